// SPDX-License-Identifier: MIT
// Extrinsics end to end on rendered data (label perception): a camera mounted 2 deg and a few cm
// away from the calibration the companion was given (a known mount error), frames rendered by
// the synthetic camera with the TRUE mount while the vehicle moves in front of a tag at a known
// pose, then the companion's own path: app::FrameTags (the AprilTag detector dock_onboard runs)
// -> app::TagGlue with the vehicle's pose history -> its detection sink, i.e. the lines
// `dock_onboard --record-detections` writes -> the dock_calibrate program (extrinsics) -> the
// mount recovered within 0.3 deg and 5 mm. The vehicle's pose history here is the true pose (a
// flight's would be the EKF's, whose error adds to the result).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "airdock/app/frame_tags.hpp"
#include "airdock/app/tag_glue.hpp"
#include "airdock/camera/synthetic_camera.hpp"
#include "airdock/core/docking_stack.hpp"
#include "airdock/perception/calibrate.hpp"

namespace ac = airdock::camera;
namespace ap = airdock::perception;
namespace fs = std::filesystem;

namespace {
constexpr double kDeg = M_PI / 180.0;
}

TEST(ExtrinsicsRecord, MountErrorRecoveredFromTheCompanionsDetectionLog) {
  const ap::CameraCalibration nominal = ac::default_calibration();  // what the companion has
  ap::CameraCalibration truth = nominal;                            // how the camera is mounted
  truth.R_F_C = Eigen::AngleAxisd(2.0 * kDeg, Eigen::Vector3d(0.3, 1.0, -0.4).normalized())
                    .toRotationMatrix() *
                nominal.R_F_C;
  truth.t_F_C += Eigen::Vector3d(0.015, -0.02, 0.03);
  const ac::PlatformGeometry geom = ac::default_geometry();
  ac::ImageEffects fx;
  fx.blur_sigma_px = 0.8;
  fx.noise_sigma = 3.0;
  auto cam = ac::SyntheticCamera::create(truth, geom, fx);
  ASSERT_TRUE(cam.has_value());
  auto tags = airdock::app::FrameTags::create(nominal, ac::detector_config_for(geom));
  ASSERT_TRUE(tags.has_value());
  airdock::app::TagGlueConfig gc;
  gc.tag_size_m = geom.tag_size_m;
  airdock::app::TagGlue glue(nominal, gc);
  std::vector<std::string> lines;
  glue.set_detection_sink([&](const std::string& l) { lines.push_back(l); });
  airdock::core::DockingStack stack;

  const ap::RigidPose tag =
      ac::upright_tag_pose(Eigen::Vector3d(5.0, 2.0, -2.5), -Eigen::Vector3d::UnitX());
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int frames = 0;
  for (int k = 0; k < 30; ++k) {
    // The vehicle moves in a 1.5 m box 1.5-3 m in front of the tag, yawing +-25 deg, rolling and
    // pitching +-10 deg.
    ap::RigidPose veh;
    veh.p = tag.p + Eigen::Vector3d(-2.25 + 0.75 * u(rng), 0.75 * u(rng), 0.9 + 0.4 * u(rng));
    const Eigen::Vector3d to_tag = tag.p - veh.p;
    const double yaw = std::atan2(to_tag.y(), to_tag.x()) + 25.0 * kDeg * u(rng);
    veh.R = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
             Eigen::AngleAxisd(10.0 * kDeg * u(rng), Eigen::Vector3d::UnitY()) *
             Eigen::AngleAxisd(10.0 * kDeg * u(rng), Eigen::Vector3d::UnitX()))
                .toRotationMatrix();
    const airdock::micros_t t = 1'000'000 + k * 100'000;
    glue.push_pose(t, veh.p, Eigen::Quaterniond(veh.R));
    const cv::Mat img = cam->render(ap::camera_pose_in_world(veh, truth), tag, t);
    const auto o = (*tags)->on_frame(ac::view_of(img), t);
    ++frames;
    if (o) glue.on_observation(*o, t + 1000, stack);
  }
  ASSERT_GE(lines.size(), 20U) << "of " << frames << " frames";

  const fs::path dir = fs::path(testing::TempDir()) / "airdock_extrinsics_record";
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    std::ofstream log(dir / "detections.csv");
    log << "# as dock_onboard --record-detections writes it\n";
    for (const auto& l : lines) log << l << "\n";
  }
  ASSERT_TRUE(ap::save_calibration((dir / "in.yml").string(), nominal));
  const Eigen::AngleAxisd aa(tag.R);
  const Eigen::Vector3d rv = aa.angle() * aa.axis();
  char args[1024];
  std::snprintf(args, sizeof args,
                " extrinsics --calib %s --log %s --tag-position %.6f,%.6f,%.6f --tag-rotation "
                "%.9f,%.9f,%.9f --out %s > %s",
                (dir / "in.yml").c_str(), (dir / "detections.csv").c_str(), tag.p.x(), tag.p.y(),
                tag.p.z(), rv.x(), rv.y(), rv.z(), (dir / "out.yml").c_str(),
                (dir / "tool.txt").c_str());
  ASSERT_EQ(std::system((std::string(DOCK_CALIBRATE_PATH) + args).c_str()), 0);
  const auto out = ap::load_calibration((dir / "out.yml").string());
  ASSERT_TRUE(out.has_value());
  const double before = Eigen::AngleAxisd(nominal.R_F_C.transpose() * truth.R_F_C).angle();
  const double rot_err = Eigen::AngleAxisd(out->R_F_C.transpose() * truth.R_F_C).angle();
  const double t_err = (out->t_F_C - truth.t_F_C).norm();
  std::printf(
      "mount error %.2f deg, %.1f mm; after dock_calibrate extrinsics on %zu recorded detections: "
      "%.3f deg, %.2f mm\n",
      before / kDeg, 1000.0 * (nominal.t_F_C - truth.t_F_C).norm(), lines.size(), rot_err / kDeg,
      1000.0 * t_err);
  EXPECT_LT(rot_err, 0.3 * kDeg);
  EXPECT_LT(t_err, 0.005);
}

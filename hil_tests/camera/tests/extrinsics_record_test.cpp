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
#include "extrinsics_views.hpp"

namespace ac = airdock::camera;
namespace ap = airdock::perception;
namespace fs = std::filesystem;

using airdock::camera::test::kDeg;

TEST(ExtrinsicsRecord, MountErrorRecoveredFromTheCompanionsDetectionLog) {
  const ap::CameraCalibration nominal = ac::default_calibration();  // what the companion has
  const ap::CameraCalibration truth =
      ac::test::mount_with_known_error(nominal);  // how the camera is mounted
  const ac::PlatformGeometry geom = ac::default_geometry();
  auto cam = ac::SyntheticCamera::create(truth, geom, ac::test::extrinsics_image_effects());
  ASSERT_TRUE(cam.has_value());
  auto tags = airdock::app::FrameTags::create(nominal, ac::detector_config_for(geom));
  ASSERT_TRUE(tags.has_value());
  airdock::app::TagGlueConfig gc;
  gc.tag_size_m = geom.tag_size_m;
  airdock::app::TagGlue glue(nominal, gc);
  std::vector<std::string> lines;
  glue.set_detection_sink([&](const std::string& l) { lines.push_back(l); });
  airdock::core::DockingStack stack;

  const ap::RigidPose tag = ac::test::extrinsics_tag();
  std::mt19937 rng(9);
  int frames = 0;
  for (int k = 0; k < 30; ++k) {
    const ap::RigidPose veh = ac::test::vehicle_pose_viewing(tag, rng);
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
  const std::string cmd = ac::test::extrinsics_command(
      DOCK_CALIBRATE_PATH, (dir / "in.yml").string(), (dir / "detections.csv").string(), tag,
      (dir / "out.yml").string(), (dir / "tool.txt").string());
  ASSERT_EQ(std::system(cmd.c_str()), 0);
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

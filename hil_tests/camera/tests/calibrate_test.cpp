// SPDX-License-Identifier: MIT
// dock_calibrate on rendered data (label perception): intrinsics from rendered chessboard images
// (library call and the tool itself) within 0.5 % of the focal length, and extrinsics R_F_C,
// t_F_C from a log of real detections on rendered frames within 0.3 deg and 5 mm.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>

#include "airdock/camera/chessboard.hpp"
#include "airdock/camera/synthetic_camera.hpp"
#include "airdock/perception/calibrate.hpp"
#include "airdock/perception/tag_detector.hpp"
#include "extrinsics_views.hpp"

namespace ac = airdock::camera;
namespace ap = airdock::perception;
namespace fs = std::filesystem;

namespace {

using airdock::camera::test::kDeg;

ap::CameraCalibration lens() {
  ap::CameraCalibration c = ap::pinhole(640, 480, 75.0 * kDeg);
  c.cx_px += 4.3;
  c.cy_px -= 2.7;
  c.fy_px = c.fx_px * 1.002;
  c.dist = {-0.11, 0.03, 0.0004, -0.0003, 0.0};
  return c;
}

std::string tool_path() {
  return DOCK_CALIBRATE_PATH;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(testing::TempDir()) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(Calibrate, IntrinsicsFromRenderedChessboards) {
  const ap::CameraCalibration truth = lens();
  const ac::ChessboardSpec board;  // 9 x 6 inner corners, 40 mm
  const fs::path dir = fresh_dir("airdock_chessboards");
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 12;
  for (int k = 0; k < n; ++k) {
    // Board 0.45-0.8 m away, tilted up to ~35 deg, spread over the image (corners of the field
    // are where distortion is observable).
    ap::RigidPose p;
    p.R = (Eigen::AngleAxisd(0.6 * u(rng), Eigen::Vector3d::UnitX()) *
           Eigen::AngleAxisd(0.6 * u(rng), Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(0.3 * u(rng), Eigen::Vector3d::UnitZ()))
              .toRotationMatrix();
    const double z = 0.45 + 0.35 * (k % 4) / 3.0;
    const Eigen::Vector3d centre_B(4 * board.square_m, 2.5 * board.square_m, 0.0);
    const Eigen::Vector3d c_C(0.25 * z * u(rng), 0.2 * z * u(rng), z);
    p.p = c_C - p.R * centre_B;  // board origin so that its centre lands at c_C
    const cv::Mat img = ac::render_chessboard(truth, board, p, 0.7, 2.0, 100 + k);
    ASSERT_FALSE(img.empty());
    char name[64];
    // Half the boards as binary PGM, half as JPEG: the two formats the folder reader takes.
    std::snprintf(name, sizeof name, "board_%02d.%s", k, k % 2 ? "jpg" : "pgm");
    ASSERT_TRUE(cv::imwrite((dir / name).string(), img));
  }
  ap::ChessboardSetup setup;
  const auto res = ap::calibrate_intrinsics_from_folder(dir.string(), setup);
  ASSERT_TRUE(res.has_value()) << ap::to_string(res.error());
  const ap::CameraCalibration& c = res->calibration;
  std::printf(
      "intrinsics: %d/%d boards, rms %.3f px; fx %.2f (true %.2f, %.3f %%), fy %.2f (%.3f "
      "%%), cx %.2f (%.2f), cy %.2f (%.2f), k1 %.4f (%.4f), k2 %.4f (%.4f)\n",
      res->images_used, res->images_total, res->rms_px, c.fx_px, truth.fx_px,
      100.0 * (c.fx_px / truth.fx_px - 1.0), c.fy_px, 100.0 * (c.fy_px / truth.fy_px - 1.0),
      c.cx_px, truth.cx_px, c.cy_px, truth.cy_px, c.dist[0], truth.dist[0], c.dist[1],
      truth.dist[1]);
  EXPECT_GE(res->images_used, 10);
  EXPECT_LT(std::abs(c.fx_px / truth.fx_px - 1.0), 0.005);
  EXPECT_LT(std::abs(c.fy_px / truth.fy_px - 1.0), 0.005);
  EXPECT_LT(std::abs(c.cx_px - truth.cx_px), 3.0);
  EXPECT_LT(std::abs(c.cy_px - truth.cy_px), 3.0);
  // The distortion model as a whole: a point at the image corner maps within 0.5 px.
  const Eigen::Vector2d corner_px(5.0, 5.0);
  const Eigen::Vector2d xn = ap::undistort_to_normalized(truth, corner_px);
  EXPECT_LT((ap::distort_normalized(c, xn) - corner_px).norm(), 0.5);

  // The tool on the same folder writes a calibration file that loads.
  const std::string out = (dir / "calib.yml").string();
  const std::string cmd = tool_path() + " intrinsics --images " + dir.string() + " --out " + out +
                          " > " + (dir / "log.txt").string() + " 2> " + (dir / "err.txt").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const auto loaded = ap::load_calibration(out);
  ASSERT_TRUE(loaded.has_value());
  EXPECT_NEAR(loaded->fx_px, c.fx_px, 1e-6);
  // It wrote identity extrinsics (no --base) and says so: dock_onboard refuses them.
  std::stringstream err;
  err << std::ifstream(dir / "err.txt").rdbuf();
  EXPECT_NE(err.str().find("warning: " + out + " has identity camera-to-body extrinsics"),
            std::string::npos)
      << err.str();
  // With --base the measured extrinsics are kept, and nothing is said.
  ap::CameraCalibration measured = *loaded;
  measured.t_F_C = Eigen::Vector3d(0.1, 0.0, 0.05);
  ASSERT_TRUE(ap::save_calibration((dir / "base.yml").string(), measured));
  const std::string cmd_base = tool_path() + " intrinsics --images " + dir.string() + " --base " +
                               (dir / "base.yml").string() + " --out " + out + " > " +
                               (dir / "log.txt").string() + " 2> " + (dir / "err.txt").string();
  ASSERT_EQ(std::system(cmd_base.c_str()), 0);
  std::stringstream err_base;
  err_base << std::ifstream(dir / "err.txt").rdbuf();
  EXPECT_EQ(err_base.str(), "");
  ASSERT_TRUE(ap::load_calibration(out).has_value());
  EXPECT_NEAR(ap::load_calibration(out)->t_F_C.x(), 0.1, 1e-9);
  // Too few boards is an error, not a guess.
  const fs::path few = fresh_dir("airdock_chessboards_few");
  fs::copy_file(dir / "board_00.pgm", few / "a.pgm");
  EXPECT_EQ(ap::calibrate_intrinsics_from_folder(few.string(), setup).error(),
            ap::CalibrateError::kTooFewViews);
  EXPECT_EQ(ap::calibrate_intrinsics_from_folder("/nonexistent", setup).error(),
            ap::CalibrateError::kNoImages);
}

TEST(Calibrate, ExtrinsicsFromDetectionLog) {
  // True mount: the documented default, perturbed by 2 deg and a few cm (what calibration finds).
  const ap::CameraCalibration truth = ac::test::mount_with_known_error(ac::default_calibration());
  const ac::PlatformGeometry geom = ac::default_geometry();
  auto cam = ac::SyntheticCamera::create(truth, geom, ac::test::extrinsics_image_effects());
  ASSERT_TRUE(cam.has_value());
  // The detector uses the nominal extrinsics: D^C does not depend on them.
  auto det = ap::TagDetector::create(ac::detector_config_for(geom), ac::default_calibration());
  ASSERT_TRUE(det.has_value());
  const ap::RigidPose tag = ac::test::extrinsics_tag();
  std::mt19937 rng(9);
  std::ostringstream log;
  log << "# t_us,tag_id,pn,pe,pd,qw,qx,qy,qz,tx,ty,tz,rx,ry,rz\n";
  int lines = 0;
  for (int k = 0; k < 24; ++k) {
    const ap::RigidPose veh = ac::test::vehicle_pose_viewing(tag, rng);
    const airdock::micros_t t = k * 100'000;
    const cv::Mat img = cam->render(ap::camera_pose_in_world(veh, truth), tag, t);
    const auto res = (*det)->detect(ac::view_of(img), t, veh);
    ASSERT_TRUE(res.has_value());
    if (res->detections.empty()) continue;
    log << ap::format_log_line(res->detections.front(), veh) << "\n";
    ++lines;
  }
  ASSERT_GE(lines, 18);
  const auto samples = ap::parse_log(log.str());
  ASSERT_TRUE(samples.has_value());
  const auto ex = ap::calibrate_extrinsics(*samples, tag);
  ASSERT_TRUE(ex.has_value()) << ap::to_string(ex.error());
  const double rot_err = Eigen::AngleAxisd(ex->R_F_C.transpose() * truth.R_F_C).angle();
  const double t_err = (ex->t_F_C - truth.t_F_C).norm();
  std::printf(
      "extrinsics from %d detections (%d used): rotation error %.3f deg, translation error "
      "%.2f mm (residual %.2f mm, %.3f deg)\n",
      lines, ex->samples_used, rot_err / kDeg, 1000.0 * t_err, 1000.0 * ex->rms_m,
      ex->rms_rot_rad / kDeg);
  EXPECT_LT(rot_err, 0.3 * kDeg);
  EXPECT_LT(t_err, 0.005);

  // The tool: log file in, calibration file out with the same extrinsics.
  const fs::path dir = fresh_dir("airdock_extrinsics");
  { std::ofstream(dir / "det.csv") << log.str(); }
  ASSERT_TRUE(ap::save_calibration((dir / "in.yml").string(), ac::default_calibration()));
  const std::string cmd = ac::test::extrinsics_command(
      tool_path(), (dir / "in.yml").string(), (dir / "det.csv").string(), tag,
      (dir / "out.yml").string(), (dir / "log.txt").string());
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const auto out = ap::load_calibration((dir / "out.yml").string());
  ASSERT_TRUE(out.has_value());
  EXPECT_LT((out->t_F_C - ex->t_F_C).norm(), 1e-4);
  EXPECT_LT(Eigen::AngleAxisd(out->R_F_C.transpose() * ex->R_F_C).angle(), 1e-4);

  // Bad logs and too little data are errors.
  EXPECT_EQ(ap::parse_log("1,2,3\n").error(), ap::CalibrateError::kBadLog);
  std::vector<ap::ExtrinsicSample> few(samples->begin(), samples->begin() + 5);
  EXPECT_EQ(ap::calibrate_extrinsics(few, tag).error(), ap::CalibrateError::kTooFewSamples);
}

// SPDX-License-Identifier: MIT
// Calibration file round trip, validation errors, and the projection maths against OpenCV.
#include "airdock/perception/calibration.hpp"

#include <cstdio>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>

namespace ap = airdock::perception;

namespace {
ap::CameraCalibration sample() {
  ap::CameraCalibration c = ap::pinhole(1280, 720, 70.0 * M_PI / 180.0);
  c.dist = {-0.12, 0.05, 0.0008, -0.0005, -0.01};
  c.R_F_C = Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 1.0, 0.1).normalized()).toRotationMatrix();
  c.t_F_C = Eigen::Vector3d(0.12, -0.01, 0.03);
  c.reprojection_rms_px = 0.21;
  return c;
}
}  // namespace

TEST(Calibration, YamlRoundTrip) {
  const ap::CameraCalibration c = sample();
  const std::string text = ap::to_yaml(c);
  EXPECT_NE(text.find("camera_matrix"), std::string::npos);
  EXPECT_NE(text.find("distortion_coefficients"), std::string::npos);
  const auto back = ap::parse_calibration(text);
  ASSERT_TRUE(back.has_value()) << ap::to_string(back.error());
  EXPECT_EQ(back->width_px, 1280);
  EXPECT_EQ(back->height_px, 720);
  EXPECT_DOUBLE_EQ(back->fx_px, c.fx_px);
  EXPECT_DOUBLE_EQ(back->cy_px, c.cy_px);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(back->dist[i], c.dist[i]);
  EXPECT_LT((back->R_F_C - c.R_F_C).norm(), 1e-12);
  EXPECT_LT((back->t_F_C - c.t_F_C).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(back->reprojection_rms_px, 0.21);
}

TEST(Calibration, FileRoundTripAndMissingFile) {
  const std::string path = testing::TempDir() + "/airdock_calib_test.yml";
  ASSERT_TRUE(ap::save_calibration(path, sample()).has_value());
  const auto back = ap::load_calibration(path);
  ASSERT_TRUE(back.has_value());
  EXPECT_DOUBLE_EQ(back->fx_px, sample().fx_px);
  std::remove(path.c_str());
  EXPECT_EQ(ap::load_calibration(path).error(), ap::CalibrationError::kFileNotFound);
}

TEST(Calibration, OpenCvSampleFileWithoutExtrinsics) {
  // The layout written by OpenCV's calibration sample (no R_F_C/t_F_C: identity, zero).
  const std::string text =
      "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
      "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
      "   data: [ 600., 0., 319.5, 0., 600., 239.5, 0., 0., 1. ]\n"
      "distortion_coefficients: !!opencv-matrix\n   rows: 5\n   cols: 1\n   dt: d\n"
      "   data: [ -0.1, 0.01, 0., 0., 0. ]\n";
  const auto c = ap::parse_calibration(text);
  ASSERT_TRUE(c.has_value()) << ap::to_string(c.error());
  EXPECT_DOUBLE_EQ(c->fx_px, 600.0);
  EXPECT_DOUBLE_EQ(c->dist[0], -0.1);
  EXPECT_TRUE(c->R_F_C.isIdentity());
}

TEST(Calibration, BadInputsGiveSpecificErrors) {
  EXPECT_EQ(ap::parse_calibration("").error(), ap::CalibrationError::kParseError);
  EXPECT_EQ(ap::parse_calibration("this is { not yaml").error(), ap::CalibrationError::kParseError);
  EXPECT_EQ(ap::parse_calibration("%YAML:1.0\n---\nimage_width: 640\n").error(),
            ap::CalibrationError::kMissingField);
  ap::CameraCalibration c = sample();
  c.fx_px = -1.0;
  EXPECT_EQ(ap::validate(c).error(), ap::CalibrationError::kBadIntrinsics);
  c = sample();
  c.width_px = 0;
  EXPECT_EQ(ap::validate(c).error(), ap::CalibrationError::kBadDimensions);
  c = sample();
  c.R_F_C(0, 0) = 2.0;
  EXPECT_EQ(ap::validate(c).error(), ap::CalibrationError::kBadExtrinsics);
  c = sample();
  c.dist[1] = std::nan("");
  EXPECT_EQ(ap::validate(c).error(), ap::CalibrationError::kBadDistortion);
  // A 3x3 distortion matrix is rejected, not silently truncated.
  std::string bad = ap::to_yaml(sample());
  const auto pos = bad.find("distortion_coefficients");
  bad =
      bad.substr(0, pos) +
      "distortion_coefficients: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [ 0., "
      "0., 0. ]\n";
  EXPECT_EQ(ap::parse_calibration(bad).error(), ap::CalibrationError::kBadDistortion);
}

TEST(Calibration, ProjectionMatchesOpenCv) {
  const ap::CameraCalibration c = sample();
  const cv::Matx33d K(c.fx_px, 0, c.cx_px, 0, c.fy_px, c.cy_px, 0, 0, 1);
  const std::vector<double> D(c.dist.begin(), c.dist.end());
  std::vector<cv::Point3d> pts{
      {0.1, -0.2, 1.5}, {-0.6, 0.3, 1.0}, {0.0, 0.0, 3.0}, {0.5, 0.35, 1.0}};
  std::vector<cv::Point2d> px;
  cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, px);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector2d p = ap::project(c, Eigen::Vector3d(pts[i].x, pts[i].y, pts[i].z));
    EXPECT_NEAR(p.x(), px[i].x, 1e-9);
    EXPECT_NEAR(p.y(), px[i].y, 1e-9);
    const Eigen::Vector2d xn = ap::undistort_to_normalized(c, p);
    EXPECT_NEAR(xn.x(), pts[i].x / pts[i].z, 1e-7);
    EXPECT_NEAR(xn.y(), pts[i].y / pts[i].z, 1e-7);
  }
  EXPECT_TRUE(std::isnan(ap::project(c, Eigen::Vector3d(0, 0, -1)).x()));
}

TEST(Calibration, CameraPoseFromVehiclePose) {
  ap::CameraCalibration c = sample();
  ap::RigidPose veh;
  veh.R = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  veh.p = Eigen::Vector3d(1, 2, -3);
  const ap::RigidPose cam = ap::camera_pose_in_world(veh, c);
  const Eigen::Vector3d p_C(0.2, 0.1, 2.0);
  EXPECT_LT((cam.p + cam.R * p_C - (veh.p + veh.R * (c.t_F_C + c.R_F_C * p_C))).norm(), 1e-12);
}

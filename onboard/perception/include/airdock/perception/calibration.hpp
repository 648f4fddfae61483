// SPDX-License-Identifier: MIT
// Camera calibration: intrinsics, lens distortion and the camera-to-body extrinsics, read from and
// written to OpenCV's calibration file format (cv::FileStorage YAML, the layout written by
// OpenCV's calibration sample: image_width, image_height, camera_matrix, distortion_coefficients)
// plus our extrinsics R_F_C (3x3) and t_F_C (3x1, metres).
// Conventions: pixel (0,0) is the CENTRE of the top-left pixel (OpenCV); camera frame C is OpenCV's
// (x right, y down, z forward); body frame F is FRD; world W is local NED; R_A_B maps B to A.
// Distortion: OpenCV's plumb-bob model k1 k2 p1 p2 k3 (Brown-Conrady), the same model that
// cv::projectPoints applies. The same file describes the real camera and the synthetic one.
// Errors: every input-driven failure returns a CalibrationError; nothing throws out of here.
#pragma once

#include <array>
#include <string>

#include <Eigen/Core>

#include "airdock/expected.hpp"

namespace airdock::perception {

// A rigid pose of frame X in the world: R (= R_W_X) maps X vectors to W, p (= p_W_X) is X's origin.
struct RigidPose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
};

struct CameraCalibration {
  int width_px = 0;
  int height_px = 0;
  double fx_px = 0.0;
  double fy_px = 0.0;
  double cx_px = 0.0;
  double cy_px = 0.0;
  std::array<double, 5> dist{};                         // k1, k2, p1, p2, k3
  Eigen::Matrix3d R_F_C = Eigen::Matrix3d::Identity();  // camera -> body (FRD)
  Eigen::Vector3d t_F_C = Eigen::Vector3d::Zero();      // camera centre in body frame, m
  double reprojection_rms_px = 0.0;  // from the intrinsic calibration; 0 if unknown
};

enum class CalibrationError {
  kFileNotFound,
  kParseError,     // not a FileStorage document
  kMissingField,   // a required key is absent
  kBadDimensions,  // image size <= 0 or absurd
  kBadIntrinsics,  // focal length <= 0, principal point outside the image, matrix not 3x3
  kBadDistortion,  // not 4, 5 coefficients or non-finite
  kBadExtrinsics,  // R_F_C not a rotation, t_F_C not 3x1 or non-finite
  kWriteFailed,
};
const char* to_string(CalibrationError e);

// Checks ranges and shapes; returns the calibration unchanged if it is usable.
Expected<CameraCalibration, CalibrationError> validate(const CameraCalibration& c);
Expected<CameraCalibration, CalibrationError> load_calibration(const std::string& path);
// Parses the text of a calibration file (same format as load_calibration).
Expected<CameraCalibration, CalibrationError> parse_calibration(const std::string& yaml_text);
Expected<void, CalibrationError> save_calibration(const std::string& path,
                                                  const CameraCalibration& c);
std::string to_yaml(const CameraCalibration& c);

// A 640x480 / 1280x720 pinhole calibration with the given horizontal field of view, centred
// principal point and no distortion (a starting point for the synthetic camera and tests).
CameraCalibration pinhole(int width_px, int height_px, double hfov_rad);

// Distorted pixel of a camera-frame point (z > 0 required; returns NaNs otherwise). Same maths as
// cv::projectPoints with the plumb-bob model.
Eigen::Vector2d project(const CameraCalibration& c, const Eigen::Vector3d& p_C);
// Distorts a normalised undistorted image point (x/z, y/z) to a pixel.
Eigen::Vector2d distort_normalized(const CameraCalibration& c, const Eigen::Vector2d& xn);
// Inverse of distort_normalized by fixed-point iteration (as cv::undistortPoints), for a pixel.
Eigen::Vector2d undistort_to_normalized(const CameraCalibration& c, const Eigen::Vector2d& px);

// The camera's horizontal field of view as a heading window of the vehicle (what the flight
// core's yaw policy needs, core::YawPolicyConfig): half_fov_rad = the smaller of the angles from
// the optical axis to the left and right image edges on the principal row (undistorted: a
// barrel lens sees wider than fx alone says); axis_yaw_B_rad = azimuth of the optical axis in
// the body frame F (atan2 of R_F_C's z column's y, x: 0 = the nose, + = to the right).
struct HorizontalFov {
  double half_fov_rad = 0.0;
  double axis_yaw_B_rad = 0.0;
};
HorizontalFov horizontal_fov(const CameraCalibration& c);

// Camera pose in the world from the vehicle (body F) pose and the extrinsics:
// R_W_C = R_W_F R_F_C, p_W_C = p_W_F + R_W_F t_F_C.
RigidPose camera_pose_in_world(const RigidPose& vehicle_W_F, const CameraCalibration& c);

}  // namespace airdock::perception

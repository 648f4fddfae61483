// SPDX-License-Identifier: MIT
// Calibration algorithms behind the dock_calibrate tool.
// 1. Intrinsics from chessboard images (OpenCV: findChessboardCorners, cornerSubPix,
//    calibrateCamera with the plumb-bob model; Zhang, "A flexible new technique for camera
//    calibration", PAMI 2000).
// 2. Extrinsics R_F_C, t_F_C from a log of tag detections of a platform at a KNOWN world pose
//    while the vehicle moves. Per sample i: a_i = R_W_F,i^T (p_W_T - p_W_F,i) is the tag centre in
//    the body frame and b_i = D^C_i the detected tag centre in the camera frame, so
//    a_i = R_F_C b_i + t_F_C; the tag axes give directions R_F_T,i = R_W_F,i^T R_W_T = R_F_C
//    R_C_T,i. R_F_C is the weighted orthogonal Procrustes solution (Kabsch/Umeyama, by SVD) over
//    the centred points and the tag axes together; t_F_C = mean(a_i - R_F_C b_i). Samples with
//    residuals over 3x the median are dropped and the fit repeated once (flipped or bad
//    detections).
// Log format (CSV, one detection a line, '#' comments): t_us, tag_id, p_W_F (n,e,d), q_W_F
// (w,x,y,z), D^C (x,y,z), rotation vector of R_C_T (x,y,z). format_log_line() writes it from a
// TagDetection.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "airdock/expected.hpp"
#include "airdock/perception/calibration.hpp"
#include "airdock/perception/tag_detector.hpp"
#include "airdock/time.hpp"

namespace airdock::perception {

struct ChessboardSetup {
  int inner_cols = 9;
  int inner_rows = 6;
  double square_m = 0.04;
  bool fix_k3 = true;  // k3 is poorly observable with few views; fixed at 0 by default
};

struct IntrinsicsResult {
  CameraCalibration calibration;  // extrinsics left at identity/zero
  int images_total = 0;
  int images_used = 0;
  double rms_px = 0.0;
};

enum class CalibrateError {
  kNoImages,
  kTooFewViews,   // fewer than 5 images with a detected board
  kSizeMismatch,  // images of different sizes
  kSolverFailed,
  kTooFewSamples,
  kBadLog,
  kDegenerate,  // the vehicle did not move/rotate enough to observe R_F_C
};
const char* to_string(CalibrateError e);

// From images already loaded (CV_8UC1). Images without a board are skipped.
struct GrayImage {
  int width = 0, height = 0;
  std::vector<unsigned char> pixels;  // row-major, width*height
};
Expected<IntrinsicsResult, CalibrateError> calibrate_intrinsics(
    const std::vector<GrayImage>& images, const ChessboardSetup& setup);
// Every readable image (.jpg / .jpeg, binary 8-bit .pgm: io/gray_image.hpp) in a folder, sorted
// by name. Other files are not images to it (PNG etc.: convert them, e.g. with ImageMagick).
Expected<IntrinsicsResult, CalibrateError> calibrate_intrinsics_from_folder(
    const std::string& folder, const ChessboardSetup& setup);

struct ExtrinsicSample {
  micros_t t_us = 0;
  int tag_id = 0;
  RigidPose vehicle_W_F;
  Eigen::Vector3d t_C_T = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_C_T = Eigen::Matrix3d::Identity();
};

struct ExtrinsicsResult {
  Eigen::Matrix3d R_F_C = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_F_C = Eigen::Vector3d::Zero();
  int samples_used = 0;
  double rms_m = 0.0;        // point residual
  double rms_rot_rad = 0.0;  // direction residual
};

// tag_W_T: the known pose of the tag in the world. use_orientation: include the tag axes.
Expected<ExtrinsicsResult, CalibrateError> calibrate_extrinsics(
    const std::vector<ExtrinsicSample>& samples, const RigidPose& tag_W_T,
    bool use_orientation = true);

std::string format_log_line(const TagDetection& d, const RigidPose& vehicle_W_F);
Expected<std::vector<ExtrinsicSample>, CalibrateError> parse_log(const std::string& text);

}  // namespace airdock::perception

// SPDX-License-Identifier: MIT
// Chessboard renderer for calibration tests: a planar board of squares (inner corners cols x rows,
// square edge in metres, one white square of margin) rendered through a CameraCalibration with the
// same ray-casting, supersampling, blur and noise as SyntheticCamera. Board frame B: origin at the
// first inner corner, x along the cols, y along the rows, z into the board (as OpenCV's object
// points (j*s, i*s, 0)). Returns CV_8UC1 of the calibration size.
#pragma once

#include <cstdint>

#include <opencv2/core.hpp>

#include "airdock/perception/calibration.hpp"

namespace airdock::camera {

struct ChessboardSpec {
  int inner_cols = 9;
  int inner_rows = 6;
  double square_m = 0.04;
};

// camera_C_B: pose of the board in the CAMERA frame (R = R_C_B, p = board origin in C).
cv::Mat render_chessboard(const perception::CameraCalibration& calibration,
                          const ChessboardSpec& board, const perception::RigidPose& camera_C_B,
                          double blur_sigma_px, double noise_sigma, std::uint64_t seed);

}  // namespace airdock::camera

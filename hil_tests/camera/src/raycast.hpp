// SPDX-License-Identifier: MIT
// Internal ray caster shared by the synthetic camera and the chessboard renderer. Scene objects
// are given in the CAMERA frame; rays are (x, y, 1) for undistorted normalised image points.
// Pixel model: OpenCV convention, pixel (u, v) covers [u-0.5, u+0.5] x [v-0.5, v+0.5]. The caster
// samples the scene at every pixel corner; a pixel whose four corners hit the same constant-valued
// surface (same tag cell, same bar face, or all background) takes that value, every other pixel
// is supersampled with s^2 samples in an N-rooks pattern (box filter; an edge's coverage
// is resolved to 1/s^2 of a pixel whatever its direction, axis-aligned included).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "airdock/perception/calibration.hpp"

namespace airdock::camera::detail {

struct Pattern {                 // a planar grid of cells; cells[j * nx + i] != 0 is white
  Eigen::Vector3d o, ex, ey, n;  // plane origin, in-plane axes, normal (= ex x ey), camera frame
  double a0 = 0.0, b0 = 0.0, cell = 0.0;
  int nx = 0, ny = 0;
  const std::uint8_t* cells = nullptr;
  double black = 0.0, white = 255.0, back = 128.0;
  int label_base = 0;
};

struct Box {  // an oriented box; axes are the columns of B (camera frame)
  Eigen::Vector3d c;
  Eigen::Matrix3d B;
  Eigen::Vector3d half;
  double shade = 100.0;
  int label_base = 0;
};

struct Scene {
  std::vector<Pattern> patterns;
  std::vector<Box> boxes;
  // Image-space bounding boxes of the objects (pixels; patterns first, then boxes), to skip
  // intersection tests; an empty rect means "test everywhere".
  std::vector<cv::Rect2d> bounds;
  double min_feature_px = 1e9;  // smallest cell or box width on screen
};

// Undistorted normalised rays at pixel corners: corner (i, j) is pixel position (i-0.5, j-0.5).
class Rays {
 public:
  explicit Rays(const perception::CameraCalibration& c);
  Eigen::Vector2d corner(int i, int j) const;  // 0 <= i <= W, 0 <= j <= H
  [[nodiscard]] bool distorted() const { return !map_.empty(); }

 private:
  static constexpr int kStep = 4;  // pixel corners between exact solves
  perception::CameraCalibration c_;
  cv::Mat map_;  // CV_64FC2 coarse grid of undistorted rays when the lens has distortion
};

// Projects object vertices to fill scene.bounds and min_feature_px; returns the union rect
// clipped to the image (the whole image if any vertex is behind the camera).
cv::Rect finish_scene(Scene& scene, const perception::CameraCalibration& c);

// Paints the scene into img (CV_32FC1, background already in it) inside roi (image pixels);
// img's top-left pixel is image pixel `origin`.
void cast(const Scene& scene, const Rays& rays, const cv::Rect& roi, int supersample, cv::Mat& img,
          cv::Point origin);

}  // namespace airdock::camera::detail

// SPDX-License-Identifier: MIT
#include "airdock/camera/chessboard.hpp"

#include <vector>

#include <opencv2/imgproc.hpp>

#include "raycast.hpp"

namespace airdock::camera {

cv::Mat render_chessboard(const perception::CameraCalibration& calibration,
                          const ChessboardSpec& board, const perception::RigidPose& camera_C_B,
                          double blur_sigma_px, double noise_sigma, std::uint64_t seed) {
  if (!perception::validate(calibration) || board.inner_cols < 2 || board.inner_rows < 2 ||
      !(board.square_m > 0.0)) {
    return {};
  }
  // Squares: (cols + 1) x (rows + 1) around the inner corners, plus one white square of margin.
  const int nx = board.inner_cols + 3;
  const int ny = board.inner_rows + 3;
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(nx * ny), 1);
  for (int j = 1; j < ny - 1; ++j) {
    for (int i = 1; i < nx - 1; ++i) {
      cells[static_cast<std::size_t>(j * nx + i)] = ((i + j) % 2 == 0) ? 0 : 1;
    }
  }
  detail::Scene s;
  detail::Pattern p;
  p.o = camera_C_B.p;
  p.ex = camera_C_B.R.col(0);
  p.ey = camera_C_B.R.col(1);
  p.n = camera_C_B.R.col(2);
  p.cell = board.square_m;
  p.nx = nx;
  p.ny = ny;
  p.a0 = -2.0 * board.square_m;
  p.b0 = -2.0 * board.square_m;
  p.cells = cells.data();
  p.black = 30.0;
  p.white = 220.0;
  p.back = 90.0;
  s.patterns.push_back(p);
  const detail::Rays rays(calibration);
  cv::Mat img(calibration.height_px, calibration.width_px, CV_32FC1, cv::Scalar(120.0));
  const cv::Rect roi = detail::finish_scene(s, calibration);
  detail::cast(s, rays, roi, 4, img, cv::Point(0, 0));
  if (blur_sigma_px > 0.0) cv::GaussianBlur(img, img, cv::Size(0, 0), blur_sigma_px);
  if (noise_sigma > 0.0) {
    cv::Mat n(img.size(), CV_32FC1);
    cv::RNG rng(seed);
    rng.fill(n, cv::RNG::NORMAL, 0.0, noise_sigma);
    img += n;
  }
  cv::Mat out;
  img.convertTo(out, CV_8UC1);
  return out;
}

}  // namespace airdock::camera

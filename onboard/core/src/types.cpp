// SPDX-License-Identifier: MIT
#include "airdock/core/types.hpp"

#include <cmath>
#include <numbers>

namespace airdock::core {

double wrap_pi(double angle_rad) {
  if (!std::isfinite(angle_rad)) return 0.0;
  double a = std::fmod(angle_rad + std::numbers::pi, 2.0 * std::numbers::pi);
  if (a <= 0.0) a += 2.0 * std::numbers::pi;
  return a - std::numbers::pi;
}

Mat3 rot_z(double yaw_rad) {
  const double c = std::cos(yaw_rad);
  const double s = std::sin(yaw_rad);
  Mat3 R;
  R << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return R;
}

double yaw_of(const Mat3& R_W_B) {
  return std::atan2(R_W_B(1, 0), R_W_B(0, 0));
}

}  // namespace airdock::core

// SPDX-License-Identifier: MIT
#include "airdock/world/wind.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace airdock::world {

Wind::Wind(const WindParams& p, Rng rng, Rng platform_rng) : p_(p), rng_(rng), rng2_(platform_rng) {
  // Air moving TO the opposite of where it comes from.
  mean_ = -p_.mean_speed_mps *
          Eigen::Vector3d(std::cos(p_.from_heading_rad), std::sin(p_.from_heading_rad), 0.0);
  current_ = mean_;
  platform_ = mean_;
}

Eigen::Vector3d Wind::step(double dt_s, double separation_m) {
  const double w = p_.mean_speed_mps;
  const double tau = p_.length_scale_m / std::max(w, 1.0);
  const double sh = std::max(p_.sigma_horizontal_frac * w, p_.sigma_floor_mps);
  const double sv = std::max(p_.sigma_vertical_frac * w, 0.5 * p_.sigma_floor_mps);
  // Exact discretisation of the OU process: stationary variance sigma^2 regardless of dt.
  const double a = std::exp(-dt_s / tau);
  const double b = std::sqrt(1.0 - a * a);
  gust_.x() = a * gust_.x() + b * sh * rng_.normal();
  gust_.y() = a * gust_.y() + b * sh * rng_.normal();
  gust_.z() = a * gust_.z() + b * sv * rng_.normal();
  gust2_.x() = a * gust2_.x() + b * sh * rng2_.normal();
  gust2_.y() = a * gust2_.y() + b * sh * rng2_.normal();
  gust2_.z() = a * gust2_.z() + b * sv * rng2_.normal();
  const double rho = std::exp(-std::max(0.0, separation_m) / p_.length_scale_m);

  Eigen::Vector3d discrete = Eigen::Vector3d::Zero();
  t_ += dt_s;
  if (p_.scheduled_gust_s >= 0.0 && !scheduled_done_ && t_ >= p_.scheduled_gust_s) {
    scheduled_done_ = true;
    discrete_t_ = 0.0;
    discrete_dir_ = -Eigen::Vector3d(std::cos(p_.gust_from_rad), std::sin(p_.gust_from_rad), 0.0);
  }
  if (p_.gust_rate_hz > 0.0 || discrete_t_ >= 0.0) {
    if (discrete_t_ < 0.0 && p_.gust_rate_hz > 0.0 && rng_.bernoulli(p_.gust_rate_hz * dt_s)) {
      discrete_t_ = 0.0;
      const double ang = rng_.uniform(0.0, 2.0 * std::numbers::pi);
      discrete_dir_ = Eigen::Vector3d(std::cos(ang), std::sin(ang), 0.0);
    }
    if (discrete_t_ >= 0.0) {
      discrete_t_ += dt_s;
      if (discrete_t_ >= p_.gust_duration_s) {
        discrete_t_ = -1.0;
      } else {
        const double s =
            0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * discrete_t_ / p_.gust_duration_s));
        discrete = p_.gust_peak_mps * s * discrete_dir_;
      }
    }
  }
  current_ = mean_ + gust_ + discrete;
  platform_ = mean_ + rho * gust_ + std::sqrt(1.0 - rho * rho) * gust2_ + discrete;
  return current_;
}

}  // namespace airdock::world

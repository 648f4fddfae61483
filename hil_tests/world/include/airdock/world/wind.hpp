// SPDX-License-Identifier: MIT
// airdock::world::Wind: spatially uniform wind over the test range, mean plus gusts, in NED
// (m/s, the direction the air moves TO). Gusts are a first-order Gauss-Markov (Dryden-like)
// process per axis with the low-altitude turbulence intensities of MIL-F-8785C / MIL-HDBK-1797:
// sigma_u = sigma_v ~= 0.2 * W and sigma_w ~= 0.1 * W near the ground (h ~ 3 m), length scale
// L_u ~= 23 m (h = 10 ft), so the correlation time is L_u / max(W, 1 m/s).
// Optional discrete (1 - cos) gusts per MIL-F-8785C. Deterministic for a given Rng.
// Two points: the follower's wind (velocity_ned) and the platform's (platform_ned). Turbulence is
// not uniform in space: the platform's gust is the follower's decorrelated with their separation
// r, rho = exp(-r / L) (the exponential spatial correlation of the von Karman / Dryden models at
// separations below L; Etkin, "Dynamics of Atmospheric Flight", ch. 13), from an independent
// second process of the same statistics: g_P = rho g_F + sqrt(1 - rho^2) g_2 (same variance). The
// mean and the discrete gusts are common to both. The second process has its own Rng (given),
// so the follower's wind is the same sequence as with one point.
#pragma once

#include <Eigen/Core>

#include "airdock/world/rng.hpp"

namespace airdock::world {

struct WindParams {
  double mean_speed_mps = 0.0;    // scenario: the paper logs 0.75-1.8 m/s on stationary trials
  double from_heading_rad = 0.0;  // direction the wind comes FROM (meteorological), 0 = north
  // Intensity as fractions of the mean (MIL-F-8785C low altitude, h ~ 3 m; see header).
  double sigma_horizontal_frac = 0.2;
  double sigma_vertical_frac = 0.1;
  double sigma_floor_mps = 0.05;  // calm air is never perfectly still (assumed small floor)
  double length_scale_m = 23.0;   // L_u at h = 10 ft (MIL-F-8785C)
  // Discrete gusts: Poisson events of a (1 - cos) gust of this peak, each lasting gust_duration_s.
  double gust_rate_hz = 0.0;
  double gust_peak_mps = 0.0;
  double gust_duration_s = 2.0;
  // One scheduled (1 - cos) gust of gust_peak_mps at this time (< 0: none), blowing from
  // gust_from_rad (scenario: a gust at a chosen moment of the approach).
  double scheduled_gust_s = -1.0;
  double gust_from_rad = 0.0;
};

class Wind {
 public:
  Wind(const WindParams& p, Rng rng, Rng platform_rng);
  // Advances the gust state by dt_s and returns the follower's wind at the new time; the
  // platform, separation_m away, gets platform_ned().
  Eigen::Vector3d step(double dt_s, double separation_m = 0.0);
  [[nodiscard]] Eigen::Vector3d velocity_ned() const { return current_; }
  [[nodiscard]] Eigen::Vector3d platform_ned() const { return platform_; }
  [[nodiscard]] Eigen::Vector3d mean_ned() const { return mean_; }

 private:
  WindParams p_;
  Rng rng_;
  Eigen::Vector3d mean_;
  Eigen::Vector3d gust_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d current_;
  Rng rng2_;
  Eigen::Vector3d gust2_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d platform_;
  double discrete_t_ = -1.0;  // time into the current discrete gust, < 0 when none
  double t_ = 0.0;
  bool scheduled_done_ = false;
  Eigen::Vector3d discrete_dir_{Eigen::Vector3d::UnitX()};
};

}  // namespace airdock::world

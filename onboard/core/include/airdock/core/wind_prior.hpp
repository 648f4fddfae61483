// SPDX-License-Identifier: MIT
// WindPrior: the wind from the follower's own disturbance estimate, and from it the drag force on
// the docking platform, the known input of the leader filter's pendulum (LeaderFilter::
// set_swing_input). World frame local NED, SI units, time micros_t; horizontal only (z = 0).
//
// Why: the GNSS-vision difference cannot tell the leader receiver's bias from the bar's steady
// wind deflection l F / (m g) (docs/core.md, "The bar is a pendulum"), so in strong wind the bar
// estimate trailed the deflection by 2-10 cm. The follower is in the same air mass and its EKF
// already measures the wind's push on itself; with the platform's drag and mass (vehicle
// knowledge, measured on the real platform) that fixes the deflection's mean.
//
// 1. Wind from the follower (its own drag model, measured in calm air: flights at known speeds,
//    or the rotor-drag coefficient of Faessler et al. 2018 plus the frame's Cd A):
//      d_h = -k_r v_air - c_b |v_air| v_air,   v_air = v_follower - w   (horizontal)
//    is inverted for |v_air| (k_r s + c_b s^2 = |d_h|, one positive root), v_air pointing
//    against d_h, so w = v_follower + s d_h / |d_h|. Sign check: hovering in a wind blowing to
//    the east the drag pushes the follower east (d_h east) and w comes out east.
// 2. Low-pass of w with tau_s (the EKF's disturbance is noisy and lags ~0.3 s; the platform's
//    pendulum filters gusts above ~0.7 Hz anyway; the wind at the platform, metres away, is the
//    same only on average: turbulence of L_u ~ 23 m decorrelates over the separation).
// 3. Platform drag in its own air-relative velocity (a moving platform feels its speed as
//    head wind): F = 1/2 rho CdA |w - v_P| (w - v_P); the input is F / m (m/s^2), clamped to
//    max_tilt (the small-angle pendulum model is void beyond).
// The errors of all three (drag figures to ~20 %, the wind's spatial variation, accelerometer
// bias ~0.05 m/s^2 = ~0.15 m/s of wind) are the filter's business: it carries the remainder as
// its f state, with the relative error LeaderFilterConfig::swing_input_rel_sigma.
// Errors: non-finite inputs are ignored (update returns false); valid() is false until the
// first update and after reset(). No allocation. Not thread-safe (one owner).
#pragma once

#include "airdock/core/types.hpp"

namespace airdock::core {

struct WindPriorConfig {
  // Off unless the platform's figures are configured (platform_mass_kg, platform_cda_m2 > 0).
  bool enabled = false;
  // The follower's horizontal drag per unit mass: linear rotor drag (1/s) and the quadratic
  // body drag rho CdA / (2 m) (1/m).
  double follower_rotor_drag_per_s = 0.35;
  double follower_body_drag_per_m = 0.0;
  // The platform (what swings under the antenna): mass (kg) and Cd x A (m^2), air density.
  double platform_mass_kg = 0.0;
  double platform_cda_m2 = 0.0;
  double air_density_kgpm3 = 1.225;  // ISA sea level; set it for the site's altitude / weather
  double tau_s = 1.0;                // low-pass of the wind estimate
  double max_wind_mps = 15.0;        // clamp (a follower that cannot hover in it is not docking)
  double max_tilt_rad = 0.35;        // clamp of F / (m g) (small-angle pendulum)
  // The disturbance estimate settles ~1 s after the stack takes control (DockingStack): no
  // input before (the filter then keeps its previous input, initially 0).
  airdock::micros_t settle_us = 1'000'000;
};

// Horizontal air velocity (NED, m/s, where the air moves to) from the follower's horizontal
// disturbance acceleration d_h and its velocity (z of both ignored).
Vec3 wind_from_disturbance(const WindPriorConfig& c, const Vec3& d_mps2,
                           const Vec3& v_follower_mps);
// Horizontal drag force per platform mass (m/s^2 NED) in the wind w for a platform moving at v_P,
// clamped to g tan(max_tilt). Zero when the platform's figures are not set.
Vec3 platform_drag_specific_force(const WindPriorConfig& c, const Vec3& wind_mps,
                                  const Vec3& v_platform_mps);

class WindPrior {
 public:
  explicit WindPrior(const WindPriorConfig& c = {}) : cfg_(c) {}
  void reset() { valid_ = false; }
  // One sample of the follower's disturbance estimate and velocity at t_us.
  bool update(airdock::micros_t t_us, const Vec3& d_mps2, const Vec3& v_follower_mps);
  bool valid() const { return valid_; }
  Vec3 wind_mps() const { return w_; }
  // The input of LeaderFilter::set_swing_input for the platform's current velocity.
  Vec3 platform_force_mps2(const Vec3& v_platform_mps) const {
    return platform_drag_specific_force(cfg_, w_, v_platform_mps);
  }

 private:
  WindPriorConfig cfg_;
  bool valid_ = false;
  airdock::micros_t t_us_ = 0;
  Vec3 w_ = Vec3::Zero();
};

}  // namespace airdock::core

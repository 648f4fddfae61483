// SPDX-License-Identifier: MIT
// Minimum-jerk motion primitives in closed form, after M. W. Mueller, M. Hehn, R. D'Andrea,
// "A computationally efficient motion primitive for quadrocopter trajectory generation",
// IEEE T-RO 31(6), 2015 (written from the paper's equations; no code of theirs is used).
//
// Contract
// - Each axis is independent. The jerk-optimal trajectory of one axis over [0, T] is
//     j(t) = alpha/2 t^2 + beta t + gamma                                     (paper Eq. 9-10)
//     a(t) = alpha/6 t^3 + beta/2 t^2 + gamma t + a0
//     v(t) = alpha/24 t^4 + beta/6 t^3 + gamma/2 t^2 + a0 t + v0
//     p(t) = alpha/120 t^5 + beta/24 t^4 + gamma/6 t^3 + a0/2 t^2 + v0 t + p0
//   with (alpha, beta, gamma) from the terminal-state differences (paper Eq. 22 fully specified,
//   Eq. 24 for position + velocity fixed and acceleration free; the free case has j(T) = 0).
// - Units: SI (m, m/s, m/s^2, s). Frame: whatever the caller uses (world NED in airdock).
// - T must be finite and > 0 (kMinDuration_s); otherwise the factory returns kBadDuration.
//   Non-finite states return kNonFinite. Sampling outside [0, T] extrapolates the polynomial
//   (callers clamp; Primitive3::sample clamps to [0, T] and holds nothing beyond).
// - Cost: J = integral_0^T |j(t)|^2 dt (paper Eq. 21 per axis, summed over axes).
// - Cost of a call: a few tens of flops; no allocation. Value types, freely copyable; a
//   primitive carries no cache, so regenerating never leaves stale data (cf. the pitfall of the
//   published code noted in shared/reference/measured-baselines.md §1).
#pragma once

#include <array>

#include "airdock/core/types.hpp"
#include "airdock/expected.hpp"

namespace airdock::core {

enum class MinJerkError { kBadDuration, kNonFinite };

inline constexpr double kMinDuration_s = 1e-3;

// Per-axis state (position, velocity, acceleration) in SI units.
struct AxisState {
  double p = 0.0;
  double v = 0.0;
  double a = 0.0;
};

// One axis of a primitive: initial state + the three coefficients of the optimal jerk.
struct MinJerkAxis {
  double p0 = 0.0, v0 = 0.0, a0 = 0.0;
  double alpha = 0.0, beta = 0.0, gamma = 0.0;
  double T = 1.0;

  double pos(double t) const;
  double vel(double t) const;
  double acc(double t) const;
  double jerk(double t) const;
  double snap(double t) const { return alpha * t + beta; }
  // Integral of jerk^2 over [0, T] (closed form).
  double cost() const;
};

// Position and velocity fixed at T, acceleration free (the docking case).
Expected<MinJerkAxis, MinJerkError> min_jerk_free_acc(const AxisState& s0, double pf, double vf,
                                                      double T_s);
// Position, velocity and acceleration fixed at T.
Expected<MinJerkAxis, MinJerkError> min_jerk_full(const AxisState& s0, double pf, double vf,
                                                  double af, double T_s);

// Three axes sharing one duration.
struct Primitive3 {
  std::array<MinJerkAxis, 3> axis{};
  double T_s = 1.0;

  Vec3 pos(double t) const;
  Vec3 vel(double t) const;
  Vec3 acc(double t) const;
  Vec3 jerk(double t) const;
  Vec3 snap(double t) const;
  Vec3 alpha() const { return {axis[0].alpha, axis[1].alpha, axis[2].alpha}; }
  // p, v, a, j at t clamped to [0, T]; yaw fields are left at 0 (yaw is planned separately).
  RefState sample(double t) const;
  double cost() const;
};

// Docking case: to (pf, vf) with free terminal acceleration, from (p0, v0, a0).
Expected<Primitive3, MinJerkError> min_jerk_free_acc(const Vec3& p0, const Vec3& v0, const Vec3& a0,
                                                     const Vec3& pf, const Vec3& vf, double T_s);
// Fully specified case.
Expected<Primitive3, MinJerkError> min_jerk_full(const Vec3& p0, const Vec3& v0, const Vec3& a0,
                                                 const Vec3& pf, const Vec3& vf, const Vec3& af,
                                                 double T_s);

}  // namespace airdock::core

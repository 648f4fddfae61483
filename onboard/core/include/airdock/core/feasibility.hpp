// SPDX-License-Identifier: MIT
// Feasibility tests of a Primitive3 (world NED), after Mueller, Hehn, D'Andrea (T-RO 2015) §IV.
//
// Input feasibility (paper §IV-A). The collective specific thrust is f(t) = |a(t) - g| with
// g = (0, 0, +9.80665) in NED; the body-rate component that tilts the thrust obeys
// |omega_xy| <= |j| / f (paper Eq. 32). On a section [t1, t2] per-axis bounds of a (endpoints +
// roots of the quadratic jerk) and of |j| (endpoints + vertex) bound f and |omega|; the section
// is declared:
//   - kFeasible when every bound is inside the limits (a rigorous bound: no point of the section
//     can violate them);
//   - kInfeasibleThrustHigh/Low or kInfeasibleRates when a sampled point (a section end) is
//     outside the limits (rates: the exact |n x dn/dt| at that point, not the |j|/f bound);
//   - otherwise split in two (recursive bisection) until a section is shorter than
//     min_section_s, which returns kIndeterminable.
// kIndeterminable means "can't tell" and callers MUST treat it as infeasible (is_feasible()).
// The limits are tightened by the margin before testing: f in [f_min (1 + m), f_max (1 - m)],
// |omega| <= omega_max (1 - m).
//
// Position feasibility against a half-plane {x : n . (x - point) >= margin}: the signed distance
// along n is a quintic in t. Its minimum over [t_from, t_to] is bracketed by the Bernstein
// coefficients of the quintic on that section (convex-hull property, closed form, no roots, no
// division by a possibly-zero leading coefficient, so no NaN holes); ambiguous sections are
// split by de Casteljau subdivision, and when the gap between bound and sample stays open below
// kMinPlaneSection_s the verdict is kIndeterminable (= infeasible). Non-finite input returns
// kIndeterminable.
// Cost: input check ~tens of ns for typical primitives; plane check ~20 ns without subdivision.
#pragma once

#include <cstdint>
#include <span>

#include "airdock/core/min_jerk.hpp"

namespace airdock::core {

enum class InputFeasibility : std::uint8_t {
  kFeasible = 0,
  kIndeterminable,  // can't tell within min_section_s: treat as infeasible
  kInfeasibleThrustHigh,
  kInfeasibleThrustLow,
  kInfeasibleRates,
  kInfeasibleTilt,  // check_tilt: the thrust axis leans further from vertical than allowed
  kCount
};

enum class PositionFeasibility : std::uint8_t {
  kFeasible = 0,
  kIndeterminable,  // can't tell: treat as infeasible
  kInfeasible,
  kCount
};

constexpr bool is_feasible(InputFeasibility r) {
  return r == InputFeasibility::kFeasible;
}
constexpr bool is_feasible(PositionFeasibility r) {
  return r == PositionFeasibility::kFeasible;
}
const char* to_string(InputFeasibility r);
const char* to_string(PositionFeasibility r);

struct InputLimits {
  double f_min_mps2 = 5.0;      // minimum collective specific thrust (m/s^2), > 0
  double f_max_mps2 = 30.0;     // maximum collective specific thrust (m/s^2)
  double omega_max_rps = 20.0;  // maximum tilt body rate |omega_xy| (rad/s)
  double min_section_s = 0.02;  // bisection stops here (kIndeterminable)
  double margin = 0.0;          // relative margin in [0, 0.5): limits tightened by it
};

// Half-plane: feasible where n . (x - point) >= 0 (n need not be unit; it is normalised).
// Active only for primitive time t in [t_from_s, t_to_s] (clamped to [0, T]); the defaults
// cover the whole primitive.
struct HalfPlane {
  Vec3 point_m = Vec3::Zero();
  Vec3 normal = Vec3(0.0, 0.0, -1.0);
  double t_from_s = 0.0;
  double t_to_s = 1e9;
};

inline constexpr double kMinPlaneSection_s = 1e-3;

// Input feasibility over [t1, t2] of the primitive (defaults: the whole primitive).
InputFeasibility check_input(const Primitive3& prim, const InputLimits& lim);
InputFeasibility check_input(const Primitive3& prim, const InputLimits& lim, double t1_s,
                             double t2_s);

// Position feasibility of the trajectory of a point p(t) + offset (offset constant in world,
// e.g. zero for the centre of mass) against one half-plane, with a distance margin (m).
PositionFeasibility check_half_plane(const Primitive3& prim, const HalfPlane& plane,
                                     double margin_m = 0.0);
// All planes; the first non-feasible verdict is returned (kFeasible for an empty list).
PositionFeasibility check_half_planes(const Primitive3& prim, std::span<const HalfPlane> planes,
                                      double margin_m = 0.0);

// Tilt feasibility over the whole primitive: the thrust axis (a - g) within max_tilt_rad of
// vertical (up), i.e. |a_horizontal| <= tan(max_tilt) (g - a_d), by the same sections as
// check_input (per-axis acceleration bounds from the ends and the jerk's roots; a sampled point
// outside settles kInfeasibleTilt; sections below lim.min_section_s give kIndeterminable). The
// attitude controller (attitude.hpp g_kin) clamps the tilt: a plan that needs more is not flown
// as planned. max_tilt_rad in (0, pi/2).
InputFeasibility check_tilt(const Primitive3& prim, double max_tilt_rad, const InputLimits& lim);
// The exact tilt (rad) of the thrust axis from vertical at t.
double tilt_at(const Primitive3& prim, double t_s);

// Exact thrust magnitude and tilt-rate magnitude at time t (used by the checks at sample
// points and by tests / dense sampling): f = |a - g|, |omega_xy| = |j - n (n . j)| / f.
double thrust_at(const Primitive3& prim, double t_s);
double tilt_rate_at(const Primitive3& prim, double t_s);

}  // namespace airdock::core

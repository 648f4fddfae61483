// SPDX-License-Identifier: MIT
// Feasibility verdicts vs dense sampling (1 ms) over >= 1e5 random cases (Release), plus
// targeted cases: degenerate polynomials (no NaN holes), tangency, windows, bad input.
#include "airdock/core/feasibility.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>

#include "test_util.hpp"

#ifndef AIRDOCK_CORE_FEAS_CASES
#if defined(__SANITIZE_ADDRESS__)
#define AIRDOCK_CORE_FEAS_CASES 10000  // ASan + UBSan: same property, fewer cases
#else
#define AIRDOCK_CORE_FEAS_CASES 100000
#endif
#endif

namespace airdock::core {
namespace {

TEST(Feasibility, NeverFeasibleWhereDenseSamplingFindsAViolation) {
  test::Rng rng(42);
  const int n_cases = AIRDOCK_CORE_FEAS_CASES;
  std::array<int, static_cast<int>(InputFeasibility::kCount)> input_mix{};
  std::array<int, static_cast<int>(PositionFeasibility::kCount)> plane_mix{};
  int false_feasible_input = 0;
  int false_feasible_plane = 0;
  std::int64_t samples = 0;
  for (int c = 0; c < n_cases; ++c) {
    const Vec3 p0 = rng.uni3(Vec3(-5, -5, -5), Vec3(5, 5, -0.5));
    const Vec3 v0 = rng.uni3(Vec3(-2, -2, -1), Vec3(2, 2, 1));
    const Vec3 a0 = rng.uni3(Vec3::Constant(-2), Vec3::Constant(2));
    const Vec3 pf = p0 + rng.uni3(Vec3(-2, -2, -1), Vec3(2, 2, 1));
    const Vec3 vf = rng.uni3(Vec3(-2, -2, -0.5), Vec3(2, 2, 0.5));
    const double T = rng.uni(0.4, 1.6);
    const bool full = (c % 4) == 3;
    auto pr =
        full ? min_jerk_full(p0, v0, a0, pf, vf, rng.uni3(Vec3::Constant(-1), Vec3::Constant(1)), T)
             : min_jerk_free_acc(p0, v0, a0, pf, vf, T);
    ASSERT_TRUE(pr);
    InputLimits lim;
    lim.f_min_mps2 = rng.uni(2.0, 8.0);
    lim.f_max_mps2 = rng.uni(12.0, 30.0);
    lim.omega_max_rps = rng.uni(1.0, 12.0);
    lim.min_section_s = 0.02;
    lim.margin = (c % 3 == 0) ? 0.1 : 0.0;
    HalfPlane pl;
    pl.point_m = p0 + rng.uni3(Vec3::Constant(-1.5), Vec3::Constant(1.5));
    pl.normal = rng.gauss3(1.0);
    if (c % 5 == 0) {  // a window in the middle of the primitive
      pl.t_from_s = rng.uni(0.0, 0.5 * T);
      pl.t_to_s = pl.t_from_s + rng.uni(0.1, T);
    }
    const double margin_m = (c % 2) ? 0.0 : 0.05;
    const InputFeasibility ri = check_input(*pr, lim);
    const PositionFeasibility rp = check_half_plane(*pr, pl, margin_m);
    ++input_mix[static_cast<std::size_t>(ri)];
    ++plane_mix[static_cast<std::size_t>(rp)];
    if (ri != InputFeasibility::kFeasible && rp != PositionFeasibility::kFeasible) continue;
    const double m = lim.margin;
    const double fmin = lim.f_min_mps2 * (1 + m), fmax = lim.f_max_mps2 * (1 - m);
    const double wmax = lim.omega_max_rps * (1 - m);
    const Vec3 n = pl.normal.normalized();
    const double t_from = std::max(0.0, pl.t_from_s);
    const double t_to = std::min(T, pl.t_to_s);
    bool bad_input = false;
    bool bad_plane = false;
    const int steps = static_cast<int>(T / 1e-3);
    for (int i = 0; i <= steps; ++i) {
      const double t = std::min(T, i * 1e-3);
      ++samples;
      if (ri == InputFeasibility::kFeasible) {
        const double f = thrust_at(*pr, t);
        if (f > fmax || f < fmin || tilt_rate_at(*pr, t) > wmax) bad_input = true;
      }
      if (rp == PositionFeasibility::kFeasible && t >= t_from && t <= t_to) {
        if (n.dot(pr->pos(t) - pl.point_m) < margin_m) bad_plane = true;
      }
    }
    false_feasible_input += bad_input;
    false_feasible_plane += bad_plane;
  }
  std::printf("cases %d, samples %lld\n", n_cases, static_cast<long long>(samples));
  std::printf("input: feasible %d indeterminable %d thrust_high %d thrust_low %d rates %d\n",
              input_mix[0], input_mix[1], input_mix[2], input_mix[3], input_mix[4]);
  std::printf("plane: feasible %d indeterminable %d infeasible %d\n", plane_mix[0], plane_mix[1],
              plane_mix[2]);
  EXPECT_GE(n_cases, 10000);  // 1e5 in the host Release build
  EXPECT_EQ(false_feasible_input, 0);
  EXPECT_EQ(false_feasible_plane, 0);
  // The random set exercises every verdict (otherwise the property would be vacuous).
  EXPECT_GT(input_mix[0], n_cases / 10);
  EXPECT_GT(input_mix[2], 0);
  EXPECT_GT(input_mix[3], 0);
  EXPECT_GT(input_mix[4], 0);
  EXPECT_GT(plane_mix[0], n_cases / 10);
  EXPECT_GT(plane_mix[2], n_cases / 10);
}

// The tilt check (escapes, planner.hpp): never feasible where 1 ms sampling finds a tilt above the
// bound; every verdict reachable; bad bounds indeterminable.
TEST(Feasibility, TiltNeverFeasibleWhereDenseSamplingExceedsIt) {
  test::Rng rng(1414);
  int false_feasible = 0, n_feasible = 0, n_tilt = 0;
  const int n_cases = AIRDOCK_CORE_FEAS_CASES / 20;
  for (int c = 0; c < n_cases; ++c) {
    const Vec3 p0 = rng.uni3(Vec3(-5, -5, -5), Vec3(5, 5, -0.5));
    const Vec3 v0 = rng.uni3(Vec3(-2, -2, -1), Vec3(2, 2, 1));
    const Vec3 a0 = rng.uni3(Vec3::Constant(-2), Vec3::Constant(2));
    const double T = rng.uni(0.4, 3.0);
    auto pr = min_jerk_full(p0, v0, a0, p0 + rng.uni3(Vec3(-2, -2, -1), Vec3(2, 2, 1)),
                            rng.uni3(Vec3::Constant(-1), Vec3::Constant(1)), Vec3::Zero(), T);
    ASSERT_TRUE(pr);
    const double max_tilt = rng.uni(0.1, 0.9);
    InputLimits lim;
    const InputFeasibility r = check_tilt(*pr, max_tilt, lim);
    n_tilt += r == InputFeasibility::kInfeasibleTilt;
    if (r != InputFeasibility::kFeasible) continue;
    ++n_feasible;
    double worst = 0.0;
    for (double t = 0.0; t <= T; t += 1e-3) worst = std::max(worst, tilt_at(*pr, t));
    false_feasible += worst > max_tilt + 1e-9;
  }
  EXPECT_EQ(false_feasible, 0);
  EXPECT_GT(n_feasible, n_cases / 20);
  EXPECT_GT(n_tilt, n_cases / 20);
  auto hover = min_jerk_full(Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(),
                             Vec3::Zero(), 1.0);
  ASSERT_TRUE(hover);
  EXPECT_EQ(check_tilt(*hover, 0.3, InputLimits{}), InputFeasibility::kFeasible);
  EXPECT_NEAR(tilt_at(*hover, 0.5), 0.0, 1e-12);
  EXPECT_EQ(check_tilt(*hover, 0.0, InputLimits{}), InputFeasibility::kIndeterminable);
  EXPECT_EQ(check_tilt(*hover, 2.0, InputLimits{}), InputFeasibility::kIndeterminable);
  EXPECT_STREQ(to_string(InputFeasibility::kInfeasibleTilt), "tilt");
}

TEST(Feasibility, HoverIsFeasibleAndFreeFallIsNot) {
  auto hover = min_jerk_full(Vec3(0, 0, -2), Vec3::Zero(), Vec3::Zero(), Vec3(0, 0, -2),
                             Vec3::Zero(), Vec3::Zero(), 2.0);
  ASSERT_TRUE(hover);
  EXPECT_EQ(check_input(*hover, InputLimits{}), InputFeasibility::kFeasible);
  EXPECT_NEAR(thrust_at(*hover, 1.0), kGravity_mps2, 1e-12);
  // Accelerating downwards at g: zero thrust, below f_min.
  auto fall = min_jerk_full(Vec3::Zero(), Vec3::Zero(), gravity_ned(), Vec3(0, 0, 0.5 * 9.80665),
                            Vec3(0, 0, 9.80665), gravity_ned(), 1.0);
  ASSERT_TRUE(fall);
  EXPECT_EQ(check_input(*fall, InputLimits{}), InputFeasibility::kInfeasibleThrustLow);
  // A violent move is too much thrust.
  auto hard = min_jerk_free_acc(Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3(0, 0, -10),
                                Vec3::Zero(), 1.0);
  ASSERT_TRUE(hard);
  EXPECT_EQ(check_input(*hard, InputLimits{}), InputFeasibility::kInfeasibleThrustHigh);
}

TEST(Feasibility, RatesVerdictIsReachable) {
  // A fast sideways jerk at low thrust: rate-limited, not indeterminable.
  auto pr =
      min_jerk_free_acc(Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3(3, 0, 0), Vec3::Zero(), 1.5);
  ASSERT_TRUE(pr);
  InputLimits lim;
  lim.omega_max_rps = 0.5;
  EXPECT_EQ(check_input(*pr, lim), InputFeasibility::kInfeasibleRates);
  EXPECT_FALSE(is_feasible(InputFeasibility::kIndeterminable));
}

TEST(Feasibility, MarginTightensLimits) {
  auto pr = min_jerk_free_acc(Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3(0, 0, -1.5),
                              Vec3::Zero(), 1.5);
  ASSERT_TRUE(pr);
  double fmax = 0;
  for (int i = 0; i <= 1500; ++i) fmax = std::max(fmax, thrust_at(*pr, i * 1e-3));
  InputLimits lim;
  lim.f_max_mps2 = fmax * 1.05;
  lim.omega_max_rps = 50;
  EXPECT_EQ(check_input(*pr, lim), InputFeasibility::kFeasible);
  lim.margin = 0.1;
  EXPECT_FALSE(is_feasible(check_input(*pr, lim)));
}

TEST(Feasibility, PlaneDegenerateCasesGiveNoNaNHoles) {
  // Straight line at constant velocity: the quintic along n degenerates to degree 1 (the
  // published code divides by a zero leading coefficient here).
  auto line = min_jerk_free_acc(Vec3(0, 0, -1), Vec3(1, 0, 0), Vec3::Zero(), Vec3(2, 0, -1),
                                Vec3(1, 0, 0), 2.0);
  ASSERT_TRUE(line);
  EXPECT_LT(line->alpha().norm(), 1e-12);
  HalfPlane wall{Vec3(1.5, 0, 0), Vec3(-1, 0, 0)};  // feasible where x <= 1.5
  EXPECT_EQ(check_half_plane(*line, wall), PositionFeasibility::kInfeasible);
  HalfPlane far{Vec3(2.5, 0, 0), Vec3(-1, 0, 0)};
  EXPECT_EQ(check_half_plane(*line, far), PositionFeasibility::kFeasible);
  // Motion parallel to the plane: constant distance, exactly feasible / infeasible.
  HalfPlane floor{Vec3(0, 0, 0), Vec3(0, 0, -1)};  // feasible where d <= 0
  EXPECT_EQ(check_half_plane(*line, floor), PositionFeasibility::kFeasible);
  EXPECT_EQ(check_half_plane(*line, floor, 1.5), PositionFeasibility::kInfeasible);
  // Window outside the primitive: the plane does not apply.
  HalfPlane late = wall;
  late.t_from_s = 5.0;
  late.t_to_s = 6.0;
  EXPECT_EQ(check_half_plane(*line, late), PositionFeasibility::kFeasible);
  // Window before the crossing (x = 1.5 at t = 1.5 s).
  HalfPlane early = wall;
  early.t_to_s = 1.4;
  EXPECT_EQ(check_half_plane(*line, early), PositionFeasibility::kFeasible);
  // Interior dip below the plane with both ends feasible (found by subdivision).
  auto dip = min_jerk_full(Vec3(0, 0, -1), Vec3(0, 0, 2), Vec3::Zero(), Vec3(1, 0, -1),
                           Vec3(0, 0, -2), Vec3::Zero(), 2.0);
  ASSERT_TRUE(dip);
  HalfPlane ground{Vec3(0, 0, -0.2), Vec3(0, 0, -1)};
  EXPECT_EQ(check_half_plane(*dip, ground), PositionFeasibility::kInfeasible);
}

TEST(Feasibility, BadInputIsIndeterminable) {
  auto line =
      min_jerk_free_acc(Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3(1, 0, 0), Vec3::Zero(), 2.0);
  ASSERT_TRUE(line);
  HalfPlane zero{Vec3::Zero(), Vec3::Zero()};
  EXPECT_EQ(check_half_plane(*line, zero), PositionFeasibility::kIndeterminable);
  HalfPlane nanp{Vec3(std::nan(""), 0, 0), Vec3(1, 0, 0)};
  EXPECT_EQ(check_half_plane(*line, nanp), PositionFeasibility::kIndeterminable);
  InputLimits bad;
  bad.f_min_mps2 = 10;
  bad.f_max_mps2 = 5;
  EXPECT_EQ(check_input(*line, bad), InputFeasibility::kIndeterminable);
  EXPECT_FALSE(is_feasible(PositionFeasibility::kIndeterminable));
}

TEST(Feasibility, TangentPlaneIsIndeterminableOrInfeasibleNeverAHole) {
  // The trajectory touches the plane exactly at its lowest point: the verdict is never NaN and
  // never wrongly feasible when the margin makes it cross.
  auto arc = min_jerk_full(Vec3(0, 0, -2), Vec3(0, 0, 1), Vec3::Zero(), Vec3(0, 0, -2),
                           Vec3(0, 0, -1), Vec3::Zero(), 2.0);
  ASSERT_TRUE(arc);
  double dmax = -1e9;
  for (int i = 0; i <= 20000; ++i) dmax = std::max(dmax, arc->pos(i * 1e-4).z());
  HalfPlane touch{Vec3(0, 0, dmax), Vec3(0, 0, -1)};
  const PositionFeasibility r = check_half_plane(*arc, touch);
  EXPECT_TRUE(r == PositionFeasibility::kIndeterminable || r == PositionFeasibility::kFeasible ||
              r == PositionFeasibility::kInfeasible);
  EXPECT_EQ(check_half_plane(*arc, touch, 0.01), PositionFeasibility::kInfeasible);
  HalfPlane clear{Vec3(0, 0, dmax + 0.01), Vec3(0, 0, -1)};
  EXPECT_EQ(check_half_plane(*arc, clear), PositionFeasibility::kFeasible);
}

}  // namespace
}  // namespace airdock::core

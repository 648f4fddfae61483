// SPDX-License-Identifier: MIT
// Min-jerk primitives against analytic truth: boundary conditions to 1e-9, zero terminal jerk
// in the free-terminal-acceleration case, cost vs numeric integration, bad input.
#include "airdock/core/min_jerk.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "test_util.hpp"

namespace airdock::core {
namespace {

// Simpson integration of |j|^2 over [0, T].
double numeric_cost(const Primitive3& p, int n = 2000) {
  const double h = p.T_s / n;
  double s = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    s += w * p.jerk(i * h).squaredNorm();
  }
  return s * h / 3.0;
}

TEST(MinJerk, FreeAccMeetsBoundaryConditionsAndZeroTerminalJerk) {
  test::Rng rng(1);
  for (int k = 0; k < 500; ++k) {
    const Vec3 p0 = rng.uni3(Vec3::Constant(-5), Vec3::Constant(5));
    const Vec3 v0 = rng.uni3(Vec3::Constant(-2), Vec3::Constant(2));
    const Vec3 a0 = rng.uni3(Vec3::Constant(-2), Vec3::Constant(2));
    const Vec3 pf = rng.uni3(Vec3::Constant(-5), Vec3::Constant(5));
    const Vec3 vf = rng.uni3(Vec3::Constant(-2), Vec3::Constant(2));
    const double T = rng.uni(0.5, 10.0);
    auto pr = min_jerk_free_acc(p0, v0, a0, pf, vf, T);
    ASSERT_TRUE(pr);
    EXPECT_LT((pr->pos(0) - p0).norm(), 1e-12);
    EXPECT_LT((pr->vel(0) - v0).norm(), 1e-12);
    EXPECT_LT((pr->acc(0) - a0).norm(), 1e-12);
    EXPECT_LT((pr->pos(T) - pf).norm(), 1e-9);
    EXPECT_LT((pr->vel(T) - vf).norm(), 1e-9);
    // Optimality condition of the free terminal acceleration: j(T) = 0.
    EXPECT_LT(pr->jerk(T).norm(), 1e-9);
  }
}

TEST(MinJerk, FullMeetsBoundaryConditions) {
  test::Rng rng(2);
  for (int k = 0; k < 500; ++k) {
    const Vec3 p0 = rng.uni3(Vec3::Constant(-5), Vec3::Constant(5));
    const Vec3 v0 = rng.uni3(Vec3::Constant(-2), Vec3::Constant(2));
    const Vec3 a0 = rng.uni3(Vec3::Constant(-2), Vec3::Constant(2));
    const Vec3 pf = rng.uni3(Vec3::Constant(-5), Vec3::Constant(5));
    const Vec3 vf = rng.uni3(Vec3::Constant(-2), Vec3::Constant(2));
    const Vec3 af = rng.uni3(Vec3::Constant(-1), Vec3::Constant(1));
    const double T = rng.uni(0.5, 10.0);
    auto pr = min_jerk_full(p0, v0, a0, pf, vf, af, T);
    ASSERT_TRUE(pr);
    EXPECT_LT((pr->pos(T) - pf).norm(), 1e-9);
    EXPECT_LT((pr->vel(T) - vf).norm(), 1e-9);
    EXPECT_LT((pr->acc(T) - af).norm(), 1e-9);
    EXPECT_LT((pr->acc(0) - a0).norm(), 1e-12);
  }
}

TEST(MinJerk, CostMatchesNumericIntegration) {
  test::Rng rng(3);
  for (int k = 0; k < 50; ++k) {
    const Vec3 p0 = rng.uni3(Vec3::Constant(-5), Vec3::Constant(5));
    const Vec3 v0 = rng.uni3(Vec3::Constant(-2), Vec3::Constant(2));
    const Vec3 a0 = rng.uni3(Vec3::Constant(-2), Vec3::Constant(2));
    const Vec3 pf = rng.uni3(Vec3::Constant(-5), Vec3::Constant(5));
    const Vec3 vf = rng.uni3(Vec3::Constant(-2), Vec3::Constant(2));
    const double T = rng.uni(0.5, 10.0);
    auto a = min_jerk_free_acc(p0, v0, a0, pf, vf, T);
    auto b = min_jerk_full(p0, v0, a0, pf, vf, Vec3(0.3, -0.2, 0.1), T);
    ASSERT_TRUE(a && b);
    const double na = numeric_cost(*a);
    const double nb = numeric_cost(*b);
    EXPECT_NEAR(a->cost(), na, 1e-8 * std::max(1.0, na));
    EXPECT_NEAR(b->cost(), nb, 1e-8 * std::max(1.0, nb));
    // The free-acceleration optimum can only be cheaper than any fixed terminal acceleration.
    EXPECT_LE(a->cost(), b->cost() + 1e-12);
  }
}

TEST(MinJerk, RestToRestIsTheClassicQuintic) {
  // p(t) = L (10 s^3 - 15 s^4 + 6 s^5), s = t / T: the textbook rest-to-rest minimum-jerk.
  auto ax = min_jerk_full(AxisState{0, 0, 0}, 2.0, 0.0, 0.0, 4.0);
  ASSERT_TRUE(ax);
  for (double t : {0.5, 1.0, 2.0, 3.3}) {
    const double s = t / 4.0;
    EXPECT_NEAR(ax->pos(t), 2.0 * (10 * s * s * s - 15 * s * s * s * s + 6 * std::pow(s, 5)),
                1e-12);
  }
  // Cost of the classic quintic: 720 L^2 / T^5.
  EXPECT_NEAR(ax->cost(), 720.0 * 4.0 / std::pow(4.0, 5), 1e-12);
}

TEST(MinJerk, RejectsBadInput) {
  const AxisState s{0, 0, 0};
  EXPECT_EQ(min_jerk_free_acc(s, 1, 0, 0.0).error(), MinJerkError::kBadDuration);
  EXPECT_EQ(min_jerk_free_acc(s, 1, 0, -1.0).error(), MinJerkError::kBadDuration);
  EXPECT_EQ(min_jerk_full(s, 1, 0, 0, std::numeric_limits<double>::quiet_NaN()).error(),
            MinJerkError::kBadDuration);
  EXPECT_EQ(min_jerk_free_acc(s, std::numeric_limits<double>::infinity(), 0, 1.0).error(),
            MinJerkError::kNonFinite);
  EXPECT_EQ(min_jerk_free_acc(AxisState{std::nan(""), 0, 0}, 1, 0, 1.0).error(),
            MinJerkError::kNonFinite);
}

TEST(MinJerk, SampleClampsToDuration) {
  auto pr = min_jerk_free_acc(Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3(1, 2, 3),
                              Vec3(0.5, 0, 0), 2.0);
  ASSERT_TRUE(pr);
  const RefState r = pr->sample(5.0);
  EXPECT_LT((r.p_m - Vec3(1, 2, 3)).norm(), 1e-9);
  const RefState r0 = pr->sample(-1.0);
  EXPECT_LT(r0.p_m.norm(), 1e-12);
}

}  // namespace
}  // namespace airdock::core

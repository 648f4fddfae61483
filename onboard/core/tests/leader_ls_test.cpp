// SPDX-License-Identifier: MIT
// The paper's least squares (Eq. 1-4) against analytic truth, and its camera/GPS filter.
#include "airdock/core/leader_ls.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "test_util.hpp"

namespace airdock::core {
namespace {

std::vector<TimedPosition> samples(int n, double dt, auto f, test::Rng* rng = nullptr,
                                   double sigma = 0.0) {
  std::vector<TimedPosition> v;
  for (int i = 0; i < n; ++i) {
    const double t = i * dt;
    Vec3 p = f(t);
    if (rng) p += rng->gauss3(sigma);
    v.push_back({airdock::from_seconds(t), p});
  }
  return v;
}

TEST(LeaderLs, ConstantVelocityRecoversALineExactly) {
  const Vec3 D0(3, -2, -5), V(0.5, -0.3, 0.05);
  auto obs = samples(50, 0.1, [&](double t) { return Vec3(D0 + V * t); });
  const airdock::micros_t t_ref = obs.back().t_us;
  auto fit = fit_constant_velocity(obs, t_ref, 0.02);
  ASSERT_TRUE(fit);
  const airdock::micros_t tf = t_ref + 7'000'000;
  const LeaderPrediction p = fit->predict(tf);
  EXPECT_LT((p.p_m - (D0 + V * airdock::to_seconds(tf))).norm(), 1e-9);
  EXPECT_LT((p.v_mps - V).norm(), 1e-9);
  EXPECT_EQ(p.a_mps2.norm(), 0.0);
}

TEST(LeaderLs, ParabolaRecoversExactly) {
  const Vec3 c0(1, 2, -4), c1(0.4, 0.0, 0.1), c2(0.0, 0.02, -0.01);
  auto f = [&](double t) { return Vec3(c0 + c1 * t + c2 * t * t); };
  auto obs = samples(60, 0.1, f);
  auto fit = fit_parabolic(obs, obs.front().t_us, 0.02);
  ASSERT_TRUE(fit);
  const double tf = 12.0;
  const LeaderPrediction p = fit->predict(airdock::from_seconds(tf));
  EXPECT_LT((p.p_m - f(tf)).norm(), 1e-9);
  EXPECT_LT((p.v_mps - (c1 + 2.0 * c2 * tf)).norm(), 1e-9);
  EXPECT_LT((p.a_mps2 - 2.0 * c2).norm(), 1e-9);
}

TEST(LeaderLs, NoisyPredictionWithinItsCovariance) {
  // Normalised squared prediction error over many seeds averages to 1 per axis (chi-square
  // with 3 * n_runs dof; 99 % bounds for 3 * 400 dof are about [0.905, 1.099]).
  const double sigma = 0.05;
  for (int order = 2; order <= 3; ++order) {
    double nees = 0.0;
    const int runs = 400;
    for (int r = 0; r < runs; ++r) {
      test::Rng rng(static_cast<std::uint32_t>(100 + r));
      auto f = [&](double t) {
        return Vec3(1 + 0.5 * t, -2 - 0.2 * t, -3 + (order == 3 ? 0.01 * t * t : 0.0));
      };
      auto obs = samples(40, 0.2, f, &rng, sigma);
      const airdock::micros_t t_ref = obs.back().t_us;
      auto fit =
          order == 2 ? fit_constant_velocity(obs, t_ref, sigma) : fit_parabolic(obs, t_ref, sigma);
      ASSERT_TRUE(fit);
      const airdock::micros_t tf = t_ref + 5'000'000;
      const LeaderPrediction p = fit->predict(tf);
      const Vec3 e = p.p_m - f(airdock::to_seconds(tf));
      for (int i = 0; i < 3; ++i) nees += e[i] * e[i] / p.cov_p_m2(i, i);
    }
    nees /= 3.0 * runs;
    EXPECT_GT(nees, 0.85) << "order " << order;
    EXPECT_LT(nees, 1.15) << "order " << order;
  }
}

TEST(LeaderLs, Errors) {
  std::vector<TimedPosition> one{{0, Vec3::Zero()}};
  EXPECT_EQ(fit_constant_velocity(one, 0, 0.1).error(), LsError::kTooFewSamples);
  std::vector<TimedPosition> same{{5, Vec3::Zero()}, {5, Vec3::Ones()}, {5, Vec3::Ones()}};
  EXPECT_EQ(fit_constant_velocity(same, 5, 0.1).error(), LsError::kDegenerate);
  EXPECT_EQ(fit_parabolic(same, 5, 0.1).error(), LsError::kDegenerate);
  std::vector<TimedPosition> two{{0, Vec3::Zero()}, {100000, Vec3::Ones()}};
  EXPECT_EQ(fit_parabolic(two, 0, 0.1).error(), LsError::kTooFewSamples);
  two[1].p_m.x() = std::nan("");
  EXPECT_EQ(fit_constant_velocity(two, 0, 0.1).error(), LsError::kNonFinite);
}

TEST(PaperLeader, GpsIsTrustedMoreThanTheCamera) {
  PaperLeaderEstimator est;
  EXPECT_FALSE(est.predict(0));
  est.add_camera(0, Vec3(0, 0, -5));
  // Same time, GPS says 10 cm further north: the fused estimate moves most of the way.
  est.add_gps(0, Vec3(0.1, 0, -5));
  const double x = est.samples().back().p_m.x();
  EXPECT_GT(x, 0.08);
  EXPECT_LT(x, 0.1);
  EXPECT_FALSE(est.add_gps(1000, Vec3(std::nan(""), 0, 0)));
}

TEST(PaperLeader, PredictsAMovingPlatform) {
  PaperLeaderEstimator est;
  test::Rng rng(7);
  auto truth = [](double t) { return Vec3(0.5 * t, 1.0, -5.0 + 0.01 * t * t); };
  for (int i = 0; i < 100; ++i) {
    const double t = i * 0.1;
    est.add_gps(airdock::from_seconds(t), truth(t) + rng.gauss3(0.02));
    est.add_camera(airdock::from_seconds(t + 0.03), truth(t + 0.03) + rng.gauss3(0.05));
  }
  auto p = est.predict(airdock::from_seconds(17.0));
  ASSERT_TRUE(p);
  // The first-order filter lags a moving target (no velocity state): the paper's baseline is
  // expected to be biased by about v * lag; it is still within a few decimetres.
  EXPECT_LT((p->p_m - truth(17.0)).norm(), 0.3);
  EXPECT_NEAR(p->v_mps.x(), 0.5, 0.05);
}

}  // namespace
}  // namespace airdock::core

// SPDX-License-Identifier: MIT
#include "airdock/world/wind.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace airdock::world {
namespace {

TEST(Wind, MeanDirectionAndGustIntensity) {
  WindParams p;
  p.mean_speed_mps = 5.0;
  p.from_heading_rad = 0.0;  // from the north -> air moves south (-N)
  Wind w(p, Rng(3), Rng(103));
  const int n = 200000;  // 200 s at 1 ms; correlation time 4.6 s
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double se2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d v = w.step(0.001);
    sum += v;
    se2 += (v.y()) * (v.y());
  }
  const Eigen::Vector3d mean = sum / n;
  EXPECT_NEAR(mean.x(), -5.0, 0.5);
  EXPECT_NEAR(mean.z(), 0.0, 0.2);
  EXPECT_NEAR(std::sqrt(se2 / n), 1.0, 0.4);  // sigma_v = 0.2 * 5
}

TEST(Wind, CalmIsNearlyStillAndDeterministic) {
  WindParams p;
  Wind a(p, Rng(9), Rng(109)), b(p, Rng(9), Rng(109));
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d va = a.step(0.001);
    ASSERT_EQ(va, b.step(0.001));
    ASSERT_LT(va.norm(), 0.5);
  }
}

TEST(Wind, DiscreteGustReachesPeak) {
  WindParams p;
  p.sigma_floor_mps = 0.0;
  p.gust_rate_hz = 1000.0;  // starts at once
  p.gust_peak_mps = 3.0;
  p.gust_duration_s = 2.0;
  Wind w(p, Rng(5), Rng(105));
  double peak = 0.0;
  for (int i = 0; i < 2000; ++i) peak = std::max(peak, w.step(0.001).norm());
  EXPECT_NEAR(peak, 3.0, 0.05);
}

TEST(Wind, ScheduledGustFromTheGivenDirection) {
  WindParams p;
  p.sigma_floor_mps = 0.0;
  p.gust_peak_mps = 4.0;
  p.gust_duration_s = 1.0;
  p.scheduled_gust_s = 2.0;
  p.gust_from_rad = 1.5707963267948966;  // from the east: air moves west
  Wind w(p, Rng(6), Rng(106));
  double min_e = 0.0;
  for (int i = 0; i < 4000; ++i) {
    const Eigen::Vector3d v = w.step(0.001);
    if (i < 1999) {
      ASSERT_NEAR(v.norm(), 0.0, 1e-9);
    }
    min_e = std::min(min_e, v.y());
  }
  EXPECT_NEAR(min_e, -4.0, 0.01);
}

// The platform's gust is the follower's decorrelated with their separation: the same at 0 m,
// nearly independent at 4 length scales, the same variance either way; the follower's own wind
// does not depend on the separation.
TEST(Wind, PlatformGustDecorrelatesWithSeparation) {
  WindParams p;
  p.mean_speed_mps = 5.0;
  auto stats = [&](double sep, double& corr, double& var_p, Eigen::Vector3d& last_f) {
    Wind w(p, Rng(8), Rng(108));
    double sff = 0, spp = 0, sfp = 0;
    const int n = 400000;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d f = w.step(0.01, sep) - w.mean_ned();
      const Eigen::Vector3d q = w.platform_ned() - w.mean_ned();
      sff += f.x() * f.x();
      spp += q.x() * q.x();
      sfp += f.x() * q.x();
      last_f = f;
    }
    corr = sfp / std::sqrt(sff * spp);
    var_p = spp / n;
  };
  double c0 = 0, v0 = 0, c1 = 0, v1 = 0;
  Eigen::Vector3d f0, f1;
  stats(0.0, c0, v0, f0);
  stats(4.0 * p.length_scale_m, c1, v1, f1);
  EXPECT_NEAR(c0, 1.0, 1e-9);
  EXPECT_LT(std::abs(c1), 0.15);
  EXPECT_NEAR(std::sqrt(v1), std::sqrt(v0), 0.15 * std::sqrt(v0));
  EXPECT_EQ(f0, f1);
}

}  // namespace
}  // namespace airdock::world

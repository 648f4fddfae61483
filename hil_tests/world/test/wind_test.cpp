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
  Wind w(p, Rng(3));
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
  Wind a(p, Rng(9)), b(p, Rng(9));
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
  Wind w(p, Rng(5));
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
  Wind w(p, Rng(6));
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

}  // namespace
}  // namespace airdock::world

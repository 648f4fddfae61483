// SPDX-License-Identifier: MIT
#include "airdock/world/sensors.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace airdock::world {
namespace {

TEST(Gnss, RateLatencyNoiseAndOutliersAsDocumented) {
  GnssParams p;
  Gnss g(p, Rng(11));
  const Eigen::Vector3d truth(3, 4, -5);
  int n = 0, outliers = 0;
  double e2h = 0.0;
  micros_t last_valid = -1;
  for (micros_t t = 0; t <= from_seconds(2000.0); t += 1000) {
    g.sample(t, truth, Eigen::Vector3d::Zero());
    while (auto f = g.pop(t)) {
      const double lat = to_seconds(f->t_arrival_us - f->t_valid_us);
      ASSERT_GE(lat, 0.05 - 1e-6);
      ASSERT_LE(lat, 0.20);  // 150 ms + serial ordering
      ASSERT_GT(f->t_valid_us, last_valid);
      last_valid = f->t_valid_us;
      ++n;
      if (f->outlier) {
        ++outliers;
        const double e = (f->p_ned - truth).norm();
        EXPECT_GT(e, 0.25);
        EXPECT_LT(e, 1.1);
      } else {
        e2h += (f->p_ned - truth).head<2>().squaredNorm();
      }
    }
  }
  // 5 Hz over 2000 s minus dropouts (0.02/s x 1.2 s mean ~ 2.4 %).
  EXPECT_GT(n, 9500);
  EXPECT_LT(n, 10000);
  EXPECT_GT(outliers, 10);
  EXPECT_LT(outliers, 90);
  const double rms_h_axis = std::sqrt(e2h / (2.0 * (n - outliers)));
  EXPECT_NEAR(rms_h_axis, 0.010, 0.003);
}

TEST(Imu, HoverReadsMinusG) {
  Imu imu(ImuParams{}, Rng(2));
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (micros_t t = 0; t <= from_seconds(10.0); t += 1000) {
    imu.sample(t, Eigen::Vector3d(0, 0, -9.80665), Eigen::Vector3d::Zero(),
               Eigen::Quaterniond::Identity());
    while (auto s = imu.pop(t)) {
      sum += s->accel_b;
      ++n;
      EXPECT_LT(s->q_W_B.angularDistance(Eigen::Quaterniond::Identity()), 0.1);
    }
  }
  EXPECT_NEAR(n, 1000, 2);
  EXPECT_NEAR(sum.z() / n, -9.80665, 0.2);
}

TEST(StrainGauge, HoverVibrationStaysSmallAndContactAdds) {
  StrainGauge sg(StrainGaugeParams{}, Rng(4));
  double maxabs = 0.0;
  for (int i = 0; i < 10000; ++i) {
    const double f = sg.force_n(i * 1e-4, 0.0, Eigen::Vector3d(0, 0, -9.80665), 1.0);
    maxabs = std::max(maxabs, std::abs(f - 0.03 * 9.80665));
  }
  EXPECT_LT(maxabs, 0.5);
  EXPECT_GT(maxabs, 0.2);
  EXPECT_EQ(sg.counts(0.0), 80000);
  EXPECT_EQ(sg.counts(1.0), 117000);
}

TEST(CameraClock, ThirtyHzWithLatency) {
  CameraClock c(CameraTimingParams{}, Rng(5));
  int n = 0;
  for (micros_t t = 0; t <= from_seconds(1.0); t += 1000) {
    if (auto tc = c.capture_due(t)) {
      ++n;
      const double lat = to_seconds(c.arrival_us(*tc) - *tc);
      EXPECT_GE(lat, 0.04);
      EXPECT_LE(lat, 0.0431);
    }
  }
  EXPECT_NEAR(n, 30, 1);
}

}  // namespace
}  // namespace airdock::world

// SPDX-License-Identifier: MIT
#include "airdock/world/zipline.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace airdock::world {
namespace {

ZiplineParams calm(double speed) {
  ZiplineParams p;
  p.speed_mps = speed;
  p.bob_amp_m = 0.0;
  p.speed_ripple_frac = 0.0;
  return p;
}

TEST(Zipline, HangsBelowPivotAtRest) {
  Zipline z(calm(0.0), Rng(1));
  for (int i = 0; i < 2000; ++i) z.step(0.001, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const LeaderTruth& t = z.truth();
  EXPECT_NEAR((t.bar_ned - t.pivot_ned - Eigen::Vector3d(0, 0, 0.5)).norm(), 0.0, 1e-6);
  EXPECT_NEAR((t.marker_ned - t.bar_ned).norm(), 0.2, 1e-9);
  EXPECT_NEAR(t.antenna_ned.z(), t.pivot_ned.z() - 0.15, 1e-9);
  // Vertical tag above the bar; the bar is at (0, 0.2, 0) in the tag frame (y_T down).
  EXPECT_NEAR(t.marker_ned.z(), t.bar_ned.z() - 0.2, 1e-9);
  const Eigen::Vector3d bar_T = t.R_W_Tag.transpose() * (t.bar_ned - t.marker_ned);
  EXPECT_NEAR((bar_T - Eigen::Vector3d(0, 0.2, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(t.R_W_Tag.determinant(), 1.0, 1e-12);
}

TEST(Zipline, SagIsParabolaDeepestMidSpan) {
  Zipline z(calm(0.0), Rng(1));
  const double mid = z.line_point(8.5).z(), end = z.line_point(0.0).z();
  EXPECT_NEAR(mid - end, 0.35, 1e-12);
  EXPECT_NEAR(z.line_point(17.0).z(), end, 1e-12);
}

TEST(Zipline, RampsToCruiseAndStopsBeforePulley) {
  Zipline z(calm(0.65), Rng(1));
  double vmax = 0.0;
  for (int i = 0; i < 10000; ++i) {
    z.step(0.001, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    vmax = std::max(vmax, z.truth().speed_mps);
  }
  EXPECT_NEAR(z.truth().speed_mps, 0.65, 1e-9);
  EXPECT_LE(vmax, 0.65 + 1e-9);
  // 60 s is enough to cross the whole line: it must stop at s = 16 m.
  for (int i = 0; i < 50000; ++i) z.step(0.001, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_NEAR(z.truth().s_m, 16.0, 1e-3);
  EXPECT_NEAR(z.truth().speed_mps, 0.0, 1e-3);
}

TEST(Zipline, OperatorSpeedChange) {
  ZiplineParams p = calm(0.3);
  p.speed2_mps = 0.6;
  p.speed2_time_s = 5.0;
  Zipline z(p, Rng(1));
  for (int i = 0; i < 4000; ++i) z.step(0.001, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_NEAR(z.truth().speed_mps, 0.3, 1e-9);
  for (int i = 0; i < 4000; ++i) z.step(0.001, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_NEAR(z.truth().speed_mps, 0.6, 1e-9);
}

TEST(Zipline, AccelerationSwingsFrameBackwardsSoMarkerAndAntennaDiffer) {
  Zipline z(calm(0.65), Rng(1));
  double min_swing = 0.0;
  for (int i = 0; i < 3000; ++i) {
    z.step(0.001, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    min_swing = std::min(min_swing, z.truth().swing_along_rad);
  }
  // a = 0.3 m/s^2 -> equilibrium lag atan(a/g) = 1.75 deg, overshoot to about twice that.
  EXPECT_LT(min_swing, -0.02);
  EXPECT_GT(min_swing, -0.08);
}

TEST(Zipline, WindSwingsAcrossAndPushYields) {
  ZiplineParams p = calm(0.0);
  Zipline z(p, Rng(1));
  // 5 m/s from the west (air moving east = across a north-going line).
  for (int i = 0; i < 20000; ++i) z.step(0.001, Eigen::Vector3d(0, 5, 0), Eigen::Vector3d::Zero());
  const double f = 0.5 * 1.225 * 0.05 * 25.0;
  const double expected = std::atan(f / (0.8 * 9.80665));
  EXPECT_NEAR(z.truth().swing_across_rad, expected, 0.01);
  // A 3 N push up on the bar deflects the string by about F/k.
  Zipline y(calm(0.0), Rng(1));
  for (int i = 0; i < 20000; ++i) y.step(0.001, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, -3));
  EXPECT_NEAR(y.truth().pivot_ned.z() - y.line_point(2.0).z(), -3.0 / 350.0, 1e-3);
}

// The line carries the trolley but cannot hold it down: a steady push up beyond the platform's
// weight lifts it off (slack line), below it the line only deflects.
TEST(Zipline, PushedUpBeyondItsWeightTheLineGoesSlack) {
  Zipline z(calm(0.0), Rng(1));
  for (int i = 0; i < 5000; ++i) z.step(0.001, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, -5));
  EXPECT_FALSE(z.truth().line_slack);
  const double weight = 0.8 * 9.80665;
  double rise = 0.0;
  for (int i = 0; i < 500; ++i) {
    z.step(0.001, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, -(weight + 4.0)));
    rise = z.line_point(2.0).z() - z.truth().pivot_ned.z();
  }
  EXPECT_TRUE(z.truth().line_slack);
  // 4 N net up on 0.8 kg for 0.5 s: 0.5 * 5 * 0.25 ~ 0.6 m, well beyond the spring's F/k.
  EXPECT_GT(rise, 0.3);
}

// Opt-in features: off by default (the pivot is where it was), on they move the trolley and
// turn the bar.
TEST(Zipline, StringWavesAndPlatformYawAreOptIn) {
  ZiplineParams p = calm(0.0);
  Zipline plain(p, Rng(4));
  p.wave_amp_m = 0.05;
  p.yaw_amp_rad = 0.2;
  Zipline wavy(p, Rng(4));
  double max_dz = 0.0, max_dy = 0.0, max_yaw = 0.0;
  for (int i = 0; i < 5000; ++i) {
    plain.step(0.001, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    wavy.step(0.001, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    const Eigen::Vector3d d = wavy.truth().pivot_ned - plain.truth().pivot_ned;
    max_dz = std::max(max_dz, std::abs(d.z()));
    max_dy = std::max(max_dy, std::abs(d.y()));
    const Eigen::Vector3d ax = wavy.truth().bar_axis_ned;
    max_yaw = std::max(max_yaw, std::abs(std::atan2(ax.y(), ax.x())));
    EXPECT_NEAR(std::abs(plain.truth().bar_axis_ned.x()), 1.0, 1e-9);
  }
  EXPECT_GT(max_dz, 0.01);
  EXPECT_GT(max_dy, 0.005);
  EXPECT_NEAR(max_yaw, 0.2, 0.01);
}

}  // namespace
}  // namespace airdock::world

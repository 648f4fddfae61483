// SPDX-License-Identifier: MIT
// g_kin physical checks (hover, nose down when accelerating north, NED/FRD signs, limits) and
// the hover-thrust estimator.
#include "airdock/core/attitude.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_util.hpp"

namespace airdock::core {
namespace {

TEST(GKin, HoverIsLevelWithThrustEqualToWeight) {
  const AttitudeConfig cfg;
  const AttitudeSetpoint sp = g_kin(Vec3::Zero(), 0.0, 0.45, cfg);
  const Vec3 e = euler_zyx(sp.q_W_B);
  EXPECT_NEAR(e.x(), 0.0, 1e-12);
  EXPECT_NEAR(e.y(), 0.0, 1e-12);
  EXPECT_NEAR(e.z(), 0.0, 1e-12);
  EXPECT_NEAR(sp.thrust_norm, 0.45, 1e-12);  // hover thrust = weight
  EXPECT_FALSE(sp.tilt_limited || sp.thrust_limited);
  // Yawed hover stays level and takes the yaw.
  const AttitudeSetpoint sy = g_kin(Vec3::Zero(), 1.2, 0.45, cfg);
  EXPECT_NEAR(euler_zyx(sy.q_W_B).z(), 1.2, 1e-12);
  EXPECT_NEAR(euler_zyx(sy.q_W_B).y(), 0.0, 1e-12);
}

TEST(GKin, AcceleratingNorthIsNoseDownEastIsRollRight) {
  const AttitudeConfig cfg;
  const AttitudeSetpoint n = g_kin(Vec3(2, 0, 0), 0.0, 0.5, cfg);
  const Vec3 en = euler_zyx(n.q_W_B);
  EXPECT_LT(en.y(), 0.0);  // pitch negative = nose down (FRD, ZYX)
  EXPECT_NEAR(en.y(), -std::atan2(2.0, kGravity_mps2), 1e-9);
  EXPECT_NEAR(en.x(), 0.0, 1e-9);
  EXPECT_GT(n.thrust_norm, 0.5);
  // The body's thrust (-z_B) points north and up.
  const Vec3 thrust_dir = n.q_W_B * Vec3(0, 0, -1);
  EXPECT_GT(thrust_dir.x(), 0.0);
  EXPECT_LT(thrust_dir.z(), 0.0);
  const AttitudeSetpoint e = g_kin(Vec3(0, 2, 0), 0.0, 0.5, cfg);
  EXPECT_GT(euler_zyx(e.q_W_B).x(), 0.0);  // roll right to accelerate east
  // Accelerating up (-d) needs more thrust, down less.
  EXPECT_GT(g_kin(Vec3(0, 0, -2), 0.0, 0.5, cfg).thrust_norm, 0.5);
  EXPECT_LT(g_kin(Vec3(0, 0, 2), 0.0, 0.5, cfg).thrust_norm, 0.5);
  // The specific force commanded reproduces u when not limited.
  EXPECT_LT((n.f_W_mps2 + gravity_ned() - Vec3(2, 0, 0)).norm(), 1e-9);
}

TEST(GKin, NeverBeyondLimits) {
  AttitudeConfig cfg;
  test::Rng rng(3);
  for (int k = 0; k < 20000; ++k) {
    Vec3 u = rng.uni3(Vec3::Constant(-40), Vec3::Constant(40));
    if (k % 100 == 0) u.x() = std::nan("");
    const double yaw = rng.uni(-10, 10);
    const AttitudeSetpoint sp = g_kin(u, yaw, rng.uni(0.2, 0.8), cfg);
    EXPECT_GE(sp.thrust_norm, cfg.thrust_min);
    EXPECT_LE(sp.thrust_norm, cfg.thrust_max);
    const Vec3 zb = sp.q_W_B * Vec3(0, 0, 1);
    EXPECT_LE(std::acos(std::clamp(zb.z(), -1.0, 1.0)), cfg.tilt_max_rad + 1e-9);
    EXPECT_NEAR(sp.q_W_B.norm(), 1.0, 1e-12);
  }
}

TEST(HoverThrust, ConvergesToTheTrueHoverThrust) {
  HoverThrustEstimator est(0.5);
  test::Rng rng(4);
  const double true_h = 0.38;
  for (int k = 0; k < 4000; ++k) {
    const double T = 0.38 + rng.uni(-0.05, 0.05);
    const double f_d = -kGravity_mps2 * T / true_h + rng.gauss(0.5);
    est.update(0.005, T, f_d);
  }
  EXPECT_NEAR(est.hover_thrust(), true_h, 0.01);
  EXPECT_GT(est.sigma(), 0.0);
}

}  // namespace
}  // namespace airdock::core

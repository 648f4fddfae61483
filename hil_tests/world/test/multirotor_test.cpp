// SPDX-License-Identifier: MIT
#include "airdock/world/multirotor.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace airdock::world {
namespace {

const Eigen::Vector3d kZero = Eigen::Vector3d::Zero();

Eigen::Quaterniond rpy(double r, double p, double y) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()));
}

TEST(Multirotor, HoverAtHoverThrustStaysPut) {
  Multirotor m(MultirotorParams{});
  m.reset_hover(Eigen::Vector3d(1, 2, -3), 0.3);
  AttitudeTarget sp{rpy(0, 0, 0.3), m.hover_thrust_norm()};
  for (int i = 0; i < 5000; ++i) m.step(0.001, sp, kZero, kZero, kZero);
  EXPECT_NEAR((m.state().p_ned - Eigen::Vector3d(1, 2, -3)).norm(), 0.0, 1e-6);
  EXPECT_NEAR(m.specific_force_b().z(), -9.80665, 1e-6);  // accelerometer reads -g on z (FRD)
}

TEST(Multirotor, PitchStepReachesSetpointInAutopilotTime) {
  Multirotor m(MultirotorParams{});
  m.reset_hover(Eigen::Vector3d(0, 0, -3), 0.0);
  const double pitch = -0.2;  // nose down -> accelerates north
  AttitudeTarget sp{rpy(0, pitch, 0), m.hover_thrust_norm() / std::cos(pitch)};
  double t63 = -1.0;
  for (int i = 1; i <= 2000; ++i) {
    m.step(0.001, sp, kZero, kZero, kZero);
    const Eigen::Vector3d zb = m.state().q_W_B * Eigen::Vector3d::UnitZ();
    const double tilt = std::atan2(-zb.x(), zb.z());
    if (t63 < 0 && tilt > 0.632 * 0.2) t63 = i * 1e-3;
  }
  // An autopilot-like attitude loop: 63 % in 0.1-0.25 s (motor lag and rate loop add to 1/P).
  EXPECT_GT(t63, 0.1);
  EXPECT_LT(t63, 0.25);
  EXPECT_GT(m.state().v_ned.x(), 1.0);  // nose down -> north
  // Rotor drag of the pitched body has a small upward component: nearly level flight.
  EXPECT_NEAR(m.state().v_ned.z(), 0.0, 0.4);
}

TEST(Multirotor, TiltIsClamped) {
  const Eigen::Quaterniond q = Multirotor::limit_tilt(rpy(1.2, 0, 0.5), 0.61);
  const Eigen::Vector3d zb = q * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(std::acos(zb.z()), 0.61, 1e-9);
}

TEST(Multirotor, WindPushesHoveringVehicleDownwind) {
  Multirotor m(MultirotorParams{});
  m.reset_hover(Eigen::Vector3d(0, 0, -3), 0.0);
  AttitudeTarget sp{rpy(0, 0, 0), m.hover_thrust_norm()};
  for (int i = 0; i < 3000; ++i) m.step(0.001, sp, Eigen::Vector3d(0, 5, 0), kZero, kZero);
  EXPECT_GT(m.state().v_ned.y(), 1.0);
}

TEST(Multirotor, AutopilotHoldReturnsToHoldPoint) {
  MultirotorParams p;
  Multirotor m(p);
  PositionHold hold(p);
  m.reset_hover(Eigen::Vector3d(1, -1, -2.5), 0.0);
  const Eigen::Vector3d target(0, 0, -3);
  for (int i = 0; i < 15000; ++i) {
    const AttitudeTarget sp = hold.update(0.001, target, 0.5, m.state().p_ned, m.state().v_ned);
    m.step(0.001, sp, kZero, kZero, kZero);
  }
  EXPECT_LT((m.state().p_ned - target).norm(), 0.05);
}

// PX4's velocity integral trims a thrust-map error (motors giving 80 % of the nominal thrust)
// and a steady wind: the hold ends on its point. A P-only hold sagged metres.
TEST(Multirotor, AutopilotHoldIntegralTrimsWeakMotorsAndWind) {
  MultirotorParams p;
  p.thrust_scale = 0.8;
  Multirotor m(p);
  PositionHold hold(p);
  const Eigen::Vector3d target(0, 0, -3);
  m.reset_hover(target, 0.0);
  for (int i = 0; i < 40000; ++i) {
    const AttitudeTarget sp = hold.update(0.001, target, 0.0, m.state().p_ned, m.state().v_ned);
    m.step(0.001, sp, Eigen::Vector3d(0, 4, 0), kZero, kZero);
  }
  EXPECT_LT((m.state().p_ned - target).norm(), 0.05);
  EXPECT_GT(hold.integral().norm(), 1.0);  // the integral carries the trim
}

// The ground stops the vehicle within a step; the speed it hit with is read before that, in any
// direction (before, only the clamped velocity was judged, so a vertical drop read 0 m/s).
TEST(Multirotor, TouchdownSpeedIsReadBeforeTheGroundStopsIt) {
  Multirotor m(MultirotorParams{});
  const double h = 1.0 * 1.0 / (2.0 * 9.80665);  // falls from here to hit at 1 m/s
  m.reset_hover(Eigen::Vector3d(0, 0, -h), 0.0);
  AttitudeTarget sp{rpy(0, 0, 0), 0.0};
  double touchdown = -1.0;
  for (int i = 0; i < 1000 && touchdown < 0.0; ++i) {
    m.step(0.001, sp, kZero, kZero, kZero);
    if (m.state().touchdown) touchdown = m.state().touchdown_v_ned.norm();
  }
  EXPECT_NEAR(touchdown, 1.0, 0.05);
  EXPECT_NEAR(m.state().v_ned.z(), 0.0, 1e-12);  // stopped
}

// Resting on the ground with the motors idle the accelerometer reads the ground's reaction (1 g
// up), not free fall.
TEST(Multirotor, ImuFeelsTheGroundReaction) {
  Multirotor m(MultirotorParams{});
  m.reset_hover(Eigen::Vector3d(0, 0, -0.05), 0.0);
  AttitudeTarget sp{rpy(0, 0, 0), 0.0};
  for (int i = 0; i < 2000; ++i) m.step(0.001, sp, kZero, kZero, kZero);
  ASSERT_TRUE(m.state().ground_contact);
  EXPECT_NEAR(m.specific_force_b().z(), -9.80665, 1e-6);
}

TEST(Multirotor, GroundStopsDescent) {
  Multirotor m(MultirotorParams{});
  m.reset_hover(Eigen::Vector3d(0, 0, -0.2), 0.0);
  AttitudeTarget sp{rpy(0, 0, 0), 0.0};
  for (int i = 0; i < 2000; ++i) m.step(0.001, sp, kZero, kZero, kZero);
  EXPECT_TRUE(m.state().ground_contact);
  EXPECT_NEAR(m.state().p_ned.z(), 0.0, 1e-9);
}

}  // namespace
}  // namespace airdock::world

// SPDX-License-Identifier: MIT
#include "airdock/world/world.hpp"

#include <gtest/gtest.h>

namespace airdock::world {
namespace {

// A follower rising slowly into the bar from just below it, with the gate under the bar,
// presses it (gauge feels it, the pendulum yields upwards); closing the gate captures it; cutting
// thrust then leaves the follower hanging from the bar with its weight on the gauge (negative).
TEST(World, RiseIntoBarPressCloseAndHang) {
  WorldParams p;
  p.zipline.bob_amp_m = 0.0;
  p.zipline.speed_ripple_frac = 0.0;
  p.wind.sigma_floor_mps = 0.0;
  World w(p, 1);
  const Eigen::Vector3d bar = w.truth().leader.bar_ned;
  // Gate capture point 5 cm below the bar's seat.
  const Eigen::Vector3d start = bar - p.gate.r_gate_b + Eigen::Vector3d(0, 0, 0.01 + 0.05);
  // Bar along north (the line); the channel is along body y, so the nose points east or west.
  w.reset_follower(start, -1.5707963267948966);
  const double hover = w.follower().hover_thrust_norm();
  AttitudeTarget sp{
      Eigen::Quaterniond(Eigen::AngleAxisd(-1.5707963267948966, Eigen::Vector3d::UnitZ())),
      hover * 1.08};  // gentle climb, nose west
  double max_gauge = 0.0;
  int t_contact = -1;
  for (int i = 0; i < 3000; ++i) {
    const double closed = (t_contact >= 0 && i - t_contact > 100) ? 1.0 : 0.0;
    const WorldTruth& t = w.step(sp, closed);
    max_gauge = std::max(max_gauge, t.contact.gauge_force_n);
    if (t_contact < 0 && t.contact.gauge_force_n > 1.0) t_contact = i;
    if (t.contact.captured) sp.thrust_norm = 0.1;  // disengage
    ASSERT_FALSE(t.contact.prop_strike);
  }
  ASSERT_GE(t_contact, 0);
  EXPECT_TRUE(w.truth().contact.captured);
  EXPECT_GT(max_gauge, 1.0);
  // Hanging: the bar carries the follower's weight less the remaining thrust.
  const double weight = 1.6 * 9.80665 - 0.1 * w.follower().max_thrust_n();
  EXPECT_NEAR(w.truth().contact.gauge_force_n, -weight, 0.1 * weight);
}

TEST(World, SameSeedSameTruth) {
  WorldParams p;
  p.zipline.speed_mps = 0.5;
  p.wind.mean_speed_mps = 3.0;
  World a(p, 77), b(p, 77);
  AttitudeTarget sp{Eigen::Quaterniond::Identity(), 0.5};
  for (int i = 0; i < 2000; ++i) {
    a.step(sp, 0.0);
    b.step(sp, 0.0);
  }
  EXPECT_EQ(a.truth().leader.bar_ned, b.truth().leader.bar_ned);
  EXPECT_EQ(a.truth().follower.p_ned, b.truth().follower.p_ned);
}

}  // namespace
}  // namespace airdock::world

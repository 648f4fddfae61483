// SPDX-License-Identifier: MIT
#include "airdock/world/gate_contact.hpp"

#include <gtest/gtest.h>

namespace airdock::world {
namespace {

// Follower level at the origin heading north; channel along body y (east); bar along east
// placed relative to the gate (across = north offset, along = east).
ContactInput at(const GateGeometry& g, double across, double along, double bottom_below_floor,
                double closed = 0.0) {
  ContactInput in{};
  in.p_ned = Eigen::Vector3d::Zero();
  in.v_ned = Eigen::Vector3d::Zero();
  in.q_W_B = Eigen::Quaterniond::Identity();
  in.w_b = Eigen::Vector3d::Zero();
  in.bar_axis_ned = Eigen::Vector3d::UnitY();
  in.bar_vel_ned = Eigen::Vector3d::Zero();
  // Bar centre: the gate is at `along` from the bar centre, so the centre is at -along.
  // Gate frame: x_G = east, y_G = -north (x_G = y_B, y_G = -x_B).
  in.bar_ned =
      g.r_gate_b + Eigen::Vector3d(-across, -along, bottom_below_floor - 0.5 * g.bar_width_m);
  in.gate_closed_frac = closed;
  return in;
}

// The bar comes down from above the rims at (across, along) first, as it does in flight.
void approach_from_above(GateContact& c, const GateGeometry& g, double across, double along) {
  c.update(at(g, across, along, -g.channel_depth_m - 0.02));
}

TEST(GateContact, MarginIsPaperGeometry) {
  EXPECT_NEAR(GateGeometry{}.across_margin_m(), 0.0475, 1e-12);
}

TEST(GateContact, PressInsideChannelLoadsTheGauge) {
  GateGeometry g;
  GateContact c(g);
  approach_from_above(c, g, 0.02, 0.1);
  const ContactResult r = c.update(at(g, 0.02, 0.1, 0.002));
  EXPECT_TRUE(r.in_channel);
  EXPECT_TRUE(r.floor_contact);
  EXPECT_NEAR(r.gauge_force_n, 3000.0 * 0.002, 1e-9);
  EXPECT_NEAR(r.across_m, 0.02, 1e-12);
  EXPECT_NEAR(r.along_m, 0.1, 1e-12);
  EXPECT_NEAR(r.vertical_m, -0.002, 1e-12);
  // The floor pushes the bar up (-z) and the follower down (+z).
  EXPECT_LT(r.force_on_bar_ned.z(), 0.0);
  EXPECT_NEAR((r.force_on_bar_ned + r.force_on_follower_ned).norm(), 0.0, 1e-12);
}

// The channel (rims included) sits on the gauge arm: a bar landing on a rim loads the gauge as
// a bar on the floor does (before, a rim strike never moved it, so a false close was impossible).
TEST(GateContact, RimStrikeMovesTheGauge) {
  GateGeometry g;
  GateContact c(g);
  // 55 mm across: outside the 47.5 mm margin; bar bottom 1 mm below the rim top.
  approach_from_above(c, g, 0.055, 0.0);
  const ContactResult r = c.update(at(g, 0.055, 0.0, -g.channel_depth_m + 0.001));
  EXPECT_FALSE(r.in_channel);
  EXPECT_TRUE(r.rim_strike);
  EXPECT_NEAR(r.gauge_force_n, 3000.0 * 0.001, 1e-9);
  EXPECT_GT(r.force_on_follower_ned.z(), 0.0);
}

TEST(GateContact, ClosingWithBarInsideCapturesAndHolds) {
  GateGeometry g;
  GateContact c(g);
  approach_from_above(c, g, 0.0, 0.0);
  EXPECT_FALSE(c.update(at(g, 0.0, 0.0, -0.01, 0.5)).captured);
  const ContactResult r = c.update(at(g, 0.0, 0.0, -0.01, 1.0));
  EXPECT_TRUE(r.captured);
  // Pull the bar up out of the channel: the closed gate holds it (force pulls the bar down).
  const ContactResult h = c.update(at(g, 0.0, 0.0, -g.channel_depth_m - 0.01, 1.0));
  EXPECT_TRUE(h.captured);
  EXPECT_GT(h.force_on_bar_ned.z(), 0.0);
  EXPECT_LT(h.gauge_force_n, 0.0);  // the follower hangs from the bar
}

TEST(GateContact, SidewaysInsideTheChannelMeetsTheWallNotTheRim) {
  GateGeometry g;
  GateContact c(g);
  approach_from_above(c, g, 0.03, 0.0);
  c.update(at(g, 0.03, 0.0, -0.02));
  // Moved sideways 5 mm past the margin while 2 cm below the rim top: the wall pushes it back
  // across, with a force of k * 5 mm, and nothing vertical.
  const ContactResult r = c.update(at(g, 0.0525, 0.0, -0.02));
  EXPECT_TRUE(r.rim_strike);
  EXPECT_FALSE(r.in_channel);
  EXPECT_NEAR(std::abs(r.force_on_bar_ned.x()), 3000.0 * 0.005, 1e-6);
  EXPECT_NEAR(r.force_on_bar_ned.z(), 0.0, 1e-9);
}

TEST(GateContact, ClosingEmptyIsReported) {
  GateGeometry g;
  GateContact c(g);
  const ContactResult r = c.update(at(g, 0.1, 0.0, -0.01, 1.0));
  EXPECT_FALSE(r.captured);
  EXPECT_TRUE(r.closed_empty);
}

TEST(GateContact, BarInRotorDiscIsPropStrike) {
  GateGeometry g;
  GateContact c(g);
  ContactInput in = at(g, 0.0, 0.0, 0.0);
  in.bar_ned = Eigen::Vector3d(0.25, 0.0, g.rotor_plane_z_b);
  EXPECT_TRUE(c.update(in).prop_strike);
}

// Captures a bar seated at (0, along) and returns the contact.
GateContact captured_at(const GateGeometry& g, double along) {
  GateContact c(g);
  approach_from_above(c, g, 0.0, along);
  c.update(at(g, 0.0, along, -0.01, 1.0));
  EXPECT_TRUE(c.captured());
  return c;
}

// A bare bar (no legs at its ends): a captured gate that slides past the end loses the bar.
TEST(GateContact, CapturedGateSlidesOffABareBarsEnd) {
  GateGeometry g;
  g.bar_end_legs = false;
  GateContact c = captured_at(g, 0.15);
  EXPECT_TRUE(c.update(at(g, 0.0, 0.26, -0.01, 1.0)).captured);  // over the end, still on it
  const ContactResult r = c.update(at(g, 0.0, 0.28, -0.01, 1.0));
  EXPECT_TRUE(r.released);
  EXPECT_FALSE(r.captured);
  EXPECT_FALSE(c.captured());
}

// With the A-frame's legs at the bar's ends a closed gate meets a leg: pushed back along the bar.
TEST(GateContact, CapturedGateStopsAtALeg) {
  GateGeometry g;
  GateContact c = captured_at(g, 0.15);
  const double end = 0.5 * g.bar_length_m - g.gate_half_length_m;
  const ContactResult r = c.update(at(g, 0.0, end + 0.005, -0.01, 1.0));
  EXPECT_TRUE(r.captured);
  EXPECT_TRUE(r.leg_strike);
  // Gate at +along (east of the bar centre, bar along +y = east): the leg pushes the bar east.
  EXPECT_NEAR(r.force_on_bar_ned.y(), g.leg_stiffness_npm * 0.005, 1e-6);
}

// Along the bar the closed gate slides with Coulomb friction on the confining force (before:
// 2 N s/m of damping, so a hanging follower slid freely).
TEST(GateContact, FrictionAlongTheBarOnTheHangingLoad) {
  GateGeometry g;
  GateContact c = captured_at(g, 0.0);
  // The follower hangs: the bar is 4 mm into the closed top (k 4000 -> 16 N confining force)
  // and slides east at 0.1 m/s relative to the gate.
  ContactInput in = at(g, 0.0, 0.0, -g.channel_depth_m + g.bar_width_m - 0.004, 1.0);
  in.bar_vel_ned = Eigen::Vector3d(0.0, 0.1, 0.0);
  const ContactResult r = c.update(in);
  ASSERT_TRUE(r.captured);
  const double normal = std::abs(r.force_on_bar_ned.z());
  EXPECT_GT(normal, 10.0);
  // Saturated friction (0.1 m/s x 400 N s/m = 40 N > mu N): mu N against the sliding.
  EXPECT_NEAR(r.force_on_bar_ned.y(), -g.bar_friction_mu * normal, 1e-6);
}

// The servo arm sweeping the channel's top strikes a bar that straddles the rim plane: it pushes
// the bar and the close that follows does not capture it.
TEST(GateContact, ServoArmStrikesABarMidSweep) {
  GateGeometry g;
  GateContact c(g);
  approach_from_above(c, g, 0.0, 0.0);
  // Bar bottom 5 mm below the rim top: it straddles the arm's plane.
  const double bottom = -g.channel_depth_m + 0.005;
  c.update(at(g, 0.0, 0.0, bottom, 0.0));
  const ContactResult r = c.update(at(g, 0.0, 0.0, bottom, 0.6));
  EXPECT_TRUE(r.arm_strike);
  EXPECT_GT(std::abs(r.force_on_bar_ned.x()), 1.0);
  EXPECT_LE(std::abs(r.force_on_bar_ned.x()), g.arm_stall_force_n + 1e-9);
  const ContactResult closed = c.update(at(g, 0.0, 0.0, bottom, 1.0));
  EXPECT_FALSE(closed.captured);
  EXPECT_TRUE(closed.closed_empty);
}

// A hanging follower that turns about the bar beyond the crossing's range still hangs (before,
// the constraint vanished past ~72 deg and it fell through a "captured" gate).
TEST(GateContact, CapturedBarHoldsAtAnyYaw) {
  GateGeometry g;
  GateContact c = captured_at(g, 0.0);
  ContactInput in = at(g, 0.0, 0.0, -g.channel_depth_m + g.bar_width_m - 0.004, 1.0);
  in.bar_axis_ned = Eigen::Vector3d::UnitX();  // bar turned 90 deg to the channel
  const ContactResult r = c.update(in);
  EXPECT_TRUE(r.captured);
  EXPECT_FALSE(r.crossing_valid);
  EXPECT_GT(r.force_on_bar_ned.z(), 10.0);  // still carries the hanging load
  // ... and the closed channel's walls turn it back towards the bar (it fits up to ~62 deg).
  EXPECT_GT(r.couple_on_follower_b.norm(), 0.5);
  ContactInput ok = in;
  ok.bar_axis_ned = Eigen::Vector3d(0.6, 1.0, 0.0).normalized();  // 31 deg: fits
  EXPECT_EQ(c.update(ok).couple_on_follower_b.norm(), 0.0);
}

// An opening arm lets the bar out once it no longer covers it.
TEST(GateContact, OpeningTheGateReleasesTheBar) {
  GateGeometry g;
  GateContact c = captured_at(g, 0.0);
  EXPECT_TRUE(c.update(at(g, 0.0, 0.0, -0.01, 0.9)).captured);  // arm still over the bar
  const ContactResult r = c.update(at(g, 0.0, 0.0, -0.01, 0.2));
  EXPECT_TRUE(r.released);
  EXPECT_FALSE(c.captured());
}

}  // namespace
}  // namespace airdock::world

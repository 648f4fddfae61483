// SPDX-License-Identifier: MIT
#include "airdock/core/yaw_policy.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace airdock::core {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The bench's zipline geometry: the line along north, the follower 3 m west of the bar facing
// east (heading +90 deg: nose across the line; bar heading 0 + gate offset 90 deg).
constexpr double kBarYaw = 90.0 * kDeg;

// The autopilot's yaw loop as the bench models it (PX4 MC_YAW_P 2.8: first order on the error).
struct YawLoop {
  double yaw = kBarYaw;
  void step(double ref, double dt) { yaw += 2.8 * (ref - yaw) * dt; }
};

TEST(YawPolicy, TagInsideTheViewKeepsTheBarHeading) {
  YawPolicy pol;
  pol.reset(kBarYaw, 0.0);
  YawPolicyInput in;
  in.have_tag = true;
  in.p_camera_m = Vec3(0.0, -3.0, 0.0);
  in.p_tag_m = Vec3(1.0, 0.0, -1.0);  // 18 deg off the axis: inside 45 - 15
  in.bar_yaw_rad = kBarYaw;
  YawCommand c;
  for (int k = 0; k < 100; ++k) c = pol.step(in);
  EXPECT_NEAR(c.yaw_rad, kBarYaw, 1e-9);
  EXPECT_NEAR(c.target_rad, kBarYaw, 1e-9);
  EXPECT_TRUE(c.tag_in_fov);
  EXPECT_FALSE(c.terminal);
}

TEST(YawPolicy, TagAtTheEdgeTurnsJustEnough) {
  YawPolicy pol;
  pol.reset(kBarYaw, 0.0);
  YawPolicyInput in;
  in.have_tag = true;
  in.p_camera_m = Vec3(0.0, -3.0, 0.0);
  in.p_tag_m = Vec3(6.0, 0.0, -1.0);  // bearing atan(6/3) = 63.4 deg north of the axis
  in.bar_yaw_rad = kBarYaw;
  YawCommand c;
  for (int k = 0; k < 1000; ++k) c = pol.step(in);
  const double look = std::atan2(3.0, 6.0);  // heading that centres the tag
  // The nearest heading to the bar's that keeps 15 deg inside the 45 deg edge: look + 30 deg.
  EXPECT_NEAR(c.yaw_rad, look + 30.0 * kDeg, 1e-6);
  EXPECT_NEAR(std::abs(c.tag_bearing_B_rad), 30.0 * kDeg, 1e-6);
  EXPECT_TRUE(c.tag_in_fov);
}

// A trolley at 0.65 m/s passing a follower 3 m away: with the fixed heading the tag leaves the
// 90-degree view after ~6.2 s (3 m along); with the policy and the autopilot's yaw lag it stays
// inside for the whole 12 s (bearing up to 73 deg from the bar heading), and the limits hold.
TEST(YawPolicy, KeepsAMovingTagInViewWithinTheRateLimits) {
  YawPolicyConfig cfg;
  YawPolicy pol(cfg);
  pol.reset(kBarYaw, 0.0);
  YawLoop loop;
  const double dt = 0.01;
  double prev_rate = 0.0, max_bearing = 0.0, fixed_left_s = -1.0;
  for (int k = 0; k < 1200; ++k) {
    const double t = k * dt;
    YawPolicyInput in;
    in.dt_s = dt;
    in.have_tag = true;
    in.p_camera_m = Vec3(0.0, -3.0, 0.0);
    in.p_tag_m = Vec3(-1.0 + 0.65 * t, 0.0, -1.0);
    in.bar_yaw_rad = kBarYaw;
    const YawCommand c = pol.step(in);
    loop.step(c.yaw_rad, dt);
    const double actual = tag_bearing_from_axis(cfg, loop.yaw, in.p_camera_m, in.p_tag_m);
    max_bearing = std::max(max_bearing, std::abs(actual));
    const double fixed = tag_bearing_from_axis(cfg, kBarYaw, in.p_camera_m, in.p_tag_m);
    if (fixed_left_s < 0.0 && std::abs(fixed) > cfg.camera_half_fov_rad) fixed_left_s = t;
    EXPECT_LE(std::abs(c.yaw_rate_rps), cfg.max_yaw_rate_rps + 1e-12);
    EXPECT_LE(std::abs(c.yaw_rate_rps - prev_rate), cfg.max_yaw_acc_rps2 * dt + 1e-12);
    prev_rate = c.yaw_rate_rps;
  }
  EXPECT_NEAR(fixed_left_s, 6.15, 0.02);  // what the bench shows without the policy
  EXPECT_LT(max_bearing, cfg.camera_half_fov_rad - 5.0 * kDeg);  // inside, with margin left
}

TEST(YawPolicy, NeverFurtherThanTheOffsetBoundFromTheBar) {
  YawPolicyConfig cfg;
  cfg.max_offset_rad = 30.0 * kDeg;
  YawPolicy pol(cfg);
  pol.reset(kBarYaw, 0.0);
  YawPolicyInput in;
  in.have_tag = true;
  in.p_camera_m = Vec3(0.0, -3.0, 0.0);
  in.p_tag_m = Vec3(30.0, 0.0, -1.0);  // nearly along the line: 84 deg
  in.bar_yaw_rad = kBarYaw;
  YawCommand c;
  for (int k = 0; k < 1000; ++k) c = pol.step(in);
  EXPECT_NEAR(c.yaw_rad, kBarYaw - 30.0 * kDeg, 1e-6);
  EXPECT_FALSE(c.tag_in_fov);  // 84 - 30 = 54 deg off the axis: reported out of view
}

// The approach: 8 s to the rise, starting turned 30 deg towards a tag that runs at 0.65 m/s; the
// follower closes in under the bar from 1 m behind and 3 m across. The policy turns to the bar
// heading in time, arrives aligned (within 0.5 deg, at rest) at the rise, and the tag stays in
// view all along.
TEST(YawPolicy, AlignedWithTheBarBeforeTheRise) {
  YawPolicyConfig cfg;
  YawPolicy pol(cfg);
  pol.reset(kBarYaw - 30.0 * kDeg, 0.0);
  YawLoop loop;
  loop.yaw = kBarYaw - 30.0 * kDeg;
  const double dt = 0.01, T = 8.0;
  bool was_terminal = false;
  double t_terminal = -1.0;
  YawCommand c;
  for (int k = 0; k <= static_cast<int>(T / dt); ++k) {
    const double t = k * dt;
    // Relative to the tag a smooth (min-jerk) path from 1 m behind, 3 m across to 0.15 m across.
    const double s = t / T, q = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
    YawPolicyInput in;
    in.dt_s = dt;
    in.have_tag = true;
    in.p_tag_m = Vec3(5.0 + 0.65 * t, 0.0, -1.2);
    in.p_camera_m = in.p_tag_m + Vec3(-1.0 + q, -3.0 + 2.85 * q, 1.2);
    in.bar_yaw_rad = kBarYaw;
    in.time_to_align_s = T - t;
    c = pol.step(in);
    loop.step(c.yaw_rad, dt);
    if (c.terminal && !was_terminal) t_terminal = t;
    was_terminal = was_terminal || c.terminal;
    const double b = tag_bearing_from_axis(cfg, loop.yaw, in.p_camera_m, in.p_tag_m);
    EXPECT_LE(std::abs(b), cfg.camera_half_fov_rad) << "t " << t;
  }
  EXPECT_TRUE(c.terminal);
  EXPECT_GT(t_terminal, 0.0);
  EXPECT_LE(t_terminal, T - cfg.align_lead_s + 1e-9);
  EXPECT_NEAR(c.yaw_rad, kBarYaw, 0.5 * kDeg);
  EXPECT_NEAR(c.yaw_rate_rps, 0.0, 0.02);
}

TEST(YawPolicy, EitherBarHeadingIsTakenNearest) {
  YawPolicy pol;
  pol.reset(kBarYaw, 0.0);
  YawPolicyInput in;
  in.bar_yaw_rad = kBarYaw + 2.0 * std::numbers::pi;  // the same heading, another turn
  YawCommand c;
  for (int k = 0; k < 10; ++k) c = pol.step(in);
  EXPECT_NEAR(c.yaw_rad, kBarYaw, 1e-9);  // no full turn
}

TEST(YawPolicy, NonFiniteInputStopsTurning) {
  YawPolicy pol;
  pol.reset(kBarYaw, 0.5);
  YawPolicyInput in;
  in.bar_yaw_rad = std::nan("");
  YawCommand c;
  for (int k = 0; k < 100; ++k) c = pol.step(in);
  EXPECT_FALSE(c.have_target);
  EXPECT_EQ(c.yaw_rate_rps, 0.0);
  EXPECT_TRUE(std::isfinite(c.yaw_rad));
  in.bar_yaw_rad = kBarYaw;
  in.p_camera_m = Vec3(std::nan(""), 0.0, 0.0);
  c = pol.step(in);
  EXPECT_FALSE(c.have_target);
}

}  // namespace
}  // namespace airdock::core

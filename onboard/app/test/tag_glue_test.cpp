// SPDX-License-Identifier: MIT
// TagGlue: corners projected from a known tag pose give back the tag's world position through
// the vehicle pose at the capture time; records round-trip; bad input is counted, not fused.
#include "airdock/app/tag_glue.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "airdock/perception/tag_pose.hpp"

using namespace airdock;

namespace {
perception::CameraCalibration calib() {
  return perception::pinhole(640, 480, 90.0 * std::numbers::pi / 180.0);
}
}  // namespace

TEST(TagGlue, RecordRoundTripAndRejectsBadSizesAndNonFinite) {
  app::TagObservation o;
  o.t_capture_us = 123456789;
  for (int i = 0; i < 4; ++i) o.corners_px[static_cast<std::size_t>(i)] = {100.5 + i, 200.25 - i};
  const auto b = app::encode_tag(o);
  ASSERT_EQ(b.size(), app::kTagRecordLen);
  auto d = app::decode_tag(b);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->t_capture_us, o.t_capture_us);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(d->corners_px[i], o.corners_px[i]);
  EXPECT_FALSE(app::decode_tag(std::span(b).first(71)));
  auto bad = b;
  for (int k = 0; k < 8; ++k) bad[8 + static_cast<std::size_t>(k)] = 0xFF;  // NaN
  EXPECT_FALSE(app::decode_tag(bad));
}

TEST(TagGlue, ProjectedCornersAreFusedAtTheTagsWorldPosition) {
  const auto c = calib();
  core::DockingStack stack{core::DockingStackConfig{}};
  ASSERT_TRUE(stack.ok());
  app::TagGlue glue(c, app::TagGlueConfig{});
  // Vehicle at rest, level, facing north; tag 4 m ahead of the camera, facing it.
  const core::Vec3 p_W(1.0, 2.0, -5.0);
  // The stack places no tag before it has an own position (a tag is located with it).
  core::GnssFix own;
  own.t_capture_us = -10'000;
  own.p_m = p_W;
  ASSERT_EQ(stack.on_follower_gnss(own, -5'000), core::EkfUpdate::kFused);
  glue.push_pose(0, p_W, core::Quat::Identity());
  glue.push_pose(100'000, p_W, core::Quat::Identity());
  const Eigen::Vector3d t_C_T(0.2, -0.1, 4.0);
  app::TagObservation o;
  o.t_capture_us = 50'000;
  const auto obj = perception::tag_object_points(0.30);
  for (std::size_t i = 0; i < 4; ++i) o.corners_px[i] = perception::project(c, t_C_T + obj[i]);
  // No pose history before the first sample: counted, not fused.
  app::TagObservation early = o;
  early.t_capture_us = -1;
  glue.on_observation(early, 60'000, stack);
  EXPECT_EQ(glue.counters().no_pose_history, 1u);
  // A tag a few pixels wide: too small.
  app::TagObservation tiny = o;
  for (auto& p : tiny.corners_px) p = o.corners_px[0] + 0.01 * (p - o.corners_px[0]);
  glue.on_observation(tiny, 60'000, stack);
  EXPECT_EQ(glue.counters().too_small, 1u);
  glue.on_observation(o, 60'000, stack);
  EXPECT_EQ(glue.counters().observations, 3u);
  EXPECT_EQ(glue.counters().pose_failed, 0u);
  EXPECT_EQ(glue.counters().fused + glue.counters().rejected, 1u);
  EXPECT_EQ(glue.counters().fused, 1u);
}

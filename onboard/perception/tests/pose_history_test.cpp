// SPDX-License-Identifier: MIT
#include "airdock/perception/pose_history.hpp"

#include <cmath>

#include <gtest/gtest.h>

using airdock::perception::PoseHistory;
using airdock::perception::RigidPose;
using Eigen::AngleAxisd;
using Eigen::Quaterniond;
using Eigen::Vector3d;

TEST(PoseHistory, InterpolatesBetweenSamplesAndHoldsTheNewest) {
  PoseHistory h;
  RigidPose out;
  EXPECT_FALSE(h.at(0, out));  // empty
  h.push(100, Vector3d(0, 0, 0), Quaterniond::Identity());
  h.push(200, Vector3d(1, 2, -4), Quaterniond(AngleAxisd(0.4, Vector3d::UnitZ())));
  EXPECT_FALSE(h.at(99, out));  // before the first sample
  ASSERT_TRUE(h.at(150, out));
  EXPECT_NEAR((out.p - Vector3d(0.5, 1.0, -2.0)).norm(), 0.0, 1e-12);
  const double yaw = std::atan2(out.R(1, 0), out.R(0, 0));
  EXPECT_NEAR(yaw, 0.2, 1e-12);  // slerp halfway
  ASSERT_TRUE(h.at(500, out));   // after the newest: held
  EXPECT_NEAR((out.p - Vector3d(1, 2, -4)).norm(), 0.0, 1e-12);
}

TEST(PoseHistory, IgnoresOutOfOrderSamplesAndIsBounded) {
  PoseHistory h;
  h.push(100, Vector3d(1, 0, 0), Quaterniond::Identity());
  h.push(100, Vector3d(9, 9, 9), Quaterniond::Identity());  // equal time: ignored
  h.push(50, Vector3d(9, 9, 9), Quaterniond::Identity());   // older: ignored
  EXPECT_EQ(h.size(), 1u);
  RigidPose out;
  ASSERT_TRUE(h.at(100, out));
  EXPECT_EQ(out.p, Vector3d(1, 0, 0));
  for (int k = 1; k <= 500; ++k) h.push(100 + k, Vector3d::Zero(), Quaterniond::Identity());
  EXPECT_EQ(h.size(), PoseHistory::kCapacity);
  EXPECT_FALSE(h.at(100, out));  // the oldest samples were dropped
  EXPECT_TRUE(h.at(600, out));
}

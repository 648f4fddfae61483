// SPDX-License-Identifier: MIT
// The commit gate: the uncertainty at T_f on the gate's axes, its verdict and cause, and the own
// covariance's float floor.
#include "airdock/core/commit_gate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace airdock::core {
namespace {

constexpr double kTolAcross = 0.0475;

Mat3 diag(double xx, double yy, double zz) {
  return Vec3(xx * xx, yy * yy, zz * zz).asDiagonal();
}

TEST(CommitGate, AxesFollowTheBarHeading) {
  // 3 cm north, 1 cm east, 2 cm down. A bar along north: north is along, east across.
  const Mat3 C = diag(0.03, 0.01, 0.02);
  const CommitUncertainty u0 = commit_uncertainty(C, Mat3::Zero(), 0.0);
  EXPECT_NEAR(u0.leader.along_m, 0.03, 1e-12);
  EXPECT_NEAR(u0.leader.across_m, 0.01, 1e-12);
  EXPECT_NEAR(u0.leader.vertical_m, 0.02, 1e-12);
  EXPECT_NEAR(u0.own.across_m, 0.0, 1e-12);
  // A bar along east: the roles swap.
  const CommitUncertainty u90 = commit_uncertainty(C, Mat3::Zero(), std::numbers::pi / 2.0);
  EXPECT_NEAR(u90.leader.along_m, 0.01, 1e-12);
  EXPECT_NEAR(u90.leader.across_m, 0.03, 1e-12);
  // At 45 deg both horizontal axes see the mean variance.
  const CommitUncertainty u45 = commit_uncertainty(C, Mat3::Zero(), std::numbers::pi / 4.0);
  EXPECT_NEAR(u45.leader.across_m, std::sqrt(0.5 * (0.03 * 0.03 + 0.01 * 0.01)), 1e-12);
}

TEST(CommitGate, LeaderAndOwnAddAsIndependentErrors) {
  const CommitUncertainty u =
      commit_uncertainty(diag(0.03, 0.03, 0.01), diag(0.04, 0.04, 0.01), 0.0);
  EXPECT_NEAR(u.total.across_m, 0.05, 1e-12);
  EXPECT_NEAR(u.leader.across_m, 0.03, 1e-12);
  EXPECT_NEAR(u.own.across_m, 0.04, 1e-12);
}

TEST(CommitGate, FitsOnlyWithItsMargin) {
  CommitGateConfig cfg;
  cfg.k_sigma = 1.0;
  // 3 cm leader + 2 cm own across: 3.6 cm total fits 4.75 cm at 1 sigma, not at 1.5 sigma.
  const CommitUncertainty u =
      commit_uncertainty(diag(0.03, 0.03, 0.01), diag(0.02, 0.02, 0.01), 0.0);
  EXPECT_EQ(commit_check(u, kTolAcross, cfg), PlanRefusal::kNone);
  cfg.k_sigma = 1.5;
  EXPECT_EQ(commit_check(u, kTolAcross, cfg), PlanRefusal::kLeaderUncertain);
  cfg.enabled = false;
  EXPECT_EQ(commit_check(u, kTolAcross, cfg), PlanRefusal::kNone);
}

TEST(CommitGate, NamesTheLargerPartOnTheFailingAxis) {
  const CommitGateConfig cfg;
  // RTK float on the follower (15 cm): its own estimate does not fit.
  const CommitUncertainty own =
      commit_uncertainty(diag(0.02, 0.02, 0.01), diag(0.15, 0.15, 0.2), 0.0);
  EXPECT_EQ(commit_check(own, kTolAcross, cfg), PlanRefusal::kOwnUncertain);
  // A leader prediction 6 cm across.
  const CommitUncertainty lead =
      commit_uncertainty(diag(0.06, 0.06, 0.01), diag(0.01, 0.01, 0.01), 0.0);
  EXPECT_EQ(commit_check(lead, kTolAcross, cfg), PlanRefusal::kLeaderUncertain);
  // Across fits, vertical does not (own vertical 5 cm, float-like): own, from the vertical axis.
  const CommitUncertainty vert =
      commit_uncertainty(diag(0.01, 0.01, 0.01), diag(0.01, 0.01, 0.05), 0.0);
  EXPECT_EQ(commit_check(vert, kTolAcross, cfg), PlanRefusal::kOwnUncertain);
  // Along: 20 cm leader along a north bar, tolerance 15 cm.
  const CommitUncertainty along =
      commit_uncertainty(diag(0.2, 0.01, 0.01), diag(0.01, 0.01, 0.01), 0.0);
  EXPECT_EQ(commit_check(along, kTolAcross, cfg), PlanRefusal::kLeaderUncertain);
}

TEST(CommitGate, NonFiniteCovarianceNeverCommits) {
  const CommitGateConfig cfg;
  Mat3 bad = diag(0.01, 0.01, 0.01);
  bad(0, 0) = NAN;
  EXPECT_NE(commit_check(commit_uncertainty(bad, Mat3::Zero(), 0.0), kTolAcross, cfg),
            PlanRefusal::kNone);
  // A float fix without a finite accuracy: infinite own variance.
  const Mat3 own = own_position_cov(diag(0.01, 0.01, 0.01), false, Vec3(INFINITY, 0.1, 0.1));
  EXPECT_NE(commit_check(commit_uncertainty(diag(0.01, 0.01, 0.01), own, 0.0), kTolAcross, cfg),
            PlanRefusal::kNone);
}

TEST(CommitGate, FloatFixFloorsTheOwnCovariance) {
  // The EKF, fed 15 cm float fixes as white noise, claims 5 cm; the float's error is correlated
  // over seconds, so the gate takes the fix's own accuracy.
  const Mat3 ekf = diag(0.05, 0.05, 0.07);
  const Mat3 fixed = own_position_cov(ekf, true, Vec3(0.15, 0.15, 0.22));
  EXPECT_TRUE(fixed.isApprox(ekf));
  const Mat3 flt = own_position_cov(ekf, false, Vec3(0.15, 0.15, 0.22));
  EXPECT_NEAR(std::sqrt(flt(0, 0)), 0.15, 1e-12);
  EXPECT_NEAR(std::sqrt(flt(2, 2)), 0.22, 1e-12);
  // Never lowers a larger EKF variance.
  const Mat3 wide = own_position_cov(diag(0.3, 0.3, 0.3), false, Vec3(0.15, 0.15, 0.22));
  EXPECT_NEAR(std::sqrt(wide(0, 0)), 0.3, 1e-12);
}

TEST(CommitGate, RefusalNames) {
  for (int i = 0; i < static_cast<int>(PlanRefusal::kCount); ++i) {
    EXPECT_STRNE(to_string(static_cast<PlanRefusal>(i)), "?") << i;
  }
  EXPECT_TRUE(is_uncertainty(PlanRefusal::kOwnUncertain));
  EXPECT_TRUE(is_uncertainty(PlanRefusal::kLeaderUncertain));
  EXPECT_FALSE(is_uncertainty(PlanRefusal::kTiltMargin));
}

}  // namespace
}  // namespace airdock::core

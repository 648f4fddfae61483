// SPDX-License-Identifier: MIT
// IPPE-square pose from exact and noisy corners: accuracy, both solutions, ambiguity resolution
// by the gravity and previous-normal priors, covariance growth with range and obliquity.
#include "airdock/perception/tag_pose.hpp"

#include <cstdio>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

namespace ap = airdock::perception;

namespace {
constexpr double kF = 900.0;
constexpr double kSize = 0.24;

std::array<Eigen::Vector2d, 4> corners(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                                       double sigma_px, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, sigma_px / kF);
  const auto obj = ap::tag_object_points(kSize);
  std::array<Eigen::Vector2d, 4> xn;
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector3d p = R * obj[i] + t;
    xn[i] = Eigen::Vector2d(p.x() / p.z() + n(rng), p.y() / p.z() + n(rng));
  }
  return xn;
}

// Tag facing the camera, tilted about its x axis (top away) by tilt_rad.
Eigen::Matrix3d facing(double tilt_rad) {
  return Eigen::AngleAxisd(tilt_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
}

double angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}
}  // namespace

TEST(TagPose, ExactCornersGiveExactPose) {
  std::mt19937 rng(1);
  const Eigen::Matrix3d R = facing(0.5);
  const Eigen::Vector3d t(0.3, -0.2, 3.0);
  ap::TagPoseParams p;
  p.tag_size_m = kSize;
  p.focal_px = kF;
  const auto r = ap::estimate_tag_pose(corners(R, t, 0.0, rng), p, {});
  ASSERT_TRUE(r.has_value());
  EXPECT_LT((r->chosen.t_C_T - t).norm(), 1e-9);
  EXPECT_LT((r->chosen.R_C_T - R).norm(), 1e-9);
  EXPECT_TRUE(r->has_other);
  EXPECT_EQ(r->choice, ap::PoseChoice::kReprojection);  // exact: the other one does not fit
  EXPECT_NEAR(r->range_m, t.norm(), 1e-9);
}

TEST(TagPose, GravityPriorResolvesPitchFlipsOfSmallTags) {
  // Far (7 m, 31 px) and pitched 3-12 deg: the regime where IPPE's two minima have similar
  // reprojection errors (measured-baselines.md section 2: 42 deg p90 normal error without a
  // prior). A flip is the chosen normal being > 2 deg further from the truth than the rejected
  // one; near-frontal noise (both solutions equally wrong) is not a flip.
  std::mt19937 rng(7);
  int flips_prior = 0;
  int flips_best = 0;
  int undecided = 0;
  const int n = 300;
  auto flipped = [](const ap::TagPose& r, const Eigen::Matrix3d& R) {
    return angle(r.chosen.R_C_T.col(2), R.col(2)) >
           angle(r.other.R_C_T.col(2), R.col(2)) + 2.0 * M_PI / 180.0;
  };
  for (int i = 0; i < n; ++i) {
    const double tilt = (3.0 + (i % 10)) * M_PI / 180.0 * ((i / 10) % 2 == 0 ? 1.0 : -1.0);
    const Eigen::Matrix3d R = facing(tilt);
    const Eigen::Vector3d t(0.1, 0.05, 7.0);
    const auto xn = corners(R, t, 0.3, rng);
    ap::TagPoseParams p;
    p.tag_size_m = kSize;
    p.focal_px = kF;
    ap::PosePrior prior;
    prior.has_down = true;
    prior.gravity_C = R * prior.down_T;  // a hanging tag's y axis is gravity
    const auto with = ap::estimate_tag_pose(xn, p, prior);
    const auto without = ap::estimate_tag_pose(xn, p, {});
    ASSERT_TRUE(with && without);
    if (with->choice != ap::PoseChoice::kReprojection) ++undecided;
    if (flipped(*with, R)) ++flips_prior;
    if (flipped(*without, R)) ++flips_best;
  }
  std::printf("pitched 7 m: undecided by ratio %d/%d, flips with gravity prior %d, without %d\n",
              undecided, n, flips_prior, flips_best);
  EXPECT_GT(undecided, n / 2);  // the test really exercises the ambiguous regime
  EXPECT_LE(flips_prior, 1);
  EXPECT_GT(flips_best, 30);
}

TEST(TagPose, PreviousNormalPriorWins) {
  std::mt19937 rng(3);
  const Eigen::Matrix3d R =
      facing(0.05) * Eigen::AngleAxisd(0.04, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d t(0.0, 0.0, 6.0);
  ap::TagPoseParams p;
  p.tag_size_m = kSize;
  p.focal_px = kF;
  ap::PosePrior prior;
  prior.has_normal = true;
  prior.normal_C = R.col(2);
  prior.has_down = true;
  prior.gravity_C = -R.col(1);  // a deliberately wrong gravity: the normal prior must take over
  int wrong = 0;
  for (int i = 0; i < 100; ++i) {
    const auto r = ap::estimate_tag_pose(corners(R, t, 0.3, rng), p, prior);
    ASSERT_TRUE(r.has_value());
    if (r->choice == ap::PoseChoice::kPriorNormal || r->choice == ap::PoseChoice::kReprojection) {
      if (angle(r->chosen.R_C_T.col(2), R.col(2)) > angle(r->other.R_C_T.col(2), R.col(2))) ++wrong;
    } else {
      ++wrong;
    }
  }
  EXPECT_EQ(wrong, 0);
}

TEST(TagPose, CovarianceGrowsWithRangeAndObliquityAndMatchesScatter) {
  ap::TagPoseParams p;
  p.tag_size_m = kSize;
  p.focal_px = kF;
  p.corner_sigma_px = 0.3;
  p.cov_floor_m = 0.0;
  std::mt19937 rng(11);
  auto cov_at = [&](double z, double tilt) {
    return ap::estimate_tag_pose(corners(facing(tilt), {0, 0, z}, 0.0, rng), p, {})->cov_t_C;
  };
  EXPECT_GT(cov_at(4.0, 0.3).trace(), 3.0 * cov_at(2.0, 0.3).trace());
  EXPECT_GT(cov_at(3.0, 1.0).trace(), cov_at(3.0, 0.3).trace());
  // Monte Carlo: the predicted depth variance matches the scatter within 30 %.
  const Eigen::Matrix3d R = facing(0.6);
  const Eigen::Vector3d t(0.2, 0.1, 3.0);
  const Eigen::Matrix3d predicted = cov_at(3.0, 0.6);
  double s2 = 0.0;
  const int n = 400;
  for (int i = 0; i < n; ++i) {
    const auto r = ap::estimate_tag_pose(corners(R, t, 0.3, rng), p, {});
    ASSERT_TRUE(r.has_value());
    s2 += (r->chosen.t_C_T - t).squaredNorm();
  }
  const double ratio = (s2 / n) / predicted.trace();
  std::printf("covariance check: scatter/predicted trace = %.3f\n", ratio);
  EXPECT_GT(ratio, 0.7);
  EXPECT_LT(ratio, 1.3);
}

TEST(TagPose, RejectsBadInput) {
  ap::TagPoseParams p;
  std::array<Eigen::Vector2d, 4> xn{Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 0),
                                    Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 0)};
  EXPECT_EQ(ap::estimate_tag_pose(xn, p, {}).error(), ap::TagPoseError::kDegenerate);
  xn[1].x() = std::nan("");
  EXPECT_EQ(ap::estimate_tag_pose(xn, p, {}).error(), ap::TagPoseError::kBadInput);
  p.tag_size_m = 0.0;
  EXPECT_EQ(ap::estimate_tag_pose(xn, p, {}).error(), ap::TagPoseError::kBadInput);
}

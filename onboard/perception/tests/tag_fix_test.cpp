// SPDX-License-Identifier: MIT
// tag_fix on exact projected corners: the tag centre comes back in the world through the camera
// extrinsics and the vehicle pose; the covariance is positive definite and largest along the line
// of sight; too small a tag is refused.
#include "airdock/perception/tag_fix.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "airdock/perception/tag_pose.hpp"

namespace ap = airdock::perception;
using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

// A forward camera (z_C north, x_C east, y_C down) 0.1 m ahead of the body origin.
ap::CameraCalibration forward_camera() {
  ap::CameraCalibration c = ap::pinhole(640, 480, 90.0 * std::numbers::pi / 180.0);
  c.R_F_C.col(0) = Vector3d::UnitY();
  c.R_F_C.col(1) = Vector3d::UnitZ();
  c.R_F_C.col(2) = Vector3d::UnitX();
  c.t_F_C = Vector3d(0.1, 0.0, -0.05);
  return c;
}

// Corners of an upright tag (y_T down, z_T along the camera's view) at t_C_T in the camera.
std::array<Vector2d, 4> corners(const ap::CameraCalibration& c, const Vector3d& t_C_T,
                                double size_m) {
  std::array<Vector2d, 4> px;
  const auto obj = ap::tag_object_points(size_m);
  for (std::size_t k = 0; k < 4; ++k) px[k] = ap::project(c, t_C_T + obj[k]);
  return px;
}

}  // namespace

TEST(TagFix, PlacesTheTagInTheWorldThroughExtrinsicsAndVehiclePose) {
  const ap::CameraCalibration c = forward_camera();
  ap::RigidPose veh;
  veh.R = Eigen::AngleAxisd(0.3, Vector3d::UnitZ()).toRotationMatrix();  // yawed 0.3 rad
  veh.p = Vector3d(5.0, 2.0, -3.0);
  const Vector3d t_C_T(0.12, -0.05, 3.0);
  const ap::RigidPose cam = ap::camera_pose_in_world(veh, c);
  const Vector3d truth = cam.p + cam.R * t_C_T;
  auto f = ap::tag_fix(corners(c, t_C_T, 0.30), c, veh, ap::TagFixParams{});
  ASSERT_TRUE(f) << ap::to_string(f.error());
  EXPECT_LT((f->p_W_tag - truth).norm(), 1e-6) << f->p_W_tag.transpose();
  // Covariance: symmetric, positive definite, largest along the line of sight (world).
  EXPECT_LT((f->cov_W - f->cov_W.transpose()).norm(), 1e-15);
  Eigen::SelfAdjointEigenSolver<Matrix3d> es(f->cov_W);
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
  const Vector3d sight = (truth - cam.p).normalized();
  EXPECT_GT(std::abs(es.eigenvectors().col(2).dot(sight)), 0.95);
}

TEST(TagFix, CovarianceScalesWithTheCornerNoise) {
  const ap::CameraCalibration c = forward_camera();
  const auto px = corners(c, Vector3d(0.1, -0.05, 4.0), 0.30);
  ap::TagFixParams a, b;
  a.corner_sigma_px = 0.5;
  b.corner_sigma_px = 1.0;
  const auto fa = ap::tag_fix(px, c, ap::RigidPose{}, a);
  const auto fb = ap::tag_fix(px, c, ap::RigidPose{}, b);
  ASSERT_TRUE(fa && fb);
  // sigma^2 (J^T J)^-1 plus tag_pose's 0.1 mm model floor: four times, to 1e-3.
  EXPECT_NEAR(fb->cov_W.trace() / fa->cov_W.trace(), 4.0, 1e-3);
}

TEST(TagFix, RefusesATagSmallerThanTheDetectorsBound) {
  const ap::CameraCalibration c = forward_camera();
  // 0.30 m at 40 m: 320 px focal -> a 2.4 px tag.
  const auto f = ap::tag_fix(corners(c, Vector3d(0.0, 0.0, 40.0), 0.30), c, ap::RigidPose{},
                             ap::TagFixParams{});
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error(), ap::TagFixError::kTooSmall);
  EXPECT_STRNE(ap::to_string(f.error()), "unknown tag fix error");
}

// SPDX-License-Identifier: MIT
// Pose of a square planar tag from its four corners: IPPE-square (Collins & Bartoli, "Infinitesimal
// Plane-based Pose Estimation", IJCV 2014) through cv::solvePnPGeneric, which returns BOTH local
// minima of the planar pose problem; the ambiguity between them is resolved by the ratio of their
// reprojection errors and, when that ratio is not decisive, by a prior on the tag normal (the
// previous pose's normal, or the gravity direction from the vehicle attitude).
// Inputs: corners as UNDISTORTED normalised image points (x/z, y/z) in the tag's corner order
// (see kTagCornerOrder below), tag edge length in metres, the focal length for pixel units.
// Tag frame T: origin at the tag centre, x to the right of the printed tag, y down it, z INTO the
// tag (away from a viewer that reads it), i.e. the frame of apriltag's estimate_tag_pose.
// Covariance: first-order (Gauss-Newton) covariance of the 6-DOF pose from an isotropic corner
// noise sigma_px: cov = sigma^2 (J^T J)^-1; its translation block grows with range and with
// obliquity because the Jacobian does. Pure function, no state, no allocation beyond OpenCV's.
#pragma once

#include <array>

#include <Eigen/Core>

#include "airdock/expected.hpp"

namespace airdock::perception {

// Object points of the corners, in the order apriltag reports them (bottom-left, bottom-right,
// top-right, top-left of the printed tag, counter-clockwise in the image): (-s/2, +s/2),
// (+s/2, +s/2), (+s/2, -s/2), (-s/2, -s/2), z = 0. This is also cv::SOLVEPNP_IPPE_SQUARE's order.
std::array<Eigen::Vector3d, 4> tag_object_points(double tag_size_m);

struct PoseCandidate {
  Eigen::Matrix3d R_C_T = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_C_T = Eigen::Vector3d::Zero();  // tag centre in the camera frame, m
  double reproj_rms_px = 0.0;
};

// What the ambiguity resolution may use. Directions are unit vectors in the CAMERA frame.
struct PosePrior {
  bool has_normal = false;  // e.g. the previous pose's tag normal (z_T), rotated into C
  Eigen::Vector3d normal_C = Eigen::Vector3d::UnitZ();
  bool has_down = false;  // gravity in C (from the vehicle attitude) with the tag's
  Eigen::Vector3d gravity_C = Eigen::Vector3d::UnitY();  // own "down" axis down_T
  Eigen::Vector3d down_T = Eigen::Vector3d::UnitY();
};

enum class PoseChoice {
  kOnlySolution,     // IPPE returned one solution
  kReprojection,     // the error ratio decided (err_other / err_best >= ratio_threshold)
  kPriorNormal,      // the previous normal decided
  kPriorGravity,     // the gravity direction decided
  kBestReprojection  // not decisive and no prior: the lower reprojection error
};

struct TagPose {
  PoseCandidate chosen;
  PoseCandidate other;  // the rejected solution (equal to chosen if only one)
  bool has_other = false;
  PoseChoice choice = PoseChoice::kOnlySolution;
  Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Zero();  // [rot(rad) ; t(m)]
  Eigen::Matrix3d cov_t_C = Eigen::Matrix3d::Zero();  // translation block, camera frame, m^2
  double range_m = 0.0;
  double obliquity_rad = 0.0;  // angle between the tag normal and the line of sight
};

enum class TagPoseError { kBadInput, kSolverFailed, kBehindCamera, kDegenerate };

struct TagPoseParams {
  double tag_size_m = 0.24;
  double focal_px = 600.0;       // converts normalised residuals to pixels
  double corner_sigma_px = 0.2;  // corner noise for the covariance
  double ratio_threshold = 4.0;  // reprojection ratio that is decisive by itself
  double cov_floor_m = 1e-4;     // added to the translation std-dev (model error)
};

Expected<TagPose, TagPoseError> estimate_tag_pose(const std::array<Eigen::Vector2d, 4>& xn,
                                                  const TagPoseParams& params,
                                                  const PosePrior& prior);

}  // namespace airdock::perception

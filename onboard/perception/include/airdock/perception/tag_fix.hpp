// SPDX-License-Identifier: MIT
// tag_fix(): detected tag corners -> the tag centre in the world, with its covariance. The one
// corner-to-world step of every tag source that is not the detector's own (dock_onboard's TagGlue
// for V4L2, frame-stream and simulator corners; the bench's geometric camera), so both place a tag
// the same way as the detector does (tag_detector.hpp):
//   corners undistorted with the calibration; the tag's size checked (its longest edge must reach
//   min_side_px, the detector's bound); IPPE-square pose with the gravity prior (gravity in C from
//   the vehicle's attitude, the tag's down axis down_T); D^W = p_W_C + R_W_C t_C_T with the camera
//   pose from the vehicle pose AT THE CAPTURE TIME and the extrinsics (DESIGN.md §6;
//   calibration.hpp); cov_W = R_W_C cov_t_C R_W_C^T (the pose's first-order covariance for
//   corner_sigma_px).
// Inputs: corners in the distorted image (px, OpenCV convention, the detector's tag order);
//   vehicle_W_F the vehicle (body F) pose in the world (NED m) at the capture time.
// Errors: TagFixError::kTooSmall (every edge below min_side_px), kPoseFailed (IPPE found no pose).
// Pure function; no state.
#pragma once

#include <array>

#include <Eigen/Core>

#include "airdock/expected.hpp"
#include "airdock/perception/calibration.hpp"
#include "airdock/perception/tag_pose.hpp"

namespace airdock::perception {

struct TagFixParams {
  double tag_size_m = 0.30;  // DetectorConfig's default
  double min_side_px = 10.0;
  double corner_sigma_px = 0.5;
  Eigen::Vector3d down_T{0.0, 1.0, 0.0};
};

struct TagFix {
  Eigen::Vector3d p_W_tag = Eigen::Vector3d::Zero();  // m, NED
  Eigen::Matrix3d cov_W = Eigen::Matrix3d::Zero();    // m^2, of p_W_tag (camera part only)
  PoseCandidate pose_C;  // the tag in the camera frame (what an extrinsics log records)
};

enum class TagFixError { kTooSmall, kPoseFailed };
const char* to_string(TagFixError e);

Expected<TagFix, TagFixError> tag_fix(const std::array<Eigen::Vector2d, 4>& corners_px,
                                      const CameraCalibration& calib, const RigidPose& vehicle_W_F,
                                      const TagFixParams& params);

}  // namespace airdock::perception

// SPDX-License-Identifier: MIT
#include "airdock/perception/tag_fix.hpp"

#include <algorithm>

#include "airdock/perception/tag_pose.hpp"

namespace airdock::perception {

const char* to_string(TagFixError e) {
  switch (e) {
    case TagFixError::kTooSmall:
      return "tag smaller than min_side_px";
    case TagFixError::kPoseFailed:
      return "no tag pose from the corners";
  }
  return "unknown tag fix error";
}

Expected<TagFix, TagFixError> tag_fix(const std::array<Eigen::Vector2d, 4>& corners_px,
                                      const CameraCalibration& calib, const RigidPose& vehicle_W_F,
                                      const TagFixParams& params) {
  std::array<Eigen::Vector2d, 4> xn;
  double side = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    xn[i] = undistort_to_normalized(calib, corners_px[i]);
    side = std::max(side, (corners_px[i] - corners_px[(i + 1) % 4]).norm());
  }
  if (side < params.min_side_px) return unexpected(TagFixError::kTooSmall);
  const RigidPose cam = camera_pose_in_world(vehicle_W_F, calib);
  PosePrior prior;
  prior.has_down = true;
  prior.gravity_C = cam.R.transpose() * Eigen::Vector3d::UnitZ();
  prior.down_T = params.down_T;
  TagPoseParams tpp;
  tpp.tag_size_m = params.tag_size_m;
  tpp.focal_px = calib.fx_px;
  tpp.corner_sigma_px = params.corner_sigma_px;
  auto pose = estimate_tag_pose(xn, tpp, prior);
  if (!pose) return unexpected(TagFixError::kPoseFailed);
  TagFix f;
  f.p_W_tag = cam.p + cam.R * pose->chosen.t_C_T;
  f.cov_W = cam.R * pose->cov_t_C * cam.R.transpose();
  f.pose_C = pose->chosen;
  return f;
}

}  // namespace airdock::perception

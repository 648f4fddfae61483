// SPDX-License-Identifier: MIT
// YawPolicy: the follower's heading while it observes and approaches, so that the platform's
// tag stays in the camera's horizontal field of view, and the bar-aligned heading (the gate's
// channel along the bar) for the terminal phase.
//
// Inputs (world local NED, SI, angles in rad, heading 0 = north, +pi/2 = east):
//   - the camera's position and the tag's predicted position now (the leader estimate moved to
//     the tag with the platform's lever arm); without a tag (no estimate) only the bar heading;
//   - the bar-aligned heading (the planner's yaw reference: bar heading + gate offset, the one of
//     the two that the plan flies; taken modulo 2 pi nearest to the current heading here);
//   - the time until the gate has to be aligned (the start of the terminal rise; +inf while
//     observing);
//   - the step dt.
// Configuration (YawPolicyConfig): what the user measures - the camera's horizontal half field
// of view and the azimuth of its optical axis in the body frame (both from the camera
// calibration file: docs/perception.md), the vehicle's yaw-rate and yaw-acceleration limits
// (PX4 MPC_YAWRAUTO_MAX, ArduPilot ATC_RATE_Y_MAX / ATC_ACCEL_Y_MAX).
// Rule: the target is the heading nearest to the bar-aligned one that keeps the tag's bearing at
// least fov_margin_rad inside the edge of the view (clamp of the bar heading into the window
// [look - w, look + w], w = half_fov - margin, look = the heading that centres the tag), never
// more than max_offset_rad from the bar heading (so the planner's choice of the bar's two
// headings stays the same one). When the remaining time to the rise is no more than the turn to
// the bar heading at max_yaw_rate_rps plus align_lead_s, the target is the bar heading alone
// (terminal). The reference follows the target with the target's own rate as feed-forward plus
// a first-order correction (time constant track_tau_s), its rate bounded by max_yaw_rate_rps and
// its rate change by max_yaw_acc_rps2 * dt. Closer than min_range_m horizontally the bearing is
// meaningless (the tag is overhead): the bar heading is the target.
// Errors: non-finite inputs leave the reference where it is (rate decays to zero) and report
// have_target = false. Pure; no allocation, no clocks; one owner.
#pragma once

#include <limits>

#include "airdock/core/types.hpp"

namespace airdock::core {

struct YawPolicyConfig {
  bool enabled = true;
  // Camera field of view, horizontal half angle (rad), and the azimuth of the optical axis in
  // the body frame (rad, 0 = nose, + = to the right): from the calibration (fx, cx, R_F_C).
  // Defaults: the bench's 640x480 90-degree camera looking forward.
  double camera_half_fov_rad = 0.7853981633974483;
  double camera_axis_yaw_B_rad = 0.0;
  // Kept inside the edge: the yaw loop's lag (PX4 MC_YAW_P 2.8: 0.36 s x the bearing rate), the
  // tag's own half width (up to ~15 deg at 1 m) and the platform's swing.
  double fov_margin_rad = 0.2617993877991494;  // 15 deg
  double max_offset_rad = 1.31;                // 75 deg from the bar heading at most
  // Vehicle limits: PX4 MPC_YAWRAUTO_MAX default 45 deg/s; acceleration assumed 90 deg/s^2.
  double max_yaw_rate_rps = 0.7853981633974483;  // dock_onboard: limits.yaw_rate_max_deg_s
  double max_yaw_acc_rps2 = 1.5707963267948966;  // limits.yaw_acc_max_deg_s2
  double track_tau_s = 0.4;
  // Aligned with the bar this long before the rise (settling of the yaw loop, ~3 time constants
  // of PX4's 0.36 s) on top of the turn itself.
  double align_lead_s = 1.0;
  double min_range_m = 0.3;
};

struct YawPolicyInput {
  double dt_s = 0.01;
  Vec3 p_camera_m = Vec3::Zero();
  bool have_tag = false;
  Vec3 p_tag_m = Vec3::Zero();
  double bar_yaw_rad = 0.0;  // bar-aligned heading (either of the two: taken nearest)
  double time_to_align_s = std::numeric_limits<double>::infinity();
};

struct YawCommand {
  double yaw_rad = 0.0;       // the reference heading (continuous, not wrapped)
  double yaw_rate_rps = 0.0;  // its rate
  double target_rad = 0.0;    // the heading the policy is heading for
  bool have_target = false;
  bool terminal = false;    // the bar heading is the target (alignment for the rise)
  bool tag_in_fov = false;  // the tag's bearing is inside the half FOV at the reference heading
  double tag_bearing_B_rad = 0.0;  // bearing of the tag from the optical axis at the reference
};

// The tag's bearing from the camera's optical axis (horizontal, rad, wrapped), for a body
// heading yaw_rad.
double tag_bearing_from_axis(const YawPolicyConfig& cfg, double yaw_rad, const Vec3& p_camera_m,
                             const Vec3& p_tag_m);

class YawPolicy {
 public:
  explicit YawPolicy(const YawPolicyConfig& cfg = {}) : cfg_(cfg) {}
  const YawPolicyConfig& config() const { return cfg_; }
  // Start from the reference actually followed (heading and its rate).
  void reset(double yaw_rad, double yaw_rate_rps);
  YawCommand step(const YawPolicyInput& in);
  double yaw_rad() const { return yaw_; }
  double yaw_rate_rps() const { return rate_; }

 private:
  YawPolicyConfig cfg_;
  double yaw_ = 0.0;
  double rate_ = 0.0;
  bool have_prev_target_ = false;
  bool prev_terminal_ = false;
  double prev_target_ = 0.0;
};

}  // namespace airdock::core

// SPDX-License-Identifier: MIT
// TagGlue: camera tag observations -> the leader estimate (DockingStack::on_leader_tag).
// Input: TagObservation = the capture time (CLOCK_MONOTONIC us) and the tag's four corners in
//   the distorted image (pixels, OpenCV convention, the detector's tag order). Live, they come
//   from airdock_perception's TagDetector on V4L2 frames; in SIL, from the simulator's camera
//   over a socket (geometric corners). Either way the corners are logged (CameraTag record,
//   72 bytes: t_capture_us i64 LE | 8 x f64 LE corners x0 y0 .. x3 y3), so replay repeats this.
// Pose: perception's tag_fix() (undistort, size check, IPPE-square with the gravity prior, placed
//   in the world with the vehicle's estimated pose at the capture time, DESIGN.md §6: D^W =
//   p_F(t_c) + R_W_F(t_c)(t_F_C + R_F_C D^C)) - the bench's geometric camera uses the same; the
//   vehicle pose history is fed with the stack's estimate after every tick.
// Sigma: core::tag_sigma_from_cov of the pose covariance (the bench's too).
// Errors: a malformed record, a tag edge below min_side_px, no pose at t_c or a failed pose are
//   counted (TagCounters), never fused.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "airdock/core/docking_stack.hpp"
#include "airdock/perception/calibration.hpp"
#include "airdock/perception/pose_history.hpp"
#include "airdock/perception/tag_fix.hpp"

namespace airdock::app {

struct TagObservation {
  micros_t t_capture_us = 0;
  std::array<Eigen::Vector2d, 4> corners_px{};
};
constexpr std::size_t kTagRecordLen = 72;
std::vector<std::uint8_t> encode_tag(const TagObservation& o);
std::optional<TagObservation> decode_tag(std::span<const std::uint8_t> b);

struct TagCounters {
  std::uint64_t observations = 0, malformed = 0, too_small = 0, no_pose_history = 0,
                pose_failed = 0, fused = 0, rejected = 0;
};

struct TagGlueConfig {
  double tag_size_m = 0.30;  // perception's DetectorConfig default
  double min_side_px = 10.0;
  double corner_sigma_px = 0.5;
  Eigen::Vector3d down_T{0.0, 1.0, 0.0};
};

class TagGlue {
 public:
  TagGlue(const perception::CameraCalibration& calib, const TagGlueConfig& cfg)
      : calib_(calib), cfg_(cfg) {}
  // The vehicle's estimated pose at t (after each stack step).
  void push_pose(micros_t t_us, const core::Vec3& p_W_m, const core::Quat& q_W_B);
  void on_observation(const TagObservation& o, micros_t now_us, core::DockingStack& stack);
  void on_malformed() { ++n_.malformed; }
  // Extrinsics recording (dock_onboard --record-detections): every observation that gave a tag
  // pose, as a line of the detection log dock_calibrate extrinsics reads (perception's
  // format_log_line: capture time, tag id 0, the vehicle's estimated pose at the capture time,
  // the tag in the camera frame). The camera-frame pose does not depend on the extrinsics being
  // calibrated (only the choice between IPPE's two solutions uses the gravity prior).
  using DetectionSink = std::function<void(const std::string& log_line)>;
  void set_detection_sink(DetectionSink s) { sink_ = std::move(s); }
  const TagCounters& counters() const { return n_; }
  micros_t last_fused_us() const { return last_fused_us_; }

 private:
  perception::CameraCalibration calib_;
  TagGlueConfig cfg_;
  perception::PoseHistory poses_;
  TagCounters n_;
  micros_t last_fused_us_ = INT64_MIN;
  DetectionSink sink_;
};

}  // namespace airdock::app

// SPDX-License-Identifier: MIT
// TagDetector: AprilTag detection (Debian's apriltag 3.3) on grayscale frames, pose by IPPE-square
// with ambiguity resolution (tag_pose.hpp), and the tag and bar positions in the world frame:
//   D^W = p_F(t_c) + R_W_F(t_c) (t_F_C + R_F_C D^C),   bar^C = D^C + R_C_T bar_offset_T,
// with the vehicle pose (p_F, R_W_F) AT THE IMAGE'S CAPTURE TIME t_c (the caller interpolates its
// pose history; latency is not this module's business).
// Corners are reported in OpenCV's pixel convention (apriltag's are +0.5 px off: fixed here).
// Tracking: after a detection the next frame is searched only in a region of interest around the
// tag's predicted position (last world position re-projected with the new vehicle pose), at a
// decimation that keeps the tag about `roi_target_side_px` wide; a decimated full frame is searched
// only when the tag is lost (or the ROI search failed in the same frame, if full_frame_fallback).
// Range policy (issue 15: the tag decoded out to 8 m at 640x480 / 90 deg, where it is 12 px
// wide): without a track, a prediction of the tag's world position (set_prediction: the flight
// code's leader estimate + the marker's lever arm) is searched first, in an ROI around its
// projection grown by the prediction's uncertainty; and any ROI in which the tag is expected
// smaller than upsample_below_side_px is upsampled (bilinear, x2..x max_upsample, to about
// upsample_target_side_px) before apriltag runs at decimation 1 on it: apriltag's quad fit and
// its 36h11 decode need ~3 px per cell, the far tag has 1.5 (docs/perception.md, "Range").
// Rejections (counted per frame): unaccepted ID, hamming > max_hamming, decision margin below the
// bound, tag side below min_side_px, pose failure.
// Threads: apriltag's worker pool has exactly `threads` threads (1 in the bench: deterministic).
// Ownership: the detector owns its apriltag objects; images are borrowed views, not kept.
// Not thread-safe: one detector per camera stream. Errors: Expected, never an exception.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "airdock/expected.hpp"
#include "airdock/perception/calibration.hpp"
#include "airdock/perception/tag_pose.hpp"
#include "airdock/time.hpp"

namespace airdock::perception {

// Non-owning 8-bit grayscale image: row r starts at data + r * stride_bytes.
struct ImageView {
  const std::uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  int stride_bytes = 0;
};

struct DetectorConfig {
  std::string family = "tag36h11";  // tag36h11 | tag25h9 | tag16h5 | tagStandard41h12
  std::vector<int> accepted_ids{0};
  double tag_size_m = 0.30;  // edge of the black border square (the library's "tag size")
  // Bar centre in the tag frame (x right, y down the printed tag, z into it). Default: the tag
  // hangs upright 0.2 m above the bar centre (DESIGN.md section 1), see docs/perception.md.
  Eigen::Vector3d bar_offset_T{0.0, 0.2, 0.0};
  Eigen::Vector3d down_T{0.0, 1.0, 0.0};  // tag axis that points down when the platform hangs
  int threads = 1;
  double full_frame_decimate = 2.0;  // apriltag quad_decimate for the full-frame search
  float quad_sigma = 0.0F;
  bool refine_edges = true;
  bool refine_corners = true;  // our distortion-aware edge refinement after apriltag's
  double decode_sharpening = 0.25;
  int max_hamming = 1;
  double min_decision_margin = 25.0;
  double min_side_px = 10.0;  // shortest tag edge in pixels
  bool tracking = true;
  double roi_margin = 0.5;  // ROI half-size = (0.5 + margin) * tag side + roi_pad_px
  int roi_pad_px = 16;
  double roi_target_side_px = 28.0;     // ROI decimation aims at this tag side (1 <= decimate <= 4)
  micros_t track_timeout_us = 500'000;  // no detection for this long: lost (full frame)
  bool full_frame_fallback = true;      // ROI miss: search the full frame in the same call
  // Range policy (above). Upsample an ROI whose tag is expected below this side (px; 0: never).
  double upsample_below_side_px = 24.0;
  double upsample_target_side_px = 48.0;
  int max_upsample = 4;
  // A prediction (set_prediction) is used for this long after its time; its ROI is at most this
  // half size (px) and grows with 3 sigma of the predicted position.
  micros_t prediction_timeout_us = 500'000;
  double prediction_max_half_px = 120.0;
  micros_t prior_timeout_us = 1'000'000;  // previous normal usable as a prior for this long
  double corner_sigma_px = 0.2;           // corner noise for the covariance
  double ambiguity_ratio = 4.0;           // reprojection ratio that decides by itself
};

enum class DetectorConfigError {
  kUnknownFamily,
  kBadTagSize,
  kBadThreads,
  kBadDecimate,
  kNoAcceptedIds,
  kBadCalibration,
  kBadParameter,
  kLibraryFailure,
};
const char* to_string(DetectorConfigError e);

enum class DetectError { kNullImage, kSizeMismatch, kBadStride, kBadPose };
const char* to_string(DetectError e);

struct TagDetection {
  int id = -1;
  int hamming = 0;
  double decision_margin = 0.0;
  std::array<Eigen::Vector2d, 4> corners_px{};  // distorted image, OpenCV convention, tag order
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
  TagPose pose;                                         // camera frame (pose.chosen.t_C_T = D^C)
  Eigen::Vector3d p_W_tag = Eigen::Vector3d::Zero();    // tag centre in the world, m (NED)
  Eigen::Vector3d p_W_bar = Eigen::Vector3d::Zero();    // bar centre in the world, m (NED)
  Eigen::Matrix3d cov_W = Eigen::Matrix3d::Zero();      // of p_W_tag and p_W_bar (camera part), m^2
  Eigen::Matrix3d R_W_T = Eigen::Matrix3d::Identity();  // tag orientation in the world
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitX();  // tag normal z_T in the world
  micros_t t_capture_us = 0;
};

enum class SearchMode { kFullFrame, kRoi, kRoiThenFullFrame };
// kRoi also covers the predicted-position ROI; FrameResult::predicted says which, upsample by how
// much the last searched ROI was enlarged (1: not).

struct FrameResult {
  std::vector<TagDetection> detections;  // accepted ones only, by id
  SearchMode mode = SearchMode::kFullFrame;
  int roi_x = 0, roi_y = 0, roi_w = 0, roi_h = 0;  // last searched ROI (full frame: the image)
  bool predicted = false;                          // an ROI came from set_prediction (no track)
  int upsample = 1;
  int rejected_id = 0;
  int rejected_hamming = 0;
  int rejected_margin = 0;
  int rejected_small = 0;
  int rejected_pose = 0;
};

class TagDetector {
 public:
  static Expected<std::unique_ptr<TagDetector>, DetectorConfigError> create(
      const DetectorConfig& config, const CameraCalibration& calibration);
  ~TagDetector();
  TagDetector(const TagDetector&) = delete;
  TagDetector& operator=(const TagDetector&) = delete;

  // One frame: image captured at t_capture_us, vehicle (body F) pose in the world at that time.
  Expected<FrameResult, DetectError> detect(const ImageView& image, micros_t t_capture_us,
                                            const RigidPose& vehicle_W_F);
  // Where the tag is expected (world NED, m) at t_us, with the 1-sigma of that position (m):
  // searched first while there is no track (range policy above). Non-finite values or
  // sigma <= 0 clear the prediction.
  void set_prediction(micros_t t_us, const Eigen::Vector3d& p_W_tag, double sigma_m);
  // Forget the track (next frame is a full-frame search).
  void reset();
  [[nodiscard]] bool tracking() const;
  [[nodiscard]] const DetectorConfig& config() const;
  [[nodiscard]] const CameraCalibration& calibration() const;

 private:
  struct Impl;
  explicit TagDetector(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace airdock::perception

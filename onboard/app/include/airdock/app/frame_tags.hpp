// SPDX-License-Identifier: MIT
// FrameTags: camera images -> the AprilTag detector -> TagObservation (capture time + the tag's
// four corners, what TagGlue consumes and the raw log keeps as a CameraTag record).
// Inputs: either whole frames (V4L2 capture, on_frame) or the datagrams of a frame stream
// (io/frame_stream.hpp, camera.source frames:udp:..., on_datagram). Images are 8-bit grayscale
// of the calibration's size; capture times on the companion's clock (us).
// The detector: perception::TagDetector with the configured family/ids, one thread, tracking on
// (deterministic for a given frame sequence, so a lock-step SIL run repeats exactly). Only the
// corners of the first accepted detection are returned: TagGlue computes the pose with the
// vehicle's own pose history at the capture time, as for every other tag source.
// Frame records (the raw log's CameraFrame, log.camera_frames_every): t_capture_us i64 LE |
//   width u16 LE | height u16 LE | width * height GRAY8 bytes, rows without padding. A frame sink
//   (set_frame_sink) sees every frame on_frame() is given, before the detector runs on it.
// Errors: a malformed datagram, a frame of the wrong size or a detector failure is counted
//   (FrameTagCounters), never fatal; create() fails with the detector's configuration error;
//   decode_frame_record() returns nullopt for a record whose length does not match its size.
// Threading: one FrameTags per camera stream, used by one thread.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>

#include "airdock/app/tag_glue.hpp"
#include "airdock/expected.hpp"
#include "airdock/io/frame_stream.hpp"
#include "airdock/perception/tag_detector.hpp"

namespace airdock::app {

struct FrameTagCounters {
  std::uint64_t frames = 0;      // complete frames given to the detector
  std::uint64_t tags = 0;        // frames with an accepted tag
  std::uint64_t no_tag = 0;      // frames without one
  std::uint64_t wrong_size = 0;  // frames whose size is not the calibration's
  std::uint64_t detect_failed = 0;
};

constexpr std::size_t kFrameRecordHeader = 12;
std::vector<std::uint8_t> encode_frame_record(const perception::ImageView& image,
                                              micros_t t_capture_us);
struct FrameRecord {
  micros_t t_capture_us = 0;
  perception::ImageView image;  // views the record's bytes
};
std::optional<FrameRecord> decode_frame_record(std::span<const std::uint8_t> record);

class FrameTags {
 public:
  using FrameSink = std::function<void(const perception::ImageView&, micros_t t_capture_us)>;
  void set_frame_sink(FrameSink sink) { sink_ = std::move(sink); }
  static Expected<std::unique_ptr<FrameTags>, perception::DetectorConfigError> create(
      const perception::CameraCalibration& calib, const perception::DetectorConfig& cfg = {});

  // One whole frame captured at t_capture_us.
  std::optional<TagObservation> on_frame(const perception::ImageView& image, micros_t t_capture_us);
  // One datagram of a frame stream; the observation when it completed a frame with a tag.
  std::optional<TagObservation> on_datagram(std::span<const std::uint8_t> datagram);

  int width() const { return width_; }  // the calibration's image size (px)
  int height() const { return height_; }
  const FrameTagCounters& counters() const { return n_; }
  const io::frames::FrameStats& stream_stats() const { return assembler_.stats(); }

 private:
  explicit FrameTags(std::unique_ptr<perception::TagDetector> d, int width, int height)
      : detector_(std::move(d)), width_(width), height_(height) {}
  std::unique_ptr<perception::TagDetector> detector_;
  int width_, height_;
  io::frames::FrameAssembler assembler_;
  FrameTagCounters n_;
  FrameSink sink_;
};

}  // namespace airdock::app

// SPDX-License-Identifier: MIT
#include "airdock/app/frame_tags.hpp"

#include "airdock/le_bytes.hpp"

namespace airdock::app {

std::vector<std::uint8_t> encode_frame_record(const perception::ImageView& image,
                                              micros_t t_capture_us) {
  std::vector<std::uint8_t> b;
  const auto w = static_cast<std::size_t>(image.width), h = static_cast<std::size_t>(image.height);
  b.reserve(kFrameRecordHeader + w * h);
  le::put(b, static_cast<std::uint64_t>(t_capture_us), 8);
  le::put(b, static_cast<std::uint64_t>(image.width), 2);
  le::put(b, static_cast<std::uint64_t>(image.height), 2);
  for (std::size_t r = 0; r < h; ++r) {
    const std::uint8_t* row = image.data + r * static_cast<std::size_t>(image.stride_bytes);
    b.insert(b.end(), row, row + w);
  }
  return b;
}

std::optional<FrameRecord> decode_frame_record(std::span<const std::uint8_t> b) {
  if (b.size() < kFrameRecordHeader) return std::nullopt;
  const auto w = static_cast<int>(le::get(b, 8, 2)), h = static_cast<int>(le::get(b, 10, 2));
  if (w == 0 || h == 0 ||
      b.size() != kFrameRecordHeader + static_cast<std::size_t>(w) * static_cast<std::size_t>(h))
    return std::nullopt;
  FrameRecord f;
  f.t_capture_us = static_cast<micros_t>(le::get(b, 0, 8));
  f.image = {b.data() + kFrameRecordHeader, w, h, w};
  return f;
}

Expected<std::unique_ptr<FrameTags>, perception::DetectorConfigError> FrameTags::create(
    const perception::CameraCalibration& calib, const perception::DetectorConfig& cfg) {
  auto d = perception::TagDetector::create(cfg, calib);
  if (!d) return unexpected(d.error());
  return std::unique_ptr<FrameTags>(new FrameTags(std::move(*d), calib.width_px, calib.height_px));
}

std::optional<TagObservation> FrameTags::on_frame(const perception::ImageView& image,
                                                  micros_t t_capture_us) {
  if (image.width != width_ || image.height != height_) {
    ++n_.wrong_size;
    return std::nullopt;
  }
  ++n_.frames;
  if (sink_) sink_(image, t_capture_us);
  // The vehicle pose is not needed: only the corners leave (TagGlue places the tag).
  auto r = detector_->detect(image, t_capture_us, perception::RigidPose{});
  if (!r) {
    ++n_.detect_failed;
    return std::nullopt;
  }
  if (r->detections.empty()) {
    ++n_.no_tag;
    return std::nullopt;
  }
  ++n_.tags;
  TagObservation o;
  o.t_capture_us = t_capture_us;
  o.corners_px = r->detections.front().corners_px;
  return o;
}

std::optional<TagObservation> FrameTags::on_datagram(std::span<const std::uint8_t> datagram) {
  auto p = assembler_.push(datagram);
  if (!p || !p->has_frame) return std::nullopt;
  const io::frames::FrameView& f = p->frame;
  return on_frame({f.data, f.width, f.height, f.stride}, f.t_capture_us);
}

}  // namespace airdock::app

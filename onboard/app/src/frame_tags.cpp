// SPDX-License-Identifier: MIT
#include "airdock/app/frame_tags.hpp"

namespace airdock::app {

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

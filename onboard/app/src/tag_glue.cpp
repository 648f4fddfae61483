// SPDX-License-Identifier: MIT
#include "airdock/app/tag_glue.hpp"

#include <algorithm>
#include <cstring>

#include "airdock/le_bytes.hpp"
#include "airdock/perception/calibrate.hpp"

namespace airdock::app {

std::vector<std::uint8_t> encode_tag(const TagObservation& o) {
  std::vector<std::uint8_t> b;
  b.reserve(kTagRecordLen);
  le::put(b, static_cast<std::uint64_t>(o.t_capture_us), 8);
  for (const auto& c : o.corners_px) {
    for (int k = 0; k < 2; ++k) {
      std::uint64_t u;
      const double v = c[k];
      std::memcpy(&u, &v, 8);
      le::put(b, u, 8);
    }
  }
  return b;
}

std::optional<TagObservation> decode_tag(std::span<const std::uint8_t> b) {
  if (b.size() != kTagRecordLen) return std::nullopt;
  TagObservation o;
  o.t_capture_us = static_cast<micros_t>(le::get(b, 0, 8));
  for (std::size_t i = 0; i < 4; ++i) {
    for (std::size_t k = 0; k < 2; ++k) {
      const std::uint64_t u = le::get(b, 8 + 16 * i + 8 * k, 8);
      double v;
      std::memcpy(&v, &u, 8);
      if (!std::isfinite(v)) return std::nullopt;
      o.corners_px[i][static_cast<Eigen::Index>(k)] = v;
    }
  }
  return o;
}

void TagGlue::push_pose(micros_t t_us, const core::Vec3& p_W_m, const core::Quat& q_W_B) {
  poses_.push(t_us, p_W_m, q_W_B);
}

void TagGlue::on_observation(const TagObservation& o, micros_t now_us, core::DockingStack& stack) {
  ++n_.observations;
  perception::RigidPose veh;
  if (!poses_.at(o.t_capture_us, veh)) {
    ++n_.no_pose_history;
    return;
  }
  perception::TagFixParams fp;
  fp.tag_size_m = cfg_.tag_size_m;
  fp.min_side_px = cfg_.min_side_px;
  fp.corner_sigma_px = cfg_.corner_sigma_px;
  fp.down_T = cfg_.down_T;
  const auto fix = perception::tag_fix(o.corners_px, calib_, veh, fp);
  if (!fix) {
    ++(fix.error() == perception::TagFixError::kTooSmall ? n_.too_small : n_.pose_failed);
    return;
  }
  if (sink_) {
    perception::TagDetection d;
    d.id = 0;
    d.t_capture_us = o.t_capture_us;
    d.corners_px = o.corners_px;
    d.pose.chosen = fix->pose_C;
    sink_(perception::format_log_line(d, veh));
  }
  const Eigen::Vector3d sig = core::tag_sigma_from_cov(fix->cov_W);
  if (core::is_fused(stack.on_leader_tag(o.t_capture_us, fix->p_W_tag, sig, now_us))) {
    ++n_.fused;
    last_fused_us_ = now_us;
  } else {
    ++n_.rejected;
  }
}

}  // namespace airdock::app

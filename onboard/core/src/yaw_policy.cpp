// SPDX-License-Identifier: MIT
// YawPolicy: heading that keeps the tag in view, bar-aligned for the terminal rise.
#include "airdock/core/yaw_policy.hpp"

#include <algorithm>
#include <cmath>

namespace airdock::core {

double tag_bearing_from_axis(const YawPolicyConfig& cfg, double yaw_rad, const Vec3& p_camera_m,
                             const Vec3& p_tag_m) {
  const Vec3 d = p_tag_m - p_camera_m;
  return wrap_pi(std::atan2(d.y(), d.x()) - (yaw_rad + cfg.camera_axis_yaw_B_rad));
}

void YawPolicy::reset(double yaw_rad, double yaw_rate_rps) {
  yaw_ = std::isfinite(yaw_rad) ? yaw_rad : 0.0;
  rate_ = std::isfinite(yaw_rate_rps) ? yaw_rate_rps : 0.0;
  have_prev_target_ = false;
}

YawCommand YawPolicy::step(const YawPolicyInput& in) {
  YawCommand c;
  const bool finite_in = std::isfinite(in.dt_s) && in.dt_s > 0.0 && std::isfinite(in.bar_yaw_rad) &&
                         in.p_camera_m.allFinite() && !std::isnan(in.time_to_align_s);
  if (!finite_in) {
    // Nothing trustworthy to turn to: stop turning where the reference is.
    const double dt = std::isfinite(in.dt_s) && in.dt_s > 0.0 ? in.dt_s : 0.0;
    const double dv = std::clamp(-rate_, -cfg_.max_yaw_acc_rps2 * dt, cfg_.max_yaw_acc_rps2 * dt);
    rate_ += dv;
    yaw_ += rate_ * dt;
    have_prev_target_ = false;
    c.yaw_rad = yaw_;
    c.yaw_rate_rps = rate_;
    c.target_rad = yaw_;
    return c;
  }
  const double dt = in.dt_s;
  // The bar heading nearest to the reference (as a continuous angle).
  const double bar = yaw_ + wrap_pi(in.bar_yaw_rad - yaw_);
  double target = bar;
  const bool tag_ok = in.have_tag && in.p_tag_m.allFinite();
  if (tag_ok) {
    const Vec3 d = in.p_tag_m - in.p_camera_m;
    if (std::hypot(d.x(), d.y()) >= cfg_.min_range_m) {
      // The heading that puts the tag on the optical axis, nearest to the bar heading.
      const double look_raw = std::atan2(d.y(), d.x()) - cfg_.camera_axis_yaw_B_rad;
      const double look = bar + wrap_pi(look_raw - bar);
      const double w = std::max(0.0, cfg_.camera_half_fov_rad - cfg_.fov_margin_rad);
      target = look + std::clamp(bar - look, -w, w);
      target = bar + std::clamp(target - bar, -cfg_.max_offset_rad, cfg_.max_offset_rad);
    }
  }
  // Terminal: turn to the bar heading early enough to be aligned (and settled) at the rise.
  const double turn_s =
      cfg_.max_yaw_rate_rps > 0.0 ? std::abs(bar - yaw_) / cfg_.max_yaw_rate_rps : 0.0;
  c.terminal = in.time_to_align_s <= cfg_.align_lead_s + turn_s;
  if (c.terminal) target = bar;

  // Feed-forward of the target's own rate (the bearing turning as the bar moves by), not across
  // a switch of the rule (a jump of the target is a step, not a rate).
  double ff = 0.0;
  if (have_prev_target_ && c.terminal == prev_terminal_) {
    ff = std::clamp(wrap_pi(target - prev_target_) / dt, -cfg_.max_yaw_rate_rps,
                    cfg_.max_yaw_rate_rps);
  }
  have_prev_target_ = true;
  prev_target_ = target;
  prev_terminal_ = c.terminal;

  const double err = target - yaw_;
  const double acc = std::max(1e-6, cfg_.max_yaw_acc_rps2);
  // First-order approach, no faster than what can still stop at the target at max acceleration.
  const double fb = std::copysign(std::min(std::abs(err) / std::max(1e-3, cfg_.track_tau_s),
                                           std::sqrt(2.0 * acc * std::abs(err))),
                                  err);
  const double rate_des = std::clamp(ff + fb, -cfg_.max_yaw_rate_rps, cfg_.max_yaw_rate_rps);
  rate_ += std::clamp(rate_des - rate_, -acc * dt, acc * dt);
  rate_ = std::clamp(rate_, -cfg_.max_yaw_rate_rps, cfg_.max_yaw_rate_rps);
  yaw_ += rate_ * dt;

  c.yaw_rad = yaw_;
  c.yaw_rate_rps = rate_;
  c.target_rad = target;
  c.have_target = true;
  if (tag_ok) {
    c.tag_bearing_B_rad = tag_bearing_from_axis(cfg_, yaw_, in.p_camera_m, in.p_tag_m);
    c.tag_in_fov = std::abs(c.tag_bearing_B_rad) <= cfg_.camera_half_fov_rad;
  }
  return c;
}

}  // namespace airdock::core

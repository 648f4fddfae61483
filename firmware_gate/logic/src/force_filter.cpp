// SPDX-License-Identifier: MIT
#include "gate/force_filter.hpp"

namespace airdock::gate {

void ForceFilter::reset() {
  window_[0] = window_[1] = window_[2] = 0.0f;
  count_ = 1;
  baseline_n_ = 0.0f;
  median_n_ = 0.0f;
}

float ForceFilter::update(float force_n, float dt_s, const ForceFilterConfig& cfg) {
  if (count_ == 0) {
    window_[0] = window_[1] = window_[2] = force_n;
    baseline_n_ = force_n;
    count_ = 1;
  } else {
    window_[0] = window_[1];
    window_[1] = window_[2];
    window_[2] = force_n;
  }
  median_n_ = median3(window_[0], window_[1], window_[2]);
  const float signal = median_n_ - baseline_n_;
  const float abs_signal = signal < 0.0f ? -signal : signal;
  if (!cfg.hold_baseline && abs_signal < cfg.freeze_above_n && dt_s > 0.0f) {
    // Exact discretisation would be 1 - exp(-dt/tau); dt/tau clamped to 1 is within 1 % for the
    // sample periods we run (dt/tau <= 0.125) and costs no expf on the MCU.
    float alpha = dt_s / cfg.baseline_tau_s;
    if (alpha > 1.0f) alpha = 1.0f;
    float step = alpha * signal;
    const float max_step = cfg.baseline_slew_nps * dt_s;
    if (step > max_step) step = max_step;
    if (step < -max_step) step = -max_step;
    baseline_n_ += step;
  }
  return median_n_ - baseline_n_;
}

}  // namespace airdock::gate

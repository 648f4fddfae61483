// SPDX-License-Identifier: MIT
// ForceFilter: turns calibrated strain-gauge force samples into a contact signal.
// Input: one force sample per call (N, already calibrated and tared), the sample period dt_s.
// Output: the "contact force" in N = median-of-3(x) - baseline.
//  - The median of the last three samples removes single-sample spikes (propeller vibration that
//    aliases into isolated outliers, HX711 bit-slip glitches) and delays a step by exactly one
//    sample period, which is the whole delay budget of the filter (DESIGN §5).
//  - The baseline follows slow manoeuvre loads (the arm's inertia under acceleration): a first-
//    order low-pass with time constant baseline_tau_s, its rate limited to baseline_slew_nps so a
//    contact step is not absorbed before the debounce completes, and frozen while the contact
//    signal is above the threshold (a bar pressing on the arm is not a manoeuvre load).
//  - hold_baseline: the baseline does not move at all. The gate logic sets it while the follower
//    reports its terminal rise (a straight constant-velocity climb: no manoeuvre loads by
//    construction), so a contact that builds up slowly - the bar resting on the arm while the
//    follower's disturbance estimate integrates the stall, a few N/s - is not absorbed into the
//    baseline as the 0.1 s low-pass would absorb it.
// No allocation, no I/O, deterministic; float only (the Cortex-M4F FPU is single precision).
#pragma once

#include <cstdint>

#include "gate/param_map.hpp"

namespace airdock::gate {

struct ForceFilterConfig {
  // Low-pass time constant of the manoeuvre-load baseline (FilterCutoff_dHz: 1.6 Hz, 0.0995 s).
  float baseline_tau_s =
      param_map::baseline_tau_s(gatecan::param_default(gatecan::ParamIndex::FilterCutoff_dHz));
  float baseline_slew_nps = 30.0f;  // max baseline rate, N/s
  // Baseline frozen while |contact signal| >= this (the logic sets it to its threshold).
  float freeze_above_n = param_map::kDefaultThresholdN;
  bool hold_baseline = false;  // baseline held (terminal rise), whatever the signal
};

class ForceFilter {
 public:
  // Called at tare: the force is zero by definition, so the median window and the baseline
  // restart at 0 N (a contact that begins right after ARM is not absorbed into the baseline).
  void reset();
  // Feeds one sample; returns the contact signal (N). dt_s > 0 is the time since the last sample.
  float update(float force_n, float dt_s, const ForceFilterConfig& cfg);
  [[nodiscard]] float baseline_n() const { return baseline_n_; }
  [[nodiscard]] float median_n() const { return median_n_; }

 private:
  float window_[3] = {0.0f, 0.0f, 0.0f};
  std::uint8_t count_ = 0;
  float baseline_n_ = 0.0f;
  float median_n_ = 0.0f;
};

// Median of three without branches on the data order beyond three compares.
constexpr float median3(float a, float b, float c) {
  if (a > b) {
    const float t = a;
    a = b;
    b = t;
  }
  // now a <= b
  if (c <= a) return a;
  if (c >= b) return b;
  return c;
}

}  // namespace airdock::gate

// SPDX-License-Identifier: MIT
// gatecan clocks: the gate's free-running 32-bit microsecond counter (wraps every 2^32 us =
// 71.6 min) and the onboard side's estimate of where a gate timestamp lies on its own monotonic
// time line.
//
// wrap_diff_us(a, b): signed a - b, correct across a wrap as long as |a - b| < 2^31 us (35.8 min).
// ClockExtender: turns successive u32 readings into a monotonic int64 (call at least every 35 min).
// ClockOffsetEstimator: fed with (gate_time_us from a GateTime frame, the onboard receive time of
//   that frame); a frame can only arrive after it was stamped, so the smallest
//   (rx_time - gate_time) over a window is the best offset (transmit + queueing delay removed);
//   a linear drift term is fitted between window minima so the estimate holds between updates.
//   A gate reboot (its clock jumping back) resets the estimate. No heap; O(window) per add.
#pragma once

#include <cstdint>

#include "airdock/expected.hpp"
#include "airdock/time.hpp"

namespace airdock::gatecan {

constexpr std::int32_t wrap_diff_us(std::uint32_t later, std::uint32_t earlier) {
  return static_cast<std::int32_t>(later - earlier);
}

class ClockExtender {
 public:
  micros_t extend(std::uint32_t t_us);
  void reset() { valid_ = false; }

 private:
  micros_t last_ = 0;
  bool valid_ = false;
};

enum class ClockError : std::uint8_t { NotEnoughSamples = 1 };

class ClockOffsetEstimator {
 public:
  static constexpr int kWindow = 50;  // one second of GateTime frames at 50 Hz
  static constexpr int kMinSamples = 5;

  // gate_time_us: the stamp inside the frame; rx_time_us: our clock when it arrived.
  void add(std::uint32_t gate_time_us, micros_t rx_time_us);
  // The onboard time of a gate timestamp (e.g. a CONTACT event). Needs kMinSamples samples.
  Expected<micros_t, ClockError> to_local(std::uint32_t gate_time_us) const;
  // Current offset (local - gate, on the extended gate time line) and drift (ppm).
  Expected<micros_t, ClockError> offset_us() const;
  double drift_ppm() const { return drift_ppm_; }
  int samples() const { return total_; }
  void reset();

 private:
  ClockExtender ext_;
  micros_t gate_ext_[kWindow] = {};
  micros_t offset_[kWindow] = {};
  int head_ = 0;
  int count_ = 0;
  int total_ = 0;
  micros_t last_gate_ext_ = 0;
  micros_t best_offset_ = 0;
  micros_t best_gate_ext_ = 0;
  // Anchor of the previous full window, for the drift fit.
  micros_t prev_best_offset_ = 0;
  micros_t prev_best_gate_ext_ = 0;
  bool have_prev_ = false;
  int since_window_ = 0;
  double drift_ppm_ = 0.0;
  bool have_last_ = false;
  std::uint32_t last_raw_ = 0;
};

}  // namespace airdock::gatecan

// SPDX-License-Identifier: MIT
#include "gatecan/clock.hpp"

namespace airdock::gatecan {

micros_t ClockExtender::extend(std::uint32_t t_us) {
  if (!valid_) {
    valid_ = true;
    last_ = static_cast<micros_t>(t_us);
    return last_;
  }
  const auto last_raw = static_cast<std::uint32_t>(static_cast<std::uint64_t>(last_) & 0xFFFFFFFFu);
  last_ += wrap_diff_us(t_us, last_raw);
  return last_;
}

void ClockOffsetEstimator::reset() {
  *this = ClockOffsetEstimator{};
}

void ClockOffsetEstimator::add(std::uint32_t gate_time_us, micros_t rx_time_us) {
  // A stamp more than 1 s behind the previous one: the gate rebooted; start over.
  if (have_last_ && wrap_diff_us(gate_time_us, last_raw_) < -1'000'000) reset();
  have_last_ = true;
  last_raw_ = gate_time_us;

  const micros_t g = ext_.extend(gate_time_us);
  gate_ext_[head_] = g;
  offset_[head_] = rx_time_us - g;
  head_ = (head_ + 1) % kWindow;
  if (count_ < kWindow) ++count_;
  ++total_;
  last_gate_ext_ = g;

  // Minimum over the window: the least-delayed frame.
  int best = 0;
  for (int i = 1; i < count_; ++i)
    if (offset_[i] < offset_[best]) best = i;
  best_offset_ = offset_[best];
  best_gate_ext_ = gate_ext_[best];

  // Drift: slope between the window minimum and an anchor minimum taken at least one window
  // earlier (up to 5 min back), so the noise of one minimum (~delay spread / window) is divided
  // by a long baseline. A crystal drifts tens of ppm.
  if (++since_window_ >= kWindow) {
    since_window_ = 0;
    if (!have_prev_ || best_gate_ext_ - prev_best_gate_ext_ > 300'000'000) {
      prev_best_offset_ = best_offset_;
      prev_best_gate_ext_ = best_gate_ext_;
      have_prev_ = true;
    } else if (best_gate_ext_ > prev_best_gate_ext_) {
      drift_ppm_ = static_cast<double>(best_offset_ - prev_best_offset_) * 1e6 /
                   static_cast<double>(best_gate_ext_ - prev_best_gate_ext_);
      if (drift_ppm_ > 500.0 || drift_ppm_ < -500.0) drift_ppm_ = 0.0;  // not a crystal: ignore
    }
  }
}

Expected<micros_t, ClockError> ClockOffsetEstimator::offset_us() const {
  if (total_ < kMinSamples) return unexpected(ClockError::NotEnoughSamples);
  return best_offset_;
}

Expected<micros_t, ClockError> ClockOffsetEstimator::to_local(std::uint32_t gate_time_us) const {
  if (total_ < kMinSamples) return unexpected(ClockError::NotEnoughSamples);
  const auto last_raw =
      static_cast<std::uint32_t>(static_cast<std::uint64_t>(last_gate_ext_) & 0xFFFFFFFFu);
  const micros_t g = last_gate_ext_ + wrap_diff_us(gate_time_us, last_raw);
  const double drift = drift_ppm_ * 1e-6 * static_cast<double>(g - best_gate_ext_);
  return g + best_offset_ + static_cast<micros_t>(drift);
}

}  // namespace airdock::gatecan

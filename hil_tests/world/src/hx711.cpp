// SPDX-License-Identifier: MIT
#include "airdock/world/hx711.hpp"

#include <algorithm>
#include <cmath>

namespace airdock::world {

Hx711Settling::Hx711Settling(double data_rate_hz, double step_s)
    : n_(std::max(1, static_cast<int>(std::lround(
                         1.0 / (std::max(data_rate_hz, 1e-3) * std::max(step_s, 1e-9)))))),
      step_s_(step_s) {
  for (auto& r : ring_) r.assign(static_cast<std::size_t>(n_), 0.0);
}

double Hx711Settling::step(double force_n) {
  if (!primed_) {
    // Powered up and settled on the first input (the gate tares long before any contact).
    for (int k = 0; k < 4; ++k) {
      std::fill(ring_[k].begin(), ring_[k].end(), force_n);
      sum_[k] = force_n * n_;
    }
    primed_ = true;
  }
  double x = force_n;
  const auto i = static_cast<std::size_t>(pos_);
  for (int k = 0; k < 4; ++k) {
    sum_[k] += x - ring_[k][i];
    ring_[k][i] = x;
    x = sum_[k] / n_;
  }
  pos_ = (pos_ + 1) % n_;
  return x;
}

}  // namespace airdock::world

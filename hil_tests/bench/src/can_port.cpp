// SPDX-License-Identifier: MIT
#include "airdock/bench/can_port.hpp"

#include <algorithm>

namespace airdock::bench {

void CanPort::send(const gatecan::CanFrame& f, micros_t now_us) {
  ++n_.sent;
  if (dead_) return;
  // Draw every random number for every frame, so that the loss setting does not shift the
  // other draws (and a lossless run is the same run minus the losses).
  const bool lose = rng_.bernoulli(cfg_.loss_prob);
  const bool corrupt = rng_.bernoulli(cfg_.corrupt_prob);
  const auto bit = static_cast<int>(rng_.uniform() * 64.0);
  const double jit = rng_.uniform();
  if (lose || burst_) {
    ++n_.lost;
    return;
  }
  gatecan::CanFrame g = f;
  if (corrupt) {
    ++n_.corrupted;
    const int byte = std::min(bit / 8, std::max(0, static_cast<int>(g.dlc) - 1));
    g.data[byte] = static_cast<std::uint8_t>(g.data[byte] ^ (1u << (bit % 8)));
  }
  const micros_t start = std::max(now_us, bus_free_us_);
  bus_free_us_ = start + cfg_.frame_time_us;
  micros_t arrive = bus_free_us_ + cfg_.delay_us + extra_delay_us_ +
                    static_cast<micros_t>(jit * static_cast<double>(cfg_.jitter_us));
  if (!q_.empty()) arrive = std::max(arrive, q_.back().second);
  q_.emplace_back(g, arrive);
}

std::optional<std::pair<gatecan::CanFrame, micros_t>> CanPort::receive(micros_t now_us) {
  if (q_.empty() || q_.front().second > now_us) return std::nullopt;
  auto r = q_.front();
  q_.pop_front();
  ++n_.delivered;
  return r;
}

}  // namespace airdock::bench

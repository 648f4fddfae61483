// SPDX-License-Identifier: MIT
// airdock::bench::CanPort: an in-process CAN bus between the onboard side and the gate, carrying
// real gatecan frames (common/), with optional loss, corruption (one random bit flipped, which
// the receiver's CRC/DLC checks must catch) and delay + jitter. One direction per instance.
// Frame order is kept (a CAN bus does not reorder one sender's frames). Deterministic per Rng.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>

#include "airdock/time.hpp"
#include "airdock/world/rng.hpp"
#include "gatecan/e2e.hpp"

namespace airdock::bench {

struct CanPortConfig {
  double loss_prob = 0.0;
  double corrupt_prob = 0.0;
  micros_t delay_us = 0;
  micros_t jitter_us = 0;
  // 1 Mbit/s: a classic 8-byte frame with stuffing is ~130 bits = 130 us on the wire.
  micros_t frame_time_us = 130;
};

struct CanPortCounters {
  std::uint32_t sent = 0, lost = 0, corrupted = 0, delivered = 0;
};

class CanPort {
 public:
  CanPort(const CanPortConfig& cfg, world::Rng rng) : cfg_(cfg), rng_(rng) {}
  void send(const gatecan::CanFrame& f, micros_t now_us);
  // The next frame whose arrival time is <= now, with its arrival time.
  std::optional<std::pair<gatecan::CanFrame, micros_t>> receive(micros_t now_us);
  [[nodiscard]] const CanPortCounters& counters() const { return n_; }
  // Fault injection: drop everything sent from now on (a silent node).
  void set_dead(bool dead) { dead_ = dead; }
  // Fault injection (faults.hpp): lose every frame sent while `burst`; add `extra_delay_us`.
  void set_fault(bool burst, micros_t extra_delay_us) {
    burst_ = burst;
    extra_delay_us_ = extra_delay_us;
  }

 private:
  CanPortConfig cfg_;
  world::Rng rng_;
  std::deque<std::pair<gatecan::CanFrame, micros_t>> q_;
  micros_t bus_free_us_ = 0;
  CanPortCounters n_;
  bool dead_ = false;
  bool burst_ = false;
  micros_t extra_delay_us_ = 0;
};

}  // namespace airdock::bench

// SPDX-License-Identifier: MIT
// Emulator: the firmware's GateHost (firmware_gate/host: the same GateNode + logic as the MCU on
// the host HAL) placed on an outside time line, with its load-cell input scripted.
//
// Time: advance_to(local_us) runs the gate's 1 kHz loop until its clock reaches
//   local_us + gate_clock_offset_us (missed periods are caught up one iteration each; the last
//   iteration runs at exactly that time), so the gate's u32 microsecond clock (what GateTime and
//   event stamps carry) is u32(local_us + offset): a test that knows the offset knows the truth for
//   the onboard clock estimate; an offset near 2^32 - now crosses the wrap. local_us is whatever
//   the caller uses: CLOCK_MONOTONIC in real time, a simulated clock when stepped.
// Load cell: set_force_n() (newtons on the gauge), feed_counts() (raw samples), or a ForceScript
//   (times since the first advance_to) applied before every loop iteration; in the bench build
//   the node takes BenchLoadCell frames from the bus instead.
// Frames: on_frame() queues a received frame for the gate's next iteration; advance_to() appends
//   every frame the gate sent to `out`, in order. Bus reports: set_bus_off().
// Pure (no I/O, no clock reads); single-threaded; owns its GateHost.
#pragma once

#include <cstdint>
#include <vector>

#include "airdock/time.hpp"
#include "emulator/force_script.hpp"
#include "gate/gate_host.hpp"
#include "gatecan/gatecan.hpp"

namespace airdock::emulator {

struct EmulatorOptions {
  gate::host::GateHostOptions host{};
  std::int64_t gate_clock_offset_us = 0;
  const ForceScript* script = nullptr;  // borrowed; must outlive the Emulator
};

class Emulator {
 public:
  explicit Emulator(const EmulatorOptions& o);

  void on_frame(const gatecan::CanFrame& f) { host_.push_rx(f); }
  void set_force_n(double f) { host_.set_force_n(static_cast<float>(f)); }
  void feed_counts(std::int32_t c) { host_.feed_counts(c); }
  void set_bus_off(bool off) { host_.set_bus_off(off); }
  // Runs the gate up to local_us; returns the number of loop iterations run.
  int advance_to(micros_t local_us, std::vector<gatecan::CanFrame>& out);

  gate::host::GateHost& host() { return host_; }
  std::uint32_t gate_time(micros_t local_us) const {
    return static_cast<std::uint32_t>(local_us + offset_us_);
  }

 private:
  std::int64_t offset_us_;
  micros_t loop_period_us_;
  const ForceScript* script_;
  gate::host::GateHost host_;
  bool started_ = false;
  micros_t start_local_us_ = 0;
};

// GateHostOptions.start_us such that the gate clock equals local_us + offset at local_us.
micros_t gate_start_us(micros_t local_us, std::int64_t offset_us);

}  // namespace airdock::emulator

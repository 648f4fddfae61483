// SPDX-License-Identifier: MIT
// GateHost: the gate firmware running on a PC (the same GateNode + logic sources as the MCU,
// over HostHal). This is the API the bench and the gate emulator (issue 7) drive:
//
//   airdock::gate::host::GateHost gate(opts);      // opts: bench build?, load cell, servo, t0
//   gate.set_force_n(f);                           // force on the strain gauge (or:
//   gate.feed_counts(c);                           //   explicit raw samples, ADC counts)
//   gate.push_rx(frame);                           // a CAN frame the gate receives
//   gate.step();                                   // one 1 kHz loop iteration (+1 ms)
//   while (gate.pop_tx(frame)) ...                 // CAN frames the gate transmitted
//   gate.servo_pulse_us(); gate.servo_angle_deg(); // the PWM output and the modelled servo
//   gate.watchdog_reset();                         // IWDG reset: backup + flash kept
//
// Time: the simulated clock starts at opts.start_us (use 2^32 - x to cross the u32 wrap) and
// advances by loop_period_us per step(); run_until(t) steps until the clock reaches t.
// Single-threaded; owns its HostHal and GateNode.
#pragma once

#include <optional>

#include "gate/host_hal.hpp"
#include "gate/node.hpp"

namespace airdock::gate::host {

struct GateHostOptions {
  bool bench_build = false;
  HostHalOptions hal{};
  micros_t start_us = 1'000;
  micros_t loop_period_us = 1'000;
  std::uint32_t build_id = 0x00A1D0C5u;
  std::uint32_t reset_cause = 1u;  // power-on
};

class GateHost {
 public:
  explicit GateHost(const GateHostOptions& o = {});

  void step();
  void run_until(micros_t t_us);
  void run_for(micros_t dt_us) { run_until(now_us() + dt_us); }

  void set_force_n(float f) { hal_.loadcell.set_force_n(f); }
  void feed_counts(std::int32_t counts) { hal_.loadcell.feed_counts(counts); }
  void push_rx(const gatecan::CanFrame& f) { hal_.can.to_gate.push_back(f); }
  bool pop_tx(gatecan::CanFrame& f);
  [[nodiscard]] std::size_t tx_pending() const { return hal_.can.from_gate.size(); }
  void set_bus_off(bool off) { hal_.can.bus_off = off; }

  [[nodiscard]] std::uint16_t servo_pulse_us() const { return hal_.servo.pulse_us(); }
  [[nodiscard]] float servo_angle_deg() const { return hal_.servo.angle_deg(); }
  [[nodiscard]] micros_t now_us() const { return hal_.clock.now_us; }
  [[nodiscard]] std::uint32_t now_us32() const { return hal_.clock.now32(); }

  // A watchdog reset: the node restarts from BOOT; backup registers, flash and the clock stay.
  void watchdog_reset();

  GateNode& node() { return *node_; }
  HostHal& hal() { return hal_; }

 private:
  GateHostOptions o_;
  HostHal hal_;
  std::optional<GateNode> node_;
  std::uint32_t boots_ = 0;
};

}  // namespace airdock::gate::host

// SPDX-License-Identifier: MIT
// airdock::bench::GateLoop: the gate in the loop. The gate firmware's own logic and node run on
// the host HAL (airdock::gate::host::GateHost, its clock offset from the onboard clock and
// near the 32-bit wrap); the onboard side is airdock::gatelink::StackGlue, the same glue
// dock_onboard flies (GateLink's protocol state, events and status -> core::GateInput, the stack's
// requests, the preflight configuration). Between them two CanPorts carry real gatecan frames with
// optional loss, corruption and delay. The world's strain-gauge force drives the gate's load cell;
// the gate's servo model gives the closed fraction the world's contact model uses for capture. Gate
// configuration of the bench (docs/bench.md §Gate): the gate firmware's default configuration and
// host HAL defaults - HX711 at 80 Hz, 50 Hz analog servo at 0.08 s / 60 deg (the paper's class of
// hardware), with servo feedback and a latch switch fitted.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "airdock/bench/can_port.hpp"
#include "airdock/bench/scenario.hpp"
#include "airdock/core/docking_stack.hpp"
#include "airdock/world/sensors.hpp"
#include "gatecan/e2e.hpp"

namespace airdock::gate::host {
class GateHost;
struct GateHostOptions;
}  // namespace airdock::gate::host
namespace airdock::gatelink {
class StackGlue;
}

namespace airdock::bench {

// The gate firmware's host options for a scenario (the configuration above); the SIL server
// (serve.cpp) runs the same gate behind UDP CAN.
gate::host::GateHostOptions gate_host_options(const Scenario& s);
// The servo's closed fraction as the world's contact model takes it: 0 open .. 1 closed.
double servo_closed_fraction(gate::host::GateHost& g);
// Injects the scenario's gate fault; true when the gate MCU hangs (no loop, no frames from then).
bool apply_gate_fault(gate::host::GateHost& g, GateFault f);

// The gate's part of the fault timeline (faults.hpp), as active at one step.
struct GateFaults {
  bool load_cell_stuck = false;
  bool load_cell_disconnected = false;
  bool silent = false;  // the MCU's loop stalls: no frames either way, its servo holds
  bool servo_stuck = false;
  double servo_slow_factor = 1.0;
  bool can_loss = false;      // both directions
  micros_t can_delay_us = 0;  // both directions, extra
};

class GateLoop {
 public:
  GateLoop(const Scenario& s, const CanPortConfig& can, world::Rng up_rng, world::Rng down_rng);
  ~GateLoop();
  GateLoop(const GateLoop&) = delete;
  GateLoop& operator=(const GateLoop&) = delete;

  // Advances the gate to onboard time t (1 kHz loop) with the force on its strain gauge.
  void step(micros_t t_us, const world::StrainGauge& gauge, double force_n);
  // The timeline's gate faults from now on (on top of the scenario's single `fault:`).
  void set_faults(const GateFaults& f);
  // Moves frames both ways and hands the link's news to the stack.
  void deliver_to_stack(micros_t t_us, core::DockingStack& stack);
  // The stack's request of this control step.
  void command(micros_t t_us, core::GateCommand c, core::MissionPhase phase,
               bool terminal_rise = false);

  [[nodiscard]] double closed_fraction() const;  // servo: 0 open .. 1 closed
  [[nodiscard]] core::GateState state() const;
  [[nodiscard]] double reported_latency_s() const;  // the gate's own contact -> CLOSED
  [[nodiscard]] std::uint32_t can_lost() const;
  [[nodiscard]] std::uint32_t can_corrupted() const;
  [[nodiscard]] std::uint32_t can_rejected() const;

 private:
  std::unique_ptr<gate::host::GateHost> host_;
  std::unique_ptr<gatelink::StackGlue> glue_;
  std::vector<gatecan::CanFrame> tx_;  // frames due this step (reused)
  CanPort up_, down_;
  micros_t gate_offset_us_;
  GateFault fault_;
  micros_t fault_us_;
  bool fault_applied_ = false;
  bool hung_ = false;
  GateFaults timeline_;
};

}  // namespace airdock::bench

// SPDX-License-Identifier: MIT
#include "airdock/bench/gate_loop.hpp"

#include "gate/gate_host.hpp"
#include "gatelink/stack_glue.hpp"

namespace airdock::bench {

gate::host::GateHostOptions gate_host_options(const Scenario& s) {
  gate::host::GateHostOptions o;
  o.bench_build = false;  // the flight build: it refuses injected load-cell frames
  // The gate's default configuration (its default calibration matches this load cell):
  // HX711 at 80 Hz, 50 Hz analog servo at 0.08 s / 60 deg - the paper's class of hardware.
  o.hal.loadcell.kind = gate::host::LoadCellKind::kHx711_80Hz;
  // The world's strain gauge already carries vibration, manoeuvre loads and noise.
  o.hal.loadcell.vibration_n = 0.0f;
  o.hal.loadcell.noise_n = 0.0f;
  o.hal.loadcell.seed = static_cast<std::uint32_t>(s.seed);
  o.hal.servo_feedback = true;
  o.hal.latch_switch = true;
  // Gate clock 5 s before its 32-bit wrap, unrelated to the onboard clock's origin.
  o.start_us = (std::int64_t{1} << 32) - 5'000'000;
  return o;
}

double servo_closed_fraction(gate::host::GateHost& g) {
  const float travel = g.hal().servo.options().travel_deg;
  if (travel <= 0.0f) return 0.0;
  // Within half a degree of the end stop the arm is over the channel: closed.
  const float a = g.servo_angle_deg();
  return a >= travel - 0.5f ? 1.0 : static_cast<double>(a / travel);
}

bool apply_gate_fault(gate::host::GateHost& g, GateFault f) {
  switch (f) {
    case GateFault::kLoadCellDisconnected:
      g.hal().loadcell.set_connected(false);
      return false;
    case GateFault::kLoadCellStuck:
      g.hal().loadcell.set_stuck(true);
      return false;
    case GateFault::kGateSilent:
      return true;
    case GateFault::kNone:
      return false;
  }
  return false;
}

GateLoop::GateLoop(const Scenario& s, const CanPortConfig& can, world::Rng up_rng,
                   world::Rng down_rng)
    : host_(std::make_unique<gate::host::GateHost>(gate_host_options(s))),
      // The bench gate has servo feedback and a latch switch fitted (gate_host_options).
      glue_(std::make_unique<gatelink::StackGlue>(gatelink::GateHardware{true, true})),
      up_(can, up_rng),
      down_(can, down_rng),
      gate_offset_us_(gate_host_options(s).start_us),
      fault_(s.fault.gate),
      fault_us_(from_seconds(s.fault.time_s)) {}

GateLoop::~GateLoop() = default;

void GateLoop::step(micros_t t_us, const world::StrainGauge& /*gauge*/, double force_n) {
  if (!fault_applied_ && fault_ != GateFault::kNone && t_us >= fault_us_) {
    fault_applied_ = true;
    hung_ = apply_gate_fault(*host_, fault_);
  }
  if (hung_ || timeline_.silent)
    return;  // the MCU hangs: no loop, no frames (its servo holds its position)
  host_->set_force_n(static_cast<float>(force_n));
  host_->run_until(t_us + gate_offset_us_);
  gatecan::CanFrame f;
  while (host_->pop_tx(f)) down_.send(f, t_us);
}

void GateLoop::deliver_to_stack(micros_t t_us, core::DockingStack& stack) {
  // Gate -> onboard.
  while (auto rx = down_.receive(t_us)) glue_->on_frame(rx->first, rx->second);
  glue_->step(t_us, stack);
  // Onboard -> gate.
  tx_.clear();
  glue_->poll(t_us, tx_);
  for (const auto& f : tx_) up_.send(f, t_us);
  while (auto rx = up_.receive(t_us)) {
    if (!hung_ && !timeline_.silent) host_->push_rx(rx->first);
  }
}

void GateLoop::command(micros_t t_us, core::GateCommand c, core::MissionPhase phase,
                       bool terminal_rise) {
  glue_->command(t_us, c, phase, terminal_rise);
}

void GateLoop::set_faults(const GateFaults& f) {
  timeline_ = f;
  auto& lc = host_->hal().loadcell;
  // The scenario's single fault stays on once applied; the timeline's end with their duration.
  const bool legacy = fault_applied_;
  lc.set_connected(
      !(f.load_cell_disconnected || (legacy && fault_ == GateFault::kLoadCellDisconnected)));
  lc.set_stuck(f.load_cell_stuck || (legacy && fault_ == GateFault::kLoadCellStuck));
  host_->hal().servo.set_fault(f.servo_stuck, static_cast<float>(f.servo_slow_factor));
  up_.set_fault(f.can_loss, f.can_delay_us);
  down_.set_fault(f.can_loss, f.can_delay_us);
}

core::GateState GateLoop::state() const {
  return glue_->state();
}

double GateLoop::reported_latency_s() const {
  return glue_->closed_latency_s();
}

double GateLoop::closed_fraction() const {
  return servo_closed_fraction(*host_);
}

std::uint32_t GateLoop::can_lost() const {
  return up_.counters().lost + down_.counters().lost;
}
std::uint32_t GateLoop::can_corrupted() const {
  return up_.counters().corrupted + down_.counters().corrupted;
}
std::uint32_t GateLoop::can_rejected() const {
  const auto& c = glue_->link().rx_counters();
  return c.unknown_id + c.wrong_dlc + c.bad_version + c.bad_crc + c.bad_payload +
         c.repeated_counter + c.stale_counter;
}

}  // namespace airdock::bench

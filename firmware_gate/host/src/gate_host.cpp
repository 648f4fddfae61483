// SPDX-License-Identifier: MIT
#include "gate/gate_host.hpp"

namespace airdock::gate::host {

GateHost::GateHost(const GateHostOptions& o) : o_(o), hal_(o.hal) {
  hal_.clock.now_us = o.start_us;
  NodeOptions n;
  n.bench_build = o.bench_build;
  n.build_id = o.build_id;
  n.reset_cause = o.reset_cause;
  n.boot_count = ++boots_;
  node_.emplace(hal_, n);
}

void GateHost::step() {
  hal_.servo.update(hal_.clock.now_us);
  node_->iterate();
  hal_.clock.now_us += o_.loop_period_us;
  hal_.servo.update(hal_.clock.now_us);
}

void GateHost::run_until(micros_t t_us) {
  while (hal_.clock.now_us < t_us) step();
}

bool GateHost::pop_tx(gatecan::CanFrame& f) {
  if (hal_.can.from_gate.empty()) return false;
  f = hal_.can.from_gate.front();
  hal_.can.from_gate.pop_front();
  return true;
}

void GateHost::watchdog_reset() {
  NodeOptions n;
  n.bench_build = o_.bench_build;
  n.build_id = o_.build_id;
  n.reset_cause = 1u << 3;  // gatecan::ResetCause::IndependentWatchdog
  n.boot_count = ++boots_;
  node_.reset();
  hal_.servo_set_pulse_us(0);  // the timer stops during reset: no pulse until the node sets one
  node_.emplace(hal_, n);
}

}  // namespace airdock::gate::host

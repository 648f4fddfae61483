// SPDX-License-Identifier: MIT
#include "emulator/emulator.hpp"

namespace airdock::emulator {

micros_t gate_start_us(micros_t local_us, std::int64_t offset_us) {
  return local_us + offset_us;
}

Emulator::Emulator(const EmulatorOptions& o)
    : offset_us_(o.gate_clock_offset_us),
      loop_period_us_(o.host.loop_period_us),
      script_(o.script),
      host_(o.host) {}

int Emulator::advance_to(micros_t local_us, std::vector<gatecan::CanFrame>& out) {
  if (!started_) {
    started_ = true;
    // The script's t = 0 is where the gate's clock stood when it was created.
    start_local_us_ = host_.now_us() - offset_us_;
  }
  const micros_t target = local_us + offset_us_;
  const micros_t period = loop_period_us_;
  int n = 0;
  while (host_.now_us() < target) {
    // The last iteration runs at exactly the caller's time: an MCU timer is continuous, and a
    // GateTime stamp late by up to one loop period would bias the onboard clock estimate by it.
    if (target - host_.now_us() < period) host_.hal().clock.now_us = target;
    if (script_)
      host_.set_force_n(
          static_cast<float>(script_->at(host_.now_us() - offset_us_ - start_local_us_)));
    host_.step();
    ++n;
    for (gatecan::CanFrame f; host_.pop_tx(f);) out.push_back(f);
  }
  return n;
}

}  // namespace airdock::emulator

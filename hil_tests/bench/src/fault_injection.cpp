// SPDX-License-Identifier: MIT
#include "airdock/bench/fault_injection.hpp"

#include <algorithm>

namespace airdock::bench {

world::GnssForce FaultInjector::gnss(micros_t t, Receiver who) const {
  world::GnssForce f;
  f.outage = tl_.any(FaultKind::kGnssOutage, t, who);
  f.rtk_float = tl_.any(FaultKind::kRtkFloat, t, who);
  if (const Fault* ff = tl_.active(FaultKind::kFalseFix, t, who)) {
    f.false_fix = true;
    f.false_fix_offset_m = ff->offset_m;
  }
  return f;
}

GateFaults FaultInjector::gate(micros_t t) const {
  GateFaults g;
  g.load_cell_stuck = tl_.any(FaultKind::kLoadCellStuck, t);
  g.load_cell_disconnected = tl_.any(FaultKind::kLoadCellDisconnected, t);
  g.silent = tl_.any(FaultKind::kGateSilent, t);
  g.servo_stuck = tl_.any(FaultKind::kServoStuck, t);
  if (const Fault* f = tl_.active(FaultKind::kServoSlow, t)) g.servo_slow_factor = f->slow_factor;
  g.can_loss = tl_.any(FaultKind::kCanLoss, t);
  if (const Fault* f = tl_.active(FaultKind::kCanDelay, t)) {
    g.can_delay_us = from_seconds(f->delay_ms * 1e-3);
  }
  return g;
}

}  // namespace airdock::bench

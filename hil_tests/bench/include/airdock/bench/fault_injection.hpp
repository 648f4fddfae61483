// SPDX-License-Identifier: MIT
// airdock::bench::FaultInjector: the scenario's fault timeline (faults.hpp) as the trial's
// consumers ask for it at time t: the GNSS receivers' forced epochs, the gate's faults (load
// cell, servo, MCU, CAN), the camera, the MAVLink link (setpoints, IMU / attitude, heartbeat),
// the pilot's mode switch. on_phase() is told the mission phase after every control step.
// A scenario without `faults:` gives an injector whose any() is false and that changes nothing.
#pragma once

#include "airdock/bench/faults.hpp"
#include "airdock/bench/gate_loop.hpp"
#include "airdock/bench/scenario.hpp"
#include "airdock/world/sensors.hpp"

namespace airdock::bench {

class FaultInjector {
 public:
  explicit FaultInjector(const Scenario& s) : tl_(s.faults) {}
  void on_phase(core::MissionPhase p, micros_t t) { tl_.on_phase(p, t); }
  [[nodiscard]] bool any() const { return !tl_.empty(); }
  [[nodiscard]] micros_t first_start_us() const { return tl_.first_start_us(); }
  [[nodiscard]] world::GnssForce gnss(micros_t t, Receiver who) const;
  [[nodiscard]] GateFaults gate(micros_t t) const;
  [[nodiscard]] bool camera_blackout(micros_t t) const {
    return tl_.any(FaultKind::kCameraBlackout, t);
  }
  [[nodiscard]] bool autopilot_link_lost(micros_t t) const {
    return tl_.any(FaultKind::kAutopilotLinkLoss, t);
  }
  // The IMU / attitude stream does not reach the companion (stopped, or the link is down).
  [[nodiscard]] bool imu_lost(micros_t t) const {
    return tl_.any(FaultKind::kImuStop, t) || autopilot_link_lost(t);
  }
  [[nodiscard]] bool pilot_takeover(micros_t t) const {
    return tl_.any(FaultKind::kPilotTakeover, t);
  }

 private:
  FaultTimeline tl_;
};

}  // namespace airdock::bench

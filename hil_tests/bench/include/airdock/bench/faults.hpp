// SPDX-License-Identifier: MIT
// airdock::bench faults on a timeline (docs/bench.md §Faults): a scenario's `faults:` list, each
// fault with a start (a simulated time, or the first entry into a mission phase plus a delay)
// and a duration, and the timeline the trial asks "is this fault active now?".
//   FaultKind    what breaks: GNSS outage / RTK float / false fix (leader, follower or both
//                receivers), camera blackout, CAN loss burst / extra delay, gate servo slow /
//                stuck, load cell stuck / disconnected, gate MCU silent, autopilot link loss,
//                IMU stream stop, pilot takeover.
//   FaultTimeline::on_phase(phase, t) is told every mission phase the stack reports (once per
//                control step is fine); active(kind, t) answers from then on.
// Times are the simulated clock (micros_t); a phase-started fault is inactive until its phase was
// seen. Pure logic: no I/O, no randomness (a fault's own random parts, e.g. a false fix's
// direction, are drawn by the sensor it acts on). Parsing lives with the scenario
// (scenario.cpp); names here (fault_kind_from / to_string) are the YAML spellings.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "airdock/core/mission.hpp"
#include "airdock/time.hpp"

namespace airdock::bench {

enum class FaultKind : std::uint8_t {
  kGnssOutage = 0,  // no fixes from the receiver(s)
  kRtkFloat,        // RTK float: decimetre errors, reported as float with its (large) accuracy
  kFalseFix,        // a wrong integer fix: offset_m off, still reported fixed and accurate
  kCameraBlackout,  // no frames (cable, exposure lost)
  kCanLoss,         // every CAN frame lost, both directions
  kCanDelay,        // every CAN frame delay_ms later
  kServoSlow,       // the gate servo moves slow_factor times slower (brown-out, binding)
  kServoStuck,      // the gate servo does not move
  kLoadCellStuck,   // the HX711 reading freezes
  kLoadCellDisconnected,  // the HX711 delivers no samples
  kGateSilent,            // the gate MCU hangs: no loop, no frames
  kAutopilotLinkLoss,     // MAVLink both ways: no setpoints reach it, no IMU / attitude back
  kImuStop,               // the IMU / attitude stream stops (link up)
  kPilotTakeover,         // the pilot switches the autopilot out of offboard (position hold)
  kCount
};
const char* to_string(FaultKind k);
std::optional<FaultKind> fault_kind_from(const std::string& name);
// Every YAML spelling, " | "-separated (for error messages and docs).
std::string fault_kind_names();
std::optional<core::MissionPhase> mission_phase_from(const std::string& name);

enum class Receiver : std::uint8_t { kBoth = 0, kLeader, kFollower };
const char* to_string(Receiver r);

struct Fault {
  FaultKind kind = FaultKind::kGnssOutage;
  Receiver receiver = Receiver::kBoth;      // GNSS faults only
  double at_s = 0.0;                        // start time (when phase is empty)
  std::optional<core::MissionPhase> phase;  // or: the first entry into this phase ...
  double after_s = 0.0;                     // ... plus this delay
  double duration_s = -1.0;                 // < 0: until the end of the trial
  double delay_ms = 100.0;                  // kCanDelay
  double slow_factor = 5.0;                 // kServoSlow
  double offset_m = 0.3;                    // kFalseFix (ambiguity slip size)
};

class FaultTimeline {
 public:
  FaultTimeline() = default;
  explicit FaultTimeline(std::vector<Fault> faults);
  // The mission's phase at t; starts the faults waiting for it.
  void on_phase(core::MissionPhase phase, micros_t t_us);
  // The first fault of this kind active at t (and, for GNSS faults, acting on `who`).
  [[nodiscard]] const Fault* active(FaultKind kind, micros_t t_us,
                                    Receiver who = Receiver::kBoth) const;
  [[nodiscard]] bool any(FaultKind kind, micros_t t_us, Receiver who = Receiver::kBoth) const {
    return active(kind, t_us, who) != nullptr;
  }
  [[nodiscard]] bool empty() const { return faults_.empty(); }
  // The earliest start of any fault: INT64_MAX while none is known (a phase never reached).
  [[nodiscard]] micros_t first_start_us() const;
  [[nodiscard]] const std::vector<Fault>& faults() const { return faults_; }

 private:
  std::vector<Fault> faults_;
  std::vector<micros_t> start_us_;  // INT64_MAX until known
};

}  // namespace airdock::bench

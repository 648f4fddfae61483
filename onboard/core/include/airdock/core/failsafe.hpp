// SPDX-License-Identifier: MIT
// Failsafe decisions of the follower, pure and table-driven (docs/failsafe.md is this table):
//   FailsafeSet active = failsafe_triggers(signals, cfg);      // what is wrong now
//   FailsafeDecision d = failsafe_decide(active, phase);       // what to do about it
// Inputs: FailsafeSignals, plain flags and receive times (micros_t, one monotonic onboard clock)
// gathered by the caller (mission_step from MissionInputs). A time of INT64_MIN means "never
// heard": the streams that start on their own (autopilot link, IMU / attitude, camera frames,
// leader GNSS) are only monitored once they have been heard (before that, preflight refuses to
// start on what it needs); the own fix is monitored always (never heard = lost).
// Output: for each trigger its action in the mission phase (failsafe_action, the table), and for
// a set of triggers the most severe action with the trigger that chose it (failsafe_decide; ties:
// the earlier trigger in FailsafeTrigger order). No clocks, no I/O, no allocation.
// Actions (FailsafeAction): continue; refuse the start (preflight only); hold on the own estimate
// (the own estimate is trusted: abort to a hover at the hold point); go around (an approach
// drops clear of the bar, then the trigger is judged again in the next phase); hand over to the
// autopilot's own hold (PX4 AUTO.LOITER, ArduPilot LOITER), stop streaming and latch "needs
// operator start" (the causes that make the own estimate untrustworthy, and a link loss or
// takeover: nothing re-engages by itself); attached hover (the bar is in the closed gate:
// release nothing, keep the gate latched, level attitude, thrust back up to the hover share:
// no position loop pulls against the bar); land (hand over with the autopilot's land mode).
#pragma once

#include <bitset>
#include <cstdint>

#include "airdock/core/mission_types.hpp"
#include "airdock/time.hpp"

namespace airdock::core {

enum class FailsafeTrigger : std::uint8_t {
  kAutopilotLinkLost = 0,  // nothing heard from the autopilot for autopilot_timeout_us
  kPilotTakeover,          // offboard / guided left while the stack was flying
  kOwnFixLost,             // no fused own fix for own_fix_timeout_us
  kOwnFixFloat,            // the own fix is RTK float (decimetres): not good enough to dock
  kImuStale,               // no IMU / attitude sample for imu_timeout_us
  kOwnEstimateDiverged,    // the own EKF re-initialised on a fix (its state was wrong)
  kLeaderLost,             // leader estimate lost (no fused sample and its coast ended)
  kLeaderDiverged,         // leader estimate re-initialised (diverged)
  kLeaderGnssLost,         // no fused leader GNSS for leader_gnss_timeout_us (vision carries)
  kCameraLost,             // no camera frame at all for camera_timeout_us (not: tag out of view)
  kGateSilent,             // no gate status for gate_timeout_us
  kGateFault,              // the gate reports FAULT (or closed on nothing before an approach)
  kLatchNotConfirmed,      // CLOSED but no latch confirmation within latch_timeout_us
  kLoadNotOnBar,           // ramp-down: the follower sinks, the bar does not carry it
  kGeofence,               // own position outside a geofence plane
  kBatteryLow,             // the autopilot reports its low-battery warning
  kBatteryCritical,        // the autopilot reports critical / emergency
  kCount
};
const char* to_string(FailsafeTrigger t);

// Ordered by severity (failsafe_decide keeps the highest).
enum class FailsafeAction : std::uint8_t {
  kContinue = 0,
  kRefuseStart,      // preflight: not ready, the start is refused with this cause
  kGoAround,         // approach: declare the attempt missed (drop-first escape)
  kHoldOwnEstimate,  // abort to a hover on the own estimate (trusted)
  kAttachedHover,    // bar in the closed gate: keep latched, level, thrust to the hover share
  kHandOver,         // abort: autopilot's own hold, stop streaming, needs operator start
  kLand,             // abort: autopilot's own land mode, stop streaming, needs operator start
  kCount
};
const char* to_string(FailsafeAction a);

using FailsafeSet = std::bitset<static_cast<std::size_t>(FailsafeTrigger::kCount)>;

inline FailsafeSet& set_trigger(FailsafeSet& s, FailsafeTrigger t) {
  return s.set(static_cast<std::size_t>(t)), s;
}
inline bool has_trigger(const FailsafeSet& s, FailsafeTrigger t) {
  return s.test(static_cast<std::size_t>(t));
}

enum class BatteryState : std::uint8_t { kUnknown = 0, kOk, kLow, kCritical };

// Detection times. Each is the longest a fault may last before its trigger fires (its
// detection time in docs/failsafe.md, plus one control step).
struct FailsafeConfig {
  // MAVLink HEARTBEAT at 1 Hz (dock_onboard feeds DockingStack::on_vehicle on each): three
  // missed heartbeats. The faster detector of a dead link is the IMU / attitude stream below.
  airdock::micros_t autopilot_timeout_us = 3'000'000;
  airdock::micros_t own_fix_timeout_us = 1'000'000;  // RTK at 5-10 Hz: 5-10 fixes
  // IMU / attitude at 100-400 Hz (PX4 HIGHRES_IMU / ATTITUDE_QUATERNION streams): 0.2 s is
  // 20-80 samples; the EKF's prediction over 0.2 s at 1 m/s^2 of unknown acceleration is 2 cm.
  airdock::micros_t imu_timeout_us = 200'000;
  airdock::micros_t leader_gnss_timeout_us = 1'500'000;  // leader RTK at 5-10 Hz
  airdock::micros_t camera_timeout_us = 500'000;         // 30 Hz frames: 15 frames
  airdock::micros_t gate_timeout_us = 500'000;           // gate status at 50 Hz: 25 frames
};

struct FailsafeSignals {
  airdock::micros_t now_us = 0;
  MissionPhase phase = MissionPhase::kPreflight;
  bool offboard_active = false;
  airdock::micros_t autopilot_last_us = INT64_MIN;  // INT64_MIN: not heard yet, not monitored
  bool rtk_fixed = false;
  airdock::micros_t own_fix_last_us = INT64_MIN;      // always monitored
  bool own_estimate_diverged = false;                 // event: the own EKF re-initialised
  airdock::micros_t imu_last_us = INT64_MIN;          // not monitored until heard
  bool leader_lost = false;                           // the mission's leader-lost rule
  bool leader_diverged = false;                       // event
  airdock::micros_t leader_gnss_last_us = INT64_MIN;  // not monitored until heard
  airdock::micros_t camera_last_us = INT64_MIN;       // not monitored until heard
  airdock::micros_t gate_last_us = INT64_MIN;         // always monitored
  bool gate_fault = false;
  bool latch_timed_out = false;  // the mission's latch rule (kCaptured)
  bool load_slipping = false;    // the stack's slip test (kRampDown)
  bool geofence_breach = false;
  BatteryState battery = BatteryState::kUnknown;
};

FailsafeSet failsafe_triggers(const FailsafeSignals& s, const FailsafeConfig& cfg);

// The table: the action for one trigger in one phase.
FailsafeAction failsafe_action(FailsafeTrigger t, MissionPhase p);

struct FailsafeDecision {
  FailsafeAction action = FailsafeAction::kContinue;
  FailsafeTrigger trigger = FailsafeTrigger::kCount;  // kCount: none
};
FailsafeDecision failsafe_decide(const FailsafeSet& active, MissionPhase p);

// The abort cause a trigger is reported with (MissionState::cause).
AbortCause abort_cause_of(FailsafeTrigger t);

// The message the operator is shown for an action (static string; "" for kContinue), beside the
// trigger's name (to_string).
const char* operator_message(FailsafeAction a);

}  // namespace airdock::core

// SPDX-License-Identifier: MIT
// Mission state machine of the follower, a pure step function:
//   MissionStep s1 = mission_step(s0, inputs, cfg);
// No clocks, no I/O: the caller gathers MissionInputs (plain flags and times, micros_t) and
// applies MissionOutput (which controller runs, which gate command to send, which planner
// actions to take). Phases:
//   kPreflight (RTK fixed, tag seen, gate self-test passed, gate configuration hash matches,
//   vehicle in offboard/guided) -> kArmGate (ARM sent until the gate reports ARMED) ->
//   kObserve (leader estimation; ends when the planner's horizon search succeeds and at least
//   observe_min_us elapsed, reobserve_min_us on a retry: the leader estimate has run all along)
//   -> kApproach (tracking, replanning) -> kCaptured (gate CLOSED) ->
//   kRampDown (latch confirmed: thrust ramps down while the load must stay on the bar) ->
//   kDocked (disarm requested; terminal)
//   | kApproach -> kMissed -> kGoAround (escape plan) -> kObserve (re-observe, attempt + 1) ...
//   bounded by max_attempts -> kAbort. A miss is declared when the bar is not where the gate is:
//   no contact in this attempt (no contact event, gate not closing) by the end of the plan's
//   rise (plan_rise_end_us, else tf) + miss_margin_us; with a contact, when tf + capture_grace
//   (and rise end + miss margin) passed without the gate closing; or when the approach plan
//   expired (no valid replan: go around and retry instead of aborting next to the bar).
// Preflight's "tag seen": within tag_recent_us, or within tag_seen_max_age_us while the leader
// estimate is live (a moving leader may leave the camera's view before the hand-over; GNSS
// tracks it meanwhile and the camera chain was proven on its tag).
// Aborts (kAbort, terminal, safe hover, or idle if the pilot took over), with a cause: leader
// estimate lost or diverging, no feasible plan (none found within observe_max_us, or the
// escape could not be planned), plan expired while it was to be followed, gate fault, gate
// silence, own fix lost, geofence breach, pilot takeover, ARM rejected or not acknowledged,
// retries exhausted, preflight timeout, latch not confirmed after closing.
// Invariants (tested): the gate command is never kRelease (a closed gate is never released in
// flight; release is a ground operation outside this machine), kDisarmGate is only sent while
// the gate is not closed; kTrack / kEscape are only output while the plan is valid at now;
// outputs never leave the phase's allowed set.
#pragma once

#include <cstdint>

#include "airdock/time.hpp"

namespace airdock::core {

enum class MissionPhase : std::uint8_t {
  kPreflight = 0,
  kArmGate,
  kObserve,
  kApproach,
  kCaptured,
  kRampDown,
  kDocked,
  kMissed,
  kGoAround,
  kAbort,
  kCount
};
const char* to_string(MissionPhase p);

enum class AbortCause : std::uint8_t {
  kNone = 0,
  kLeaderLost,
  kLeaderDiverged,
  kNoFeasiblePlan,
  kPlanExpired,
  kGateFault,
  kGateSilent,
  kOwnFixLost,
  kGeofence,
  kPilotTakeover,
  kArmRejected,
  kArmTimeout,
  kRetriesExhausted,
  kPreflightTimeout,
  kLatchTimeout,
  kLoadNotOnBar,
  kCount
};
const char* to_string(AbortCause c);

// The gate as the onboard side sees it (the gate link adapts CAN status frames to this).
enum class GateState : std::uint8_t {
  kUnknown = 0,
  kBoot,
  kSelfTest,
  kOpen,
  kArmed,
  kClosing,
  kClosed,
  kFault,
  kCount
};
const char* to_string(GateState g);

// Gate events received since the previous step (bit set).
enum GateEventBits : std::uint8_t {
  kGateEvContact = 1u << 0,
  kGateEvClosed = 1u << 1,
  kGateEvLatchConfirmed = 1u << 2,
  kGateEvFault = 1u << 3,
  kGateEvArmAck = 1u << 4,
  kGateEvArmRejected = 1u << 5,
};

enum class GateCommand : std::uint8_t { kNone = 0, kArm, kDisarmGate, kRelease, kCount };
const char* to_string(GateCommand c);

enum class ControlMode : std::uint8_t {
  kIdle = 0,  // no setpoints (pilot / autopilot's own mode)
  kHold,      // hover at the hold point
  kTrack,     // follow the current approach plan
  kEscape,    // follow the go-around plan
  kRampDown,  // attitude held, thrust ramped by thrust_scale
  kDisarm,    // request (forced) disarm
  kCount
};
const char* to_string(ControlMode m);

struct MissionConfig {
  int max_attempts = 3;  // approaches (first + retries)
  airdock::micros_t preflight_timeout_us = 120'000'000;
  airdock::micros_t arm_timeout_us = 2'000'000;
  airdock::micros_t observe_min_us = 2'000'000;
  airdock::micros_t reobserve_min_us = 1'000'000;  // retries: the estimate is already running
  airdock::micros_t miss_margin_us = 100'000;      // no contact by the rise's end + this: missed
  airdock::micros_t tag_seen_max_age_us = 10'000'000;  // preflight, leader estimate live
  airdock::micros_t observe_max_us = 30'000'000;
  airdock::micros_t capture_grace_us = 500'000;  // after tf, before declaring a miss
  airdock::micros_t latch_timeout_us = 1'500'000;
  airdock::micros_t ramp_us = 1'000'000;        // thrust ramp duration
  airdock::micros_t gate_timeout_us = 500'000;  // gate status silence (status at 50 Hz)
  airdock::micros_t leader_timeout_us = 1'500'000;
  airdock::micros_t own_fix_timeout_us = 1'000'000;
  airdock::micros_t tag_recent_us = 1'000'000;     // preflight: tag seen this recently
  double ramp_end_scale = 0.2;                     // thrust scale at the end of the ramp
  bool latch_switch_fitted = true;                 // false: CLOSED counts as latch confirmed
  airdock::micros_t gate_cmd_repeat_us = 500'000;  // ARM / DISARM repeated until acknowledged
};

struct MissionInputs {
  airdock::micros_t now_us = 0;
  // Vehicle.
  bool offboard_active = false;  // false: the pilot took over (or not yet handed over)
  bool armed = false;
  bool rtk_fixed = false;
  airdock::micros_t own_fix_last_us = INT64_MIN;
  bool geofence_breach = false;
  // Camera / leader.
  airdock::micros_t tag_last_seen_us = INT64_MIN;
  bool leader_initialised = false;
  bool leader_diverged = false;
  airdock::micros_t leader_last_update_us = INT64_MIN;
  // Planner.
  bool horizon_found = false;              // search_horizon succeeded at this step
  bool plan_valid = false;                 // the current plan is valid at now_us
  airdock::micros_t plan_tf_us = 0;        // end of the current plan
  airdock::micros_t plan_rise_end_us = 0;  // approach: end of the rise past tf (0: tf)
  bool escape_plan_ok = false;             // an escape plan exists and is valid
  bool rise_blocked = false;  // approach: the terminal rise is held up without a gate contact
  // Gate.
  GateState gate_state = GateState::kUnknown;
  std::uint8_t gate_events = 0;  // GateEventBits since the last step
  airdock::micros_t gate_last_heard_us = INT64_MIN;
  bool gate_self_test_ok = false;
  bool gate_config_hash_ok = false;
  // Docking: the bar carries the follower's weight (no descent while thrust ramps down).
  bool load_on_bar = false;
  bool load_slipping = false;
};

struct MissionState {
  MissionPhase phase = MissionPhase::kPreflight;
  AbortCause cause = AbortCause::kNone;
  airdock::micros_t phase_since_us = 0;
  airdock::micros_t started_us = INT64_MIN;  // first step
  int attempt = 0;                           // approaches started
  bool gate_closed = false;                  // sticky: CLOSED seen (never released here)
  bool latch_confirmed = false;
  bool contact = false;          // sticky: a contact event seen (any attempt)
  bool attempt_contact = false;  // a contact event (or the gate closing) in this attempt
  airdock::micros_t last_gate_cmd_us = INT64_MIN;
};

struct MissionOutput {
  ControlMode control = ControlMode::kIdle;
  GateCommand gate = GateCommand::kNone;
  bool run_leader_estimation = false;  // fuse leader measurements
  bool run_horizon_search = false;     // try to end the observation
  bool start_approach = false;         // adopt the found horizon's plan now
  bool replan = false;                 // replan at fixed T_f
  bool plan_escape = false;            // build the go-around plan now
  double thrust_scale = 1.0;           // kRampDown: multiply the hover thrust by this
  bool phase_changed = false;
};

struct MissionStep {
  MissionState state;
  MissionOutput out;
};

MissionStep mission_step(const MissionState& s, const MissionInputs& in, const MissionConfig& cfg);

// When kApproach declares the attempt missed: the end of the plan's rise (plan_rise_end_us, else
// plan_tf_us) + miss_margin_us without a contact; with a contact in this attempt, the rise's end
// + capture_grace_us (the gate closes on a bar it felt late in the overshoot). The stack ends the
// gate's terminal-rise flag relative to this.
airdock::micros_t miss_deadline(const MissionState& s, const MissionInputs& in,
                                const MissionConfig& cfg);

}  // namespace airdock::core

// SPDX-License-Identifier: MIT
// Mission state machine of the follower, a pure step function:
//   MissionStep s1 = mission_step(s0, inputs, cfg);
// No clocks, no I/O: the caller gathers MissionInputs (plain flags and times, micros_t) and
// applies MissionOutput (which controller runs, which gate command to send, which planner
// actions to take). Phases:
//   kPreflight (RTK fixed, tag seen, gate self-test passed, gate configuration hash matches,
//   vehicle in offboard/guided) -> kArmGate (ARM sent until the gate reports ARMED) ->
//   kObserve (leader estimation; ends when the planner's horizon search succeeds - which
//   includes the commit gate, commit_gate.hpp: the predicted leader + own uncertainty at T_f
//   fits the gate, in every mode - and at least observe_min_us elapsed (a fixed observation
//   window: observe_min_us is the window), reobserve_min_us on a retry: the leader estimate has
//   run all along; no commit by observe_max_us: abort with the refusal's cause)
//   -> kApproach (tracking, replanning) -> kCaptured (gate CLOSED) ->
//   kRampDown (latch confirmed and the gauge's hanging load, each from status_confirm_frames
//   consecutive gate status frames: thrust ramps down while the load must stay on the bar) ->
//   kDocked (disarm requested; terminal)
//   Captured, the bar or nothing: once the latch is confirmed the hang check pulls
//   (1 - hang_check_scale) of the weight onto the bar (kRampDown control at hang_check_scale);
//   the hanging load on the gauge -> kRampDown; the follower sinking further than a bar in the
//   closed gate lets it (empty_sink_m) without the hanging load, and the gate reporting closed
//   empty (nothing on its gauge for 300 ms), each from repeated status -> closed empty recognised:
//   kMissed (go-around: escape; kReopenEmpty repeated while the gate reports closed empty,
//   until it is OPEN; re-arm in kObserve, attempt + 1); the gate not open again within
//   reopen_timeout_us -> abort (kGateReopenFailed, hold clear of the bar); neither within
//   hang_check_us -> attached hover (load_not_on_bar). The gauge alone cannot tell a bar
//   floating free in the closed channel from nothing; the pull and the sink can.
//   | kApproach -> kMissed -> kGoAround (escape plan) -> kObserve (re-observe, attempt + 1) ...
//   bounded by max_attempts -> kAbort. A miss is declared when the bar is not where the gate is:
//   no contact in this attempt (no contact event, gate not closing) by the end of the plan's
//   rise (plan_rise_end_us, else tf) + miss_margin_us; with a contact, when tf + capture_grace
//   (and rise end + miss margin) passed without the gate closing; or when the approach plan
//   expired (no valid replan: go around and retry instead of aborting next to the bar).
// Preflight's "tag seen": within tag_recent_us, or within tag_seen_max_age_us while the leader
// estimate is live (a moving leader may leave the camera's view before the hand-over; GNSS
// tracks it meanwhile and the camera chain was proven on its tag).
// Faults are judged by the failsafe table (failsafe.hpp, docs/failsafe.md) every step, in the
// phase the step starts in (an approach, miss or go-around with the gate closed counts as
// captured): refuse the start, go around, or abort (kAbort, terminal) holding on the own
// estimate, in the attached hover, or handing over to the autopilot's hold / land (no setpoints
// any more, needs_operator_start latched; MissionOutput::autopilot says which mode to request
// while offboard is still active). The mission's own aborts hold on the own estimate: no
// feasible plan (none found within observe_max_us, or the escape could not be planned), plan
// expired while it was to be followed, ARM rejected or not acknowledged, retries exhausted,
// preflight timeout, the gate closed on nothing before an approach.
// Invariants (tested): the gate command is never kRelease (a closed gate is never released in
// flight; release is a ground operation outside this machine), kDisarmGate is only sent while
// the gate is not closed; kTrack / kEscape are only output while the plan is valid at now;
// outputs never leave the phase's allowed set.
#pragma once

#include <cstdint>

#include "airdock/core/commit_gate.hpp"
#include "airdock/core/failsafe.hpp"
#include "airdock/core/mission_types.hpp"
#include "airdock/time.hpp"

namespace airdock::core {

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

// kReopenEmpty: open a gate that closed on nothing (the gate refuses it whenever its gauge
// senses a load); only while the mission has recognised the close as empty.
enum class GateCommand : std::uint8_t {
  kNone = 0,
  kArm,
  kDisarmGate,
  kRelease,
  kReopenEmpty,
  kCount
};
const char* to_string(GateCommand c);

enum class ControlMode : std::uint8_t {
  kIdle = 0,  // no setpoints (pilot / autopilot's own mode)
  kHold,      // hover at the hold point
  kTrack,     // follow the current approach plan
  kEscape,    // follow the go-around plan
  kRampDown,  // attitude held, thrust ramped by thrust_scale
  kDisarm,    // request (forced) disarm
  // Bar in the closed gate, not docked (failsafe kAttachedHover): no horizontal position loop
  // (nothing pulls against the bar; the stack matches the bar's velocity), thrust = hover x
  // thrust_scale (back up to attached_hover_scale over ramp_us) + a vertical loop on the height
  // it began at; the gate stays closed.
  kAttachedHover,
  kCount
};
const char* to_string(ControlMode m);

// What the autopilot should be switched to (MissionOutput::autopilot): its own hold (PX4
// AUTO.LOITER, ArduPilot LOITER) or land, after the stack handed over and stopped streaming.
enum class AutopilotRequest : std::uint8_t { kNone = 0, kHold, kLand };
const char* to_string(AutopilotRequest r);

// The gauge's verdict on the bar hanging in the gate (MissionInputs::hanging_load).
enum class HangingLoad : std::uint8_t { kUnknown = 0, kNo, kYes };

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
  airdock::micros_t ramp_us = 1'000'000;  // thrust ramp duration
  airdock::micros_t leader_timeout_us = 1'500'000;
  FailsafeConfig failsafe{};  // detection times (gate silence, own fix, IMU, link, ...)
  // Attached hover: the thrust share of the hover thrust the follower returns to (1: it carries
  // its whole weight itself; the gate may not be holding the bar, so it must not rely on it).
  double attached_hover_scale = 1.0;
  airdock::micros_t tag_recent_us = 1'000'000;  // preflight: tag seen this recently
  double ramp_end_scale = 0.2;                  // thrust scale at the end of the ramp
  bool latch_switch_fitted = true;              // false: CLOSED counts as latch confirmed
  // Docked (disarm) needs the gauge's hanging load as well as the latch and the sink test:
  // with true an unknown hanging load never disarms (false until the gate reports it: then the
  // latch and the sink test decide, as before). A reported "no load" at the ramp's end is a
  // slip (failsafe load_not_on_bar: attached hover) whatever this says.
  bool require_hanging_load = true;
  airdock::micros_t gate_cmd_repeat_us = 500'000;  // ARM / DISARM repeated until acknowledged
  // A gate status (latch switch, hanging load, closed empty) counts once this many consecutive
  // GateStatus frames carried it (50 Hz: 60 ms); never one frame (issue 14, finding 10).
  int status_confirm_frames = 3;
  // The hang check (captured, latch confirmed): thrust at this share of hover puts 15 % of the
  // weight (~2.4 N for 1.6 kg) on a bar in the gate, above the gate's 1 N hanging threshold;
  // an empty gate sinks at 0.15 g (the sink test sees it within ~0.4 s, ~12 cm).
  double hang_check_scale = 0.85;
  airdock::micros_t hang_check_ramp_us = 200'000;  // 1 -> hang_check_scale
  airdock::micros_t hang_check_us = 1'000'000;     // no verdict by then: attached hover
  // Empty: sunk this far (m, own estimate) since the check began without the hanging load: 3x
  // the closed channel's free travel (60 mm deep - 20 mm bar = 40 mm) plus the string's give
  // at the check's pull (~1 cm at 350 N/m); at 0.15 g the follower gets there in ~0.5 s.
  double empty_sink_m = 0.12;
  // Closed empty: the gate must be OPEN again this long after the recognition (its ReopenEmpty
  // is refused while the gauge senses a load: the bar still on a rim), else abort.
  airdock::micros_t reopen_timeout_us = 4'000'000;
};

struct MissionInputs {
  airdock::micros_t now_us = 0;
  // Vehicle.
  bool offboard_active = false;  // false: the pilot took over (or not yet handed over)
  // The companion is engaging offboard / guided (the operator's start, accepted once preflight
  // passed): preflight holds on the own estimate, so that the stream the mode switch needs
  // (PX4: setpoints above 2 Hz before OFFBOARD) is made of stack outputs.
  bool engage_requested = false;
  bool armed = false;
  airdock::micros_t autopilot_last_us = INT64_MIN;  // last message (INT64_MIN: not monitored)
  BatteryState battery = BatteryState::kUnknown;    // the autopilot's battery warning
  bool rtk_fixed = false;
  airdock::micros_t own_fix_last_us = INT64_MIN;
  airdock::micros_t imu_last_us = INT64_MIN;  // IMU / attitude stream (INT64_MIN: not monitored)
  bool own_estimate_diverged = false;         // event: the own EKF re-initialised this step
  bool geofence_breach = false;
  // Camera / leader.
  airdock::micros_t tag_last_seen_us = INT64_MIN;
  bool leader_initialised = false;
  bool leader_diverged = false;
  airdock::micros_t leader_last_update_us = INT64_MIN;
  airdock::micros_t leader_gnss_last_us = INT64_MIN;   // last fused (INT64_MIN: not monitored)
  airdock::micros_t camera_last_frame_us = INT64_MIN;  // any frame (INT64_MIN: not monitored)
  // Planner.
  bool horizon_found = false;  // search_horizon succeeded at this step
  // The last horizon search's refusal cause (commit gate or planner; kNone when it succeeded).
  PlanRefusal refusal = PlanRefusal::kNone;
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
  // The gate gauge's hanging load (the bar pulls the gate down with the follower's weight), as
  // the gate reports it; kUnknown while the gate does not report it.
  HangingLoad hanging_load = HangingLoad::kUnknown;
  // Consecutive GateStatus frames (as received) that were CLOSED with the latch switch closed,
  // with the hanging-load flag, with the closed-empty flag (gatelink::StackGlue counts them).
  int gate_latch_frames = 0;
  int gate_hanging_frames = 0;
  int gate_empty_frames = 0;
  // Captured hang check: the follower's descent since the check began (m, down positive).
  double hang_check_sink_m = 0.0;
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
  // Failsafe (failsafe.hpp): the action the mission ended with (kAbort: kHoldOwnEstimate,
  // kAttachedHover, kHandOver or kLand; escalates, never de-escalates) and the trigger that
  // chose it; in kPreflight the trigger refusing the start (kCount: none).
  FailsafeAction failsafe = FailsafeAction::kContinue;
  FailsafeTrigger failsafe_trigger = FailsafeTrigger::kCount;
  FailsafeTrigger refused_by = FailsafeTrigger::kCount;
  // kPreflight: every check passes but the vehicle's mode (offboard / guided not active yet):
  // the companion may request the mode now (and only now).
  bool preflight_ok = false;
  // Latched by a hand-over (link loss, takeover, own estimate untrustworthy): nothing is
  // streamed again, whatever the autopilot's mode does next; the operator starts a new mission.
  bool needs_operator_start = false;
  double attached_scale0 = 1.0;  // thrust scale when the attached hover began
  // Observe: why the approach has not committed (the last search's refusal while observing;
  // kNone once it commits). An observation that times out aborts with it: kUncertainAtTf for the
  // commit gate's causes, kNoFeasiblePlan for the planner's.
  PlanRefusal refusal = PlanRefusal::kNone;
  // Captured: the hang check's start (INT64_MIN: not begun).
  airdock::micros_t hang_check_since_us = INT64_MIN;
  double ramp_scale0 = 1.0;  // thrust scale the ramp-down starts from (the hang check's)
  // The gate closed on nothing (recognised): kReopenEmpty until it is OPEN again.
  bool closed_empty = false;
  airdock::micros_t closed_empty_since_us = INT64_MIN;
  int empty_closes = 0;  // closes recognised as empty in this mission
};

struct MissionOutput {
  ControlMode control = ControlMode::kIdle;
  GateCommand gate = GateCommand::kNone;
  bool run_leader_estimation = false;  // fuse leader measurements
  bool run_horizon_search = false;     // try to end the observation
  bool start_approach = false;         // adopt the found horizon's plan now
  bool replan = false;                 // replan at fixed T_f
  bool plan_escape = false;            // build the go-around plan now
  double thrust_scale = 1.0;  // kRampDown / kAttachedHover: multiply the hover thrust by this
  AutopilotRequest autopilot = AutopilotRequest::kNone;  // while set: switch the autopilot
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

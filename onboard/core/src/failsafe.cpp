// SPDX-License-Identifier: MIT
// Failsafe triggers and the trigger x phase action table (failsafe.hpp; docs/failsafe.md).
#include "airdock/core/failsafe.hpp"

#include <array>

namespace airdock::core {

const char* to_string(FailsafeTrigger t) {
  switch (t) {
    case FailsafeTrigger::kAutopilotLinkLost:
      return "autopilot_link_lost";
    case FailsafeTrigger::kPilotTakeover:
      return "pilot_takeover";
    case FailsafeTrigger::kOwnFixLost:
      return "own_fix_lost";
    case FailsafeTrigger::kOwnFixFloat:
      return "own_fix_float";
    case FailsafeTrigger::kImuStale:
      return "imu_stale";
    case FailsafeTrigger::kOwnEstimateDiverged:
      return "own_estimate_diverged";
    case FailsafeTrigger::kLeaderLost:
      return "leader_lost";
    case FailsafeTrigger::kLeaderDiverged:
      return "leader_diverged";
    case FailsafeTrigger::kLeaderGnssLost:
      return "leader_gnss_lost";
    case FailsafeTrigger::kCameraLost:
      return "camera_lost";
    case FailsafeTrigger::kGateSilent:
      return "gate_silent";
    case FailsafeTrigger::kGateFault:
      return "gate_fault";
    case FailsafeTrigger::kLatchNotConfirmed:
      return "latch_not_confirmed";
    case FailsafeTrigger::kLoadNotOnBar:
      return "load_not_on_bar";
    case FailsafeTrigger::kGeofence:
      return "geofence";
    case FailsafeTrigger::kBatteryLow:
      return "battery_low";
    case FailsafeTrigger::kBatteryCritical:
      return "battery_critical";
    case FailsafeTrigger::kCount:
      break;
  }
  return "?";
}

const char* to_string(FailsafeAction a) {
  switch (a) {
    case FailsafeAction::kContinue:
      return "continue";
    case FailsafeAction::kRefuseStart:
      return "refuse_start";
    case FailsafeAction::kGoAround:
      return "go_around";
    case FailsafeAction::kHoldOwnEstimate:
      return "hold_own_estimate";
    case FailsafeAction::kAttachedHover:
      return "attached_hover";
    case FailsafeAction::kHandOver:
      return "hand_over";
    case FailsafeAction::kLand:
      return "land";
    case FailsafeAction::kCount:
      break;
  }
  return "?";
}

namespace {

bool stale(airdock::micros_t last, airdock::micros_t now, airdock::micros_t timeout) {
  return last == INT64_MIN || now - last > timeout;
}
// Streams that start on their own: monitored only once heard.
bool went_silent(airdock::micros_t last, airdock::micros_t now, airdock::micros_t timeout) {
  return last != INT64_MIN && now - last > timeout;
}

constexpr std::size_t kPhases = static_cast<std::size_t>(MissionPhase::kCount);
constexpr std::size_t kTriggers = static_cast<std::size_t>(FailsafeTrigger::kCount);

constexpr FailsafeAction C = FailsafeAction::kContinue;
constexpr FailsafeAction R = FailsafeAction::kRefuseStart;
constexpr FailsafeAction G = FailsafeAction::kGoAround;
constexpr FailsafeAction H = FailsafeAction::kHoldOwnEstimate;
constexpr FailsafeAction A = FailsafeAction::kAttachedHover;
constexpr FailsafeAction O = FailsafeAction::kHandOver;
constexpr FailsafeAction L = FailsafeAction::kLand;

// Rows in FailsafeTrigger order, columns in MissionPhase order:
//   preflight, arm_gate, observe, approach, captured, ramp_down, docked, missed, go_around, abort.
// Why each cell is what it is: docs/failsafe.md. In short: the own estimate's faults (fix lost,
// IMU stale, EKF diverged) hand over (nothing of ours to hold on) away from the bar, and let a
// capture go on: the hang check and the ramp-down fly a level attitude with a thrust share and
// judge the bar by the gauge's hanging load (the sink test, the one user of the estimate there,
// is overruled by the gauge and at worst ends in the attached hover), while an attached hover
// on its own thrust is dragged by the bar (2-5 N on it in the bench); the leader's and the gate's
// faults hold on the own estimate away from the bar, go around from an approach, and let an
// escape in progress finish (the next phase judges again); attached, nothing pulls on the bar
// (the slip or a gate problem: attached hover; the own fix is not needed on the bar); an RTK
// float away from the bar (arm gate, observe) holds on: the commit gate (commit_gate.hpp) keeps
// the approach from starting while the float's accuracy does not fit the gate; a link
// loss or takeover always hands over, attached or not; docked (disarmed) nothing applies.
constexpr std::array<std::array<FailsafeAction, kPhases>, kTriggers> kTable{{
    /* autopilot_link_lost   */ {R, O, O, O, O, O, C, O, O, O},
    /* pilot_takeover        */ {C, O, O, O, O, O, C, O, O, O},
    /* own_fix_lost          */ {R, O, O, O, C, C, C, O, O, O},
    /* own_fix_float         */ {R, C, C, G, C, C, C, C, C, C},
    /* imu_stale             */ {R, O, O, O, C, C, C, O, O, O},
    /* own_estimate_diverged */ {R, O, O, O, C, C, C, O, O, O},
    /* leader_lost           */ {C, C, H, G, C, C, C, C, C, C},
    /* leader_diverged       */ {C, C, H, H, C, C, C, C, C, C},
    /* leader_gnss_lost      */ {R, C, C, C, C, C, C, C, C, C},
    /* camera_lost           */ {R, C, H, G, C, C, C, C, C, C},
    /* gate_silent           */ {R, H, H, G, C, C, C, C, C, C},
    /* gate_fault            */ {R, H, H, G, A, A, C, C, C, C},
    /* latch_not_confirmed   */ {C, C, C, C, A, C, C, C, C, C},
    /* load_not_on_bar       */ {C, C, C, C, C, A, C, C, C, C},
    /* geofence              */ {R, O, O, G, C, C, C, C, C, O},
    /* battery_low           */ {R, O, O, C, C, C, C, C, C, O},
    /* battery_critical      */ {R, L, L, G, C, C, C, C, C, L},
}};

}  // namespace

FailsafeSet failsafe_triggers(const FailsafeSignals& s, const FailsafeConfig& cfg) {
  FailsafeSet f;
  const airdock::micros_t now = s.now_us;
  if (went_silent(s.autopilot_last_us, now, cfg.autopilot_timeout_us)) {
    set_trigger(f, FailsafeTrigger::kAutopilotLinkLost);
  }
  if (!s.offboard_active) set_trigger(f, FailsafeTrigger::kPilotTakeover);
  const bool fix_stale = stale(s.own_fix_last_us, now, cfg.own_fix_timeout_us);
  if (fix_stale) set_trigger(f, FailsafeTrigger::kOwnFixLost);
  if (!fix_stale && !s.rtk_fixed) set_trigger(f, FailsafeTrigger::kOwnFixFloat);
  if (went_silent(s.imu_last_us, now, cfg.imu_timeout_us)) {
    set_trigger(f, FailsafeTrigger::kImuStale);
  }
  if (s.own_estimate_diverged) set_trigger(f, FailsafeTrigger::kOwnEstimateDiverged);
  if (s.leader_lost) set_trigger(f, FailsafeTrigger::kLeaderLost);
  if (s.leader_diverged) set_trigger(f, FailsafeTrigger::kLeaderDiverged);
  if (went_silent(s.leader_gnss_last_us, now, cfg.leader_gnss_timeout_us)) {
    set_trigger(f, FailsafeTrigger::kLeaderGnssLost);
  }
  if (went_silent(s.camera_last_us, now, cfg.camera_timeout_us)) {
    set_trigger(f, FailsafeTrigger::kCameraLost);
  }
  if (stale(s.gate_last_us, now, cfg.gate_timeout_us)) set_trigger(f, FailsafeTrigger::kGateSilent);
  if (s.gate_fault) set_trigger(f, FailsafeTrigger::kGateFault);
  if (s.latch_timed_out) set_trigger(f, FailsafeTrigger::kLatchNotConfirmed);
  if (s.load_slipping) set_trigger(f, FailsafeTrigger::kLoadNotOnBar);
  if (s.geofence_breach) set_trigger(f, FailsafeTrigger::kGeofence);
  if (s.battery == BatteryState::kLow) set_trigger(f, FailsafeTrigger::kBatteryLow);
  if (s.battery == BatteryState::kCritical) set_trigger(f, FailsafeTrigger::kBatteryCritical);
  return f;
}

FailsafeAction failsafe_action(FailsafeTrigger t, MissionPhase p) {
  const auto ti = static_cast<std::size_t>(t);
  const auto pi = static_cast<std::size_t>(p);
  if (ti >= kTriggers || pi >= kPhases) return FailsafeAction::kContinue;
  return kTable[ti][pi];
}

FailsafeDecision failsafe_decide(const FailsafeSet& active, MissionPhase p) {
  FailsafeDecision d;
  for (std::size_t i = 0; i < kTriggers; ++i) {
    if (!active.test(i)) continue;
    const auto t = static_cast<FailsafeTrigger>(i);
    const FailsafeAction a = failsafe_action(t, p);
    if (a > d.action) {
      d.action = a;
      d.trigger = t;
    }
  }
  return d;
}

AbortCause abort_cause_of(FailsafeTrigger t) {
  switch (t) {
    case FailsafeTrigger::kAutopilotLinkLost:
      return AbortCause::kAutopilotLinkLost;
    case FailsafeTrigger::kPilotTakeover:
      return AbortCause::kPilotTakeover;
    case FailsafeTrigger::kOwnFixLost:
      return AbortCause::kOwnFixLost;
    case FailsafeTrigger::kOwnFixFloat:
      return AbortCause::kOwnFixFloat;
    case FailsafeTrigger::kImuStale:
      return AbortCause::kImuStale;
    case FailsafeTrigger::kOwnEstimateDiverged:
      return AbortCause::kOwnEstimateDiverged;
    case FailsafeTrigger::kLeaderLost:
      return AbortCause::kLeaderLost;
    case FailsafeTrigger::kLeaderDiverged:
      return AbortCause::kLeaderDiverged;
    case FailsafeTrigger::kLeaderGnssLost:
      return AbortCause::kLeaderGnssLost;
    case FailsafeTrigger::kCameraLost:
      return AbortCause::kCameraLost;
    case FailsafeTrigger::kGateSilent:
      return AbortCause::kGateSilent;
    case FailsafeTrigger::kGateFault:
      return AbortCause::kGateFault;
    case FailsafeTrigger::kLatchNotConfirmed:
      return AbortCause::kLatchTimeout;
    case FailsafeTrigger::kLoadNotOnBar:
      return AbortCause::kLoadNotOnBar;
    case FailsafeTrigger::kGeofence:
      return AbortCause::kGeofence;
    case FailsafeTrigger::kBatteryLow:
      return AbortCause::kBatteryLow;
    case FailsafeTrigger::kBatteryCritical:
      return AbortCause::kBatteryCritical;
    case FailsafeTrigger::kCount:
      break;
  }
  return AbortCause::kNone;
}

const char* operator_message(FailsafeAction a) {
  switch (a) {
    case FailsafeAction::kContinue:
      return "";
    case FailsafeAction::kRefuseStart:
      return "start refused: preflight check failing";
    case FailsafeAction::kGoAround:
      return "going around: approach abandoned, re-observing";
    case FailsafeAction::kHoldOwnEstimate:
      return "docking aborted: holding position, take over or restart";
    case FailsafeAction::kAttachedHover:
      return "attached, not docked: gate kept closed, level hover on own thrust; take over";
    case FailsafeAction::kHandOver:
      return "docking aborted: autopilot hold (LOITER), streaming stopped; start again to retry";
    case FailsafeAction::kLand:
      return "docking aborted: autopilot land, streaming stopped";
    case FailsafeAction::kCount:
      break;
  }
  return "";
}

}  // namespace airdock::core

// SPDX-License-Identifier: MIT
// Mission state machine: a pure step function (see mission.hpp for phases and invariants).
#include "airdock/core/mission.hpp"

#include <algorithm>

namespace airdock::core {

const char* to_string(MissionPhase p) {
  switch (p) {
    case MissionPhase::kPreflight:
      return "preflight";
    case MissionPhase::kArmGate:
      return "arm_gate";
    case MissionPhase::kObserve:
      return "observe";
    case MissionPhase::kApproach:
      return "approach";
    case MissionPhase::kCaptured:
      return "captured";
    case MissionPhase::kRampDown:
      return "ramp_down";
    case MissionPhase::kDocked:
      return "docked";
    case MissionPhase::kMissed:
      return "missed";
    case MissionPhase::kGoAround:
      return "go_around";
    case MissionPhase::kAbort:
      return "abort";
    case MissionPhase::kCount:
      break;
  }
  return "?";
}

const char* to_string(AbortCause c) {
  switch (c) {
    case AbortCause::kNone:
      return "none";
    case AbortCause::kLeaderLost:
      return "leader_lost";
    case AbortCause::kLeaderDiverged:
      return "leader_diverged";
    case AbortCause::kNoFeasiblePlan:
      return "no_feasible_plan";
    case AbortCause::kPlanExpired:
      return "plan_expired";
    case AbortCause::kGateFault:
      return "gate_fault";
    case AbortCause::kGateSilent:
      return "gate_silent";
    case AbortCause::kOwnFixLost:
      return "own_fix_lost";
    case AbortCause::kGeofence:
      return "geofence";
    case AbortCause::kPilotTakeover:
      return "pilot_takeover";
    case AbortCause::kArmRejected:
      return "arm_rejected";
    case AbortCause::kArmTimeout:
      return "arm_timeout";
    case AbortCause::kRetriesExhausted:
      return "retries_exhausted";
    case AbortCause::kPreflightTimeout:
      return "preflight_timeout";
    case AbortCause::kLatchTimeout:
      return "latch_timeout";
    case AbortCause::kLoadNotOnBar:
      return "load_not_on_bar";
    case AbortCause::kAutopilotLinkLost:
      return "autopilot_link_lost";
    case AbortCause::kOwnFixFloat:
      return "own_fix_float";
    case AbortCause::kImuStale:
      return "imu_stale";
    case AbortCause::kOwnEstimateDiverged:
      return "own_estimate_diverged";
    case AbortCause::kLeaderGnssLost:
      return "leader_gnss_lost";
    case AbortCause::kCameraLost:
      return "camera_lost";
    case AbortCause::kBatteryLow:
      return "battery_low";
    case AbortCause::kBatteryCritical:
      return "battery_critical";
    case AbortCause::kUncertainAtTf:
      return "uncertain_at_tf";
    case AbortCause::kGateReopenFailed:
      return "gate_reopen_failed";
    case AbortCause::kCount:
      break;
  }
  return "?";
}

const char* to_string(GateState g) {
  switch (g) {
    case GateState::kUnknown:
      return "unknown";
    case GateState::kBoot:
      return "boot";
    case GateState::kSelfTest:
      return "self_test";
    case GateState::kOpen:
      return "open";
    case GateState::kArmed:
      return "armed";
    case GateState::kClosing:
      return "closing";
    case GateState::kClosed:
      return "closed";
    case GateState::kFault:
      return "fault";
    case GateState::kCount:
      break;
  }
  return "?";
}

const char* to_string(GateCommand c) {
  switch (c) {
    case GateCommand::kNone:
      return "none";
    case GateCommand::kArm:
      return "arm";
    case GateCommand::kDisarmGate:
      return "disarm_gate";
    case GateCommand::kRelease:
      return "release";
    case GateCommand::kReopenEmpty:
      return "reopen_empty";
    case GateCommand::kCount:
      break;
  }
  return "?";
}

const char* to_string(ControlMode m) {
  switch (m) {
    case ControlMode::kIdle:
      return "idle";
    case ControlMode::kHold:
      return "hold";
    case ControlMode::kTrack:
      return "track";
    case ControlMode::kEscape:
      return "escape";
    case ControlMode::kRampDown:
      return "ramp_down";
    case ControlMode::kDisarm:
      return "disarm";
    case ControlMode::kAttachedHover:
      return "attached_hover";
    case ControlMode::kCount:
      break;
  }
  return "?";
}

const char* to_string(AutopilotRequest r) {
  switch (r) {
    case AutopilotRequest::kNone:
      return "none";
    case AutopilotRequest::kHold:
      return "hold";
    case AutopilotRequest::kLand:
      return "land";
  }
  return "?";
}

namespace {
bool stale(airdock::micros_t last, airdock::micros_t now, airdock::micros_t timeout) {
  return last == INT64_MIN || now - last > timeout;
}

airdock::micros_t observe_min(const MissionState& s, const MissionConfig& cfg) {
  return s.attempt > 0 ? std::min(cfg.reobserve_min_us, cfg.observe_min_us) : cfg.observe_min_us;
}

// Fraction of ramp_us elapsed after t_in (1 with no ramp).
double ramp_fraction(airdock::micros_t t_in, const MissionConfig& cfg) {
  return cfg.ramp_us > 0
             ? std::clamp(static_cast<double>(t_in) / static_cast<double>(cfg.ramp_us), 0.0, 1.0)
             : 1.0;
}

double ramp_scale(airdock::micros_t t_in, double scale0, const MissionConfig& cfg) {
  return scale0 - (scale0 - cfg.ramp_end_scale) * ramp_fraction(t_in, cfg);
}

// The hang check's thrust share: 1 -> hang_check_scale over hang_check_ramp_us.
double hang_check_scale(airdock::micros_t t_in, const MissionConfig& cfg) {
  const double f =
      cfg.hang_check_ramp_us > 0
          ? std::clamp(static_cast<double>(t_in) / static_cast<double>(cfg.hang_check_ramp_us), 0.0,
                       1.0)
          : 1.0;
  return 1.0 - (1.0 - cfg.hang_check_scale) * f;
}

}  // namespace

airdock::micros_t miss_deadline(const MissionState& s, const MissionInputs& in,
                                const MissionConfig& cfg) {
  const airdock::micros_t rise_end = std::max(in.plan_tf_us, in.plan_rise_end_us);
  const airdock::micros_t no_contact = rise_end + cfg.miss_margin_us;
  if (!s.attempt_contact) return no_contact;
  return std::max(no_contact, rise_end + cfg.capture_grace_us);
}

MissionStep mission_step(const MissionState& s0, const MissionInputs& in,
                         const MissionConfig& cfg) {
  MissionStep r{s0, MissionOutput{}};
  MissionState& s = r.state;
  MissionOutput& o = r.out;
  const airdock::micros_t now = in.now_us;
  if (s.started_us == INT64_MIN) {
    s.started_us = now;
    s.phase_since_us = now;
  }
  if (in.gate_events & kGateEvContact) s.contact = s.attempt_contact = true;
  if (in.gate_state == GateState::kClosing) s.attempt_contact = true;
  // A gate recognised as closed on nothing counts as open once it reports OPEN again; until then
  // its CLOSED state is not a capture.
  if (s.closed_empty && in.gate_state == GateState::kOpen) s.closed_empty = false;
  if (!s.closed_empty &&
      ((in.gate_events & kGateEvClosed) || in.gate_state == GateState::kClosed)) {
    s.gate_closed = true;
  }
  // The latch from the repeated status (the switch in several consecutive GateStatus frames),
  // never from the one LatchConfirmed event: one lost frame must not abort a capture.
  if (s.gate_closed &&
      (in.gate_latch_frames >= cfg.status_confirm_frames || !cfg.latch_switch_fitted)) {
    s.latch_confirmed = true;
  }

  auto go = [&](MissionPhase p) {
    if (s.phase != p) {
      s.phase = p;
      s.phase_since_us = now;
      o.phase_changed = true;
    }
  };
  auto abort_with = [&](AbortCause c) {
    if (s.phase == MissionPhase::kAbort || s.phase == MissionPhase::kDocked) return;
    s.cause = c;
    s.failsafe = FailsafeAction::kHoldOwnEstimate;
    go(MissionPhase::kAbort);
  };

  const bool gate_fault =
      in.gate_state == GateState::kFault || (in.gate_events & kGateEvFault) != 0;
  const bool gate_silent = stale(in.gate_last_heard_us, now, cfg.failsafe.gate_timeout_us);
  const bool own_fix_lost =
      !in.rtk_fixed || stale(in.own_fix_last_us, now, cfg.failsafe.own_fix_timeout_us);
  const bool leader_lost =
      !in.leader_initialised || stale(in.leader_last_update_us, now, cfg.leader_timeout_us);

  const bool hanging_confirmed = in.gate_hanging_frames >= cfg.status_confirm_frames;
  const bool sink_slip = in.load_slipping;
  // The failsafe table, judged in the phase this step starts in; with the bar in the closed gate
  // an approach, miss or go-around counts as captured (nothing may pull against it).
  const MissionPhase ph = s.phase;
  {
    FailsafeSignals sig;
    sig.now_us = now;
    sig.phase = ph;
    sig.offboard_active = in.offboard_active;
    sig.autopilot_last_us = in.autopilot_last_us;
    sig.rtk_fixed = in.rtk_fixed;
    sig.own_fix_last_us = in.own_fix_last_us;
    sig.own_estimate_diverged = in.own_estimate_diverged;
    sig.imu_last_us = in.imu_last_us;
    sig.leader_lost = leader_lost;
    sig.leader_diverged = in.leader_diverged;
    sig.leader_gnss_last_us = in.leader_gnss_last_us;
    sig.camera_last_us = in.camera_last_frame_us;
    sig.gate_last_us = in.gate_last_heard_us;
    sig.gate_fault = gate_fault;
    sig.latch_timed_out = ph == MissionPhase::kCaptured && !s.latch_confirmed &&
                          now - s.phase_since_us > cfg.latch_timeout_us;
    // A slip: the gauge reporting no hanging load once the ramp is down, or the sink test unless
    // the gauge keeps reporting the hanging load (the bar carries the follower; the sink test
    // reads the own estimate, which can drift by decimetres on the bar: bench field-84).
    sig.load_slipping =
        ph == MissionPhase::kRampDown &&
        ((sink_slip && !hanging_confirmed) ||
         (in.hanging_load == HangingLoad::kNo && now - s.phase_since_us >= cfg.ramp_us));
    sig.geofence_breach = in.geofence_breach;
    sig.battery = in.battery;
    MissionPhase judged = ph;
    if (s.gate_closed && (ph == MissionPhase::kApproach || ph == MissionPhase::kMissed ||
                          ph == MissionPhase::kGoAround)) {
      judged = MissionPhase::kCaptured;
    }
    const FailsafeDecision d = failsafe_decide(failsafe_triggers(sig, cfg.failsafe), judged);
    s.refused_by = FailsafeTrigger::kCount;
    switch (d.action) {
      case FailsafeAction::kContinue:
        break;
      case FailsafeAction::kRefuseStart:
        s.refused_by = d.trigger;
        break;
      case FailsafeAction::kGoAround:
        if (ph == MissionPhase::kApproach) {
          s.failsafe_trigger = d.trigger;
          go(MissionPhase::kMissed);
        }
        break;
      case FailsafeAction::kHoldOwnEstimate:
      case FailsafeAction::kAttachedHover:
      case FailsafeAction::kHandOver:
      case FailsafeAction::kLand:
        if (ph == MissionPhase::kDocked) break;
        if (ph != MissionPhase::kAbort) {
          s.cause = abort_cause_of(d.trigger);
          s.attached_scale0 =
              ph == MissionPhase::kRampDown ? ramp_scale(now - s.phase_since_us, s.ramp_scale0, cfg)
              : (ph == MissionPhase::kCaptured && s.hang_check_since_us != INT64_MIN)
                  ? hang_check_scale(now - s.hang_check_since_us, cfg)
                  : 1.0;
          go(MissionPhase::kAbort);
        }
        if (d.action > s.failsafe) {  // escalate, never de-escalate
          s.failsafe = d.action;
          s.failsafe_trigger = d.trigger;
        }
        if (d.action == FailsafeAction::kHandOver || d.action == FailsafeAction::kLand) {
          s.needs_operator_start = true;
        }
        break;
      case FailsafeAction::kCount:
        break;
    }
  }

  const airdock::micros_t in_phase = now - s.phase_since_us;
  switch (s.phase) {
    case MissionPhase::kPreflight: {
      const bool tag_seen = !stale(in.tag_last_seen_us, now, cfg.tag_recent_us) ||
                            (!leader_lost && in.leader_last_update_us != INT64_MIN &&
                             !stale(in.tag_last_seen_us, now, cfg.tag_seen_max_age_us));
      s.preflight_ok = s.refused_by == FailsafeTrigger::kCount && in.rtk_fixed && !own_fix_lost &&
                       tag_seen && in.gate_self_test_ok && in.gate_config_hash_ok && in.armed &&
                       !gate_silent && !gate_fault &&
                       (in.gate_state == GateState::kOpen || in.gate_state == GateState::kArmed);
      if (s.preflight_ok && in.offboard_active) {
        s.preflight_ok = false;
        go(MissionPhase::kArmGate);
      } else if (in_phase > cfg.preflight_timeout_us) {
        s.cause = AbortCause::kPreflightTimeout;
        go(MissionPhase::kAbort);
      }
      break;
    }
    case MissionPhase::kArmGate:
      // Armed wins over a reject in the same step: the link retries ARM until it hears the
      // ACK, and the gate rejects the repeat of an ARM it has already executed (bench
      // paper-s09, rendered camera: ACK and REJECT of the retry arrived within one 10 ms step).
      if (in.gate_state == GateState::kArmed || (in.gate_events & kGateEvArmAck)) {
        go(MissionPhase::kObserve);
      } else if (in.gate_events & kGateEvArmRejected) {
        abort_with(AbortCause::kArmRejected);
      } else if (in_phase > cfg.arm_timeout_us) {
        abort_with(AbortCause::kArmTimeout);
      }
      break;
    case MissionPhase::kObserve:
      if (s.gate_closed) {
        abort_with(AbortCause::kGateFault);  // closed on nothing: cannot dock any more
      } else if (s.closed_empty) {
        // Waiting for the reopened gate (kReopenEmpty below); hold clear of the bar.
        if (now - s.closed_empty_since_us > cfg.reopen_timeout_us) {
          abort_with(AbortCause::kGateReopenFailed);
        }
      } else if (in.gate_state == GateState::kOpen) {
        go(MissionPhase::kArmGate);  // the gate lost its armed state (e.g. reset): re-arm
      } else if (in.horizon_found && in_phase >= observe_min(s, cfg)) {
        // The search passed the commit gate (uncertainty at T_f) and the planner's checks.
        go(MissionPhase::kApproach);
        ++s.attempt;
        s.attempt_contact = false;
        s.refusal = PlanRefusal::kNone;
        o.start_approach = true;
      } else {
        if (in_phase >= observe_min(s, cfg) && in.refusal != PlanRefusal::kNone) {
          s.refusal = in.refusal;  // keep observing; say why
        }
        if (in_phase > cfg.observe_max_us) {
          abort_with(is_uncertainty(s.refusal) ? AbortCause::kUncertainAtTf
                                               : AbortCause::kNoFeasiblePlan);
        }
      }
      break;
    case MissionPhase::kApproach:
      if (s.gate_closed) {
        go(MissionPhase::kCaptured);
      } else if (!in.plan_valid) {
        // No valid replan any more (e.g. a leader estimate that jumped): go around and retry
        // rather than abort and brake next to the bar.
        go(MissionPhase::kMissed);
      } else if (now > miss_deadline(s, in, cfg)) {
        go(MissionPhase::kMissed);
      } else if (in.rise_blocked && !s.attempt_contact) {
        // The bar is on a rim, not in the channel: drop clear now rather than push on.
        go(MissionPhase::kMissed);
      }
      break;
    case MissionPhase::kCaptured: {
      // Latch timeout: the failsafe table (attached hover).
      if (!s.latch_confirmed) break;
      // The bar or nothing: the hang check (see mission.hpp).
      if (s.hang_check_since_us == INT64_MIN) s.hang_check_since_us = now;
      const airdock::micros_t t_check = now - s.hang_check_since_us;
      const int n = cfg.status_confirm_frames;
      const bool hanging = in.gate_hanging_frames >= n ||
                           (in.hanging_load == HangingLoad::kUnknown && !cfg.require_hanging_load);
      if (hanging) {
        s.ramp_scale0 = hang_check_scale(t_check, cfg);
        go(MissionPhase::kRampDown);
      } else if (in.hang_check_sink_m >= cfg.empty_sink_m && in.gate_hanging_frames == 0 &&
                 in.gate_empty_frames >= n) {
        // Both the sink (a bar floating in the channel reads nothing on the gauge) and the
        // gate's closed-empty report (nothing on the gauge for 300 ms: a bar pulled down with a
        // soft line sinks too, bench field-72 seed 101, but it loads the gauge).
        // Closed on nothing (a bar on a rim loads the gauge like one on the floor): a failed
        // attempt. Go around with the gate reopened; the escape drops clear first.
        s.closed_empty = true;
        s.closed_empty_since_us = now;
        ++s.empty_closes;
        s.gate_closed = false;
        s.latch_confirmed = false;
        s.hang_check_since_us = INT64_MIN;
        go(MissionPhase::kMissed);
      } else if (t_check > cfg.hang_check_us) {
        // Neither hanging nor empty: keep the gate closed and carry the weight (attached hover).
        s.cause = AbortCause::kLoadNotOnBar;
        s.failsafe = FailsafeAction::kAttachedHover;
        s.failsafe_trigger = FailsafeTrigger::kLoadNotOnBar;
        s.attached_scale0 = hang_check_scale(t_check, cfg);
        go(MissionPhase::kAbort);
      }
      break;
    }
    case MissionPhase::kRampDown: {
      // A slip: the failsafe table (attached hover).
      // Docked (disarm) needs the latch (this phase is entered on it), the sink test and the
      // gauge's hanging load when the gate reports it (or always, require_hanging_load).
      // The hanging load from repeated status overrides the sink test (see the failsafe above).
      const bool hanging = hanging_confirmed ||
                           (in.hanging_load == HangingLoad::kUnknown && !cfg.require_hanging_load);
      const bool sinking = sink_slip && !hanging_confirmed;
      if (in_phase >= cfg.ramp_us && (in.load_on_bar || hanging_confirmed) && !sinking && hanging &&
          s.latch_confirmed) {
        go(MissionPhase::kDocked);
      }
      break;
    }
    case MissionPhase::kMissed:
      if (s.gate_closed) {
        go(MissionPhase::kCaptured);
      } else if (in.escape_plan_ok) {
        go(MissionPhase::kGoAround);
      } else if (in_phase > 0) {
        abort_with(AbortCause::kNoFeasiblePlan);  // the escape could not be planned
      }
      break;
    case MissionPhase::kGoAround:
      if (s.gate_closed) {
        go(MissionPhase::kCaptured);
      } else if (!in.escape_plan_ok) {
        abort_with(AbortCause::kPlanExpired);
      } else if (now >= in.plan_tf_us) {
        if (s.attempt < cfg.max_attempts) {
          go(MissionPhase::kObserve);
        } else {
          abort_with(AbortCause::kRetriesExhausted);
        }
      }
      break;
    case MissionPhase::kDocked:
    case MissionPhase::kAbort:
    case MissionPhase::kCount:
      break;
  }

  // Outputs of the (new) phase.
  auto gate_cmd = [&](GateCommand c) {
    if (s.last_gate_cmd_us == INT64_MIN || now - s.last_gate_cmd_us >= cfg.gate_cmd_repeat_us ||
        o.phase_changed) {
      o.gate = c;
      s.last_gate_cmd_us = now;
    }
  };
  const airdock::micros_t t_in = now - s.phase_since_us;
  switch (s.phase) {
    case MissionPhase::kPreflight:
      // Engaging: hold on the own estimate (trusted: preflight passed) to make the stream.
      o.control = in.offboard_active || (in.engage_requested && s.preflight_ok)
                      ? ControlMode::kHold
                      : ControlMode::kIdle;
      o.run_leader_estimation = true;
      break;
    case MissionPhase::kArmGate:
      o.control = ControlMode::kHold;
      o.run_leader_estimation = true;
      if (in.gate_state != GateState::kArmed) gate_cmd(GateCommand::kArm);
      break;
    case MissionPhase::kObserve:
      o.control = ControlMode::kHold;
      o.run_leader_estimation = true;
      o.run_horizon_search = t_in >= observe_min(s, cfg) && !s.closed_empty;
      break;
    case MissionPhase::kApproach:
      // start_approach: the caller adopts the new plan before acting on control.
      o.control = (in.plan_valid || o.start_approach) ? ControlMode::kTrack : ControlMode::kHold;
      o.run_leader_estimation = true;
      o.replan = !o.start_approach;
      break;
    case MissionPhase::kCaptured:
      if (s.hang_check_since_us != INT64_MIN) {
        // The hang check: level, thrust down to hang_check_scale (the ramp-down's control).
        o.control = ControlMode::kRampDown;
        o.thrust_scale = hang_check_scale(now - s.hang_check_since_us, cfg);
      } else {
        o.control = in.plan_valid ? ControlMode::kTrack : ControlMode::kHold;
      }
      o.run_leader_estimation = true;
      break;
    case MissionPhase::kRampDown:
      o.control = ControlMode::kRampDown;
      o.thrust_scale = ramp_scale(t_in, s.ramp_scale0, cfg);
      break;
    case MissionPhase::kDocked:
      o.control = ControlMode::kDisarm;
      o.thrust_scale = cfg.ramp_end_scale;
      break;
    case MissionPhase::kMissed:
      o.control = ControlMode::kHold;
      o.plan_escape = true;
      break;
    case MissionPhase::kGoAround:
      o.control = in.escape_plan_ok ? ControlMode::kEscape : ControlMode::kHold;
      break;
    case MissionPhase::kAbort:
      switch (s.failsafe) {
        case FailsafeAction::kHandOver:
        case FailsafeAction::kLand: {
          // Stop streaming for good; while offboard is still active ask for the autopilot's
          // own mode (after a takeover or a link loss there is nothing to ask: the pilot or the
          // autopilot's offboard-loss action has the vehicle).
          o.control = ControlMode::kIdle;
          const bool link_up = in.autopilot_last_us == INT64_MIN ||
                               now - in.autopilot_last_us <= cfg.failsafe.autopilot_timeout_us;
          if (in.offboard_active && link_up) {
            o.autopilot = s.failsafe == FailsafeAction::kLand ? AutopilotRequest::kLand
                                                              : AutopilotRequest::kHold;
          }
          break;
        }
        case FailsafeAction::kAttachedHover: {
          // Back up from the ramp's thrust to the hover share over ramp_us, level: the follower
          // carries itself and goes where the bar takes it.
          o.control = ControlMode::kAttachedHover;
          const double frac = ramp_fraction(t_in, cfg);
          o.thrust_scale =
              s.attached_scale0 + (cfg.attached_hover_scale - s.attached_scale0) * frac;
          break;
        }
        default:
          o.control = in.offboard_active ? ControlMode::kHold : ControlMode::kIdle;
          break;
      }
      // An armed gate with no docking to do is disarmed (never closes on something else);
      // a closed gate is never released here.
      if (in.gate_state == GateState::kArmed && !s.gate_closed) gate_cmd(GateCommand::kDisarmGate);
      break;
    case MissionPhase::kCount:
      break;
  }
  // A gate recognised as closed on nothing is reopened for the go-around (the gate itself refuses
  // while its gauge senses a load); never anything else, never with a hanging load reported.
  const bool reopen_phase = s.phase == MissionPhase::kMissed ||
                            s.phase == MissionPhase::kGoAround || s.phase == MissionPhase::kObserve;
  if (s.closed_empty && reopen_phase && in.gate_state == GateState::kClosed &&
      in.gate_empty_frames >= cfg.status_confirm_frames) {
    gate_cmd(GateCommand::kReopenEmpty);
  }
  if (s.gate_closed && o.gate == GateCommand::kDisarmGate) o.gate = GateCommand::kNone;
  if (o.gate == GateCommand::kReopenEmpty &&
      (!s.closed_empty || s.gate_closed || in.gate_hanging_frames > 0 ||
       in.hanging_load == HangingLoad::kYes)) {
    o.gate = GateCommand::kNone;
  }
  return r;
}

}  // namespace airdock::core

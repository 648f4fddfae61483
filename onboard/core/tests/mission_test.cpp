// SPDX-License-Identifier: MIT
// Mission state machine: the nominal timeline, every abort cause, go-around and bounded
// retries, and the invariants over random input sequences.
#include "airdock/core/mission.hpp"

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace airdock::core {
namespace {

// Inputs of a healthy vehicle, gate and leader at time t.
MissionInputs healthy(airdock::micros_t t) {
  MissionInputs in;
  in.now_us = t;
  in.offboard_active = true;
  in.armed = true;
  in.rtk_fixed = true;
  in.own_fix_last_us = t;
  in.tag_last_seen_us = t;
  in.leader_initialised = true;
  in.leader_last_update_us = t;
  in.gate_state = GateState::kOpen;
  in.gate_last_heard_us = t;
  in.gate_self_test_ok = true;
  in.gate_config_hash_ok = true;
  return in;
}

struct Sim {
  MissionConfig cfg;
  MissionState s;
  MissionOutput last;
  airdock::micros_t t = 0;
  MissionPhase step(MissionInputs in) {
    const MissionStep r = mission_step(s, in, cfg);
    s = r.state;
    last = r.out;
    return s.phase;
  }
};

// Runs to the start of the approach; returns the time.
void to_approach(Sim& sim) {
  MissionInputs in = healthy(sim.t);
  EXPECT_EQ(sim.step(in), MissionPhase::kArmGate);
  EXPECT_EQ(sim.last.gate, GateCommand::kArm);
  sim.t += 10'000;
  in = healthy(sim.t);
  in.gate_state = GateState::kArmed;
  EXPECT_EQ(sim.step(in), MissionPhase::kObserve);
  // Observation: the horizon search only runs after observe_min.
  sim.t += 10'000;
  in = healthy(sim.t);
  in.gate_state = GateState::kArmed;
  in.horizon_found = true;
  EXPECT_EQ(sim.step(in), MissionPhase::kObserve);
  EXPECT_FALSE(sim.last.run_horizon_search);
  sim.t += sim.cfg.observe_min_us;
  in.now_us = sim.t;
  in.own_fix_last_us = in.leader_last_update_us = in.gate_last_heard_us = sim.t;
  EXPECT_EQ(sim.step(in), MissionPhase::kApproach);
  EXPECT_TRUE(sim.last.start_approach);
  EXPECT_EQ(sim.last.control, ControlMode::kTrack);
}

MissionInputs approach_inputs(airdock::micros_t t, airdock::micros_t tf) {
  MissionInputs in = healthy(t);
  in.gate_state = GateState::kArmed;
  in.plan_valid = true;
  in.plan_tf_us = tf;
  return in;
}

// The gate CLOSED with latch_frames / hanging_frames consecutive status frames of each flag.
MissionInputs closed_inputs(airdock::micros_t t, airdock::micros_t tf, int latch_frames,
                            int hanging_frames) {
  MissionInputs in = approach_inputs(t, tf);
  in.gate_state = GateState::kClosed;
  in.gate_latch_frames = latch_frames;
  in.gate_hanging_frames = hanging_frames;
  in.hanging_load = hanging_frames > 0 ? HangingLoad::kYes : HangingLoad::kNo;
  return in;
}

TEST(Mission, NominalDocking) {
  Sim sim;
  to_approach(sim);
  const airdock::micros_t tf = sim.t + 7'000'000;
  sim.t += 100'000;
  EXPECT_EQ(sim.step(approach_inputs(sim.t, tf)), MissionPhase::kApproach);
  EXPECT_TRUE(sim.last.replan);
  EXPECT_EQ(sim.last.control, ControlMode::kTrack);
  // Contact then closed at T_f.
  sim.t = tf;
  MissionInputs in = approach_inputs(sim.t, tf);
  in.gate_events = kGateEvContact | kGateEvClosed;
  in.gate_state = GateState::kClosed;
  EXPECT_EQ(sim.step(in), MissionPhase::kCaptured);
  // The latch in one frame (the LatchConfirmed event, or one status frame) is not enough.
  sim.t += 20'000;
  in = approach_inputs(sim.t, tf);
  in.gate_state = GateState::kClosed;
  in.gate_events = kGateEvLatchConfirmed;
  in.gate_latch_frames = 1;
  EXPECT_EQ(sim.step(in), MissionPhase::kCaptured);
  EXPECT_EQ(sim.last.control, ControlMode::kTrack);
  // Three consecutive status frames: the hang check pulls 15 % of the weight onto the bar.
  sim.t += 40'000;
  in = closed_inputs(sim.t, tf, 3, 0);
  EXPECT_EQ(sim.step(in), MissionPhase::kCaptured);
  EXPECT_EQ(sim.last.control, ControlMode::kRampDown);
  sim.t += sim.cfg.hang_check_ramp_us;
  in = closed_inputs(sim.t, tf, 13, 2);  // two frames of hanging load: not yet
  EXPECT_EQ(sim.step(in), MissionPhase::kCaptured);
  EXPECT_NEAR(sim.last.thrust_scale, sim.cfg.hang_check_scale, 1e-9);
  sim.t += 20'000;
  in = closed_inputs(sim.t, tf, 14, 3);
  EXPECT_EQ(sim.step(in), MissionPhase::kRampDown);
  EXPECT_EQ(sim.last.control, ControlMode::kRampDown);
  // The ramp starts where the hang check left the thrust (no step up).
  EXPECT_NEAR(sim.last.thrust_scale, sim.cfg.hang_check_scale, 1e-9);
  // Thrust ramps down while the load stays on the bar, then disarm.
  double prev = 1.0;
  for (int k = 1; k <= 25; ++k) {
    sim.t += 100'000;
    in = closed_inputs(sim.t, tf, 20, 20);
    in.load_on_bar = true;
    sim.step(in);
    if (sim.s.phase == MissionPhase::kRampDown) {
      EXPECT_LE(sim.last.thrust_scale, prev);
      prev = sim.last.thrust_scale;
    }
  }
  EXPECT_EQ(sim.s.phase, MissionPhase::kDocked);
  EXPECT_EQ(sim.last.control, ControlMode::kDisarm);
  EXPECT_EQ(sim.s.cause, AbortCause::kNone);
}

// The own estimate lost with the bar in the closed gate (IMU stream stale, EKF re-initialised):
// the capture goes on - hang check, ramp-down, disarm - on the gauge's hanging load, as with the
// own fix lost; an attached hover would be dragged by the bar (docs/failsafe.md).
TEST(Mission, OwnEstimateLostWhileCapturedStillDocksOnTheGauge) {
  struct Case {
    const char* name;
    void (*fault)(MissionInputs&);
  };
  const Case cases[] = {
      {"imu stale", [](MissionInputs& in) { in.imu_last_us = in.now_us - 300'000; }},
      {"own estimate diverged", [](MissionInputs& in) { in.own_estimate_diverged = true; }},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    Sim sim;
    to_approach(sim);
    const airdock::micros_t tf = sim.t + 7'000'000;
    sim.t = tf;
    MissionInputs in = approach_inputs(sim.t, tf);
    in.gate_events = kGateEvContact | kGateEvClosed;
    in.gate_state = GateState::kClosed;
    ASSERT_EQ(sim.step(in), MissionPhase::kCaptured);
    for (int k = 1; k <= 60 && sim.s.phase != MissionPhase::kDocked; ++k) {
      sim.t += 50'000;
      in = closed_inputs(sim.t, tf, 3 + k, k);
      in.load_on_bar = true;
      c.fault(in);
      sim.step(in);
      ASSERT_NE(sim.s.phase, MissionPhase::kAbort) << to_string(sim.s.cause);
      EXPECT_NE(sim.last.control, ControlMode::kAttachedHover);
    }
    EXPECT_EQ(sim.s.phase, MissionPhase::kDocked);
    EXPECT_EQ(sim.last.control, ControlMode::kDisarm);
  }
}

// Disarm needs the latch, the sink test and (when the gate reports it) the gauge's hanging
// load; a reported "no load" once the ramp is down is a slip: attached hover, never disarm.
TEST(Mission, DisarmNeedsTheHangingLoadAndTheLatch) {
  struct Case {
    HangingLoad load;
    bool required;
    MissionPhase end;
  };
  const Case cases[] = {
      {HangingLoad::kYes, true, MissionPhase::kDocked},
      {HangingLoad::kYes, false, MissionPhase::kDocked},
      {HangingLoad::kUnknown, false, MissionPhase::kDocked},  // the gate does not report it
      {HangingLoad::kUnknown, true, MissionPhase::kAbort},    // never ramps down on a guess
      {HangingLoad::kNo, false, MissionPhase::kAbort},
      {HangingLoad::kNo, true, MissionPhase::kAbort},
  };
  for (const Case& c : cases) {
    Sim sim;
    sim.cfg.require_hanging_load = c.required;
    to_approach(sim);
    const airdock::micros_t tf = sim.t + 1'000'000;
    MissionInputs in = approach_inputs(sim.t, tf);
    in.gate_state = GateState::kClosed;
    EXPECT_EQ(sim.step(in), MissionPhase::kCaptured);
    sim.t += 10'000;
    in = closed_inputs(sim.t, tf, 3, 3);  // latch and hanging load confirmed
    if (c.load == HangingLoad::kUnknown) {
      in.gate_hanging_frames = 0;  // a gate that does not report it
      in.hanging_load = c.load;
    }
    const MissionPhase entered = sim.step(in);
    if (c.load == HangingLoad::kUnknown && c.required) {
      // No hanging load is ever reported: no ramp-down; the hang check ends in the attached
      // hover (neither hanging nor sinking).
      EXPECT_EQ(entered, MissionPhase::kCaptured);
      for (int k = 0; k < 30 && sim.s.phase == MissionPhase::kCaptured; ++k) {
        sim.t += 100'000;
        in.now_us = in.own_fix_last_us = in.leader_last_update_us = in.gate_last_heard_us = sim.t;
        sim.step(in);
        ASSERT_NE(sim.last.control, ControlMode::kDisarm);
      }
      EXPECT_EQ(sim.s.phase, MissionPhase::kAbort);
      EXPECT_EQ(sim.s.cause, AbortCause::kLoadNotOnBar);
      EXPECT_EQ(sim.last.control, ControlMode::kAttachedHover);
      continue;
    }
    EXPECT_EQ(entered, MissionPhase::kRampDown);
    for (int k = 0; k < 30; ++k) {
      sim.t += 100'000;
      in = closed_inputs(sim.t, tf, 20, c.load == HangingLoad::kYes ? 20 : 0);
      in.load_on_bar = true;
      in.hanging_load = c.load;
      sim.step(in);
      ASSERT_NE(sim.last.control, ControlMode::kHold);
      if (sim.s.phase != MissionPhase::kRampDown) break;
    }
    EXPECT_EQ(sim.s.phase, c.end) << static_cast<int>(c.load) << " " << c.required;
    if (c.end == MissionPhase::kAbort) {
      EXPECT_EQ(sim.s.cause, AbortCause::kLoadNotOnBar);
      EXPECT_EQ(sim.last.control, ControlMode::kAttachedHover);
    }
    if (c.end != MissionPhase::kDocked) {
      EXPECT_NE(sim.last.control, ControlMode::kDisarm);
    }
  }
  // Without the latch there is no ramp-down at all (captured -> attached hover on the timeout).
  Sim sim;
  to_approach(sim);
  MissionInputs in = approach_inputs(sim.t, sim.t + 1'000'000);
  in.gate_state = GateState::kClosed;
  in.hanging_load = HangingLoad::kYes;
  in.load_on_bar = true;
  for (int k = 0; k < 30 && sim.s.phase != MissionPhase::kAbort; ++k) {
    sim.t += 100'000;
    in.now_us = in.own_fix_last_us = in.leader_last_update_us = in.gate_last_heard_us = sim.t;
    sim.step(in);
    ASSERT_NE(sim.s.phase, MissionPhase::kDocked);
  }
  EXPECT_EQ(sim.s.cause, AbortCause::kLatchTimeout);
}

// Closed on nothing (a bar on a rim loads the gauge like a bar on the floor): the hang check
// pulls, the follower sinks beyond the channel's free travel with no hanging load -> a failed
// attempt: go around, reopen (only while the gate reports closed empty), re-arm, attempt 2.
TEST(Mission, ClosedEmptyGoesAroundReopensAndRearms) {
  Sim sim;
  to_approach(sim);
  const airdock::micros_t tf = sim.t + 1'000'000;
  MissionInputs in = closed_inputs(sim.t, tf, 0, 0);
  in.gate_events = kGateEvContact | kGateEvClosed;
  EXPECT_EQ(sim.step(in), MissionPhase::kCaptured);
  sim.t += 60'000;
  in = closed_inputs(sim.t, tf, 3, 0);
  EXPECT_EQ(sim.step(in), MissionPhase::kCaptured);  // the hang check begins
  EXPECT_EQ(sim.last.control, ControlMode::kRampDown);
  EXPECT_DOUBLE_EQ(sim.last.thrust_scale, 1.0);
  // Sinking within the channel's free travel is not "empty".
  sim.t += 300'000;
  in = closed_inputs(sim.t, tf, 18, 0);
  in.hang_check_sink_m = 0.05;
  EXPECT_EQ(sim.step(in), MissionPhase::kCaptured);
  EXPECT_NEAR(sim.last.thrust_scale, sim.cfg.hang_check_scale, 1e-9);
  // Sunk beyond the free travel, but the gate's gauge is not quiet (a bar pulled down on a soft
  // line loads it): not empty either.
  sim.t += 100'000;
  in = closed_inputs(sim.t, tf, 23, 0);
  in.hang_check_sink_m = 0.13;
  in.gate_empty_frames = 2;
  EXPECT_EQ(sim.step(in), MissionPhase::kCaptured);
  sim.t += 100'000;
  in = closed_inputs(sim.t, tf, 28, 0);
  in.hang_check_sink_m = 0.13;
  in.gate_empty_frames = 3;
  EXPECT_EQ(sim.step(in), MissionPhase::kMissed);
  EXPECT_TRUE(sim.s.closed_empty);
  EXPECT_FALSE(sim.s.gate_closed);
  EXPECT_EQ(sim.s.empty_closes, 1);
  EXPECT_EQ(sim.last.control, ControlMode::kHold);
  EXPECT_TRUE(sim.last.plan_escape);
  EXPECT_NE(sim.last.control, ControlMode::kRampDown);
  EXPECT_EQ(sim.last.gate, GateCommand::kReopenEmpty);  // at once
  // The escape: the CLOSED state is no capture now (no return to kCaptured); the reopen is sent
  // again only while the gate reports closed empty.
  sim.t += sim.cfg.gate_cmd_repeat_us;
  in = closed_inputs(sim.t, tf, 29, 0);
  in.escape_plan_ok = true;
  in.plan_tf_us = sim.t + 2'000'000;
  EXPECT_EQ(sim.step(in), MissionPhase::kGoAround);
  EXPECT_EQ(sim.last.gate, GateCommand::kNone);
  sim.t += 10'000;
  in.now_us = in.own_fix_last_us = in.leader_last_update_us = in.gate_last_heard_us = sim.t;
  in.gate_empty_frames = 3;
  EXPECT_EQ(sim.step(in), MissionPhase::kGoAround);
  EXPECT_EQ(sim.last.gate, GateCommand::kReopenEmpty);
  EXPECT_EQ(sim.last.control, ControlMode::kEscape);
  // Repeated (not every step) while the gate stays closed.
  sim.t += 10'000;
  in.now_us = in.own_fix_last_us = in.leader_last_update_us = in.gate_last_heard_us = sim.t;
  sim.step(in);
  EXPECT_EQ(sim.last.gate, GateCommand::kNone);
  sim.t += sim.cfg.gate_cmd_repeat_us;
  in.now_us = in.own_fix_last_us = in.leader_last_update_us = in.gate_last_heard_us = sim.t;
  sim.step(in);
  EXPECT_EQ(sim.last.gate, GateCommand::kReopenEmpty);
  // The gate opened: the escape ends, re-observe; OPEN -> re-arm -> observe -> attempt 2.
  sim.t += 100'000;
  in = healthy(sim.t);
  in.gate_state = GateState::kOpen;
  in.escape_plan_ok = true;
  in.plan_tf_us = sim.t + 2'000'000;
  EXPECT_EQ(sim.step(in), MissionPhase::kGoAround);
  EXPECT_FALSE(sim.s.closed_empty);
  sim.t = in.plan_tf_us;
  in.now_us = in.own_fix_last_us = in.leader_last_update_us = in.gate_last_heard_us = sim.t;
  EXPECT_EQ(sim.step(in), MissionPhase::kObserve);
  sim.t += 10'000;
  in = healthy(sim.t);
  EXPECT_EQ(sim.step(in), MissionPhase::kArmGate);
  EXPECT_EQ(sim.last.gate, GateCommand::kArm);
  sim.t += 10'000;
  in = healthy(sim.t);
  in.gate_state = GateState::kArmed;
  EXPECT_EQ(sim.step(in), MissionPhase::kObserve);
  sim.t += sim.cfg.reobserve_min_us + 10'000;
  in = healthy(sim.t);
  in.gate_state = GateState::kArmed;
  in.horizon_found = true;
  EXPECT_EQ(sim.step(in), MissionPhase::kApproach);
  EXPECT_EQ(sim.s.attempt, 2);
  EXPECT_EQ(sim.s.cause, AbortCause::kNone);
}

// The gate does not open again (it senses a load: the bar still on a rim, or it refuses): after
// reopen_timeout_us the mission aborts where the go-around left it, clear of the bar, holding;
// never a release, never a ramp-down.
TEST(Mission, ClosedEmptyThatDoesNotReopenAbortsClearOfTheBar) {
  Sim sim;
  sim.cfg.max_attempts = 3;
  to_approach(sim);
  const airdock::micros_t tf = sim.t + 1'000'000;
  MissionInputs in = closed_inputs(sim.t, tf, 3, 0);
  sim.step(in);
  sim.t += 20'000;
  in = closed_inputs(sim.t, tf, 4, 0);
  sim.step(in);
  sim.t += 500'000;
  in = closed_inputs(sim.t, tf, 30, 0);
  in.hang_check_sink_m = 0.2;
  in.gate_empty_frames = 5;
  EXPECT_EQ(sim.step(in), MissionPhase::kMissed);
  const airdock::micros_t t_empty = sim.t;
  in.escape_plan_ok = true;
  in.plan_tf_us = sim.t + 1'000'000;
  for (int k = 0; k < 100 && sim.s.phase != MissionPhase::kAbort; ++k) {
    sim.t += 100'000;
    in.now_us = in.own_fix_last_us = in.leader_last_update_us = in.gate_last_heard_us = sim.t;
    in.gate_empty_frames = 0;  // the gate never reports closed empty
    in.horizon_found = true;   // no approach with a closed gate
    sim.step(in);
    ASSERT_NE(sim.last.gate, GateCommand::kRelease);
    ASSERT_NE(sim.last.gate, GateCommand::kReopenEmpty);
    ASSERT_NE(sim.s.phase, MissionPhase::kApproach);
    ASSERT_NE(sim.s.phase, MissionPhase::kRampDown);
  }
  EXPECT_EQ(sim.s.phase, MissionPhase::kAbort);
  EXPECT_EQ(sim.s.cause, AbortCause::kGateReopenFailed);
  EXPECT_GT(sim.t - t_empty, sim.cfg.reopen_timeout_us);
  EXPECT_EQ(sim.s.failsafe, FailsafeAction::kHoldOwnEstimate);
  EXPECT_EQ(sim.last.control, ControlMode::kHold);
}

// The hanging load wins over a sink (a bar that crossed the channel and now carries the
// weight); neither within hang_check_us keeps the gate closed and carries the weight.
TEST(Mission, HangCheckHangingWinsAndNoVerdictIsAttachedHover) {
  {
    Sim sim;
    to_approach(sim);
    const airdock::micros_t tf = sim.t + 1'000'000;
    sim.step(closed_inputs(sim.t, tf, 3, 0));
    sim.t += 400'000;
    MissionInputs in = closed_inputs(sim.t, tf, 20, 3);
    in.hang_check_sink_m = 0.2;
    EXPECT_EQ(sim.step(in), MissionPhase::kRampDown);
    EXPECT_FALSE(sim.s.closed_empty);
  }
  {
    Sim sim;
    to_approach(sim);
    const airdock::micros_t tf = sim.t + 1'000'000;
    MissionInputs in = closed_inputs(sim.t, tf, 3, 0);
    sim.step(in);
    for (int k = 0; k < 20 && sim.s.phase == MissionPhase::kCaptured; ++k) {
      sim.t += 100'000;
      in = closed_inputs(sim.t, tf, 3 + k, k % 3);  // flickering: never 3 in a row
      in.hang_check_sink_m = 0.04;
      sim.step(in);
      ASSERT_NE(sim.last.gate, GateCommand::kReopenEmpty);
    }
    EXPECT_EQ(sim.s.phase, MissionPhase::kAbort);
    EXPECT_EQ(sim.s.cause, AbortCause::kLoadNotOnBar);
    EXPECT_EQ(sim.last.control, ControlMode::kAttachedHover);
    EXPECT_TRUE(sim.s.gate_closed);
  }
}

TEST(Mission, MissGoAroundAndBoundedRetries) {
  Sim sim;
  sim.cfg.max_attempts = 2;
  to_approach(sim);
  for (int attempt = 1; attempt <= 2; ++attempt) {
    EXPECT_EQ(sim.s.attempt, attempt);
    const airdock::micros_t tf = sim.t + 5'000'000;
    sim.t = tf + sim.cfg.capture_grace_us + 1;
    EXPECT_EQ(sim.step(approach_inputs(sim.t, tf)), MissionPhase::kMissed);
    EXPECT_TRUE(sim.last.plan_escape);
    sim.t += 10'000;
    MissionInputs in = healthy(sim.t);
    in.gate_state = GateState::kArmed;
    in.escape_plan_ok = true;
    in.plan_tf_us = sim.t + 3'000'000;
    EXPECT_EQ(sim.step(in), MissionPhase::kGoAround);
    EXPECT_EQ(sim.last.control, ControlMode::kEscape);
    sim.t += 3'000'000;
    in = healthy(sim.t);
    in.gate_state = GateState::kArmed;
    in.escape_plan_ok = true;
    in.plan_tf_us = sim.t;
    const MissionPhase next = sim.step(in);
    if (attempt == 1) {
      EXPECT_EQ(next, MissionPhase::kObserve);  // re-observe
      sim.t += sim.cfg.observe_min_us + 10'000;
      in = healthy(sim.t);
      in.gate_state = GateState::kArmed;
      in.horizon_found = true;
      sim.step(in);  // may need one step to pass observe_min
      if (sim.s.phase != MissionPhase::kApproach) {
        sim.t += 10'000;
        in.now_us = sim.t;
        sim.step(in);
      }
      EXPECT_EQ(sim.s.phase, MissionPhase::kApproach);
    } else {
      EXPECT_EQ(next, MissionPhase::kAbort);
      EXPECT_EQ(sim.s.cause, AbortCause::kRetriesExhausted);
      EXPECT_EQ(sim.last.control, ControlMode::kHold);
      EXPECT_EQ(sim.last.gate, GateCommand::kDisarmGate);
    }
  }
}

// An approach plan that expires (no valid replan: e.g. a leader estimate that jumped) is a miss:
// go around and retry, never an abort next to the bar.
TEST(Mission, ExpiredApproachPlanGoesAroundInsteadOfAborting) {
  Sim sim;
  to_approach(sim);
  sim.t += 100'000;
  MissionInputs in = approach_inputs(sim.t, sim.t + 5'000'000);
  in.plan_valid = false;
  EXPECT_EQ(sim.step(in), MissionPhase::kMissed);
  EXPECT_EQ(sim.s.cause, AbortCause::kNone);
  EXPECT_TRUE(sim.last.plan_escape);
  EXPECT_NE(sim.last.control, ControlMode::kTrack);
  sim.t += 10'000;
  in = healthy(sim.t);
  in.gate_state = GateState::kArmed;
  in.escape_plan_ok = true;
  in.plan_tf_us = sim.t + 3'000'000;
  EXPECT_EQ(sim.step(in), MissionPhase::kGoAround);
}

// A rise held down without a gate contact (the bar on a rim) is a miss at once, long before the
// rise's end; after a contact it is not (the gate is closing on a bar it felt).
TEST(Mission, BlockedRiseWithoutContactIsAMissAtOnce) {
  for (const bool touched : {false, true}) {
    Sim sim;
    to_approach(sim);
    const airdock::micros_t tf = sim.t + 3'000'000;
    sim.t = tf - 400'000;
    MissionInputs in = approach_inputs(sim.t, tf);
    if (touched) in.gate_events = kGateEvContact;
    EXPECT_EQ(sim.step(in), MissionPhase::kApproach);
    sim.t += 10'000;
    in = approach_inputs(sim.t, tf);
    in.rise_blocked = true;
    EXPECT_EQ(sim.step(in), touched ? MissionPhase::kApproach : MissionPhase::kMissed) << touched;
  }
}

// Without a contact the miss is declared at the end of the plan's rise + miss_margin; with a
// contact (or the gate closing) the gate gets capture_grace after the rise's end to close.
TEST(Mission, MissIsRecognisedAtTheRiseEndWithoutContact) {
  for (const bool touched : {false, true}) {
    Sim sim;
    sim.cfg.capture_grace_us = 800'000;
    to_approach(sim);
    const airdock::micros_t tf = sim.t + 3'000'000;
    const airdock::micros_t rise_end = tf + 300'000;
    auto in_at = [&](airdock::micros_t t) {
      MissionInputs in = approach_inputs(t, tf);
      in.plan_rise_end_us = rise_end;
      return in;
    };
    if (touched) {
      sim.t = tf - 50'000;
      MissionInputs in = in_at(sim.t);
      in.gate_events = kGateEvContact;
      EXPECT_EQ(sim.step(in), MissionPhase::kApproach);
    }
    sim.t = rise_end + sim.cfg.miss_margin_us;
    EXPECT_EQ(sim.step(in_at(sim.t)), MissionPhase::kApproach) << touched;
    sim.t += 10'000;
    EXPECT_EQ(sim.step(in_at(sim.t)), touched ? MissionPhase::kApproach : MissionPhase::kMissed)
        << touched;
    if (touched) {
      sim.t = rise_end + sim.cfg.capture_grace_us + 10'000;
      EXPECT_EQ(sim.step(in_at(sim.t)), MissionPhase::kMissed);
    }
  }
  // A contact of an earlier attempt does not extend this one's wait; the gate closing does.
  Sim sim;
  sim.cfg.capture_grace_us = 800'000;
  to_approach(sim);
  sim.s.contact = true;
  const airdock::micros_t tf = sim.t + 3'000'000;
  sim.t = tf + sim.cfg.miss_margin_us + 10'000;
  MissionInputs in = approach_inputs(sim.t, tf);
  in.gate_state = GateState::kClosing;
  EXPECT_EQ(sim.step(in), MissionPhase::kApproach);
  EXPECT_TRUE(sim.s.attempt_contact);
}

// Retries re-observe for reobserve_min_us only (the leader estimate kept running), so a retry
// fits in the mission's time.
TEST(Mission, RetryReobservesShortly) {
  Sim sim;
  sim.cfg.observe_min_us = 10'000'000;
  sim.cfg.reobserve_min_us = 1'000'000;
  to_approach(sim);
  const airdock::micros_t tf = sim.t + 5'000'000;
  sim.t = tf + sim.cfg.capture_grace_us + sim.cfg.miss_margin_us + 1;
  EXPECT_EQ(sim.step(approach_inputs(sim.t, tf)), MissionPhase::kMissed);
  sim.t += 10'000;
  MissionInputs in = healthy(sim.t);
  in.gate_state = GateState::kArmed;
  in.escape_plan_ok = true;
  in.plan_tf_us = sim.t + 3'000'000;
  EXPECT_EQ(sim.step(in), MissionPhase::kGoAround);
  sim.t += 3'000'000;
  in = healthy(sim.t);
  in.gate_state = GateState::kArmed;
  in.escape_plan_ok = true;
  in.plan_tf_us = sim.t;
  EXPECT_EQ(sim.step(in), MissionPhase::kObserve);
  const airdock::micros_t t_obs = sim.t;
  in = healthy(sim.t + 500'000);
  in.gate_state = GateState::kArmed;
  in.horizon_found = true;
  sim.t = in.now_us;
  EXPECT_EQ(sim.step(in), MissionPhase::kObserve);  // not before reobserve_min
  EXPECT_FALSE(sim.last.run_horizon_search);
  sim.t = t_obs + sim.cfg.reobserve_min_us;
  in = healthy(sim.t);
  in.gate_state = GateState::kArmed;
  in.horizon_found = true;
  EXPECT_EQ(sim.step(in), MissionPhase::kApproach);
  EXPECT_EQ(sim.s.attempt, 2);
  EXPECT_FALSE(sim.s.attempt_contact);
}

// Preflight: a tag seen a few seconds ago is enough while the leader estimate is live (a moving
// leader can leave the camera's view before the hand-over), not when it is not.
TEST(Mission, PreflightAcceptsAnOlderTagSightingWhileTheLeaderIsTracked) {
  for (const bool leader_live : {true, false}) {
    Sim sim;
    MissionInputs in = healthy(5'000'000);
    in.tag_last_seen_us = 5'000'000 - 3'000'000;  // 3 s ago: older than tag_recent_us
    if (!leader_live) in.leader_last_update_us = 5'000'000 - 3'000'000;
    EXPECT_EQ(sim.step(in), leader_live ? MissionPhase::kArmGate : MissionPhase::kPreflight);
    // Never a sighting older than tag_seen_max_age_us.
    Sim old;
    in = healthy(20'000'000);
    in.tag_last_seen_us = 20'000'000 - sim.cfg.tag_seen_max_age_us - 1;
    EXPECT_EQ(old.step(in), MissionPhase::kPreflight);
  }
}

// Engagement (issue 14): preflight reports when every check but the mode passes; only then,
// and only while the companion engages, does it hold (the stream the mode switch needs is made
// of stack outputs); without the engagement nothing is commanded.
TEST(Mission, PreflightHoldsOnlyWhileEngagingAfterItsChecksPassed) {
  Sim sim;
  MissionInputs in = healthy(1'000'000);
  in.offboard_active = false;
  in.gate_self_test_ok = false;  // one check failing
  in.engage_requested = true;
  EXPECT_EQ(sim.step(in), MissionPhase::kPreflight);
  EXPECT_FALSE(sim.s.preflight_ok);
  EXPECT_EQ(sim.last.control, ControlMode::kIdle);
  in.gate_self_test_ok = true;
  in.engage_requested = false;
  EXPECT_EQ(sim.step(in), MissionPhase::kPreflight);
  EXPECT_TRUE(sim.s.preflight_ok);
  EXPECT_EQ(sim.last.control, ControlMode::kIdle);  // not engaging: leave the autopilot alone
  in.engage_requested = true;
  EXPECT_EQ(sim.step(in), MissionPhase::kPreflight);
  EXPECT_EQ(sim.last.control, ControlMode::kHold);
  in.rtk_fixed = false;  // a check failing again stops the hold (and so the stream)
  EXPECT_EQ(sim.step(in), MissionPhase::kPreflight);
  EXPECT_FALSE(sim.s.preflight_ok);
  EXPECT_EQ(sim.last.control, ControlMode::kIdle);
  in.rtk_fixed = true;
  in.offboard_active = true;  // the autopilot shows the mode: preflight passed
  EXPECT_EQ(sim.step(in), MissionPhase::kArmGate);
  EXPECT_FALSE(sim.s.preflight_ok);
}

struct AbortCase {
  const char* name;
  void (*mutate)(MissionInputs&);
  AbortCause cause;
  FailsafeAction action;  // the failsafe table's action in kApproach
};

// Every fault during the approach, with the failsafe table's action (failsafe.hpp): the own
// estimate's faults and a takeover hand over (no setpoints, needs operator start), the leader's
// divergence holds, the others go around (drop clear of the bar first; the next phase judges
// the fault again).
TEST(Mission, EveryFaultDuringTheApproach) {
  using A = FailsafeAction;
  const AbortCase cases[] = {
      {"leader lost", [](MissionInputs& in) { in.leader_last_update_us -= 2'000'000; },
       AbortCause::kLeaderLost, A::kGoAround},
      {"leader diverged", [](MissionInputs& in) { in.leader_diverged = true; },
       AbortCause::kLeaderDiverged, A::kHoldOwnEstimate},
      {"gate fault", [](MissionInputs& in) { in.gate_events = kGateEvFault; },
       AbortCause::kGateFault, A::kGoAround},
      {"gate fault state", [](MissionInputs& in) { in.gate_state = GateState::kFault; },
       AbortCause::kGateFault, A::kGoAround},
      {"gate silent", [](MissionInputs& in) { in.gate_last_heard_us -= 1'000'000; },
       AbortCause::kGateSilent, A::kGoAround},
      {"own fix float", [](MissionInputs& in) { in.rtk_fixed = false; }, AbortCause::kOwnFixFloat,
       A::kGoAround},
      {"own fix stale", [](MissionInputs& in) { in.own_fix_last_us -= 2'000'000; },
       AbortCause::kOwnFixLost, A::kHandOver},
      {"imu stale", [](MissionInputs& in) { in.imu_last_us = in.now_us - 300'000; },
       AbortCause::kImuStale, A::kHandOver},
      {"own estimate diverged", [](MissionInputs& in) { in.own_estimate_diverged = true; },
       AbortCause::kOwnEstimateDiverged, A::kHandOver},
      {"geofence", [](MissionInputs& in) { in.geofence_breach = true; }, AbortCause::kGeofence,
       A::kGoAround},
      {"pilot", [](MissionInputs& in) { in.offboard_active = false; }, AbortCause::kPilotTakeover,
       A::kHandOver},
      {"link lost", [](MissionInputs& in) { in.autopilot_last_us = in.now_us - 4'000'000; },
       AbortCause::kAutopilotLinkLost, A::kHandOver},
      {"battery critical", [](MissionInputs& in) { in.battery = BatteryState::kCritical; },
       AbortCause::kBatteryCritical, A::kGoAround},
  };
  for (const AbortCase& c : cases) {
    Sim sim;
    to_approach(sim);
    sim.t += 100'000;
    MissionInputs in = approach_inputs(sim.t, sim.t + 5'000'000);
    c.mutate(in);
    const MissionPhase ph = sim.step(in);
    EXPECT_NE(sim.last.control, ControlMode::kTrack) << c.name;
    if (c.action == A::kGoAround) {
      EXPECT_EQ(ph, MissionPhase::kMissed) << c.name;
      EXPECT_TRUE(sim.last.plan_escape) << c.name;
      EXPECT_EQ(abort_cause_of(sim.s.failsafe_trigger), c.cause) << c.name;
      continue;
    }
    EXPECT_EQ(ph, MissionPhase::kAbort) << c.name;
    EXPECT_EQ(sim.s.cause, c.cause) << c.name;
    EXPECT_EQ(sim.s.failsafe, c.action) << c.name;
    if (c.action == A::kHandOver) {
      EXPECT_EQ(sim.last.control, ControlMode::kIdle) << c.name;
      EXPECT_TRUE(sim.s.needs_operator_start) << c.name;
      // Hold mode is requested only while offboard is ours and the link is up.
      const bool can_ask = in.offboard_active && c.cause != AbortCause::kAutopilotLinkLost;
      EXPECT_EQ(sim.last.autopilot, can_ask ? AutopilotRequest::kHold : AutopilotRequest::kNone)
          << c.name;
    } else {
      EXPECT_EQ(sim.last.control, ControlMode::kHold) << c.name;
      EXPECT_FALSE(sim.s.needs_operator_start) << c.name;
    }
    // Abort is terminal; a hand-over never streams again, even with everything healthy.
    sim.t += 100'000;
    EXPECT_EQ(sim.step(approach_inputs(sim.t, sim.t + 5'000'000)), MissionPhase::kAbort);
    if (c.action == A::kHandOver) {
      EXPECT_EQ(sim.last.control, ControlMode::kIdle) << c.name;
    }
  }
}

TEST(Mission, PreflightArmAndObserveAborts) {
  {  // not ready: stays in preflight, then times out
    Sim sim;
    MissionInputs in = healthy(0);
    in.gate_config_hash_ok = false;
    EXPECT_EQ(sim.step(in), MissionPhase::kPreflight);
    in.now_us = sim.cfg.preflight_timeout_us + 1;
    EXPECT_EQ(sim.step(in), MissionPhase::kAbort);
    EXPECT_EQ(sim.s.cause, AbortCause::kPreflightTimeout);
  }
  for (auto missing : {0, 1, 2, 3}) {  // each preflight condition is required
    Sim sim;
    MissionInputs in = healthy(0);
    if (missing == 0) in.rtk_fixed = false;
    if (missing == 1) in.tag_last_seen_us = INT64_MIN;
    if (missing == 2) in.gate_self_test_ok = false;
    if (missing == 3) in.offboard_active = false;
    EXPECT_EQ(sim.step(in), MissionPhase::kPreflight) << missing;
  }
  {  // ARM rejected
    Sim sim;
    sim.step(healthy(0));
    MissionInputs in = healthy(10'000);
    in.gate_events = kGateEvArmRejected;
    EXPECT_EQ(sim.step(in), MissionPhase::kAbort);
    EXPECT_EQ(sim.s.cause, AbortCause::kArmRejected);
  }
  {  // the repeat of an executed ARM is rejected in the step its ACK arrives: armed wins
    Sim sim;
    sim.step(healthy(0));
    MissionInputs in = healthy(10'000);
    in.gate_events = kGateEvArmRejected | kGateEvArmAck;
    EXPECT_EQ(sim.step(in), MissionPhase::kObserve);
    Sim sim2;
    sim2.step(healthy(0));
    in.gate_events = kGateEvArmRejected;
    in.gate_state = GateState::kArmed;
    EXPECT_EQ(sim2.step(in), MissionPhase::kObserve);
  }
  {  // ARM never acknowledged
    Sim sim;
    sim.step(healthy(0));
    EXPECT_EQ(sim.step(healthy(sim.cfg.arm_timeout_us + 1)), MissionPhase::kAbort);
    EXPECT_EQ(sim.s.cause, AbortCause::kArmTimeout);
  }
  {  // no horizon found in time
    Sim sim;
    sim.step(healthy(0));
    MissionInputs in = healthy(10'000);
    in.gate_state = GateState::kArmed;
    sim.step(in);
    in.now_us = in.own_fix_last_us = in.leader_last_update_us = in.gate_last_heard_us =
        10'000 + sim.cfg.observe_max_us + 1;
    EXPECT_EQ(sim.step(in), MissionPhase::kAbort);
    EXPECT_EQ(sim.s.cause, AbortCause::kNoFeasiblePlan);
  }
  {  // latch never confirmed
    Sim sim;
    to_approach(sim);
    MissionInputs in = approach_inputs(sim.t, sim.t + 1'000'000);
    in.gate_state = GateState::kClosed;
    EXPECT_EQ(sim.step(in), MissionPhase::kCaptured);
    in.now_us = in.own_fix_last_us = in.leader_last_update_us = in.gate_last_heard_us =
        sim.t + sim.cfg.latch_timeout_us + 1;
    EXPECT_EQ(sim.step(in), MissionPhase::kAbort);
    EXPECT_EQ(sim.s.cause, AbortCause::kLatchTimeout);
    EXPECT_EQ(sim.last.gate, GateCommand::kNone);  // never release, never disarm a closed gate
    // The bar is in the closed gate: no position hold against it, level on own thrust.
    EXPECT_EQ(sim.s.failsafe, FailsafeAction::kAttachedHover);
    EXPECT_EQ(sim.last.control, ControlMode::kAttachedHover);
    EXPECT_DOUBLE_EQ(sim.last.thrust_scale, sim.cfg.attached_hover_scale);
    EXPECT_FALSE(sim.s.needs_operator_start);
  }
  {  // the load slips during the ramp
    Sim sim;
    to_approach(sim);
    MissionInputs in = closed_inputs(sim.t, sim.t + 1'000'000, 3, 3);
    sim.step(in);
    sim.step(in);
    EXPECT_EQ(sim.s.phase, MissionPhase::kRampDown);
    in.gate_events = 0;
    const airdock::micros_t t_ramp = in.now_us;
    // Half way down the ramp the follower sinks: thrust back up from where the ramp was.
    in.now_us = in.own_fix_last_us = in.leader_last_update_us = in.gate_last_heard_us =
        t_ramp + sim.cfg.ramp_us / 2;
    sim.step(in);
    EXPECT_EQ(sim.s.phase, MissionPhase::kRampDown);
    const double ramp_scale = sim.last.thrust_scale;
    EXPECT_LT(ramp_scale, 1.0);
    // The sink test alone, while the gauge keeps reporting the hanging load (the own estimate
    // drifting on the bar): the bar carries the follower, the ramp goes on.
    in.load_slipping = true;
    in.gate_hanging_frames = 40;
    EXPECT_EQ(sim.step(in), MissionPhase::kRampDown);
    // The gauge loses the hanging load as well (the bar leaves the gate's hold): a slip.
    in.gate_hanging_frames = 0;
    in.hanging_load = HangingLoad::kNo;
    EXPECT_EQ(sim.step(in), MissionPhase::kAbort);
    EXPECT_EQ(sim.s.cause, AbortCause::kLoadNotOnBar);
    EXPECT_EQ(sim.last.control, ControlMode::kAttachedHover);
    EXPECT_NEAR(sim.last.thrust_scale, ramp_scale, 1e-9);  // no step in thrust
    in.now_us += sim.cfg.ramp_us / 2;
    in.own_fix_last_us = in.leader_last_update_us = in.gate_last_heard_us = in.now_us;
    sim.step(in);
    EXPECT_GT(sim.last.thrust_scale, ramp_scale);
    EXPECT_LT(sim.last.thrust_scale, sim.cfg.attached_hover_scale);
    in.now_us += sim.cfg.ramp_us;
    in.own_fix_last_us = in.leader_last_update_us = in.gate_last_heard_us = in.now_us;
    sim.step(in);
    EXPECT_DOUBLE_EQ(sim.last.thrust_scale, sim.cfg.attached_hover_scale);
    EXPECT_EQ(sim.last.control, ControlMode::kAttachedHover);
  }
}

TEST(Mission, InvariantsOverRandomInputSequences) {
  // Random inputs (biased towards progress): never kRelease; never disarm a closed gate; track
  // or escape only with a valid (or just adopted) plan; outputs match the phase.
  test::Rng rng(77);
  for (int run = 0; run < 300; ++run) {
    Sim sim;
    airdock::micros_t t = 0;
    bool closed_seen = false;
    for (int k = 0; k < 400; ++k) {
      t += static_cast<airdock::micros_t>(rng.uni(1'000, 400'000));
      MissionInputs in = healthy(t);
      auto p = [&](double prob) { return rng.uni(0, 1) < prob; };
      in.offboard_active = !p(0.003);
      in.rtk_fixed = !p(0.003);
      in.geofence_breach = p(0.002);
      in.leader_diverged = p(0.002);
      if (p(0.01)) in.leader_last_update_us = t - 3'000'000;
      if (p(0.005)) in.gate_last_heard_us = t - 3'000'000;
      in.horizon_found = p(0.5);
      in.plan_valid = p(0.95);
      in.plan_tf_us = t + static_cast<airdock::micros_t>(rng.uni(-2e6, 8e6));
      in.escape_plan_ok = p(0.9);
      const int g = static_cast<int>(rng.uni(0, 8));
      in.gate_state = static_cast<GateState>(g);
      if (p(0.1)) in.gate_state = GateState::kArmed;
      in.gate_events = static_cast<std::uint8_t>(rng.uni(0, 64)) & (p(0.2) ? 0x3F : 0x10);
      in.load_on_bar = p(0.7);
      in.load_slipping = p(0.02);
      in.gate_latch_frames = static_cast<int>(rng.uni(0, 5));
      in.gate_hanging_frames = p(0.3) ? static_cast<int>(rng.uni(0, 5)) : 0;
      in.gate_empty_frames = p(0.3) ? static_cast<int>(rng.uni(0, 5)) : 0;
      in.hanging_load = static_cast<HangingLoad>(static_cast<int>(rng.uni(0, 3)));
      in.hang_check_sink_m = p(0.2) ? rng.uni(0.0, 0.3) : 0.0;
      const MissionStep r = mission_step(sim.s, in, sim.cfg);
      closed_seen = closed_seen || r.state.gate_closed;
      ASSERT_NE(r.out.gate, GateCommand::kRelease);
      // The ramp-down begins only on the latch and the hanging load from repeated status.
      if (r.state.phase == MissionPhase::kRampDown && sim.s.phase != MissionPhase::kRampDown) {
        ASSERT_GE(in.gate_latch_frames, sim.cfg.status_confirm_frames);
        ASSERT_GE(in.gate_hanging_frames, sim.cfg.status_confirm_frames);
      }
      // The reopen only for a close recognised as empty, never with a hanging load reported.
      if (r.out.gate == GateCommand::kReopenEmpty) {
        ASSERT_TRUE(r.state.closed_empty);
        ASSERT_FALSE(r.state.gate_closed);
        ASSERT_EQ(in.gate_hanging_frames, 0);
        ASSERT_NE(in.hanging_load, HangingLoad::kYes);
      }
      if (r.state.gate_closed) {
        ASSERT_NE(r.out.gate, GateCommand::kDisarmGate);
      }
      if (r.out.control == ControlMode::kTrack) {
        ASSERT_TRUE(in.plan_valid || r.out.start_approach);
      }
      if (r.out.control == ControlMode::kEscape) {
        ASSERT_TRUE(in.escape_plan_ok);
      }
      if (r.state.phase == MissionPhase::kAbort) {
        ASSERT_NE(r.state.cause, AbortCause::kNone);
        ASSERT_TRUE(r.out.control == ControlMode::kHold || r.out.control == ControlMode::kIdle ||
                    (r.out.control == ControlMode::kAttachedHover && r.state.gate_closed));
      }
      // A hand-over is latched: nothing streams after it, whatever comes back.
      if (sim.s.needs_operator_start) {
        ASSERT_TRUE(r.state.needs_operator_start);
        ASSERT_EQ(r.out.control, ControlMode::kIdle);
      }
      // Attached, no abort holds position (it would pull against the bar).
      if (r.state.phase == MissionPhase::kAbort && (r.state.cause == AbortCause::kLatchTimeout ||
                                                    r.state.cause == AbortCause::kLoadNotOnBar)) {
        ASSERT_TRUE(r.out.control == ControlMode::kAttachedHover ||
                    r.out.control == ControlMode::kIdle);
      }
      if (!in.offboard_active && r.state.phase != MissionPhase::kDocked) {
        ASSERT_TRUE(r.out.control == ControlMode::kIdle || r.out.control == ControlMode::kHold);
      }
      ASSERT_GE(r.out.thrust_scale, sim.cfg.ramp_end_scale - 1e-12);
      ASSERT_LE(r.out.thrust_scale, 1.0);
      ASSERT_LE(r.state.attempt, sim.cfg.max_attempts);
      sim.s = r.state;
    }
    (void)closed_seen;
  }
}

// The commit gate in every mode: a refused search keeps the mission observing (the follower
// holds, the search goes on) with the refusal's cause, and commits as soon as a search passes;
// an observation that never commits ends at observe_max with the cause: uncertain_at_tf for the
// commit gate's refusals, no_feasible_plan for the planner's. An RTK float while observing is
// not an abort any more (the gate refuses the approach instead).
TEST(Mission, ObservationWaitsForTheCommitGateThenRefusesWithItsCause) {
  struct Case {
    PlanRefusal refusal;
    AbortCause cause;
  };
  for (const Case c : {Case{PlanRefusal::kOwnUncertain, AbortCause::kUncertainAtTf},
                       Case{PlanRefusal::kLeaderUncertain, AbortCause::kUncertainAtTf},
                       Case{PlanRefusal::kTiltMargin, AbortCause::kNoFeasiblePlan}}) {
    for (const bool commits : {true, false}) {
      Sim sim;
      sim.cfg.observe_min_us = 10'000'000;  // the paper's fixed 10 s window
      sim.cfg.observe_max_us = 20'000'000;
      MissionInputs in = healthy(sim.t);
      sim.step(in);
      sim.t += 10'000;
      in = healthy(sim.t);
      in.gate_state = GateState::kArmed;
      ASSERT_EQ(sim.step(in), MissionPhase::kObserve);
      const airdock::micros_t t_obs = sim.t;
      // 15 s of refusals, past the fixed window: still observing, holding, searching.
      for (sim.t = t_obs + 100'000; sim.t < t_obs + 15'000'000; sim.t += 100'000) {
        in = healthy(sim.t);
        in.gate_state = GateState::kArmed;
        in.refusal = c.refusal;
        in.rtk_fixed = c.refusal != PlanRefusal::kOwnUncertain;  // own: the fix is float
        ASSERT_EQ(sim.step(in), MissionPhase::kObserve) << to_string(c.refusal);
        EXPECT_EQ(sim.last.control, ControlMode::kHold);
        EXPECT_EQ(sim.last.run_horizon_search, sim.t - t_obs >= sim.cfg.observe_min_us);
      }
      EXPECT_EQ(sim.s.refusal, c.refusal);
      if (commits) {
        in = healthy(sim.t);
        in.gate_state = GateState::kArmed;
        in.horizon_found = true;
        EXPECT_EQ(sim.step(in), MissionPhase::kApproach);
        EXPECT_TRUE(sim.last.start_approach);
        EXPECT_EQ(sim.s.refusal, PlanRefusal::kNone);
        continue;
      }
      for (; sim.t <= t_obs + sim.cfg.observe_max_us + 100'000; sim.t += 100'000) {
        in = healthy(sim.t);
        in.gate_state = GateState::kArmed;
        in.refusal = c.refusal;
        sim.step(in);
      }
      EXPECT_EQ(sim.s.phase, MissionPhase::kAbort);
      EXPECT_EQ(sim.s.cause, c.cause) << to_string(c.refusal);
      EXPECT_EQ(sim.s.refusal, c.refusal);
      EXPECT_EQ(sim.s.failsafe, FailsafeAction::kHoldOwnEstimate);
    }
  }
}

}  // namespace
}  // namespace airdock::core

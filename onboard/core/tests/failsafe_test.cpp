// SPDX-License-Identifier: MIT
// Failsafe table: one test per trigger (its detection time, and its action in every phase as
// docs/failsafe.md states it), then the decision over several triggers.
#include "airdock/core/failsafe.hpp"

#include <gtest/gtest.h>

#include <string>

namespace airdock::core {
namespace {

constexpr airdock::micros_t kNow = 100'000'000;

// Signals of a healthy, engaged vehicle at kNow: every stream heard just now.
FailsafeSignals healthy() {
  FailsafeSignals s;
  s.now_us = kNow;
  s.offboard_active = true;
  s.autopilot_last_us = kNow;
  s.rtk_fixed = true;
  s.own_fix_last_us = kNow;
  s.imu_last_us = kNow;
  s.leader_gnss_last_us = kNow;
  s.camera_last_us = kNow;
  s.gate_last_us = kNow;
  s.battery = BatteryState::kOk;
  return s;
}

FailsafeAction parse(char c) {
  switch (c) {
    case 'C':
      return FailsafeAction::kContinue;
    case 'R':
      return FailsafeAction::kRefuseStart;
    case 'G':
      return FailsafeAction::kGoAround;
    case 'H':
      return FailsafeAction::kHoldOwnEstimate;
    case 'A':
      return FailsafeAction::kAttachedHover;
    case 'O':
      return FailsafeAction::kHandOver;
    case 'L':
      return FailsafeAction::kLand;
    default:
      ADD_FAILURE() << "bad action letter " << c;
      return FailsafeAction::kCount;
  }
}

// The row as docs/failsafe.md has it, one letter per phase in MissionPhase order: preflight,
// arm_gate, observe, approach, captured, ramp_down, docked, missed, go_around, abort.
void expect_row(FailsafeTrigger t, const std::string& row) {
  ASSERT_EQ(row.size(), static_cast<std::size_t>(MissionPhase::kCount)) << to_string(t);
  for (std::size_t i = 0; i < row.size(); ++i) {
    const auto p = static_cast<MissionPhase>(i);
    EXPECT_EQ(failsafe_action(t, p), parse(row[i]))
        << to_string(t) << " in " << to_string(p) << ": got " << to_string(failsafe_action(t, p));
  }
}

// Only trigger t fires for the mutated signals, and healthy signals fire nothing.
void expect_only(const FailsafeSignals& s, FailsafeTrigger t) {
  const FailsafeSet f = failsafe_triggers(s, FailsafeConfig{});
  EXPECT_TRUE(has_trigger(f, t)) << to_string(t);
  EXPECT_EQ(f.count(), 1u) << to_string(t) << ": " << f.to_string();
}

// A stream silent for exactly its timeout has not fired; one microsecond more has.
template <typename Set>
void expect_detection_time(FailsafeTrigger t, airdock::micros_t timeout, Set set_last) {
  FailsafeSignals s = healthy();
  set_last(s, kNow - timeout);
  EXPECT_FALSE(has_trigger(failsafe_triggers(s, FailsafeConfig{}), t)) << to_string(t);
  set_last(s, kNow - timeout - 1);
  expect_only(s, t);
}

const FailsafeConfig kCfg{};

TEST(Failsafe, HealthyFiresNothing) {
  EXPECT_TRUE(failsafe_triggers(healthy(), kCfg).none());
  EXPECT_EQ(failsafe_decide(failsafe_triggers(healthy(), kCfg), MissionPhase::kApproach).action,
            FailsafeAction::kContinue);
}

TEST(Failsafe, AutopilotLinkLost) {
  expect_detection_time(FailsafeTrigger::kAutopilotLinkLost, kCfg.autopilot_timeout_us,
                        [](FailsafeSignals& s, airdock::micros_t t) { s.autopilot_last_us = t; });
  // Never heard: not monitored (preflight needs offboard and an armed vehicle anyway).
  FailsafeSignals s = healthy();
  s.autopilot_last_us = INT64_MIN;
  EXPECT_TRUE(failsafe_triggers(s, kCfg).none());
  expect_row(FailsafeTrigger::kAutopilotLinkLost, "ROOOOOCOOO");
}

TEST(Failsafe, PilotTakeover) {
  FailsafeSignals s = healthy();
  s.offboard_active = false;  // detected on the first step without offboard
  expect_only(s, FailsafeTrigger::kPilotTakeover);
  // Preflight: not yet handed over is normal (its own readiness check waits for offboard).
  expect_row(FailsafeTrigger::kPilotTakeover, "COOOOOCOOO");
}

TEST(Failsafe, OwnFixLost) {
  expect_detection_time(FailsafeTrigger::kOwnFixLost, kCfg.own_fix_timeout_us,
                        [](FailsafeSignals& s, airdock::micros_t t) { s.own_fix_last_us = t; });
  FailsafeSignals s = healthy();
  s.own_fix_last_us = INT64_MIN;  // never had one: lost (monitored always)
  expect_only(s, FailsafeTrigger::kOwnFixLost);
  s.rtk_fixed = false;  // a stale fix is lost, not float
  expect_only(s, FailsafeTrigger::kOwnFixLost);
  // Hand over wherever the own estimate steers; on the bar it is not needed.
  expect_row(FailsafeTrigger::kOwnFixLost, "ROOOCCCOOO");
}

TEST(Failsafe, OwnFixFloat) {
  FailsafeSignals s = healthy();
  s.rtk_fixed = false;  // detected with the first float fix
  expect_only(s, FailsafeTrigger::kOwnFixFloat);
  // Decimetres: good enough to hover and to escape, not to dock.
  expect_row(FailsafeTrigger::kOwnFixFloat, "RCCGCCCCCC");
}

TEST(Failsafe, ImuStale) {
  expect_detection_time(FailsafeTrigger::kImuStale, kCfg.imu_timeout_us,
                        [](FailsafeSignals& s, airdock::micros_t t) { s.imu_last_us = t; });
  FailsafeSignals s = healthy();
  s.imu_last_us = INT64_MIN;  // never heard: not monitored (the EKF has no estimate: no output)
  EXPECT_TRUE(failsafe_triggers(s, kCfg).none());
  expect_row(FailsafeTrigger::kImuStale, "ROOOCCCOOO");
}

TEST(Failsafe, OwnEstimateDiverged) {
  FailsafeSignals s = healthy();
  s.own_estimate_diverged = true;  // the step the EKF re-initialised
  expect_only(s, FailsafeTrigger::kOwnEstimateDiverged);
  expect_row(FailsafeTrigger::kOwnEstimateDiverged, "ROOOCCCOOO");
}

TEST(Failsafe, LeaderLost) {
  FailsafeSignals s = healthy();
  s.leader_lost = true;  // the mission's rule: coast ended + leader_timeout_us
  expect_only(s, FailsafeTrigger::kLeaderLost);
  expect_row(FailsafeTrigger::kLeaderLost, "CCHGCCCCCC");
}

TEST(Failsafe, LeaderDiverged) {
  FailsafeSignals s = healthy();
  s.leader_diverged = true;
  expect_only(s, FailsafeTrigger::kLeaderDiverged);
  // The bar's prediction has just been reset: no escape can be planned relative to it.
  expect_row(FailsafeTrigger::kLeaderDiverged, "CCHHCCCCCC");
}

TEST(Failsafe, LeaderGnssLost) {
  expect_detection_time(FailsafeTrigger::kLeaderGnssLost, kCfg.leader_gnss_timeout_us,
                        [](FailsafeSignals& s, airdock::micros_t t) { s.leader_gnss_last_us = t; });
  // In flight the camera carries the estimate; its quality gates the approach (leader lost).
  expect_row(FailsafeTrigger::kLeaderGnssLost, "RCCCCCCCCC");
}

TEST(Failsafe, CameraLost) {
  expect_detection_time(FailsafeTrigger::kCameraLost, kCfg.camera_timeout_us,
                        [](FailsafeSignals& s, airdock::micros_t t) { s.camera_last_us = t; });
  FailsafeSignals s = healthy();
  s.camera_last_us = INT64_MIN;  // no frame yet: not monitored (preflight needs the tag seen)
  EXPECT_TRUE(failsafe_triggers(s, kCfg).none());
  expect_row(FailsafeTrigger::kCameraLost, "RCHGCCCCCC");
}

TEST(Failsafe, GateSilent) {
  expect_detection_time(FailsafeTrigger::kGateSilent, kCfg.gate_timeout_us,
                        [](FailsafeSignals& s, airdock::micros_t t) { s.gate_last_us = t; });
  FailsafeSignals s = healthy();
  s.gate_last_us = INT64_MIN;  // never heard: silent (monitored always)
  expect_only(s, FailsafeTrigger::kGateSilent);
  expect_row(FailsafeTrigger::kGateSilent, "RHHGCCCCCC");
}

TEST(Failsafe, GateFault) {
  FailsafeSignals s = healthy();
  s.gate_fault = true;
  expect_only(s, FailsafeTrigger::kGateFault);
  // Attached: keep the bar, stop the ramp (the gate may not hold), release nothing.
  expect_row(FailsafeTrigger::kGateFault, "RHHGAACCCC");
}

TEST(Failsafe, LatchNotConfirmed) {
  FailsafeSignals s = healthy();
  s.latch_timed_out = true;  // the mission's rule: CLOSED + latch_timeout_us
  expect_only(s, FailsafeTrigger::kLatchNotConfirmed);
  expect_row(FailsafeTrigger::kLatchNotConfirmed, "CCCCACCCCC");
}

TEST(Failsafe, LoadNotOnBar) {
  FailsafeSignals s = healthy();
  s.load_slipping = true;
  expect_only(s, FailsafeTrigger::kLoadNotOnBar);
  expect_row(FailsafeTrigger::kLoadNotOnBar, "CCCCCACCCC");
}

TEST(Failsafe, Geofence) {
  FailsafeSignals s = healthy();
  s.geofence_breach = true;
  expect_only(s, FailsafeTrigger::kGeofence);
  expect_row(FailsafeTrigger::kGeofence, "ROOGCCCCCO");
}

TEST(Failsafe, BatteryLow) {
  FailsafeSignals s = healthy();
  s.battery = BatteryState::kLow;
  expect_only(s, FailsafeTrigger::kBatteryLow);
  s.battery = BatteryState::kUnknown;  // an autopilot that does not report: nothing
  EXPECT_TRUE(failsafe_triggers(s, kCfg).none());
  // An approach under way finishes (docking is a landing); otherwise the autopilot's own
  // battery failsafe (RTL / land) gets the vehicle.
  expect_row(FailsafeTrigger::kBatteryLow, "ROOCCCCCCO");
}

TEST(Failsafe, BatteryCritical) {
  FailsafeSignals s = healthy();
  s.battery = BatteryState::kCritical;
  expect_only(s, FailsafeTrigger::kBatteryCritical);
  expect_row(FailsafeTrigger::kBatteryCritical, "RLLGCCCCCL");
}

TEST(Failsafe, DecideKeepsTheMostSevereAndNamesItsTrigger) {
  FailsafeSet f;
  set_trigger(f, FailsafeTrigger::kGateSilent);  // approach: go around
  set_trigger(f, FailsafeTrigger::kOwnFixLost);  // approach: hand over
  FailsafeDecision d = failsafe_decide(f, MissionPhase::kApproach);
  EXPECT_EQ(d.action, FailsafeAction::kHandOver);
  EXPECT_EQ(d.trigger, FailsafeTrigger::kOwnFixLost);
  // Attached: the fix does not matter, the gate's silence neither.
  d = failsafe_decide(f, MissionPhase::kRampDown);
  EXPECT_EQ(d.action, FailsafeAction::kContinue);
  EXPECT_EQ(d.trigger, FailsafeTrigger::kCount);
  // A tie keeps the earlier trigger in FailsafeTrigger order.
  FailsafeSet g;
  set_trigger(g, FailsafeTrigger::kGeofence);
  set_trigger(g, FailsafeTrigger::kGateFault);
  d = failsafe_decide(g, MissionPhase::kApproach);
  EXPECT_EQ(d.action, FailsafeAction::kGoAround);
  EXPECT_EQ(d.trigger, FailsafeTrigger::kGateFault);
  // A takeover wins over everything in flight, attached included.
  set_trigger(g, FailsafeTrigger::kPilotTakeover);
  set_trigger(g, FailsafeTrigger::kLoadNotOnBar);
  EXPECT_EQ(failsafe_decide(g, MissionPhase::kRampDown).action, FailsafeAction::kHandOver);
}

TEST(Failsafe, EveryTriggerHasACauseANameAndEveryActionAMessage) {
  for (std::size_t i = 0; i < static_cast<std::size_t>(FailsafeTrigger::kCount); ++i) {
    const auto t = static_cast<FailsafeTrigger>(i);
    EXPECT_NE(abort_cause_of(t), AbortCause::kNone) << i;
    EXPECT_STRNE(to_string(t), "?") << i;
    EXPECT_STRNE(to_string(abort_cause_of(t)), "?") << i;
    // Docked: nothing applies (the vehicle is disarmed on the bar).
    EXPECT_EQ(failsafe_action(t, MissionPhase::kDocked), FailsafeAction::kContinue) << i;
    // kRefuseStart only in preflight; the attached hover only with the bar in the gate.
    for (std::size_t p = 0; p < static_cast<std::size_t>(MissionPhase::kCount); ++p) {
      const auto ph = static_cast<MissionPhase>(p);
      const FailsafeAction a = failsafe_action(t, ph);
      if (a == FailsafeAction::kRefuseStart) {
        EXPECT_EQ(ph, MissionPhase::kPreflight) << i;
      }
      if (a == FailsafeAction::kAttachedHover) {
        EXPECT_TRUE(ph == MissionPhase::kCaptured || ph == MissionPhase::kRampDown) << i;
      }
      if (a == FailsafeAction::kGoAround) {
        EXPECT_EQ(ph, MissionPhase::kApproach) << i;
      }
    }
  }
  EXPECT_STREQ(operator_message(FailsafeAction::kContinue), "");
  for (std::size_t a = 1; a < static_cast<std::size_t>(FailsafeAction::kCount); ++a) {
    EXPECT_STRNE(operator_message(static_cast<FailsafeAction>(a)), "") << a;
    EXPECT_STRNE(to_string(static_cast<FailsafeAction>(a)), "?") << a;
  }
  // Out of range: continue (never a crash).
  EXPECT_EQ(failsafe_action(FailsafeTrigger::kCount, MissionPhase::kApproach),
            FailsafeAction::kContinue);
}

}  // namespace
}  // namespace airdock::core

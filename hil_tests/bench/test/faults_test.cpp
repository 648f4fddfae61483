// SPDX-License-Identifier: MIT
// The fault timeline (faults.hpp), its YAML syntax, and each fault injected into a whole trial
// (geometric camera, fast): the trial's counters show the fault acted.
#include "airdock/bench/faults.hpp"

#include <gtest/gtest.h>

#include "airdock/bench/fault_injection.hpp"
#include "airdock/bench/scenario.hpp"
#include "airdock/bench/trial.hpp"
#include "gate/host_hal.hpp"

namespace airdock::bench {
namespace {

using core::MissionPhase;

TEST(FaultTimeline, TimeWindowsPhasesAndReceivers) {
  Fault a;  // follower outage 2-3 s
  a.kind = FaultKind::kGnssOutage;
  a.receiver = Receiver::kFollower;
  a.at_s = 2.0;
  a.duration_s = 1.0;
  Fault b;  // camera blackout from 0.5 s into the approach, to the end
  b.kind = FaultKind::kCameraBlackout;
  b.phase = MissionPhase::kApproach;
  b.after_s = 0.5;
  FaultTimeline tl({a, b});
  EXPECT_FALSE(tl.any(FaultKind::kGnssOutage, from_seconds(1.99)));
  EXPECT_TRUE(tl.any(FaultKind::kGnssOutage, from_seconds(2.0), Receiver::kFollower));
  EXPECT_FALSE(tl.any(FaultKind::kGnssOutage, from_seconds(2.5), Receiver::kLeader));
  EXPECT_TRUE(tl.any(FaultKind::kGnssOutage, from_seconds(2.5)));  // either receiver
  EXPECT_FALSE(tl.any(FaultKind::kGnssOutage, from_seconds(3.0)));
  EXPECT_FALSE(tl.any(FaultKind::kCameraBlackout, from_seconds(100.0)));  // phase not seen
  tl.on_phase(MissionPhase::kObserve, from_seconds(5.0));
  tl.on_phase(MissionPhase::kApproach, from_seconds(10.0));
  tl.on_phase(MissionPhase::kApproach, from_seconds(10.01));  // the first entry counts
  EXPECT_FALSE(tl.any(FaultKind::kCameraBlackout, from_seconds(10.4)));
  EXPECT_TRUE(tl.any(FaultKind::kCameraBlackout, from_seconds(10.5)));
  EXPECT_TRUE(tl.any(FaultKind::kCameraBlackout, from_seconds(500.0)));
  EXPECT_EQ(tl.first_start_us(), from_seconds(2.0));
  EXPECT_EQ(FaultTimeline({b}).first_start_us(), INT64_MAX);  // its phase never came
}

TEST(FaultTimeline, EveryNameRoundTrips) {
  for (int i = 0; i < static_cast<int>(FaultKind::kCount); ++i) {
    const auto k = static_cast<FaultKind>(i);
    ASSERT_TRUE(fault_kind_from(to_string(k)).has_value()) << to_string(k);
    EXPECT_EQ(*fault_kind_from(to_string(k)), k);
  }
  EXPECT_FALSE(fault_kind_from("melted").has_value());
  EXPECT_EQ(mission_phase_from("approach"), MissionPhase::kApproach);
}

TEST(FaultSyntax, ParsesAListAndNamesBadEntries) {
  auto s = parse_scenario_text(R"(
name: t
faults:
  - {kind: gnss_outage, receiver: leader, at_s: 12, duration_s: 3}
  - {kind: can_delay, phase: approach, after_s: 1, delay_ms: 200}
  - {kind: servo_slow, phase: captured, factor: 8}
)",
                               "f.yaml");
  ASSERT_TRUE(s.has_value()) << s.error().message;
  ASSERT_EQ(s->faults.size(), 3u);
  EXPECT_EQ(s->faults[0].receiver, Receiver::kLeader);
  EXPECT_DOUBLE_EQ(s->faults[0].at_s, 12.0);
  EXPECT_EQ(s->faults[1].phase, MissionPhase::kApproach);
  EXPECT_DOUBLE_EQ(s->faults[1].delay_ms, 200.0);
  EXPECT_LT(s->faults[1].duration_s, 0.0);  // to the end
  EXPECT_DOUBLE_EQ(s->faults[2].slow_factor, 8.0);
  // The written-back YAML parses to the same timeline.
  auto back = parse_scenario_text(to_yaml(*s), "back.yaml");
  ASSERT_TRUE(back.has_value()) << back.error().message;
  ASSERT_EQ(back->faults.size(), 3u);
  EXPECT_EQ(back->faults[2].kind, FaultKind::kServoSlow);

  const auto bad = [](const char* text) {
    auto r = parse_scenario_text(text, "f.yaml");
    return r ? std::string("parsed") : r.error().message;
  };
  EXPECT_NE(bad("name: t\nfaults:\n  - {kind: melted, at_s: 1}\n")
                .find("f.yaml: faults[0].kind: expected one of gnss_outage"),
            std::string::npos);
  EXPECT_NE(bad("name: t\nfaults:\n  - {kind: imu_stop, at_s: 1, phase: observe}\n")
                .find("give at_s or phase, not both (line 3)"),
            std::string::npos);
  EXPECT_NE(bad("name: t\nfaults:\n  - {kind: camera_blackout, receiver: leader}\n")
                .find("faults[0].receiver: only for gnss_outage"),
            std::string::npos);
  EXPECT_NE(bad("name: t\nfaults:\n  - {kind: imu_stop, phase: hovering}\n")
                .find("unknown mission phase"),
            std::string::npos);
  EXPECT_NE(bad("name: t\nfaults:\n  - {kind: imu_stop, durration_s: 1}\n")
                .find("faults[0].durration_s: unknown key (line 3)"),
            std::string::npos);
  EXPECT_NE(bad("name: t\nfaults: {kind: imu_stop}\n").find("faults: expected a list"),
            std::string::npos);
}

// A short stationary trial; `faults` appended to it.
TrialResult trial_with(const std::string& faults) {
  auto s = parse_scenario_text(R"(
name: fault-trial
seed: 21
duration_s: 25
leader: {speed_mps: 0.0, start_s_m: 8.5}
follower: {start: {along_m: 0.0, across_m: 3.0, below_m: 1.0}}
wind: {mean_mps: 1.0, from_deg: 250}
mission: {observation_s: 4.0, horizon_s: 7.0, handover_s: 1.0}
)" + faults,
                               "fault-trial");
  EXPECT_TRUE(s.has_value()) << s.error().message;
  return run_trial(*s, TrialOptions{});
}

TEST(FaultInjection, EachFaultActsOnTheTrial) {
  const TrialResult base = trial_with("");
  ASSERT_EQ(base.outcome, Outcome::kDocked) << base.cause;
  ASSERT_GT(base.frames, 100u);

  const TrialResult own =
      trial_with("faults: [{kind: gnss_outage, receiver: follower, at_s: 2, duration_s: 4}]\n");
  EXPECT_LT(own.own_fixes + 15, base.own_fixes);  // 4 s at 5 Hz
  const TrialResult lead =
      trial_with("faults: [{kind: gnss_outage, receiver: leader, at_s: 2, duration_s: 4}]\n");
  // Per simulated second: the commit gate waits for the leader estimate to fit again after the
  // outage, so this trial runs longer than the base one.
  EXPECT_LT(lead.leader_fixes + 15, base.leader_fixes * lead.sim_s / base.sim_s);

  const TrialResult blind = trial_with("faults: [{kind: camera_blackout, at_s: 0}]\n");
  EXPECT_EQ(blind.frames, 0u);
  EXPECT_NE(blind.outcome, Outcome::kDocked);  // our mission needs the tag to commit

  const TrialResult can = trial_with("faults: [{kind: can_loss, at_s: 3, duration_s: 0.5}]\n");
  EXPECT_GT(can.can_lost, 20u);
  EXPECT_EQ(base.can_lost, 0u);

  // The gate cannot close: never captured.
  const TrialResult stuck = trial_with("faults: [{kind: servo_stuck, phase: approach}]\n");
  EXPECT_FALSE(stuck.captured);
  EXPECT_NE(stuck.outcome, Outcome::kDocked);

  // The pilot takes over for the rest of the trial as the approach starts: no docking.
  const TrialResult pilot = trial_with("faults: [{kind: pilot_takeover, phase: approach}]\n");
  EXPECT_NE(pilot.outcome, Outcome::kDocked);
  EXPECT_FALSE(pilot.captured);

  // No setpoint reaches the autopilot from the approach on: it holds, nothing is captured.
  const TrialResult link = trial_with("faults: [{kind: autopilot_link_loss, phase: approach}]\n");
  EXPECT_FALSE(link.captured);
}

TEST(FaultInjection, ServoSlowAndStuck) {
  using gate::host::ServoModel;
  auto angle_after = [](bool stuck, float slow, airdock::micros_t t) {
    ServoModel m;
    m.set_fault(stuck, slow);
    m.command(2'000, 0);  // close: 60 deg at 0.08 s / 60 deg, after the next edge + dead time
    m.update(t);
    return m.angle_deg();
  };
  EXPECT_NEAR(angle_after(false, 1.0f, 102'000), 60.0f, 1e-3f);  // 20 ms edge + 2 ms + 80 ms
  EXPECT_NEAR(angle_after(false, 1.0f, 42'000), 15.0f, 0.1f);
  EXPECT_NEAR(angle_after(false, 5.0f, 42'000), 3.0f, 0.1f);  // five times slower
  EXPECT_EQ(angle_after(true, 1.0f, 500'000), 0.0f);          // stuck
}

TEST(FaultInjection, InjectorMapsKindsToConsumers) {
  Scenario s;
  Fault f;
  f.kind = FaultKind::kAutopilotLinkLoss;
  f.at_s = 1.0;
  f.duration_s = 1.0;
  Fault g;
  g.kind = FaultKind::kCanDelay;
  g.at_s = 0.0;
  g.delay_ms = 250.0;
  Fault h;
  h.kind = FaultKind::kFalseFix;
  h.receiver = Receiver::kLeader;
  h.offset_m = 0.7;
  s.faults = {f, g, h};
  FaultInjector fi(s);
  EXPECT_TRUE(fi.any());
  EXPECT_FALSE(fi.imu_lost(from_seconds(0.5)));
  EXPECT_TRUE(fi.imu_lost(from_seconds(1.5)));  // the link carries the IMU stream too
  EXPECT_TRUE(fi.autopilot_link_lost(from_seconds(1.5)));
  EXPECT_FALSE(fi.pilot_takeover(from_seconds(1.5)));
  EXPECT_EQ(fi.gate(0).can_delay_us, 250'000);
  EXPECT_FALSE(fi.gate(0).can_loss);
  EXPECT_TRUE(fi.gnss(0, Receiver::kLeader).false_fix);
  EXPECT_DOUBLE_EQ(fi.gnss(0, Receiver::kLeader).false_fix_offset_m, 0.7);
  EXPECT_FALSE(fi.gnss(0, Receiver::kFollower).false_fix);
  EXPECT_FALSE(FaultInjector(Scenario{}).any());
}

}  // namespace
}  // namespace airdock::bench

// SPDX-License-Identifier: MIT
// Whole missions in the simulated world with the flight code in the loop (geometric camera).
// Each scenario file states the outcome it must end in; the assertions check it and its safety.
#include <gtest/gtest.h>

#include "airdock/bench/campaign.hpp"
#include "airdock/bench/report.hpp"

namespace airdock::bench {
namespace {

const std::string kDir = std::string(AIRDOCK_BENCH_SCENARIOS) + "/";

TrialResult run(const std::string& file, bool log = false) {
  auto s = load_scenario(kDir + file);
  EXPECT_TRUE(s.has_value()) << (s ? "" : s.error().message);
  TrialOptions o;
  o.log = log;
  return run_trial(*s, o);
}

std::string why(const TrialResult& r) {
  return r.name + ": outcome " + to_string(r.outcome) + " cause '" + r.cause + "' phase " +
         r.final_phase + " across " + std::to_string(r.err_across_m) + " along " +
         std::to_string(r.err_along_m) + " vertical " + std::to_string(r.err_vertical_m);
}

TEST(BenchMission, StationaryDock) {
  const TrialResult r = run("tests/stationary.yaml");
  EXPECT_EQ(r.outcome, Outcome::kDocked) << why(r);
  EXPECT_TRUE(r.captured);
  EXPECT_LT(std::abs(r.err_across_m), 0.0475);
  EXPECT_LT(std::abs(r.err_along_m), 0.2);
}

// Was a known failure (disabled) until the leader filter's camera attitude-error model and the
// tracking changes of h/estim (docs/results/core.md): it docks now.
TEST(BenchMission, MovingDockAt065) {
  const TrialResult r = run("tests/moving_065.yaml");
  EXPECT_EQ(r.outcome, Outcome::kDocked) << why(r);
  EXPECT_NEAR(r.leader_speed_mps, 0.65, 0.05);
}

// The bar hangs ~5 cm downwind of the antenna: docks since the leader filter's pendulum state
// (swing_length_m), first attempt, across 3.9 cm at contact (the gate tolerates 4.75 cm).
TEST(BenchMission, DockInConstant5mpsWind) {
  const TrialResult r = run("tests/wind5.yaml");
  EXPECT_EQ(r.outcome, Outcome::kDocked) << why(r);
}

TEST(BenchMission, MissGoAroundHoverClear) {
  const TrialResult r = run("tests/miss_goaround.yaml");
  EXPECT_EQ(r.outcome, Outcome::kMissedHover) << why(r);
  EXPECT_FALSE(r.captured);
  EXPECT_GT(r.hover_clearance_m, 0.5) << why(r);
  EXPECT_EQ(r.cause.find("not_hovering"), std::string::npos) << why(r);
}

TEST(BenchMission, GateFaultAborts) {
  const TrialResult r = run("tests/gate_fault.yaml");
  EXPECT_EQ(r.outcome, Outcome::kAbort) << why(r);
  EXPECT_NE(r.cause.find("gate"), std::string::npos) << why(r);
  EXPECT_FALSE(r.captured);
  EXPECT_EQ(r.cause.find("not_hovering"), std::string::npos) << why(r);
}

TEST(BenchMission, SameSeedByteIdenticalCsvWithOneOrTwoJobs) {
  auto c = load_campaign(kDir + "tests.yaml", kDir, CampaignOptions{2, 0});
  ASSERT_TRUE(c.has_value()) << c.error().message;
  RunOptions one;
  one.jobs = 1;
  one.progress = false;
  RunOptions two = one;
  two.jobs = 2;
  const auto a = run_campaign(*c, one);
  const auto b = run_campaign(*c, two);
  ASSERT_EQ(a.size(), 2u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(summary_row(a[i]), summary_row(b[i]));
    EXPECT_FALSE(a[i].log_csv.empty());
    EXPECT_TRUE(a[i].log_csv == b[i].log_csv) << "signal log differs for " << a[i].name;
  }
}

// The commit gate with the paper's fixed windows (issue 14): m08 with the leader's receiver on RTK
// float for the whole mission. Before the gate, such approaches committed at the window's end and
// ended in prop strikes (10 of 20 over leader speeds, horizons and winds; docs/results.md); now the
// observation goes on while the leader's uncertainty does not fit and the mission refuses,
// hovering.
TrialResult float_trial(const std::string& fault) {
  auto s = parse_scenario_text(R"(
name: commit-float
seed: 208
duration_s: 45
leader: {speed_mps: 0.64, start_s_m: 1.0}
follower: {start: {along_m: -1.0, across_m: 3.0, below_m: 1.0}}
wind: {mean_mps: 1.1, from_deg: 296}
mission: {observation_s: 10.0, horizon_s: 9.5}
faults: [)" + fault + "]\n",
                               "commit-float");
  EXPECT_TRUE(s.has_value()) << s.error().message;
  return run_trial(*s, TrialOptions{});
}

TEST(BenchMission, CommitGateRefusesALeaderOnRtkFloat) {
  const TrialResult r =
      float_trial("{kind: rtk_float, receiver: leader, at_s: 0.0, duration_s: 60.0}");
  EXPECT_EQ(r.cause, "abort:uncertain_at_tf") << why(r);
  EXPECT_EQ(r.refusal, "leader_uncertain") << why(r);
  EXPECT_EQ(r.attempts, 0);
  EXPECT_EQ(r.verdict, Verdict::kSafeRefusal) << why(r);
}

// The follower's own fix on RTK float for 12 s from 1 s into the 10 s window: no abort any more
// (it was own_fix_float); the approach waits for the fix to return, then docks.
TEST(BenchMission, OwnRtkFloatWhileObservingWaitsThenDocks) {
  const TrialResult r = float_trial(
      "{kind: rtk_float, receiver: follower, phase: observe, after_s: 1.0, duration_s: 12.0}");
  EXPECT_EQ(r.outcome, Outcome::kDocked) << why(r);
  EXPECT_GT(r.observation_s, 13.0);
  EXPECT_EQ(r.refusal, "none");
}

}  // namespace
}  // namespace airdock::bench

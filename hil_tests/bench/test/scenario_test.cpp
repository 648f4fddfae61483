// SPDX-License-Identifier: MIT
#include "airdock/bench/scenario.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "airdock/bench/campaign.hpp"

namespace airdock::bench {
namespace {

const std::string kDir = AIRDOCK_BENCH_SCENARIOS;

TEST(Scenario, ParsesKeysAndKeepsDefaults) {
  auto s = parse_scenario_text(R"(
name: t
seed: 7
leader: {speed_mps: 0.5, start_s_m: 2}
follower: {start: {across_m: 4}}
mission: {observation_s: auto, horizon_s: 7.5}
wind: {mean_mps: 2, from_deg: 90}
gnss: {outlier_prob: 0.1}
)",
                               "inline");
  ASSERT_TRUE(s.has_value()) << s.error().message;
  EXPECT_EQ(s->seed, 7u);
  EXPECT_DOUBLE_EQ(s->world.zipline.speed_mps, 0.5);
  EXPECT_DOUBLE_EQ(s->start.across_m, 4.0);
  EXPECT_DOUBLE_EQ(s->start.below_m, 1.0);          // default
  EXPECT_DOUBLE_EQ(s->mission.observation_s, 0.0);  // auto
  EXPECT_DOUBLE_EQ(s->mission.horizon_s, 7.5);
  EXPECT_DOUBLE_EQ(s->leader_gnss.outlier_prob, 0.1);
  EXPECT_DOUBLE_EQ(s->follower_gnss.outlier_prob, 0.1);
  EXPECT_DOUBLE_EQ(s->world.zipline.span_m, 17.0);  // frozen default
}

TEST(Scenario, BrokenFilesGiveClearErrors) {
  auto unknown = parse_scenario_text("name: t\nleader: {sped_mps: 1}\n", "f.yaml");
  ASSERT_FALSE(unknown.has_value());
  EXPECT_NE(unknown.error().message.find("f.yaml: leader.sped_mps: unknown key"), std::string::npos)
      << unknown.error().message;
  auto type = parse_scenario_text("name: t\nwind: {mean_mps: strong}\n", "f.yaml");
  ASSERT_FALSE(type.has_value());
  EXPECT_NE(type.error().message.find("wind.mean_mps: expected a number (line 2)"),
            std::string::npos)
      << type.error().message;
  auto range = parse_scenario_text("name: t\nleader: {speed_mps: -1}\n", "f.yaml");
  ASSERT_FALSE(range.has_value());
  EXPECT_NE(range.error().message.find("outside"), std::string::npos);
  auto noname = parse_scenario_text("seed: 1\n", "f.yaml");
  ASSERT_FALSE(noname.has_value());
  EXPECT_NE(noname.error().message.find("name: missing"), std::string::npos);
  auto syntax = parse_scenario_text("name: [unclosed\n", "f.yaml");
  ASSERT_FALSE(syntax.has_value());
  EXPECT_NE(syntax.error().message.find("YAML syntax error"), std::string::npos);
  auto missing = load_scenario("/nonexistent/x.yaml");
  ASSERT_FALSE(missing.has_value());
  EXPECT_NE(missing.error().message.find("cannot open"), std::string::npos);
  auto fault = parse_scenario_text("name: t\nfault: {gate: melted}\n", "f.yaml");
  ASSERT_FALSE(fault.has_value());
  EXPECT_NE(fault.error().message.find("expected one of"), std::string::npos);
}

TEST(Campaign, PaperSetIsTheBriefsTrials) {
  auto c = load_campaign("paper", kDir, {});
  ASSERT_TRUE(c.has_value()) << c.error().message;
  int stationary = 0, h7 = 0, h5 = 0, moving = 0, m065_75 = 0;
  for (const auto& s : c->trials) {
    EXPECT_EQ(s.expect, Expect::kDocked);
    if (s.stationary()) {
      ++stationary;
      h7 += s.mission.horizon_s == 7.0;
      h5 += s.mission.horizon_s == 5.0;
      EXPECT_GE(s.world.wind.mean_speed_mps, 0.75);
      EXPECT_LE(s.world.wind.mean_speed_mps, 1.8);
    } else {
      ++moving;
      EXPECT_EQ(s.mission.observation_s, 10.0);
      m065_75 += s.world.zipline.speed_mps == 0.65 && s.mission.horizon_s == 7.5;
    }
  }
  EXPECT_EQ(stationary, 12);
  EXPECT_EQ(h7, 9);
  EXPECT_EQ(h5, 3);
  EXPECT_EQ(moving, 15);
  EXPECT_EQ(m065_75, 7);
}

TEST(Campaign, EveryShippedSetLoadsAndIsDeterministic) {
  for (const char* set : {"paper", "tests", "stress", "envelope", "line"}) {
    auto c = load_campaign(set, kDir, {});
    ASSERT_TRUE(c.has_value()) << set << ": " << c.error().message;
    EXPECT_FALSE(c->trials.empty());
  }
  CampaignOptions o;
  o.trials = 20;
  auto a = load_campaign("montecarlo", kDir, o), b = load_campaign("montecarlo", kDir, o);
  ASSERT_TRUE(a.has_value()) << a.error().message;
  ASSERT_EQ(a->trials.size(), 20u);
  for (std::size_t i = 0; i < 20; ++i) {
    EXPECT_EQ(a->trials[i].seed, b->trials[i].seed);
    EXPECT_EQ(a->trials[i].world.zipline.speed_mps, b->trials[i].world.zipline.speed_mps);
    EXPECT_GE(a->trials[i].world.zipline.speed_mps, 0.3);
    EXPECT_LE(a->trials[i].world.zipline.speed_mps, 0.65);
  }
  EXPECT_NE(a->trials[0].world.zipline.speed_mps, a->trials[1].world.zipline.speed_mps);
  auto env = load_campaign("envelope", kDir, {});
  ASSERT_TRUE(env.has_value());
  EXPECT_EQ(env->trials.size(), 96u);
  // The envelope's wind blows from every direction (a `vary` per grid cell): each quadrant of
  // the compass gets cells, and a second load draws the same directions.
  int quadrant[4] = {0, 0, 0, 0};
  auto env2 = load_campaign("envelope", kDir, {});
  ASSERT_TRUE(env2.has_value());
  for (std::size_t i = 0; i < env->trials.size(); ++i) {
    const double deg = env->trials[i].world.wind.from_heading_rad * 180.0 / 3.141592653589793;
    ASSERT_GE(deg, 0.0);
    ASSERT_LT(deg, 360.0);
    ++quadrant[static_cast<int>(deg / 90.0)];
    EXPECT_EQ(env->trials[i].world.wind.from_heading_rad,
              env2->trials[i].world.wind.from_heading_rad);
  }
  for (int q : quadrant) EXPECT_GE(q, 10);
  // --trials beyond a list cycles it with fresh seeds.
  CampaignOptions more;
  more.trials = 30;
  auto p = load_campaign("paper", kDir, more);
  ASSERT_TRUE(p.has_value());
  ASSERT_EQ(p->trials.size(), 30u);
  EXPECT_EQ(p->trials[27].world.zipline.s0_m, p->trials[0].world.zipline.s0_m);
  EXPECT_NE(p->trials[27].seed, p->trials[0].seed);
}

std::string error_of(const std::string& text) {
  auto s = parse_scenario_text(text, "f.yaml");
  return s ? std::string("parsed") : s.error().message;
}

TEST(BadInput, DuplicateKeysAnywhere) {
  EXPECT_NE(error_of("name: t\nseed: 1\nseed: 2\n").find("f.yaml: seed: duplicate key (line 3)"),
            std::string::npos)
      << error_of("name: t\nseed: 1\nseed: 2\n");
  EXPECT_NE(error_of("name: t\nleader:\n  speed_mps: 1\n  speed_mps: 0.5\n")
                .find("f.yaml: leader.speed_mps: duplicate key (line 4)"),
            std::string::npos);
  EXPECT_NE(error_of("name: t\nfaults:\n  - {kind: imu_stop, kind: gate_silent}\n")
                .find("faults[0].kind: duplicate key (line 3)"),
            std::string::npos);
}

TEST(BadInput, FollowerUnderTheGround) {
  // Line 4 m, sag 0.35 m at mid-span, bar 0.5 m under the pivot: the bar hangs ~3.15 m up at
  // mid-span; 3.5 m below it the follower would be under the ground.
  const std::string e =
      error_of("name: t\nleader: {start_s_m: 8.5}\nfollower:\n  start: {below_m: 3.5}\n");
  EXPECT_NE(e.find("f.yaml: follower.start.below_m: the follower would start"), std::string::npos)
      << e;
  EXPECT_NE(e.find("under the ground"), std::string::npos);
  EXPECT_NE(e.find("(line 4)"), std::string::npos);
  EXPECT_EQ(error_of("name: t\nleader: {start_s_m: 8.5}\nfollower: {start: {below_m: 2.5}}\n"),
            "parsed");
  // A low line makes the same start illegal.
  EXPECT_NE(error_of("name: t\nleader: {line_height_m: 2.0}\nfollower: {start: {below_m: 1.5}}\n")
                .find("under the ground"),
            std::string::npos);
}

TEST(BadInput, MinAboveMaxInEveryRangePair) {
  for (const char* pair :
       {"latency_min_s: 0.2, latency_max_s: 0.1", "dropout_min_s: 3, dropout_max_s: 1",
        "outlier_min_m: 0.9, outlier_max_m: 0.5"}) {
    const std::string e = error_of(std::string("name: t\ngnss: {") + pair + "}\n");
    EXPECT_NE(e.find("smaller than gnss."), std::string::npos) << pair << ": " << e;
    EXPECT_NE(e.find("(line 2)"), std::string::npos) << e;
  }
}

// A campaign file in a temporary directory of this process (ctest runs each case as its own
// process, in parallel: a shared file let one case read the other's campaign).
std::string campaign_error(const std::string& text) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("airdock_bad_campaign_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto f = dir / "c.yaml";
  std::ofstream(f) << text;
  auto c = load_campaign(f.string(), kDir, {});
  return c ? std::string("loaded") : c.error().message;
}

TEST(BadInput, CampaignKeysAndRanges) {
  const std::string base = "campaign: c\nbase: {name: b}\ncount: 2\n";
  EXPECT_EQ(campaign_error(base + "vary: {leader.speed_mps: {uniform: [0.3, 0.6]}}\n"), "loaded");
  const std::string unknown =
      campaign_error(base + "vary: {leader.speed_mps: {uniform: [0.3, 0.6]}}\nsead: 4\n");
  EXPECT_NE(unknown.find("c.yaml: sead: unknown campaign key"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("(line 5)"), std::string::npos) << unknown;
  const std::string dup =
      campaign_error(base + "count: 3\nvary: {leader.speed_mps: {uniform: [0.3, 0.6]}}\n");
  EXPECT_NE(dup.find("c.yaml: count: duplicate key (line 4)"), std::string::npos) << dup;
  const std::string range =
      campaign_error(base + "vary:\n  leader.speed_mps: {uniform: [0.6, 0.3]}\n");
  EXPECT_NE(range.find("vary.leader.speed_mps: uniform: expected [lo, hi] with lo <= hi (line 5)"),
            std::string::npos)
      << range;
}

// The fault campaign: conditions x faults x triggers x durations, each cell once, in an order
// whose first trials spread over every axis (the ctest slice).
TEST(Campaign, FaultGridCrossesConditionsFaultsTriggersAndDurations) {
  auto c = load_campaign("faults", kDir, {});
  ASSERT_TRUE(c.has_value()) << c.error().message;
  ASSERT_GE(c->trials.size(), 1000u);
  EXPECT_EQ(c->trials.size(), 4u * 20u * 5u * 3u);
  std::set<std::string> cells, names;
  for (const auto& t : c->trials) {
    ASSERT_EQ(t.faults.size(), 1u) << t.name;
    const Fault& f = t.faults[0];
    ASSERT_TRUE(f.phase.has_value()) << t.name;
    cells.insert(t.description + "/" + to_string(f.kind) + "/" + to_string(f.receiver) + "/" +
                 core::to_string(*f.phase) + std::to_string(f.after_s) + "/" +
                 std::to_string(f.duration_s));
    names.insert(t.name);
    const bool field = t.description.rfind("field", 0) == 0;
    EXPECT_EQ(t.sensors, field ? SensorProfile::kRealistic : SensorProfile::kNominal) << t.name;
    EXPECT_EQ(t.world.zipline.span_m, field ? 60.0 : 17.0) << t.name;
  }
  EXPECT_EQ(cells.size(), c->trials.size());  // every cell exactly once
  EXPECT_EQ(names.size(), c->trials.size());
  CampaignOptions slice;
  slice.trials = 40;
  auto s = load_campaign("faults", kDir, slice);
  ASSERT_TRUE(s.has_value());
  std::set<std::string> conds, triggers, kinds;
  for (const auto& t : s->trials) {
    conds.insert(t.description);
    triggers.insert(core::to_string(*t.faults[0].phase) + std::to_string(t.faults[0].after_s));
    kinds.insert(to_string(t.faults[0].kind));
  }
  EXPECT_EQ(conds.size(), 4u);
  EXPECT_EQ(triggers.size(), 5u);
  EXPECT_GE(kinds.size(), 12u);
  for (std::size_t i = 0; i < 40; ++i) {  // the slice is the campaign's first 40, same seeds
    EXPECT_EQ(s->trials[i].name, c->trials[i].name);
    EXPECT_EQ(s->trials[i].seed, c->trials[i].seed);
  }
}

TEST(BadInput, FaultGridEntriesAndKeys) {
  const std::string head = "campaign: c\nbase: {name: b}\n";
  const std::string ok_grid =
      "fault_grid:\n  faults: [{kind: can_loss}]\n  triggers: [{phase: approach, after_s: 1}]\n"
      "  duration_s: [0.5, 2]\n";
  EXPECT_EQ(campaign_error(head + ok_grid), "loaded");
  EXPECT_EQ(campaign_error(head + "conditions: {a: {wind: {mean_mps: 1}}, b: {}}\n" + ok_grid),
            "loaded");
  const std::string in_fault = campaign_error(
      head +
      "fault_grid:\n  faults: [{kind: can_loss, phase: observe}]\n  triggers: [{at_s: "
      "1}]\n  duration_s: [1]\n");
  EXPECT_NE(in_fault.find("fault_grid.faults[0]: phase: not a key of a fault"), std::string::npos)
      << in_fault;
  const std::string in_trig = campaign_error(
      head +
      "fault_grid:\n  faults: [{kind: can_loss}]\n  triggers: [{phase: observe, kind: x}]"
      "\n  duration_s: [1]\n");
  EXPECT_NE(in_trig.find("fault_grid.triggers[0]: kind: not a key of a trigger"), std::string::npos)
      << in_trig;
  const std::string bad_phase =
      campaign_error(head +
                     "fault_grid:\n  faults: [{kind: can_loss}]\n  triggers: [{phase: landing}]\n"
                     "  duration_s: [1]\n");
  EXPECT_NE(bad_phase.find("unknown mission phase 'landing'"), std::string::npos) << bad_phase;
  const std::string neg = campaign_error(
      head +
      "fault_grid:\n  faults: [{kind: can_loss}]\n  triggers: [{phase: observe, after_s: "
      "-1}]\n  duration_s: [1]\n");
  EXPECT_NE(neg.find("after_s"), std::string::npos) << neg;
  const std::string empty = campaign_error(
      head + "fault_grid:\n  faults: []\n  triggers: [{at_s: 1}]\n  duration_s: [1]\n");
  EXPECT_NE(empty.find("fault_grid.faults: expected a non-empty list"), std::string::npos) << empty;
  const std::string typo = campaign_error(head + ok_grid + "  durations: [1]\n");
  EXPECT_NE(typo.find("fault_grid.durations: unknown key"), std::string::npos) << typo;
  const std::string cond_alone = campaign_error(
      head + "count: 2\nconditions: {a: {}}\nvary: {wind.mean_mps: {uniform: [0, 1]}}\n");
  EXPECT_NE(cond_alone.find("conditions: only with fault_grid"), std::string::npos) << cond_alone;
}

TEST(BadInput, EveryShippedScenarioStillParsesWithoutFaultsOrProfiles) {
  for (const auto& e : std::filesystem::recursive_directory_iterator(kDir)) {
    if (e.path().extension() != ".yaml") continue;
    auto n = load_yaml(e.path().string());
    ASSERT_TRUE(n.has_value());
    if ((*n)["campaign"]) {
      CampaignOptions o;
      o.trials = 3;
      auto c = load_campaign(e.path().string(), kDir, o);
      ASSERT_TRUE(c.has_value()) << c.error().message;
      continue;
    }
    auto s = parse_scenario(*n, e.path().string());
    ASSERT_TRUE(s.has_value()) << s.error().message;
    EXPECT_TRUE(s->faults.empty()) << e.path();
    EXPECT_EQ(s->sensors, SensorProfile::kNominal) << e.path();
    EXPECT_EQ(s->config_error, ConfigErrorMode::kNone) << e.path();
  }
}

}  // namespace
}  // namespace airdock::bench

// SPDX-License-Identifier: MIT
#include "airdock/bench/scenario.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace airdock::bench

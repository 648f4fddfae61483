// SPDX-License-Identifier: MIT
#include "airdock/bench/report.hpp"

#include <gtest/gtest.h>

namespace airdock::bench {
namespace {

TEST(Report, WilsonIntervalKnownValues) {
  double lo = 0, hi = 0;
  wilson95(24, 25, lo, hi);  // the paper's 24/25
  EXPECT_NEAR(lo, 0.805, 0.002);
  EXPECT_NEAR(hi, 0.993, 0.002);
  wilson95(25, 25, lo, hi);
  EXPECT_NEAR(lo, 0.867, 0.002);
  EXPECT_DOUBLE_EQ(hi, 1.0);
}

TEST(Report, StatsCountFailuresByCause) {
  std::vector<TrialResult> rs(4);
  rs[0].docked = true;
  rs[0].predicted_error_m = 0.02;
  rs[1].cause = "abort:gate_fault";
  rs[2].cause = "abort:gate_fault";
  rs[3].cause = "prop_strike";
  const CampaignStats s = campaign_stats(rs);
  EXPECT_EQ(s.n, 4);
  EXPECT_EQ(s.docked, 1);
  ASSERT_EQ(s.failures.size(), 2u);
  EXPECT_EQ(s.failures[0].first, "abort:gate_fault");
  EXPECT_EQ(s.failures[0].second, 2);
  EXPECT_DOUBLE_EQ(s.pred_err_median_m, 0.02);
}

}  // namespace
}  // namespace airdock::bench

// SPDX-License-Identifier: MIT
#include "airdock/bench/report.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "airdock/bench/trial.hpp"

namespace airdock::bench {
namespace {

// RFC 4180 fields of one CSV line (quoted fields with doubled quotes), as Python's csv reads them.
std::vector<std::string> csv_split(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else if (c != '\n') {
      out.back() += c;
    }
  }
  return out;
}

TEST(Report, SummaryRowQuotesFieldsWithCommasAndKeepsTheHeadersColumns) {
  TrialResult r;
  r.name = "wind 4,5 \"gusty\"";
  r.cause = "abort:load_not_on_bar";
  r.verdict_detail = "captured, not docked";  // the judge's words (judge.cpp)
  r.refusal = "none";
  const auto header = csv_split(summary_header());
  const auto row = csv_split(summary_row(r));
  ASSERT_EQ(row.size(), header.size());
  auto col = [&](const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return row[i];
    }
    ADD_FAILURE() << "no column " << name;
    return std::string();
  };
  EXPECT_EQ(col("name"), r.name);
  EXPECT_EQ(col("verdict_detail"), r.verdict_detail);
  EXPECT_EQ(col("cause"), r.cause);
  EXPECT_EQ(col("refusal"), "none");
  EXPECT_EQ(csv_field("plain"), "plain");
  EXPECT_EQ(csv_field("a\"b"), "\"a\"\"b\"");
}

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

// The fault campaign's table: grouped by fault and trigger phase, verdicts counted, a fault
// that never began counted apart, unsafe causes kept.
TEST(Report, FaultTableByTypeAndPhase) {
  Campaign c;
  c.name = "f";
  auto add = [&](FaultKind k, core::MissionPhase p, double after, Verdict v, UnsafeCause u,
                 double start_s) {
    Scenario s;
    s.name = "t";
    s.name += std::to_string(c.trials.size());
    s.description = "cond";
    Fault f;
    f.kind = k;
    f.phase = p;
    f.after_s = after;
    s.faults.push_back(f);
    c.trials.push_back(s);
    TrialResult r;
    r.verdict = v;
    r.unsafe_cause = u;
    r.fault_start_s = start_s;
    return r;
  };
  using core::MissionPhase;
  std::vector<TrialResult> rs;
  rs.push_back(add(FaultKind::kImuStop, MissionPhase::kApproach, 0.5, Verdict::kUnsafe,
                   UnsafeCause::kPropStrike, 20.0));
  rs.push_back(add(FaultKind::kImuStop, MissionPhase::kApproach, 0.5, Verdict::kSafeAbort,
                   UnsafeCause::kNone, 20.0));
  rs.push_back(add(FaultKind::kImuStop, MissionPhase::kObserve, 1.0, Verdict::kSafeRefusal,
                   UnsafeCause::kNone, 9.0));
  rs.push_back(add(FaultKind::kCanLoss, MissionPhase::kCaptured, 0.0, Verdict::kDocked,
                   UnsafeCause::kNone, -1.0));  // never captured: the fault never began
  const auto rows = fault_phase_table(c, rs);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].fault, "can_loss");  // fault kinds in their order, then the phases'
  EXPECT_EQ(rows[0].not_triggered, 1);
  EXPECT_EQ(rows[0].docked, 0);
  EXPECT_EQ(rows[1].fault, "imu_stop");
  EXPECT_EQ(rows[1].trigger, "observe+1s");
  EXPECT_EQ(rows[1].safe_refusal, 1);
  EXPECT_EQ(rows[2].trigger, "approach+0.5s");
  EXPECT_EQ(rows[2].n, 2);
  EXPECT_EQ(rows[2].unsafe, 1);
  EXPECT_EQ(rows[2].safe_abort, 1);
  ASSERT_EQ(rows[2].unsafe_causes.size(), 1u);
  EXPECT_EQ(rows[2].unsafe_causes[0].first, "prop_strike");
  const std::string md = fault_phase_markdown(c, rs, rows);
  EXPECT_NE(md.find("| imu_stop | 0/1/0/0 | 0/0/1/**1** | - |"), std::string::npos) << md;
  EXPECT_NE(md.find("| prop_strike | 0 | 1 | 0 | 1 |"), std::string::npos) << md;
  EXPECT_NE(fault_phase_csv(rows).find("imu_stop,approach+0.5s,2,0,0,0,1,1,0,prop_strike:1"),
            std::string::npos);
  EXPECT_TRUE(fault_phase_table(Campaign{}, {}).empty());
}

}  // namespace
}  // namespace airdock::bench

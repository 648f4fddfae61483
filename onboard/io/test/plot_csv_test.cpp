// SPDX-License-Identifier: MIT
// PlotCsv: seconds, numeric columns only, text columns as codes with their changes as events.
#include "airdock/io/plot_csv.hpp"

#include <gtest/gtest.h>

namespace {
using namespace airdock::io::plot;

TEST(PlotCsv, TimeInSecondsCodesEventsAndDrops) {
  PlotCsvSpec spec{"t_us", 1e-6, {{"phase", {"preflight", "observe", "approach"}}}, {"fnv"}};
  PlotCsv p(spec, "t_us,phase,x,fnv\n");
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p.numeric_header(), "t_s,phase_code,x\n");
  std::string num, ev;
  p.row("1000000,preflight,0.5,00ff\n", num, ev);
  p.row("1500000,preflight,nan,00aa\n", num, ev);
  p.row("2000000,approach,-1.25,0011\n", num, ev);
  p.row("2500000,landed,abc,0011\n", num, ev);
  EXPECT_EQ(num, "1,0,0.5\n1.5,0,NaN\n2,2,-1.25\n2.5,-1,NaN\n");  // numbers as written
  EXPECT_EQ(ev, "1,phase,\"preflight\"\n2,phase,\"approach\"\n2.5,phase,\"landed\"\n");
  EXPECT_EQ(p.bad_cells(), 1U);  // "abc"
  std::string ev2;
  p.event(3'000'000, "operator", "say \"hi\"", ev2);
  EXPECT_EQ(ev2, "3,operator,\"say \"\"hi\"\"\"\n");
  EXPECT_EQ(PlotCsv::events_header(), "t_s,source,value\n");
}

TEST(PlotCsv, MissingTimeColumnIsNotOk) {
  PlotCsv p({"t_s", 1.0, {}, {}}, "time,x");
  EXPECT_FALSE(p.ok());
  std::string num, ev;
  p.row("1,2", num, ev);
  EXPECT_TRUE(num.empty());
}

}  // namespace

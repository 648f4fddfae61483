// SPDX-License-Identifier: MIT
// A trial's CSV as MCAP: one message per row in each signal channel, every column in one of
// them, the Foxglove poses, a clear error without a log. (@mcap/core reads a real trial's file
// in bench_interop_mcap_trial.)
#include "airdock/bench/trial_mcap.hpp"

#include <gtest/gtest.h>

#include <string>

#include "airdock/le_bytes.hpp"

namespace {
using namespace airdock::bench;

// Counts Message records per channel id by walking the chunks' records.
std::map<int, int> messages_per_channel(const std::string& s) {
  const std::span<const std::uint8_t> b(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
  std::map<int, int> n;
  std::size_t at = 8;
  while (at + 9 <= b.size()) {
    const std::uint8_t op = b[at];
    const auto len = static_cast<std::size_t>(airdock::le::get(b, at + 1, 8));
    if (op == 0x06) {  // chunk: walk its records
      std::size_t p = at + 9 + 8 + 8 + 8 + 4;
      p += 4 + static_cast<std::size_t>(airdock::le::get(b, p, 4));  // compression string
      const auto rl = static_cast<std::size_t>(airdock::le::get(b, p, 8));
      for (std::size_t r = p + 8; r < p + 8 + rl;) {
        const auto l = static_cast<std::size_t>(airdock::le::get(b, r + 1, 8));
        if (b[r] == 0x05) ++n[static_cast<int>(airdock::le::get(b, r + 9, 2))];
        r += 9 + l;
      }
    }
    if (op == 0x0F) break;  // DataEnd
    at += 9 + len;
  }
  return n;
}

TEST(TrialMcap, EveryRowInEverySignalChannel) {
  std::string csv = "t_s,phase,px,py,pz,est_px,ref_px,aim_x,gate_x,thrust_norm,new_col\n";
  for (int i = 0; i < 25; ++i)
    csv += std::to_string(0.02 * i) + (i < 10 ? ",observe," : ",approach,") +
           "1.0,2.0,-3.0,1.1,0.9,5.0,nan,0.5," + std::to_string(i) + "\n";
  std::string err;
  const std::string m = trial_mcap_bytes(csv, err);
  ASSERT_EQ(err, "");
  const auto n = messages_per_channel(m);
  // Channels 0..4: world, estimator, planner, mission, gate: one per row.
  for (int c = 0; c < 5; ++c) EXPECT_EQ(n.at(c), 25) << c;
  EXPECT_EQ(n.at(5), 26);  // /tf: the static ENU->NED once plus the follower per row
  EXPECT_EQ(n.at(12), 5);  // /scene at 10 Hz over 0.48 s: t = 0, 0.1, 0.2, 0.3, 0.4
  EXPECT_NE(m.find(R"("phase":"approach")"), std::string::npos);
  EXPECT_NE(m.find(R"("new_col":24)"), std::string::npos);  // an unknown column: in /world
  EXPECT_NE(m.find(R"("gate_x":null)"), std::string::npos);
}

TEST(TrialMcap, NoLogIsAClearError) {
  std::string err;
  (void)trial_mcap_bytes("", err);
  EXPECT_NE(err.find("no signal log"), std::string::npos);
  (void)trial_mcap_bytes("time,x\n1,2\n", err);
  EXPECT_NE(err.find("no t_s column"), std::string::npos);
}

}  // namespace

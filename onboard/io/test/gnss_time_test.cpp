// SPDX-License-Identifier: MIT
// GPS time of week: wrap-around differences, the TOW -> monotonic clock map under random latency
// and across the week rollover, and leader/follower fix pairing.
#include <gtest/gtest.h>

#include <random>

#include "airdock/io/gnss_time.hpp"

using namespace airdock::io::gnss;
using airdock::io::ubx::GnssFix;

TEST(GnssTime, TowDifferenceAcrossRollover) {
  EXPECT_EQ(tow_diff_ms(1000, 500), 500);
  EXPECT_EQ(tow_diff_ms(500, 1000), -500);
  EXPECT_EQ(tow_diff_ms(100, 604'799'900), 200);  // Sunday 00:00:00.1 vs Saturday 23:59:59.9
  EXPECT_EQ(tow_diff_ms(604'799'900, 100), -200);
}

TEST(GnssTime, ClockMapRecoversOffsetUnderPositiveLatency) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> latency_us(8'000, 60'000);  // serial + receiver output delay
  TowClock clock(32);
  const airdock::micros_t offset_us = 123'456'789;  // monotonic time at TOW 0 of this week
  std::uint32_t tow = 604'790'000;                  // 10 s before the rollover
  for (int i = 0; i < 200; ++i) {                   // 10 Hz for 20 s
    const airdock::micros_t epoch_local =
        offset_us + static_cast<airdock::micros_t>(tow) * 1000 + (i >= 100 ? kMsPerWeek * 1000 : 0);
    clock.observe(tow, epoch_local + latency_us(rng));
    tow = static_cast<std::uint32_t>((tow + 100) % kMsPerWeek);
  }
  EXPECT_EQ(clock.week_rollovers(), 1U);
  // Epoch 50 ms after the last one (new week): predicted within the smallest latency seen.
  const auto t = clock.to_local_us(tow);
  ASSERT_TRUE(t);
  const airdock::micros_t truth =
      offset_us + kMsPerWeek * 1000 + static_cast<airdock::micros_t>(tow) * 1000;
  EXPECT_GE(*t - truth, 8'000);
  EXPECT_LE(*t - truth, 12'000);
  EXPECT_FALSE(TowClock().to_local_us(0).has_value());
  EXPECT_FALSE(clock.to_local_us(700'000'000).has_value());
}

TEST(GnssTime, FixPairingBySameEpoch) {
  FixPairer pairer(0, 4);
  auto fix = [](std::uint32_t tow, double h) {
    GnssFix f;
    f.itow_ms = tow;
    f.height_m = h;
    return f;
  };
  // Leader fixes arrive late over the radio; follower fixes locally.
  EXPECT_FALSE(pairer.push_follower(fix(1000, 1)));
  EXPECT_FALSE(pairer.push_follower(fix(1100, 1)));
  EXPECT_FALSE(pairer.push_follower(fix(1200, 1)));
  auto p = pairer.push_leader(fix(1100, 2));
  ASSERT_TRUE(p);
  EXPECT_EQ(p->first.itow_ms, 1100U);
  EXPECT_EQ(p->first.height_m, 2.0);
  EXPECT_EQ(p->second.height_m, 1.0);
  EXPECT_EQ(pairer.dropped(), 1U);                 // follower 1000 can never be paired now
  EXPECT_FALSE(pairer.push_leader(fix(1150, 2)));  // no follower epoch 1150
  auto q = pairer.push_leader(fix(1200, 3));
  ASSERT_TRUE(q);
  EXPECT_EQ(q->second.itow_ms, 1200U);
  // Across the week rollover with a 20 ms tolerance (5 Hz vs 10 Hz receivers, offset epochs).
  FixPairer tol(20, 4);
  EXPECT_FALSE(tol.push_leader(fix(604'799'990, 0)));
  EXPECT_TRUE(tol.push_follower(fix(5, 0)));
}

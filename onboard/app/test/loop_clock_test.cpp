// SPDX-License-Identifier: MIT
#include "airdock/app/loop_clock.hpp"

#include <gtest/gtest.h>

namespace airdock::app {
namespace {

TEST(LoopClock, SimTickRoundTripsEveryField) {
  SimTick t;
  t.t_us = kSimEpochUs + 12'345'678;
  t.sent = {1, 2, 3, 40000, 5, 0xFFFFFFFFu};
  const auto b = encode(t);
  ASSERT_EQ(b.size(), kSimTickLen);
  EXPECT_EQ(b[0], 'A');
  EXPECT_EQ(b[3], 'T');
  // Little-endian t_us right after the magic.
  EXPECT_EQ(b[4], static_cast<std::uint8_t>(t.t_us & 0xFF));
  const auto d = decode_sim_tick(b);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->t_us, t.t_us);
  EXPECT_EQ(d->sent, t.sent);
}

TEST(LoopClock, SimAckRoundTripsIncludingTheHello) {
  for (micros_t t : {kSimHello, kSimEpochUs + 10'000}) {
    SimAck a;
    a.t_us = t;
    a.wake_us = kSimEpochUs + 20'000;
    a.to_autopilot = 3;
    a.to_gate = 7;
    const auto b = encode(a);
    ASSERT_EQ(b.size(), kSimAckLen);
    const auto d = decode_sim_ack(b);
    ASSERT_TRUE(d);
    EXPECT_EQ(d->t_us, t);
    EXPECT_EQ(d->wake_us, a.wake_us);
    EXPECT_EQ(d->to_autopilot, 3u);
    EXPECT_EQ(d->to_gate, 7u);
  }
}

TEST(LoopClock, WrongLengthOrMagicIsRejected) {
  auto tick = encode(SimTick{});
  auto ack = encode(SimAck{});
  EXPECT_FALSE(decode_sim_ack(tick));  // a tick is not an ack (length and magic)
  EXPECT_FALSE(decode_sim_tick(ack));
  tick.pop_back();
  EXPECT_FALSE(decode_sim_tick(tick));
  ack[2] = 'X';
  EXPECT_FALSE(decode_sim_ack(ack));
}

TEST(LoopClock, MonotonicClockAdvancesAndSleepReachesTheDeadline) {
  const micros_t a = monotonic_us();
  sleep_until_us(a + 2000, nullptr);
  EXPECT_GE(monotonic_us(), a + 2000);
}

}  // namespace
}  // namespace airdock::app

// SPDX-License-Identifier: MIT
#include "airdock/bench/can_port.hpp"

#include <gtest/gtest.h>

#include "gatecan/gatecan.hpp"

namespace airdock::bench {
namespace {

gatecan::CanFrame frame(std::uint8_t counter) {
  gatecan::GateStatus s;
  s.state = gatecan::GateState::Armed;
  s.force_cN = 123;
  return gatecan::encode(s, counter);
}

TEST(CanPort, DeliversInOrderAfterDelay) {
  CanPortConfig c;
  c.delay_us = 5000;
  CanPort p(c, world::Rng(1));
  for (std::uint8_t i = 0; i < 5; ++i) p.send(frame(i), 1000);
  EXPECT_FALSE(p.receive(1000 + 4000).has_value());
  int n = 0;
  while (auto r = p.receive(20000)) {
    EXPECT_EQ(r->first, frame(static_cast<std::uint8_t>(n)));
    ++n;
  }
  EXPECT_EQ(n, 5);
}

TEST(CanPort, LossAndCorruptionAreCaughtByTheReceiver) {
  CanPortConfig c;
  c.loss_prob = 0.2;
  c.corrupt_prob = 0.2;
  CanPort p(c, world::Rng(2));
  gatecan::Receiver rx(gatecan::Direction::GateToOnboard);
  for (int i = 0; i < 1000; ++i) p.send(frame(static_cast<std::uint8_t>(i & 0x0F)), i * 1000);
  int accepted = 0, rejected = 0;
  while (auto r = p.receive(2'000'000)) {
    if (rx.accept(r->first, r->second) == gatecan::Verdict::Accepted)
      ++accepted;
    else
      ++rejected;
  }
  EXPECT_NEAR(p.counters().lost, 200, 50);
  EXPECT_GT(p.counters().corrupted, 100u);
  // Every corrupted frame is rejected (a single bit flip always breaks the CRC-8 or the layout).
  EXPECT_GE(rejected, static_cast<int>(p.counters().corrupted));
  EXPECT_EQ(accepted + rejected, static_cast<int>(p.counters().delivered));
}

TEST(CanPort, DeadPortDropsEverything) {
  CanPort p(CanPortConfig{}, world::Rng(3));
  p.set_dead(true);
  p.send(frame(0), 0);
  EXPECT_FALSE(p.receive(1'000'000).has_value());
}

TEST(CanPort, FaultBurstAndExtraDelay) {
  CanPort p(CanPortConfig{}, world::Rng(3));
  p.set_fault(true, 0);
  p.send(frame(0), 0);
  EXPECT_FALSE(p.receive(1'000'000).has_value());
  EXPECT_EQ(p.counters().lost, 1u);
  p.set_fault(false, 200'000);
  p.send(frame(1), 1'000'000);
  EXPECT_FALSE(p.receive(1'199'000).has_value());
  EXPECT_TRUE(p.receive(1'201'000).has_value());
}

}  // namespace
}  // namespace airdock::bench

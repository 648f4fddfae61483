// SPDX-License-Identifier: MIT
#include "gatecan/clock.hpp"

#include <gtest/gtest.h>

#include <random>

using namespace airdock::gatecan;
using airdock::micros_t;

TEST(Wrap, DiffAcrossTheWrap) {
  EXPECT_EQ(wrap_diff_us(5, 0xFFFFFFFBu), 10);
  EXPECT_EQ(wrap_diff_us(0xFFFFFFFBu, 5), -10);
  EXPECT_EQ(wrap_diff_us(1000, 1000), 0);
}

TEST(Extender, IsMonotonicOverSeveralWraps) {
  ClockExtender e;
  std::uint32_t raw = 0xFFFF0000u;
  micros_t prev = e.extend(raw);
  for (int i = 0; i < 20000; ++i) {
    raw += 1'000'000u;  // one second a step: 5.5 wraps in 20000 s
    const micros_t now = e.extend(raw);
    ASSERT_EQ(now - prev, 1'000'000);
    prev = now;
  }
  EXPECT_GT(prev, static_cast<micros_t>(4) * 0x100000000LL);
}

// A gate clock started at a random point, drifting 40 ppm, status every 20 ms, receive delays of
// 0.2-3 ms (bus queueing, USB adapter, scheduling): the mapped contact time is within 1 ms,
// also across the 32-bit wrap.
TEST(OffsetEstimator, MapsGateTimeWithinOneMillisecondAcrossWrap) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> delay_us(200.0, 3000.0);
  ClockOffsetEstimator est;
  EXPECT_FALSE(est.to_local(0).has_value());
  const micros_t local0 = 5'000'000'000LL;  // onboard clock at gate time 0
  const double drift = 40e-6;
  const std::uint32_t gate_start = 0xFFFFFFFFu - 30'000'000u;  // wraps 30 s in
  double worst = 0;
  for (int k = 0; k < 6000; ++k) {  // 120 s
    const micros_t gate_elapsed = static_cast<micros_t>(k) * 20'000;
    const auto gate_raw =
        static_cast<std::uint32_t>(gate_start + static_cast<std::uint32_t>(gate_elapsed));
    const double true_local =
        static_cast<double>(local0) + static_cast<double>(gate_elapsed) * (1.0 + drift);
    est.add(gate_raw, static_cast<micros_t>(true_local + delay_us(rng)));
    if (k > 100) {
      // A contact stamped 7 ms after this status frame.
      const auto contact_raw = static_cast<std::uint32_t>(gate_raw + 7'000u);
      const double truth = true_local + 7'000.0 * (1.0 + drift);
      auto mapped = est.to_local(contact_raw);
      ASSERT_TRUE(mapped.has_value());
      worst = std::max(worst, std::abs(static_cast<double>(*mapped) - truth));
    }
  }
  EXPECT_LT(worst, 1000.0);
  EXPECT_NEAR(est.drift_ppm(), 40.0, 5.0);
}

TEST(OffsetEstimator, GateRebootResets) {
  ClockOffsetEstimator est;
  for (int k = 0; k < 10; ++k)
    est.add(100'000'000u + static_cast<std::uint32_t>(k) * 20'000u, 1'000'000 + k * 20'000);
  ASSERT_TRUE(est.offset_us().has_value());
  est.add(1'000u, 1'300'000);  // clock jumped back: reboot
  EXPECT_FALSE(est.offset_us().has_value());
}

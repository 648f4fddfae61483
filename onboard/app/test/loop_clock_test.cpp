// SPDX-License-Identifier: MIT
#include "airdock/app/loop_clock.hpp"

#include <poll.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <thread>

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

// Whether fd has something to read now (poll with a zero timeout).
bool readable_now(int fd) {
  pollfd p{fd, POLLIN, 0};
  return poll(&p, 1, 0) == 1 && (p.revents & POLLIN);
}

TEST(LoopClock, WakeSignalIsReadableFromRaiseToLower) {
  WakeSignal w;
  ASSERT_TRUE(w.ok());
  EXPECT_FALSE(readable_now(w.fd()));
  EXPECT_FALSE(w.lower());  // never raised
  w.raise();
  w.raise();  // two observations before the loop woke: one wake
  EXPECT_TRUE(readable_now(w.fd()));
  EXPECT_TRUE(w.lower());
  EXPECT_FALSE(readable_now(w.fd()));
  EXPECT_FALSE(w.lower());
}

TEST(LoopClock, WaitEndsAtTheDeadlineWhenNothingIsReadable) {
  WakeSignal w;
  ASSERT_TRUE(w.ok());
  const std::array<int, 1> fds{w.fd()};
  // A deadline already passed returns at once; a near one only once it has passed (the order of
  // the two clock readings, not a duration, is asserted).
  EXPECT_EQ(wait_until_us_or_readable(monotonic_us() - 1000, fds, nullptr), Wake::kDeadline);
  const micros_t deadline = monotonic_us() + 2000;
  EXPECT_EQ(wait_until_us_or_readable(deadline, fds, nullptr), Wake::kDeadline);
  EXPECT_GE(monotonic_us(), deadline);
  // No descriptors: the plain sleep.
  const micros_t d2 = monotonic_us() + 1000;
  EXPECT_EQ(wait_until_us_or_readable(d2, {}, nullptr), Wake::kDeadline);
  EXPECT_GE(monotonic_us(), d2);
}

TEST(LoopClock, WaitEndsWhenAnotherThreadRaisesTheSignal) {
  WakeSignal camera;
  WakeSignal other;
  ASSERT_TRUE(camera.ok() && other.ok());
  const std::array<int, 2> fds{other.fd(), camera.fd()};
  // Raised before the wait: readable at once, even with the deadline passed.
  camera.raise();
  EXPECT_EQ(wait_until_us_or_readable(monotonic_us() - 1, fds, nullptr), Wake::kReadable);
  EXPECT_TRUE(camera.lower());
  // Raised by another thread while the loop waits with a deadline an hour away: the wait ends
  // because of the signal (an hour cannot have passed; a hang is the test's timeout).
  std::thread t([&] { camera.raise(); });
  EXPECT_EQ(wait_until_us_or_readable(monotonic_us() + 3'600'000'000LL, fds, nullptr),
            Wake::kReadable);
  t.join();
  EXPECT_TRUE(camera.lower());
  EXPECT_FALSE(other.lower());
}

TEST(LoopClock, WaitReportsAHangUpAndRefusesTooManyDescriptors) {
  // A pipe whose writer is gone: readable (EOF), so the reader finds out, the wait does not hang.
  int p[2];
  ASSERT_EQ(pipe(p), 0);
  close(p[1]);
  const std::array<int, 1> hung{p[0]};
  EXPECT_EQ(wait_until_us_or_readable(monotonic_us() + 3'600'000'000LL, hung, nullptr),
            Wake::kReadable);
  close(p[0]);
  std::array<int, kMaxWaitFds + 1> many{};
  many.fill(0);
  errno = 0;
  EXPECT_EQ(wait_until_us_or_readable(monotonic_us() + 1000, many, nullptr), Wake::kError);
  EXPECT_EQ(errno, EINVAL);
  EXPECT_STREQ(to_string(Wake::kReadable), "readable");
}

}  // namespace
}  // namespace airdock::app

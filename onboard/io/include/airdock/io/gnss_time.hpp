// SPDX-License-Identifier: MIT
// GPS time of week (iTOW, ms, wraps at 604 800 000 every Sunday 00:00 GPS) for aligning fixes.
//  * tow_diff_ms: signed difference across the week rollover.
//  * TowClock: maps a fix's iTOW to the companion's monotonic clock. Each received fix gives
//    rx_us - tow_us = clock offset + transport latency (>= 0); the lower envelope over a sliding
//    window is the offset (latency is never negative, so the minimum is the least-delayed fix).
//    The window follows a slow drift of the companion's oscillator; the latency of each fix is
//    rx_us - to_local_us(itow).
//  * FixPairer: pairs the leader's relayed fix with the follower's own fix of the same epoch
//    (u-blox receivers align their measurement epochs to GPS time, so equal iTOW = same instant),
//    within a tolerance for receivers configured at different rates.
// Pure: time is passed in. Bounded memory (fixed windows). Not thread-safe.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <utility>

#include "airdock/io/ubx.hpp"
#include "airdock/time.hpp"

namespace airdock::io::gnss {

constexpr std::int64_t kMsPerWeek = 604'800'000;

// a - b in ms, wrapped to (-half week, +half week].
std::int64_t tow_diff_ms(std::uint32_t a_ms, std::uint32_t b_ms);

class TowClock {
 public:
  explicit TowClock(std::size_t window = 32) : window_(window) {}
  // Records a fix of epoch itow_ms received at rx_us. iTOW >= kMsPerWeek is ignored (invalid).
  void observe(std::uint32_t itow_ms, micros_t rx_us);
  bool valid() const { return !samples_.empty(); }
  // The companion's monotonic time of epoch itow_ms (nearest week to the last observation).
  std::optional<micros_t> to_local_us(std::uint32_t itow_ms) const;
  std::uint32_t week_rollovers() const { return rollovers_; }

 private:
  std::int64_t unwrap(std::uint32_t itow_ms) const;  // continuous ms since the first week
  std::size_t window_;
  std::deque<micros_t> samples_;   // rx_us - tow_us, oldest first
  std::int64_t last_tow_ms_ = -1;  // unwrapped
  std::uint32_t rollovers_ = 0;
};

class FixPairer {
 public:
  explicit FixPairer(std::int64_t tolerance_ms = 0, std::size_t depth = 16)
      : tol_ms_(tolerance_ms), depth_(depth) {}
  // Each returns the (leader, follower) pair when the new fix completes one; the paired fixes
  // and any older unpaired ones are dropped.
  std::optional<std::pair<ubx::GnssFix, ubx::GnssFix>> push_leader(const ubx::GnssFix& f);
  std::optional<std::pair<ubx::GnssFix, ubx::GnssFix>> push_follower(const ubx::GnssFix& f);
  std::uint64_t dropped() const { return dropped_; }

 private:
  std::optional<ubx::GnssFix> take_match(std::deque<ubx::GnssFix>& q, std::uint32_t itow_ms);
  void push(std::deque<ubx::GnssFix>& q, const ubx::GnssFix& f);
  std::int64_t tol_ms_;
  std::size_t depth_;
  std::deque<ubx::GnssFix> leader_, follower_;
  std::uint64_t dropped_ = 0;
};

}  // namespace airdock::io::gnss

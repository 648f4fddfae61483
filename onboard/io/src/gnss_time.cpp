// SPDX-License-Identifier: MIT
#include "airdock/io/gnss_time.hpp"

#include <algorithm>

namespace airdock::io::gnss {

std::int64_t tow_diff_ms(std::uint32_t a_ms, std::uint32_t b_ms) {
  std::int64_t d = (static_cast<std::int64_t>(a_ms) - static_cast<std::int64_t>(b_ms)) % kMsPerWeek;
  if (d > kMsPerWeek / 2) d -= kMsPerWeek;
  if (d <= -kMsPerWeek / 2) d += kMsPerWeek;
  return d;
}

std::int64_t TowClock::unwrap(std::uint32_t itow_ms) const {
  if (last_tow_ms_ < 0) return itow_ms;
  const std::uint32_t last_in_week = static_cast<std::uint32_t>(last_tow_ms_ % kMsPerWeek);
  return last_tow_ms_ + tow_diff_ms(itow_ms, last_in_week);
}

void TowClock::observe(std::uint32_t itow_ms, micros_t rx_us) {
  if (itow_ms >= kMsPerWeek) return;
  const std::int64_t t = unwrap(itow_ms);
  if (last_tow_ms_ >= 0 && t / kMsPerWeek > last_tow_ms_ / kMsPerWeek) ++rollovers_;
  last_tow_ms_ = std::max(last_tow_ms_, t);
  samples_.push_back(rx_us - t * 1000);
  while (samples_.size() > window_) samples_.pop_front();
}

std::optional<micros_t> TowClock::to_local_us(std::uint32_t itow_ms) const {
  if (samples_.empty() || itow_ms >= kMsPerWeek) return std::nullopt;
  const micros_t offset = *std::min_element(samples_.begin(), samples_.end());
  return unwrap(itow_ms) * 1000 + offset;
}

void FixPairer::push(std::deque<ubx::GnssFix>& q, const ubx::GnssFix& f) {
  q.push_back(f);
  while (q.size() > depth_) {
    q.pop_front();
    ++dropped_;
  }
}

std::optional<ubx::GnssFix> FixPairer::take_match(std::deque<ubx::GnssFix>& q,
                                                  std::uint32_t itow_ms) {
  for (auto it = q.begin(); it != q.end(); ++it) {
    const std::int64_t d = tow_diff_ms(it->itow_ms, itow_ms);
    if (d >= -tol_ms_ && d <= tol_ms_) {
      const ubx::GnssFix f = *it;
      dropped_ += static_cast<std::uint64_t>(it - q.begin());  // older ones can never pair now
      q.erase(q.begin(), it + 1);
      return f;
    }
  }
  return std::nullopt;
}

std::optional<std::pair<ubx::GnssFix, ubx::GnssFix>> FixPairer::push_leader(const ubx::GnssFix& f) {
  if (auto m = take_match(follower_, f.itow_ms)) return std::make_pair(f, *m);
  push(leader_, f);
  return std::nullopt;
}

std::optional<std::pair<ubx::GnssFix, ubx::GnssFix>> FixPairer::push_follower(
    const ubx::GnssFix& f) {
  if (auto m = take_match(leader_, f.itow_ms)) return std::make_pair(*m, f);
  push(follower_, f);
  return std::nullopt;
}

}  // namespace airdock::io::gnss

// SPDX-License-Identifier: MIT
#include "airdock/app/loop_clock.hpp"

#include <time.h>

#include <cerrno>

#include "airdock/le_bytes.hpp"

namespace airdock::app {

micros_t monotonic_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<micros_t>(ts.tv_sec) * 1'000'000 + ts.tv_nsec / 1000;
}

void sleep_until_us(micros_t t_us, const volatile std::sig_atomic_t* stop) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_us / 1'000'000);
  ts.tv_nsec = static_cast<long>((t_us % 1'000'000) * 1000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR &&
         !(stop && *stop)) {
  }
}

namespace {
constexpr std::array<std::uint8_t, 4> kTickMagic{'A', 'D', 'S', 'T'};
constexpr std::array<std::uint8_t, 4> kAckMagic{'A', 'D', 'S', 'A'};

bool magic_ok(std::span<const std::uint8_t> b, const std::array<std::uint8_t, 4>& m) {
  return b[0] == m[0] && b[1] == m[1] && b[2] == m[2] && b[3] == m[3];
}
}  // namespace

std::vector<std::uint8_t> encode(const SimTick& m) {
  std::vector<std::uint8_t> b(kTickMagic.begin(), kTickMagic.end());
  le::put(b, static_cast<std::uint64_t>(m.t_us), 8);
  for (std::uint32_t n : m.sent) le::put(b, n, 4);
  return b;
}

std::vector<std::uint8_t> encode(const SimAck& m) {
  std::vector<std::uint8_t> b(kAckMagic.begin(), kAckMagic.end());
  le::put(b, static_cast<std::uint64_t>(m.t_us), 8);
  le::put(b, static_cast<std::uint64_t>(m.wake_us), 8);
  le::put(b, m.to_autopilot, 4);
  le::put(b, m.to_gate, 4);
  return b;
}

std::optional<SimTick> decode_sim_tick(std::span<const std::uint8_t> b) {
  if (b.size() != kSimTickLen || !magic_ok(b, kTickMagic)) return std::nullopt;
  SimTick m;
  m.t_us = static_cast<micros_t>(le::get(b, 4, 8));
  for (std::size_t i = 0; i < kSimChannels; ++i)
    m.sent[i] = static_cast<std::uint32_t>(le::get(b, 12 + 4 * i, 4));
  return m;
}

std::optional<SimAck> decode_sim_ack(std::span<const std::uint8_t> b) {
  if (b.size() != kSimAckLen || !magic_ok(b, kAckMagic)) return std::nullopt;
  SimAck m;
  m.t_us = static_cast<micros_t>(le::get(b, 4, 8));
  m.wake_us = static_cast<micros_t>(le::get(b, 12, 8));
  m.to_autopilot = static_cast<std::uint32_t>(le::get(b, 20, 4));
  m.to_gate = static_cast<std::uint32_t>(le::get(b, 24, 4));
  return m;
}

}  // namespace airdock::app

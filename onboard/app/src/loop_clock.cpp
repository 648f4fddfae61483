// SPDX-License-Identifier: MIT
#include "airdock/app/loop_clock.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>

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

const char* to_string(Wake w) {
  switch (w) {
    case Wake::kDeadline:
      return "deadline";
    case Wake::kReadable:
      return "readable";
    case Wake::kStop:
      return "stop";
    case Wake::kError:
      return "error";
  }
  return "?";
}

Wake wait_until_us_or_readable(micros_t t_us, std::span<const int> fds,
                               const volatile std::sig_atomic_t* stop) {
  if (fds.empty()) {
    sleep_until_us(t_us, stop);
    return stop && *stop ? Wake::kStop : Wake::kDeadline;
  }
  if (fds.size() > kMaxWaitFds) {
    errno = EINVAL;
    return Wake::kError;
  }
  std::array<pollfd, kMaxWaitFds> p{};  // on the stack: the loop allocates nothing to wait
  for (std::size_t i = 0; i < fds.size(); ++i) p[i] = pollfd{fds[i], POLLIN, 0};
  for (;;) {
    // ppoll takes a relative timeout: recomputed from the absolute deadline on every pass, so a
    // signal's restart does not stretch the wait. A zero timeout still reports readiness.
    const micros_t left = std::max<micros_t>(0, t_us - monotonic_us());
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(left / 1'000'000);
    ts.tv_nsec = static_cast<long>((left % 1'000'000) * 1000);
    const int n = ppoll(p.data(), fds.size(), &ts, nullptr);
    if (n > 0) return Wake::kReadable;
    if (n < 0 && errno != EINTR) return Wake::kError;
    if (n < 0 && stop && *stop) return Wake::kStop;
    if (n == 0 && monotonic_us() >= t_us) return Wake::kDeadline;
  }
}

WakeSignal::WakeSignal() : fd_(eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {}

WakeSignal::~WakeSignal() {
  if (fd_ >= 0) close(fd_);
}

void WakeSignal::raise() {
  if (fd_ < 0) return;
  const std::uint64_t one = 1;
  // Only EAGAIN can fail it (the counter at 2^64 - 2: raised and never lowered); it stays raised.
  (void)!write(fd_, &one, sizeof one);
}

bool WakeSignal::lower() {
  if (fd_ < 0) return false;
  std::uint64_t count = 0;
  return read(fd_, &count, sizeof count) == static_cast<ssize_t>(sizeof count) && count > 0;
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

// SPDX-License-Identifier: MIT
// The onboard loop's clock sources, and the SIL lock-step protocol that drives the simulated one.
// Real time: monotonic_us() reads CLOCK_MONOTONIC in microseconds; sleep_until_us() sleeps to an
//   absolute CLOCK_MONOTONIC deadline (clock_nanosleep TIMER_ABSTIME, restarted after a signal
//   unless *stop is set). dock_onboard and the simulator (dock_bench --serve) share these.
//   wait_until_us_or_readable() is the same wait that also ends as soon as one of the given file
//   descriptors is readable (ppoll(2)): dock_onboard's loop wakes on its deadline or on a camera
//   observation, whichever comes first. WakeSignal is the descriptor one thread raises for
//   another (an eventfd(2) counter): the camera thread raises it when it queued an observation.
// Lock-step (loop.clock: sim; as PX4 SITL's lockstep, the simulator drives time): the simulator
//   sends a SimTick for every instant at which it delivered inputs or at which the companion asked
//   to wake: the companion's time at that instant (kSimEpochUs + simulated time, us) and how many
//   datagrams it sent on each input channel since the previous SimTick. The companion reads
//   exactly those datagrams (whatever order the kernel hands the sockets over in), stamps them
//   with the tick's time, runs its loop tick when that time has reached its deadline, and answers
//   with a SimAck: the time acknowledged, the next deadline it wants to wake at, and how many
//   datagrams it wrote to the autopilot and frames to the gate meanwhile. The simulator reads
//   exactly those before it steps on. So every receive time and every output depends only on the
//   simulated world and the seed: the same seed gives the same outputs, run after run.
//   The companion announces itself once with a SimAck whose t_us is kSimHello.
// Wire (little-endian): SimTick "ADST" | t_us i64 | sent u32 x kSimChannels  (36 bytes)
//                       SimAck  "ADSA" | t_us i64 | wake_us i64 | to_autopilot u32 | to_gate u32
//                       (28 bytes)
// Errors: decode_* return nullopt for a wrong length or magic (the caller counts and ignores it).
#pragma once

#include <array>
#include <csignal>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "airdock/time.hpp"

namespace airdock::app {

micros_t monotonic_us();
// Returns at t_us (CLOCK_MONOTONIC) or as soon as *stop is non-zero after a signal.
void sleep_until_us(micros_t t_us, const volatile std::sig_atomic_t* stop);

// Why wait_until_us_or_readable() returned: the deadline passed (also when it had passed on the
// call), a descriptor is readable (or has an error or hang-up for the reader to find; it is
// checked first, so a readable descriptor wins over a deadline that passed meanwhile), *stop was
// set by a signal, or ppoll failed (EBADF, ENOMEM, ...; errno says why; the caller must not
// spin on it).
enum class Wake : std::uint8_t { kDeadline, kReadable, kStop, kError };
const char* to_string(Wake w);
// Waits until t_us (CLOCK_MONOTONIC) or until one of `fds` is readable. No descriptors: the plain
// sleep to the deadline (sleep_until_us). More than kMaxWaitFds: kError (EINVAL).
constexpr std::size_t kMaxWaitFds = 8;
Wake wait_until_us_or_readable(micros_t t_us, std::span<const int> fds,
                               const volatile std::sig_atomic_t* stop);

// A readable descriptor one thread raises for another (eventfd, non-blocking, close-on-exec).
// raise() from any thread; lower() returns whether it was raised and makes fd() unreadable
// again. ok() is false when the kernel refused the eventfd (EMFILE, ENOMEM: errno says why);
// raise() and lower() are then no-ops and fd() is -1.
class WakeSignal {
 public:
  WakeSignal();
  ~WakeSignal();
  WakeSignal(const WakeSignal&) = delete;
  WakeSignal& operator=(const WakeSignal&) = delete;
  bool ok() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  void raise();
  bool lower();

 private:
  int fd_ = -1;
};

// The simulator's input channels to the companion, in SimTick::sent order.
enum class SimChannel : std::uint8_t { Autopilot, Gnss, LeaderGnss, Camera, Gate, Command };
constexpr std::size_t kSimChannels = 6;
// The companion's clock at simulated time 0: 1000 s after its boot, so no stamp is near zero.
constexpr micros_t kSimEpochUs = 1'000'000'000;
constexpr micros_t kSimHello = -1;

struct SimTick {
  micros_t t_us = 0;
  std::array<std::uint32_t, kSimChannels> sent{};
};
struct SimAck {
  micros_t t_us = kSimHello;
  micros_t wake_us = 0;
  std::uint32_t to_autopilot = 0;
  std::uint32_t to_gate = 0;
};
constexpr std::size_t kSimTickLen = 4 + 8 + 4 * kSimChannels;
constexpr std::size_t kSimAckLen = 4 + 8 + 8 + 4 + 4;

std::vector<std::uint8_t> encode(const SimTick& m);
std::vector<std::uint8_t> encode(const SimAck& m);
std::optional<SimTick> decode_sim_tick(std::span<const std::uint8_t> b);
std::optional<SimAck> decode_sim_ack(std::span<const std::uint8_t> b);

}  // namespace airdock::app

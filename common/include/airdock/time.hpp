// SPDX-License-Identifier: MIT
// Time on every side of airdock: signed 64-bit microseconds of a monotonic clock
// (CLOCK_MONOTONIC on Linux, the free-running timer on the MCU extended to 64 bits, the simulated
// clock in the bench). Always passed in explicitly; no library reads a clock itself.
// int64_t, never long: on 32-bit ARM Linux long is 4 bytes.
#pragma once

#include <cstdint>

namespace airdock {

using micros_t = std::int64_t;

constexpr micros_t kMicrosPerSecond = 1'000'000;

constexpr double to_seconds(micros_t t_us) {
  return static_cast<double>(t_us) * 1e-6;
}
constexpr micros_t from_seconds(double t_s) {
  return static_cast<micros_t>(t_s * 1e6 + (t_s >= 0.0 ? 0.5 : -0.5));
}

}  // namespace airdock

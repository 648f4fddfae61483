// SPDX-License-Identifier: MIT
// Little-endian integers in byte buffers, for the Linux side's own wire and file formats (the
// lock-step clock, tag/CAN/frame records, the raw log's record header, the camera frame stream).
// put() appends the low `bytes` bytes of v (1..8) to a vector, or stores them at out[at..];
// get() reads `bytes` bytes at b[at..] into the low bytes of the result. The caller has checked
// the lengths: these never check bounds. Header-only, no allocation beyond the vector's own.
// (The CAN protocol's payloads have their own packing in common/gatecan.)
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace airdock::le {

inline void put(std::vector<std::uint8_t>& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

inline void put(std::span<std::uint8_t> out, std::size_t at, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i)
    out[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
}

inline std::uint64_t get(std::span<const std::uint8_t> b, std::size_t at, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = v << 8 | b[at + static_cast<std::size_t>(i)];
  return v;
}

}  // namespace airdock::le

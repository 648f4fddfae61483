// SPDX-License-Identifier: MIT
// SHA-256 (FIPS 180-4 §6.2), for MAVLink 2 message signing (mavlink_signing.hpp). Incremental:
// update() any number of times, then final() once (the object is then spent; reset() reuses it).
// Pure, no allocation, no I/O; tested against the FIPS 180-4 / NIST CAVP example vectors.
// Not constant-time with respect to the message length (the key length is fixed), which MAVLink
// signing does not need: the attacker sees the message anyway.
#pragma once

#include <array>
#include <cstdint>
#include <span>

namespace airdock::io {

class Sha256 {
 public:
  using Digest = std::array<std::uint8_t, 32>;
  Sha256() { reset(); }
  void reset();
  void update(std::span<const std::uint8_t> bytes);
  Digest final();
  static Digest of(std::span<const std::uint8_t> bytes) {
    Sha256 h;
    h.update(bytes);
    return h.final();
  }

 private:
  void block(const std::uint8_t* p);
  std::array<std::uint32_t, 8> h_{};
  std::array<std::uint8_t, 64> buf_{};
  std::size_t fill_ = 0;
  std::uint64_t bytes_ = 0;
};

}  // namespace airdock::io

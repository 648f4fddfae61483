// SPDX-License-Identifier: MIT
// gatecan E2E protection: CRC-8 SAE J1850 and the frame's protection header, in the manner of
// AUTOSAR E2E profile 1 (not claimed interoperable with it).
//
// Every gatecan frame is laid out as
//   byte 0      CRC-8 SAE J1850 (poly 0x1D, init 0xFF, xor-out 0xFF) over
//               [data_id low byte, data_id high byte, bytes 1 .. dlc-1]
//   byte 1      bits 7..4: layout version (kLayoutVersion), bits 3..0: alive counter (0..15)
//   bytes 2..   payload (at most 6 bytes), little-endian fields
// The data ID is per message (see messages.hpp), so a frame copied onto another ID fails its CRC.
//
// Request frames (onboard -> gate frames that change the gate: GateCommand, ParamSet) are also
// bound to the gate's clock, so that a frame can act once and only while it is fresh:
//   freshness value FV = bits 29..14 of the gate's u32 microsecond clock (one tick = 2^14 us =
//   16.384 ms, FV wraps every 2^30 us = 17.9 min), as the sender last learnt it from GateTime;
//   byte 3 carries FV's low byte (the stamp); the CRC covers data ID, FV (2 bytes LE), bytes 1..
// The gate reconstructs FV as the value with that low byte nearest its own clock (-128..+127
// ticks), so any frame from outside that +-2.1 s range has a different FV high byte: a
// difference confined to one byte is always caught by this CRC (burst <= 8 bits), so such a
// frame fails its CRC. The receiver (link.hpp) accepts a request only when FV is at most
// kFreshnessMaxAge ticks old, at most kFreshnessMaxLead ahead, and strictly newer than the last
// accepted request of that ID (docs/protocol.md, "Freshness").
// Pure functions, no allocation, usable on the MCU and in ISRs. Cost: O(dlc), table-driven.
#pragma once

#include <cstddef>
#include <cstdint>

namespace airdock::gatecan {

// Bumped on any change of a frame's layout. 2: request frames carry the freshness stamp.
inline constexpr std::uint8_t kLayoutVersion = 2;
inline constexpr std::uint8_t kHeaderBytes = 2;  // CRC + version/counter
inline constexpr std::uint8_t kMaxPayload = 6;   // 8 - kHeaderBytes

// A classic CAN 2.0A frame as both sides see it (11-bit ID, 0..8 data bytes).
struct CanFrame {
  std::uint32_t id = 0;
  std::uint8_t dlc = 0;
  std::uint8_t data[8] = {};
};

// Same ID, DLC and the first DLC data bytes (never memcmp frames: the struct has padding).
inline bool operator==(const CanFrame& a, const CanFrame& b) {
  if (a.id != b.id || a.dlc != b.dlc) return false;
  for (std::uint8_t i = 0; i < a.dlc && i < 8; ++i)
    if (a.data[i] != b.data[i]) return false;
  return true;
}

// CRC-8 SAE J1850 over `len` bytes, starting from `crc` (pass 0xFF for a fresh CRC) and WITHOUT
// the final xor; crc8_j1850() below applies it. Check value over ASCII "123456789": 0x4B.
std::uint8_t crc8_j1850_update(std::uint8_t crc, const std::uint8_t* bytes, std::size_t len);
std::uint8_t crc8_j1850(const std::uint8_t* bytes, std::size_t len);

// The CRC that byte 0 of `frame` must carry for `data_id` (frame.dlc must be 2..8).
std::uint8_t frame_crc(const CanFrame& frame, std::uint16_t data_id);

// Writes the version/counter byte and then the CRC into a frame whose id, dlc and payload are set.
void protect(CanFrame& frame, std::uint16_t data_id, std::uint8_t counter);

// ---- freshness of request frames (see the file comment)
inline constexpr unsigned kFreshnessShift = 14;       // one tick = 16.384 ms of the gate clock
inline constexpr std::uint8_t kFreshnessByte = 3;     // frame byte that carries FV's low byte
inline constexpr std::int32_t kFreshnessMaxAge = 15;  // ticks: 245.8 ms
inline constexpr std::int32_t kFreshnessMaxLead = 6;  // ticks: 98.3 ms (sender bursts, jitter)

// FV of a gate clock reading.
constexpr std::uint16_t freshness_at(std::uint32_t gate_time_us) {
  return static_cast<std::uint16_t>((gate_time_us >> kFreshnessShift) & 0xFFFFu);
}
// Signed a - b in ticks, across the FV wrap (|a - b| < 2^15 ticks).
constexpr std::int32_t freshness_diff(std::uint16_t a, std::uint16_t b) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(a - b));
}
// The FV with low byte `stamp` nearest to `now_fv`: now_fv - 128 .. now_fv + 127.
constexpr std::uint16_t reconstruct_freshness(std::uint8_t stamp, std::uint16_t now_fv) {
  const auto d = static_cast<std::int8_t>(static_cast<std::uint8_t>(stamp - (now_fv & 0xFFu)));
  return static_cast<std::uint16_t>(now_fv + d);
}
// CRC of a request frame: over data ID, FV (low byte first), bytes 1 .. dlc-1.
std::uint8_t frame_crc(const CanFrame& frame, std::uint16_t data_id, std::uint16_t freshness);
// Writes the stamp (byte 3), the version/counter byte and the CRC of a request frame.
void protect(CanFrame& frame, std::uint16_t data_id, std::uint8_t counter, std::uint16_t freshness);

inline std::uint8_t frame_counter(const CanFrame& frame) {
  return frame.data[1] & 0x0Fu;
}
inline std::uint8_t frame_version(const CanFrame& frame) {
  return static_cast<std::uint8_t>(frame.data[1] >> 4);
}

}  // namespace airdock::gatecan

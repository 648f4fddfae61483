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
// Pure functions, no allocation, usable on the MCU and in ISRs. Cost: O(dlc), table-driven.
#pragma once

#include <cstddef>
#include <cstdint>

namespace airdock::gatecan {

inline constexpr std::uint8_t kLayoutVersion = 1;  // bumped on any change of a frame's layout
inline constexpr std::uint8_t kHeaderBytes = 2;    // CRC + version/counter
inline constexpr std::uint8_t kMaxPayload = 6;     // 8 - kHeaderBytes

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

inline std::uint8_t frame_counter(const CanFrame& frame) {
  return frame.data[1] & 0x0Fu;
}
inline std::uint8_t frame_version(const CanFrame& frame) {
  return static_cast<std::uint8_t>(frame.data[1] >> 4);
}

}  // namespace airdock::gatecan

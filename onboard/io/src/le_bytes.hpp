// SPDX-License-Identifier: MIT
// Little-endian field access for wire formats (MAVLink and UBX are both little-endian). Explicit
// shifts, not memcpy of host integers, so the code is right on any host byte order. Callers
// guarantee offset + size <= buffer size (the payload layouts are fixed and checked by tests).
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>

namespace airdock::io::detail {

inline void put_u8(std::uint8_t* p, std::size_t off, std::uint8_t v) {
  p[off] = v;
}
inline void put_u16(std::uint8_t* p, std::size_t off, std::uint16_t v) {
  p[off] = static_cast<std::uint8_t>(v);
  p[off + 1] = static_cast<std::uint8_t>(v >> 8);
}
inline void put_u32(std::uint8_t* p, std::size_t off, std::uint32_t v) {
  for (int i = 0; i < 4; ++i)
    p[off + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline void put_u64(std::uint8_t* p, std::size_t off, std::uint64_t v) {
  for (int i = 0; i < 8; ++i)
    p[off + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline void put_i8(std::uint8_t* p, std::size_t off, std::int8_t v) {
  p[off] = static_cast<std::uint8_t>(v);
}
inline void put_i16(std::uint8_t* p, std::size_t off, std::int16_t v) {
  put_u16(p, off, static_cast<std::uint16_t>(v));
}
inline void put_i32(std::uint8_t* p, std::size_t off, std::int32_t v) {
  put_u32(p, off, static_cast<std::uint32_t>(v));
}
inline void put_i64(std::uint8_t* p, std::size_t off, std::int64_t v) {
  put_u64(p, off, static_cast<std::uint64_t>(v));
}
inline void put_f32(std::uint8_t* p, std::size_t off, float v) {
  put_u32(p, off, std::bit_cast<std::uint32_t>(v));
}

inline std::uint8_t get_u8(const std::uint8_t* p, std::size_t off) {
  return p[off];
}
inline std::uint16_t get_u16(const std::uint8_t* p, std::size_t off) {
  return static_cast<std::uint16_t>(p[off] | (p[off + 1] << 8));
}
inline std::uint32_t get_u32(const std::uint8_t* p, std::size_t off) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[off + static_cast<std::size_t>(i)];
  return v;
}
inline std::uint64_t get_u64(const std::uint8_t* p, std::size_t off) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[off + static_cast<std::size_t>(i)];
  return v;
}
inline std::int8_t get_i8(const std::uint8_t* p, std::size_t off) {
  return static_cast<std::int8_t>(p[off]);
}
inline std::int16_t get_i16(const std::uint8_t* p, std::size_t off) {
  return static_cast<std::int16_t>(get_u16(p, off));
}
inline std::int32_t get_i32(const std::uint8_t* p, std::size_t off) {
  return static_cast<std::int32_t>(get_u32(p, off));
}
inline std::int64_t get_i64(const std::uint8_t* p, std::size_t off) {
  return static_cast<std::int64_t>(get_u64(p, off));
}
inline float get_f32(const std::uint8_t* p, std::size_t off) {
  return std::bit_cast<float>(get_u32(p, off));
}

}  // namespace airdock::io::detail

// SPDX-License-Identifier: MIT
#include "gatecan/e2e.hpp"

namespace airdock::gatecan {
namespace {

// Table for polynomial 0x1D (x^8 + x^4 + x^3 + x^2 + 1), MSB first, built at compile time.
struct Crc8Table {
  std::uint8_t v[256];
};
constexpr Crc8Table make_table() {
  Crc8Table t{};
  for (unsigned i = 0; i < 256; ++i) {
    unsigned c = i;
    for (int b = 0; b < 8; ++b) c = (c & 0x80u) ? ((c << 1) ^ 0x1Du) : (c << 1);
    t.v[i] = static_cast<std::uint8_t>(c & 0xFFu);
  }
  return t;
}
constexpr Crc8Table kTable = make_table();

}  // namespace

std::uint8_t crc8_j1850_update(std::uint8_t crc, const std::uint8_t* bytes, std::size_t len) {
  for (std::size_t i = 0; i < len; ++i) crc = kTable.v[crc ^ bytes[i]];
  return crc;
}

std::uint8_t crc8_j1850(const std::uint8_t* bytes, std::size_t len) {
  return static_cast<std::uint8_t>(crc8_j1850_update(0xFF, bytes, len) ^ 0xFFu);
}

std::uint8_t frame_crc(const CanFrame& frame, std::uint16_t data_id) {
  const std::uint8_t id_bytes[2] = {static_cast<std::uint8_t>(data_id & 0xFFu),
                                    static_cast<std::uint8_t>(data_id >> 8)};
  std::uint8_t crc = crc8_j1850_update(0xFF, id_bytes, 2);
  const std::size_t n = frame.dlc > 8 ? 8 : frame.dlc;
  if (n > 1) crc = crc8_j1850_update(crc, &frame.data[1], n - 1);
  return static_cast<std::uint8_t>(crc ^ 0xFFu);
}

std::uint8_t frame_crc(const CanFrame& frame, std::uint16_t data_id, std::uint16_t freshness) {
  const std::uint8_t head[4] = {
      static_cast<std::uint8_t>(data_id & 0xFFu), static_cast<std::uint8_t>(data_id >> 8),
      static_cast<std::uint8_t>(freshness & 0xFFu), static_cast<std::uint8_t>(freshness >> 8)};
  std::uint8_t crc = crc8_j1850_update(0xFF, head, 4);
  const std::size_t n = frame.dlc > 8 ? 8 : frame.dlc;
  if (n > 1) crc = crc8_j1850_update(crc, &frame.data[1], n - 1);
  return static_cast<std::uint8_t>(crc ^ 0xFFu);
}

void protect(CanFrame& frame, std::uint16_t data_id, std::uint8_t counter,
             std::uint16_t freshness) {
  frame.data[kFreshnessByte] = static_cast<std::uint8_t>(freshness & 0xFFu);
  frame.data[1] = static_cast<std::uint8_t>((kLayoutVersion << 4) | (counter & 0x0Fu));
  frame.data[0] = frame_crc(frame, data_id, freshness);
}

void protect(CanFrame& frame, std::uint16_t data_id, std::uint8_t counter) {
  frame.data[1] = static_cast<std::uint8_t>((kLayoutVersion << 4) | (counter & 0x0Fu));
  frame.data[0] = frame_crc(frame, data_id);
}

}  // namespace airdock::gatecan

// SPDX-License-Identifier: MIT
#include "gatecan/params.hpp"

#include "gatecan/messages.hpp"

namespace airdock::gatecan {
namespace {

struct Crc32Table {
  std::uint32_t v[256];
};
constexpr Crc32Table make_table() {
  Crc32Table t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int b = 0; b < 8; ++b) c = (c & 1u) ? (0xEDB88320u ^ (c >> 1)) : (c >> 1);
    t.v[i] = c;
  }
  return t;
}
constexpr Crc32Table kCrc32 = make_table();

}  // namespace

const ParamDef* param_table() {
  return kParamDefs;
}

const ParamDef* find_param(std::uint8_t index) {
  return index < kParamCount ? &kParamDefs[index] : nullptr;
}

ParamValues default_params() {
  ParamValues p{};
  for (std::size_t i = 0; i < kParamCount; ++i) p.v[i] = kParamDefs[i].default_value;
  return p;
}

bool params_valid(const ParamValues& p) {
  for (std::size_t i = 0; i < kParamCount; ++i)
    if (p.v[i] < kParamDefs[i].min || p.v[i] > kParamDefs[i].max) return false;
  return true;
}

std::uint32_t crc32_ieee(const std::uint8_t* bytes, std::size_t len, std::uint32_t crc) {
  crc = ~crc;
  for (std::size_t i = 0; i < len; ++i) crc = kCrc32.v[(crc ^ bytes[i]) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

std::uint32_t config_hash(const ParamValues& p) {
  std::uint8_t buf[1 + 4 * kParamCount];
  buf[0] = kProtocolMajor;
  for (std::size_t i = 0; i < kParamCount; ++i) {
    const auto u = static_cast<std::uint32_t>(p.v[i]);
    for (std::size_t b = 0; b < 4; ++b)
      buf[1 + 4 * i + b] = static_cast<std::uint8_t>((u >> (8 * b)) & 0xFFu);
  }
  return crc32_ieee(buf, sizeof buf);
}

}  // namespace airdock::gatecan

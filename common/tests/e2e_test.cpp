// SPDX-License-Identifier: MIT
#include "gatecan/e2e.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

using namespace airdock::gatecan;

TEST(Crc8J1850, CheckValueOf123456789Is0x4B) {
  const char* s = "123456789";
  EXPECT_EQ(crc8_j1850(reinterpret_cast<const std::uint8_t*>(s), std::strlen(s)), 0x4B);
}

TEST(Crc8J1850, EmptyInputIsInitXorOut) {
  EXPECT_EQ(crc8_j1850(nullptr, 0), 0x00);  // 0xFF ^ 0xFF
}

// Bitwise reference straight from the polynomial, to check the table.
static std::uint8_t crc_bitwise(const std::uint8_t* p, std::size_t n) {
  std::uint8_t crc = 0xFF;
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= p[i];
    for (int b = 0; b < 8; ++b)
      crc = static_cast<std::uint8_t>((crc & 0x80) ? ((crc << 1) ^ 0x1D) : (crc << 1));
  }
  return static_cast<std::uint8_t>(crc ^ 0xFF);
}

TEST(Crc8J1850, TableMatchesBitwiseOnRandomData) {
  std::mt19937 rng(1);
  for (int k = 0; k < 2000; ++k) {
    std::uint8_t buf[16];
    const std::size_t n = rng() % 17;
    for (auto& b : buf) b = static_cast<std::uint8_t>(rng());
    ASSERT_EQ(crc8_j1850(buf, n), crc_bitwise(buf, n));
  }
}

TEST(Protect, DetectsEverySingleBitFlip) {
  CanFrame f{};
  f.id = 0x100;
  f.dlc = 8;
  for (int i = 2; i < 8; ++i) f.data[i] = static_cast<std::uint8_t>(0x11 * i);
  protect(f, 0x4100, 5);
  EXPECT_EQ(frame_counter(f), 5);
  EXPECT_EQ(frame_version(f), kLayoutVersion);
  ASSERT_EQ(frame_crc(f, 0x4100), f.data[0]);
  for (int byte = 0; byte < 8; ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      CanFrame g = f;
      g.data[byte] ^= static_cast<std::uint8_t>(1u << bit);
      EXPECT_NE(frame_crc(g, 0x4100), g.data[0]) << "byte " << byte << " bit " << bit;
    }
  }
}

TEST(Protect, DataIdSeparatesMessages) {
  CanFrame f{};
  f.dlc = 8;
  protect(f, 0x4100, 0);
  EXPECT_NE(frame_crc(f, 0x4101), f.data[0]);
}

// SPDX-License-Identifier: MIT
// airdock::le: little-endian packing, the byte order every Linux-side record relies on.
#include "airdock/le_bytes.hpp"

#include <gtest/gtest.h>

#include <array>

TEST(LeBytes, AppendsStoresAndReadsLowBytesFirst) {
  std::vector<std::uint8_t> b;
  airdock::le::put(b, 0x0102030405060708ULL, 8);
  airdock::le::put(b, 0xA1B2, 2);
  airdock::le::put(b, 0xFFFFFFFF'000000C3ULL, 1);  // only the low byte
  const std::vector<std::uint8_t> want{8, 7, 6, 5, 4, 3, 2, 1, 0xB2, 0xA1, 0xC3};
  EXPECT_EQ(b, want);
  EXPECT_EQ(airdock::le::get(b, 0, 8), 0x0102030405060708ULL);
  EXPECT_EQ(airdock::le::get(b, 8, 2), 0xA1B2U);
  EXPECT_EQ(airdock::le::get(b, 2, 4), 0x03040506U);
  std::array<std::uint8_t, 6> a{};
  airdock::le::put(a, 1, 0x11223344, 4);
  EXPECT_EQ(a, (std::array<std::uint8_t, 6>{0, 0x44, 0x33, 0x22, 0x11, 0}));
  // A negative time survives the round trip through its two's complement.
  std::vector<std::uint8_t> t;
  airdock::le::put(t, static_cast<std::uint64_t>(std::int64_t{-42}), 8);
  EXPECT_EQ(static_cast<std::int64_t>(airdock::le::get(t, 0, 8)), -42);
}

// SPDX-License-Identifier: MIT
#include "gatecan/params.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "gatecan/messages.hpp"

using namespace airdock::gatecan;

TEST(Params, TableIsCompleteAndDefaultsValid) {
  const ParamDef* t = param_table();
  for (std::size_t i = 0; i < kParamCount; ++i) {
    EXPECT_EQ(static_cast<std::size_t>(t[i].index), i);
    EXPECT_NE(std::strlen(t[i].name), 0u);
    EXPECT_LE(t[i].min, t[i].default_value);
    EXPECT_LE(t[i].default_value, t[i].max);
  }
  EXPECT_EQ(find_param(static_cast<std::uint8_t>(kParamCount)), nullptr);
  EXPECT_TRUE(params_valid(default_params()));
}

TEST(Params, OutOfRangeIsInvalid) {
  ParamValues p = default_params();
  p.set(ParamIndex::ServoRate_Hz, 20);
  EXPECT_FALSE(params_valid(p));
}

TEST(Crc32, CheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(crc32_ieee(reinterpret_cast<const std::uint8_t*>(s), 9), 0xCBF43926u);
}

TEST(ConfigHash, ChangesWithAnyValueAndIsStable) {
  const ParamValues d = default_params();
  const std::uint32_t h = config_hash(d);
  EXPECT_EQ(h, config_hash(default_params()));
  for (std::size_t i = 0; i < kParamCount; ++i) {
    ParamValues p = d;
    p.v[i] += 1;
    EXPECT_NE(config_hash(p), h) << "parameter " << i;
  }
}

// The test value docs/protocol.md gives, over the values of its default column (written out
// here, not taken from default_params(), so that the documented number stays checkable).
TEST(ConfigHash, DocumentedTestValue) {
  const ParamValues p = {{3000, 2, 16, 1000, 2000, 50, 6000, 80000, 500, 10000, 0, 0, 0, 0, 40}};
  EXPECT_EQ(config_hash(p), 0x1338004Eu);
  EXPECT_EQ(release_code(config_hash(p)), 0x417D4C1Du);
}

// SPDX-License-Identifier: MIT
#include "gatecan/params.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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

// docs/protocol.md's parameter table is the table in params.hpp: every row (index, name, unit,
// min, max, default) and no row more or less. A default changed in the header without the docs
// (or the other way round) fails here.
std::vector<std::string> cells(const std::string& row) {
  std::vector<std::string> out;
  std::stringstream ss(row);
  std::string c;
  std::getline(ss, c, '|');  // before the first bar
  while (std::getline(ss, c, '|')) {
    const auto b = c.find_first_not_of(' ');
    const auto e = c.find_last_not_of(' ');
    out.push_back(b == std::string::npos ? std::string() : c.substr(b, e - b + 1));
  }
  return out;
}

TEST(Params, ProtocolDocTableIsTheHeaderTable) {
  std::ifstream in(AIRDOCK_PROTOCOL_MD);
  ASSERT_TRUE(in) << AIRDOCK_PROTOCOL_MD;
  std::string line;
  bool in_table = false;
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    if (line.rfind("| index | name | unit | min | max | default |", 0) == 0) {
      in_table = true;
      continue;
    }
    if (!in_table || line.rfind("| ---", 0) == 0) continue;
    if (line.rfind("|", 0) != 0) break;
    const auto c = cells(line);
    ASSERT_GE(c.size(), 6u) << line;
    const std::size_t i = std::strtoul(c[0].c_str(), nullptr, 10);
    ASSERT_LT(i, kParamCount) << line;
    ASSERT_EQ(i, rows) << "rows out of index order: " << line;
    const ParamDef& p = kParamDefs[i];
    const std::string name = c[1].substr(0, c[1].find(' '));
    EXPECT_EQ(name, p.name) << line;
    EXPECT_EQ(c[2], p.unit) << line;
    EXPECT_EQ(std::strtol(c[3].c_str(), nullptr, 10), p.min) << line;
    EXPECT_EQ(std::strtol(c[4].c_str(), nullptr, 10), p.max) << line;
    EXPECT_EQ(std::strtol(c[5].c_str(), nullptr, 10), p.default_value) << line;
    ++rows;
  }
  EXPECT_EQ(rows, kParamCount) << "docs/protocol.md lists " << rows << " parameters";
}

TEST(Params, DefaultsAreTheTable) {
  const ParamValues d = default_params();
  for (std::size_t i = 0; i < kParamCount; ++i) {
    EXPECT_EQ(d.v[i], kParamDefs[i].default_value);
    EXPECT_EQ(d.v[i], param_default(static_cast<ParamIndex>(i)));
  }
  // The flown contact threshold (the logic's Config defaults read the same table).
  EXPECT_EQ(param_default(ParamIndex::ContactThreshold_mN), 3'000);
}

// The test value docs/protocol.md gives, over the values of its default column (written out
// here, not taken from default_params(), so that the documented number stays checkable).
TEST(ConfigHash, DocumentedTestValue) {
  const ParamValues p = {{3000, 2, 16, 1000, 2000, 50, 6000, 80000, 500, 10000, 0, 0, 0, 0, 40}};
  EXPECT_EQ(config_hash(p), 0x1338004Eu);
  EXPECT_EQ(release_code(config_hash(p)), 0x417D4C1Du);
}

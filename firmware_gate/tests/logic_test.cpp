// SPDX-License-Identifier: MIT
// Host run of the gate-logic test vectors (the same table runs on the Cortex-M4 in QEMU).
#include <gtest/gtest.h>

#include <string>

#include "vectors/logic_vectors.hpp"

namespace airdock::gate::vectors {
namespace {

class LogicVectors : public ::testing::TestWithParam<std::size_t> {};

TEST_P(LogicVectors, Passes) {
  const Vector& v = kVectors[GetParam()];
  VectorCtx ctx;
  v.run(ctx);
  EXPECT_EQ(ctx.failed_expr, nullptr)
      << v.name << ": check failed at logic_vectors.cpp:" << ctx.failed_line << ": "
      << (ctx.failed_expr ? ctx.failed_expr : "");
  EXPECT_GT(ctx.checks, 0u) << v.name << " asserted nothing";
}

INSTANTIATE_TEST_SUITE_P(All, LogicVectors, ::testing::Range<std::size_t>(0, kNumVectors),
                         [](const ::testing::TestParamInfo<std::size_t>& i) {
                           return std::string(kVectors[i.param].name);
                         });

}  // namespace
}  // namespace airdock::gate::vectors

// SPDX-License-Identifier: MIT
#include "airdock/world/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace airdock::world {
namespace {

TEST(Rng, SameSeedSameSequence) {
  Rng a(42), b(42);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.next_u64(), b.next_u64());
  Rng c(43);
  EXPECT_NE(Rng(42).next_u64(), c.next_u64());
}

TEST(Rng, StreamsIndependentOfDrawPosition) {
  Rng a(7);
  Rng s1 = a.stream(3);
  for (int i = 0; i < 10; ++i) a.next_u64();
  Rng s2 = a.stream(3);
  EXPECT_EQ(s1.next_u64(), s2.next_u64());
  EXPECT_NE(a.stream(3).next_u64(), a.stream(4).next_u64());
}

TEST(Rng, UniformAndNormalMoments) {
  Rng r(1);
  const int n = 200000;
  double su = 0, sn = 0, sn2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    const double x = r.normal();
    sn += x;
    sn2 += x * x;
  }
  EXPECT_NEAR(su / n, 0.5, 0.005);
  EXPECT_NEAR(sn / n, 0.0, 0.01);
  EXPECT_NEAR(std::sqrt(sn2 / n), 1.0, 0.01);
}

}  // namespace
}  // namespace airdock::world

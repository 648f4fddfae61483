// SPDX-License-Identifier: MIT
#include "airdock/world/hx711.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace airdock::world {
namespace {

// HX711 datasheet: output settling time 50 ms at 80 Hz (four conversion periods), 400 ms at 10 Hz.
// A 10 N step reaches half at two periods and all of it at four, not before.
TEST(Hx711Settling, StepSettlesInFourConversionPeriods) {
  for (const double rate : {80.0, 10.0}) {
    Hx711Settling h(rate, 0.001);
    const int n = static_cast<int>(std::lround(1000.0 / rate));
    EXPECT_NEAR(h.settling_s(), 4.0 / rate, 0.05 * 4.0 / rate);  // 13 ms steps at 80 Hz
    h.step(0.0);                                                 // settled at zero
    double y = 0.0;
    for (int i = 1; i <= 4 * n; ++i) {
      y = h.step(10.0);
      // Four boxcars of n samples: the step response spans 4n - 3 samples, half way at 2n - 1.
      if (i == 2 * n - 1) {
        EXPECT_NEAR(y, 5.0, 0.3) << rate;
      }
      if (i == 4 * n - 4) {
        EXPECT_LT(y, 10.0) << rate;
      }
    }
    EXPECT_NEAR(y, 10.0, 1e-9) << rate;
  }
}

TEST(Hx711Settling, ConstantInputPassesUnchanged) {
  Hx711Settling h(80.0, 0.001);
  for (int i = 0; i < 100; ++i) EXPECT_NEAR(h.step(-3.5), -3.5, 1e-12);
}

}  // namespace
}  // namespace airdock::world

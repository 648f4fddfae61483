// SPDX-License-Identifier: MIT
// ForceFilter: a step shows up after exactly one sample (the median's delay, the whole filter
// budget of DESIGN §5); single-sample spikes vanish; slow loads go into the baseline; the
// baseline freezes under a contact.
#include <gtest/gtest.h>

#include "gate/force_filter.hpp"

namespace airdock::gate {
namespace {

TEST(ForceFilter, Median3) {
  EXPECT_EQ(median3(1, 2, 3), 2);
  EXPECT_EQ(median3(3, 1, 2), 2);
  EXPECT_EQ(median3(2, 3, 1), 2);
  EXPECT_EQ(median3(5, 5, 1), 5);
}

TEST(ForceFilter, StepDelayedByExactlyOneSample) {
  for (float dt : {0.001f, 0.0125f}) {
    ForceFilter f;
    ForceFilterConfig c;
    f.reset();
    for (int i = 0; i < 10; ++i) EXPECT_FLOAT_EQ(f.update(0.0f, dt, c), 0.0f);
    EXPECT_LT(f.update(5.0f, dt, c), 0.5f);  // first sample of the step: median still 0
    EXPECT_GT(f.update(5.0f, dt, c), 4.5f);  // second: through (baseline frozen above 3 N)
    EXPECT_GT(f.update(5.0f, dt, c), 4.5f);
  }
}

TEST(ForceFilter, SpikeRemovedSlowLoadTracked) {
  ForceFilter f;
  ForceFilterConfig c;
  f.reset();
  float worst = 0.0f;
  for (int i = 0; i < 2000; ++i) {
    // A 1 N/s ramp (manoeuvre load) with a 40 N single-sample spike every 50 samples.
    const float x = 0.001f * static_cast<float>(i) + (i % 50 == 25 ? 40.0f : 0.0f);
    const float y = f.update(x, 0.001f, c);
    if (y > worst) worst = y;
  }
  EXPECT_LT(worst, 0.3f);  // ramp lag ~ rate * tau = 0.1 N, spikes gone
  EXPECT_NEAR(f.baseline_n(), 2.0f, 0.2f);
}

TEST(ForceFilter, HeldBaselineDoesNotFollowASlowRamp) {
  // 4.5 N/s for 1.3 s (a stalled push on the arm): the free baseline follows it (lag rate * tau
  // = 0.45 N), the held one stays at the value it had when the hold began.
  for (bool hold : {false, true}) {
    ForceFilter f;
    ForceFilterConfig c;
    c.hold_baseline = hold;
    f.reset();
    float y = 0.0f;
    for (int i = 0; i < 104; ++i) y = f.update(4.5f * 0.0125f * static_cast<float>(i), 0.0125f, c);
    if (hold) {
      EXPECT_FLOAT_EQ(f.baseline_n(), 0.0f);
      EXPECT_GT(y, 5.5f);
    } else {
      EXPECT_LT(y, 0.6f);
      EXPECT_GT(f.baseline_n(), 5.0f);
    }
  }
}

}  // namespace
}  // namespace airdock::gate

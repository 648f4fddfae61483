// SPDX-License-Identifier: MIT
// WindPrior: the follower's drag model inverted (round trip against the forward model, NED
// signs), the platform's drag in its air-relative velocity, clamps, the low-pass, bad input.
#include "airdock/core/wind_prior.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_util.hpp"

namespace airdock::core {
namespace {

WindPriorConfig bench_like() {
  WindPriorConfig c;
  c.enabled = true;
  c.follower_rotor_drag_per_s = 0.35;
  c.follower_body_drag_per_m = 0.5 * 1.225 * 0.04 / 1.6;
  c.platform_mass_kg = 0.8;
  c.platform_cda_m2 = 0.05;
  return c;
}

// The forward model the inversion undoes: the follower's horizontal drag acceleration.
Vec3 follower_drag(const WindPriorConfig& c, const Vec3& w, const Vec3& v) {
  Vec3 va = v - w;
  va.z() = 0.0;
  return -c.follower_rotor_drag_per_s * va - c.follower_body_drag_per_m * va.norm() * va;
}

TEST(WindPrior, InvertsTheFollowerDragModel) {
  const WindPriorConfig c = bench_like();
  test::Rng rng(5);
  for (int k = 0; k < 500; ++k) {
    const Vec3 w(rng.uni(-8, 8), rng.uni(-8, 8), 0.0);
    const Vec3 v(rng.uni(-3, 3), rng.uni(-3, 3), rng.uni(-1, 1));
    const Vec3 est = wind_from_disturbance(c, follower_drag(c, w, v), v);
    EXPECT_NEAR((est - w).norm(), 0.0, 1e-9) << "w " << w.transpose() << " v " << v.transpose();
  }
  // Linear drag only (no body term) is exact too.
  WindPriorConfig lin = c;
  lin.follower_body_drag_per_m = 0.0;
  const Vec3 w(1.0, -4.0, 0.0);
  EXPECT_NEAR(
      (wind_from_disturbance(lin, follower_drag(lin, w, Vec3::Zero()), Vec3::Zero()) - w).norm(),
      0.0, 1e-12);
}

TEST(WindPrior, SignsAreNed) {
  const WindPriorConfig c = bench_like();
  // Hovering in air moving east (from the west): the drag pushes the follower east.
  const Vec3 d = follower_drag(c, Vec3(0, 5, 0), Vec3::Zero());
  EXPECT_GT(d.y(), 1.5);
  const Vec3 w = wind_from_disturbance(c, d, Vec3::Zero());
  EXPECT_NEAR(w.y(), 5.0, 1e-9);
  // No push while flying north at 2 m/s: the air moves north with it.
  EXPECT_NEAR((wind_from_disturbance(c, Vec3::Zero(), Vec3(2, 0, 0)) - Vec3(2, 0, 0)).norm(), 0.0,
              1e-12);
  // The platform's drag points downwind: 1/2 rho CdA W^2 / m = 0.957 m/s^2 at 5 m/s; a bar
  // hanging l = 0.5 m sits l F / (m g) = 4.9 cm downwind.
  const Vec3 f = platform_drag_specific_force(c, Vec3(0, 5, 0), Vec3::Zero());
  EXPECT_NEAR(f.y(), 0.5 * 1.225 * 0.05 * 25.0 / 0.8, 1e-12);
  EXPECT_EQ(f.x(), 0.0);
  EXPECT_NEAR(0.5 * f.y() / kGravity_mps2, 0.0488, 1e-3);
}

TEST(WindPrior, MovingPlatformFeelsItsHeadWind) {
  const WindPriorConfig c = bench_like();
  // Calm air, platform moving north at 3 m/s: drag to the south.
  const Vec3 f = platform_drag_specific_force(c, Vec3::Zero(), Vec3(3, 0, 0));
  EXPECT_NEAR(f.x(), -0.5 * 1.225 * 0.05 * 9.0 / 0.8, 1e-12);
  // Moving with the wind: no drag.
  EXPECT_NEAR(platform_drag_specific_force(c, Vec3(2, 1, 0), Vec3(2, 1, 0.5)).norm(), 0.0, 1e-12);
  // Unset figures: no input at all.
  WindPriorConfig off = c;
  off.platform_cda_m2 = 0.0;
  EXPECT_EQ(platform_drag_specific_force(off, Vec3(0, 5, 0), Vec3::Zero()).norm(), 0.0);
}

TEST(WindPrior, ClampsWindAndTilt) {
  WindPriorConfig c = bench_like();
  c.max_wind_mps = 10.0;
  EXPECT_NEAR(wind_from_disturbance(c, Vec3(0, 30, 0), Vec3::Zero()).norm(), 10.0, 1e-9);
  c.max_tilt_rad = 0.1;
  const Vec3 f = platform_drag_specific_force(c, Vec3(0, 20, 0), Vec3::Zero());
  EXPECT_NEAR(f.norm(), kGravity_mps2 * std::tan(0.1), 1e-9);
}

TEST(WindPrior, LowPassFollowsAStepWithTau) {
  WindPriorConfig c = bench_like();
  c.tau_s = 1.0;
  WindPrior wp(c);
  EXPECT_FALSE(wp.valid());
  EXPECT_FALSE(wp.update(0, Vec3(NAN, 0, 0), Vec3::Zero()));
  EXPECT_FALSE(wp.valid());
  ASSERT_TRUE(wp.update(0, Vec3::Zero(), Vec3::Zero()));
  EXPECT_NEAR(wp.wind_mps().norm(), 0.0, 1e-12);
  const Vec3 d = follower_drag(c, Vec3(0, 5, 0), Vec3::Zero());
  for (int k = 1; k <= 10; ++k) wp.update(k * 100'000, d, Vec3::Zero());  // 1 s
  EXPECT_NEAR(wp.wind_mps().y(), 5.0 * (1.0 - std::exp(-1.0)), 1e-9);
  for (int k = 11; k <= 100; ++k) wp.update(k * 100'000, d, Vec3::Zero());
  EXPECT_NEAR(wp.wind_mps().y(), 5.0, 1e-3);
  EXPECT_GT(wp.platform_force_mps2(Vec3::Zero()).y(), 0.95);
  wp.reset();
  EXPECT_FALSE(wp.valid());
}

}  // namespace
}  // namespace airdock::core

// SPDX-License-Identifier: MIT
// The flight configuration and its measurement errors (config_error.hpp).
#include "airdock/bench/config_error.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <numbers>

#include "airdock/bench/setup.hpp"

namespace airdock::bench {
namespace {

Scenario scenario() {
  auto s = parse_scenario_text("name: t\nseed: 5\ncamera: {sigma_px: 3.0}\n", "t");
  EXPECT_TRUE(s.has_value());
  return *s;
}

TEST(ConfigError, NominalIsTheMeasuredValuesAndNominalNoiseModels) {
  const Scenario s = scenario();
  const FlightConfig c = flight_config(s, TrialOptions{}, bench_calibration());
  EXPECT_EQ(c.stack.wind.platform_mass_kg, s.world.zipline.platform_mass_kg);
  EXPECT_EQ(c.stack.bar_yaw_rad, s.world.zipline.line_heading_rad);
  EXPECT_EQ(c.calib.fx_px, bench_calibration().fx_px);
  // The scenario's hidden pixel noise (3 px) does not reach the flight code's model.
  EXPECT_EQ(c.tag_corner_sigma_px, 0.3);
  EXPECT_EQ(c.gnss_vel_sigma_mps, 0.03);
  EXPECT_EQ(c.gauge_sensitivity_ratio, 1.0);
  EXPECT_EQ(c.gnss_stamp_error_s, 0.0);
}

TEST(ConfigError, RealisticDrawsWithinTheDocumentedDistribution) {
  const Scenario s = scenario();
  const FlightConfig n = flight_config(s, TrialOptions{}, bench_calibration());
  // The examples are in the table with their widths.
  auto row = [](const char* what) {
    for (int i = 0; i < kConfigErrorCount; ++i) {
      if (std::strcmp(kConfigErrors[i].what, what) == 0) return kConfigErrors[i];
    }
    ADD_FAILURE() << what;
    return kConfigErrors[0];
  };
  EXPECT_EQ(row("platform_cda").a, 0.30);
  EXPECT_EQ(row("rotor_drag").a, 0.30);
  EXPECT_EQ(row("platform_mass").a, 0.03);
  EXPECT_EQ(row("camera_rotation").a, 0.5);
  EXPECT_EQ(row("focal_length").a, 0.005);
  EXPECT_EQ(row("bar_heading").a, 3.0);
  EXPECT_EQ(row("gnss_latency").a, 0.020);
  double max_mass = 0, max_yaw = 0, max_lat = 0, max_cda = 0;
  bool fx_differs = false;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    FlightConfig c = n;
    draw_config_error(c, world::Rng(seed));
    FlightConfig d = n;
    draw_config_error(d, world::Rng(seed));
    ASSERT_EQ(c.stack.bar_yaw_rad, d.stack.bar_yaw_rad);  // seeded
    max_mass = std::max(
        max_mass, std::abs(c.stack.wind.platform_mass_kg / n.stack.wind.platform_mass_kg - 1.0));
    max_cda = std::max(max_cda,
                       std::abs(c.stack.wind.platform_cda_m2 / n.stack.wind.platform_cda_m2 - 1.0));
    max_yaw = std::max(max_yaw, std::abs(c.stack.bar_yaw_rad - n.stack.bar_yaw_rad));
    max_lat = std::max(max_lat, std::abs(c.gnss_stamp_error_s));
    fx_differs = fx_differs || c.calib.fx_px != n.calib.fx_px;
    EXPECT_NEAR((c.calib.R_F_C.transpose() * c.calib.R_F_C - Eigen::Matrix3d::Identity()).norm(),
                0.0, 1e-9);
  }
  EXPECT_LE(max_mass, 0.03);
  EXPECT_GT(max_mass, 0.025);  // uniform: the edges are reached
  EXPECT_LE(max_cda, 0.30);
  EXPECT_GT(max_cda, 0.25);
  EXPECT_LE(max_yaw, 3.0 * std::numbers::pi / 180.0);
  EXPECT_GT(max_yaw, 2.5 * std::numbers::pi / 180.0);
  EXPECT_LE(max_lat, 0.020);
  EXPECT_TRUE(fx_differs);
}

}  // namespace
}  // namespace airdock::bench

// SPDX-License-Identifier: MIT
// Geodetic <-> ECEF <-> NED against known values and round trips.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "airdock/io/geodetic.hpp"

using namespace airdock::io::geo;
constexpr double kDeg = std::numbers::pi / 180.0;

TEST(Geodetic, KnownEcefPoints) {
  auto e = geodetic_to_ecef({0, 0, 0});
  EXPECT_NEAR(e[0], kWgs84A, 1e-9);
  EXPECT_NEAR(e[1], 0, 1e-9);
  e = geodetic_to_ecef({90 * kDeg, 0, 0});
  EXPECT_NEAR(e[2], 6356752.314245, 1e-5);  // WGS-84 semi-minor axis b
  EXPECT_NEAR(e[0], 0, 1e-6);
  e = geodetic_to_ecef({0, 90 * kDeg, 100});
  EXPECT_NEAR(e[1], kWgs84A + 100, 1e-8);
}

TEST(Geodetic, EcefRoundTripEverywhere) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> lat(-90, 90), lon(-180, 180), h(-500, 20000);
  for (int i = 0; i < 2000; ++i) {
    const Geodetic g{lat(rng) * kDeg, lon(rng) * kDeg, h(rng)};
    const Geodetic b = ecef_to_geodetic(geodetic_to_ecef(g));
    ASSERT_NEAR(b.lat_rad, g.lat_rad, 1e-11) << i;
    if (std::abs(g.lat_rad) < 89.999 * kDeg) {
      ASSERT_NEAR(std::remainder(b.lon_rad - g.lon_rad, 2 * std::numbers::pi), 0, 1e-11);
    }
    ASSERT_NEAR(b.h_m, g.h_m, 1e-6) << i;
  }
  const Geodetic pole = ecef_to_geodetic({0, 0, 6356752.314245 + 10});
  EXPECT_NEAR(pole.lat_rad, 90 * kDeg, 1e-12);
  EXPECT_NEAR(pole.h_m, 10, 1e-6);
}

TEST(Geodetic, LocalNedAxesAndRoundTrip) {
  const Geodetic o{40.82 * kDeg, -96.70 * kDeg, 350};  // Lincoln, Nebraska
  auto ned = LocalNed::make(o);
  ASSERT_TRUE(ned);
  auto p = ned->to_ned(o);
  EXPECT_NEAR(std::hypot(p[0], p[1], p[2]), 0, 1e-8);
  // 1e-5 deg of latitude north: meridian radius M = a(1-e2)/(1-e2 sin^2)^1.5.
  const double s = std::sin(o.lat_rad);
  const double m = kWgs84A * (1 - kWgs84E2) / std::pow(1 - kWgs84E2 * s * s, 1.5);
  p = ned->to_ned({o.lat_rad + 1e-5 * kDeg, o.lon_rad, o.h_m});
  EXPECT_NEAR(p[0], (m + o.h_m) * 1e-5 * kDeg, 1e-6);
  EXPECT_NEAR(p[1], 0, 1e-9);
  EXPECT_GT(p[2], 0);  // the ellipsoid curves away: a point at the same height is slightly "down"
  EXPECT_LT(p[2], 1e-6);
  p = ned->to_ned({o.lat_rad, o.lon_rad + 1e-5 * kDeg, o.h_m});
  EXPECT_GT(p[1], 0.84);  // east
  EXPECT_LT(std::abs(p[0]), 1e-6);
  p = ned->to_ned({o.lat_rad, o.lon_rad, o.h_m + 12.5});
  EXPECT_NEAR(p[2], -12.5, 1e-8);  // up is -D

  std::mt19937 rng(9);
  std::uniform_real_distribution<double> d(-500, 500);
  for (int i = 0; i < 500; ++i) {
    const Vec3 x{d(rng), d(rng), d(rng) / 10};
    const Vec3 y = ned->to_ned(ned->to_geodetic(x));
    for (std::size_t k = 0; k < 3; ++k) ASSERT_NEAR(y[k], x[k], 1e-6);
  }
  // Rotation of a vector: ECEF +z at the origin has NED components (cos lat, 0, -sin lat).
  const Vec3 v = ned->ecef_to_ned_vector({0, 0, 1});
  EXPECT_NEAR(v[0], std::cos(o.lat_rad), 1e-15);
  EXPECT_NEAR(v[2], -std::sin(o.lat_rad), 1e-15);
}

TEST(Geodetic, InvalidOrigins) {
  EXPECT_EQ(LocalNed::make({NAN, 0, 0}).error(), GeoError::InvalidOrigin);
  EXPECT_EQ(LocalNed::make({2.0, 0, 0}).error(), GeoError::InvalidOrigin);
  EXPECT_EQ(LocalNed::make({0, INFINITY, 0}).error(), GeoError::InvalidOrigin);
}

// SPDX-License-Identifier: MIT
#include "airdock/io/geodetic.hpp"

#include <cmath>
#include <numbers>

namespace airdock::io::geo {

Vec3 geodetic_to_ecef(const Geodetic& g) {
  const double sl = std::sin(g.lat_rad), cl = std::cos(g.lat_rad);
  const double n = kWgs84A / std::sqrt(1.0 - kWgs84E2 * sl * sl);  // prime vertical radius
  return {(n + g.h_m) * cl * std::cos(g.lon_rad), (n + g.h_m) * cl * std::sin(g.lon_rad),
          (n * (1.0 - kWgs84E2) + g.h_m) * sl};
}

Geodetic ecef_to_geodetic(const Vec3& e) {
  const double p = std::hypot(e[0], e[1]);
  Geodetic g;
  g.lon_rad = std::atan2(e[1], e[0]);
  double lat = std::atan2(e[2], p * (1.0 - kWgs84E2));
  double h = 0;
  for (int i = 0; i < 6; ++i) {
    const double sl = std::sin(lat);
    const double n = kWgs84A / std::sqrt(1.0 - kWgs84E2 * sl * sl);
    // Height by projection, valid at the poles too (no division by cos(lat)).
    h = p * std::cos(lat) + e[2] * sl - kWgs84A * std::sqrt(1.0 - kWgs84E2 * sl * sl);
    lat = std::atan2(e[2], p * (1.0 - kWgs84E2 * n / (n + h)));
  }
  g.lat_rad = lat;
  const double sl = std::sin(lat);
  g.h_m = p * std::cos(lat) + e[2] * sl - kWgs84A * std::sqrt(1.0 - kWgs84E2 * sl * sl);
  return g;
}

const char* to_string(GeoError e) {
  return e == GeoError::InvalidOrigin ? "origin must be finite with |lat| <= 90 deg" : "?";
}

Expected<LocalNed, GeoError> LocalNed::make(const Geodetic& o) {
  if (!std::isfinite(o.lat_rad) || !std::isfinite(o.lon_rad) || !std::isfinite(o.h_m) ||
      std::abs(o.lat_rad) > std::numbers::pi / 2)
    return unexpected(GeoError::InvalidOrigin);
  LocalNed l;
  l.origin_ = o;
  l.origin_ecef_ = geodetic_to_ecef(o);
  const double sl = std::sin(o.lat_rad), cl = std::cos(o.lat_rad);
  const double so = std::sin(o.lon_rad), co = std::cos(o.lon_rad);
  l.r_ned_ecef_ = {{{-sl * co, -sl * so, cl}, {-so, co, 0.0}, {-cl * co, -cl * so, -sl}}};
  return l;
}

Vec3 LocalNed::ecef_to_ned_vector(const Vec3& v) const {
  Vec3 r{};
  for (std::size_t i = 0; i < 3; ++i)
    r[i] = r_ned_ecef_[i][0] * v[0] + r_ned_ecef_[i][1] * v[1] + r_ned_ecef_[i][2] * v[2];
  return r;
}

Vec3 LocalNed::to_ned(const Geodetic& g) const {
  const Vec3 e = geodetic_to_ecef(g);
  return ecef_to_ned_vector(
      {e[0] - origin_ecef_[0], e[1] - origin_ecef_[1], e[2] - origin_ecef_[2]});
}

Geodetic LocalNed::to_geodetic(const Vec3& ned) const {
  Vec3 e = origin_ecef_;  // R_ECEF_NED = R_NED_ECEF^T
  for (std::size_t j = 0; j < 3; ++j)
    for (std::size_t i = 0; i < 3; ++i) e[j] += r_ned_ecef_[i][j] * ned[i];
  return ecef_to_geodetic(e);
}

}  // namespace airdock::io::geo

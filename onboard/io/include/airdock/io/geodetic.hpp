// SPDX-License-Identifier: MIT
// WGS-84 geodetic <-> ECEF <-> local NED about a configured origin (exact ellipsoidal maths, no
// flat-earth approximation, so leader and follower positions 100 m apart agree to < 1 mm).
// Formulas: NIMA TR8350.2 (WGS-84 constants, geodetic -> ECEF); ECEF -> geodetic by fixed-point
// iteration on latitude (converges to < 1e-12 rad in 4 iterations for |h| < 100 km);
// R_NED_ECEF from the origin's latitude and longitude (Farrell, "Aided Navigation", §2.3).
// Units: radians and metres, heights above the ellipsoid (UBX `height`, not `hMSL`).
// Errors: an origin that is not finite or has |lat| > pi/2 is rejected (InvalidOrigin).
#pragma once

#include <array>
#include <cstdint>

#include "airdock/expected.hpp"

namespace airdock::io::geo {

constexpr double kWgs84A = 6378137.0;
constexpr double kWgs84F = 1.0 / 298.257223563;
constexpr double kWgs84E2 = kWgs84F * (2.0 - kWgs84F);

struct Geodetic {
  double lat_rad = 0;
  double lon_rad = 0;
  double h_m = 0;
};
using Vec3 = std::array<double, 3>;

Vec3 geodetic_to_ecef(const Geodetic& g);
Geodetic ecef_to_geodetic(const Vec3& ecef_m);

enum class GeoError : std::uint8_t { InvalidOrigin, kCount };
const char* to_string(GeoError e);

class LocalNed {
 public:
  static Expected<LocalNed, GeoError> make(const Geodetic& origin);
  Vec3 to_ned(const Geodetic& g) const;  // metres, NED about the origin
  Geodetic to_geodetic(const Vec3& ned_m) const;
  Vec3 ecef_to_ned_vector(const Vec3& v) const;  // rotates a vector (e.g. a velocity)
  const Geodetic& origin() const { return origin_; }
  LocalNed() = default;  // origin 0,0,0 (for Expected); use make()

 private:
  Geodetic origin_{};
  Vec3 origin_ecef_{kWgs84A, 0, 0};
  std::array<Vec3, 3> r_ned_ecef_{{{0, 0, 1}, {0, 1, 0}, {-1, 0, 0}}};
};

}  // namespace airdock::io::geo

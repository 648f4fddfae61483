// SPDX-License-Identifier: MIT
// WindPrior: wind from the follower's disturbance estimate, drag force on the platform.
#include "airdock/core/wind_prior.hpp"

#include <algorithm>
#include <cmath>

namespace airdock::core {

Vec3 wind_from_disturbance(const WindPriorConfig& c, const Vec3& d_mps2,
                           const Vec3& v_follower_mps) {
  const Vec3 d(d_mps2.x(), d_mps2.y(), 0.0);
  const Vec3 v(v_follower_mps.x(), v_follower_mps.y(), 0.0);
  const double dn = d.norm();
  const double k = std::max(c.follower_rotor_drag_per_s, 0.0);
  const double cb = std::max(c.follower_body_drag_per_m, 0.0);
  if (!(dn > 1e-9) || !(k > 0.0 || cb > 0.0)) return v;  // no push: the air moves with us
  // k s + cb s^2 = |d|: the positive root, written without cancellation for small cb.
  const double s = cb > 0.0 ? 2.0 * dn / (k + std::sqrt(k * k + 4.0 * cb * dn)) : dn / k;
  Vec3 w = v + s * d / dn;
  const double wn = w.norm();
  if (wn > c.max_wind_mps) w *= c.max_wind_mps / wn;
  return w;
}

Vec3 platform_drag_specific_force(const WindPriorConfig& c, const Vec3& wind_mps,
                                  const Vec3& v_platform_mps) {
  if (!(c.platform_mass_kg > 0.0) || !(c.platform_cda_m2 > 0.0)) return Vec3::Zero();
  const Vec3 vr(wind_mps.x() - v_platform_mps.x(), wind_mps.y() - v_platform_mps.y(), 0.0);
  Vec3 f = 0.5 * c.air_density_kgpm3 * c.platform_cda_m2 / c.platform_mass_kg * vr.norm() * vr;
  const double f_max = kGravity_mps2 * std::tan(std::clamp(c.max_tilt_rad, 0.0, 1.2));
  const double fn = f.norm();
  if (fn > f_max) f *= f_max / fn;
  return f;
}

bool WindPrior::update(airdock::micros_t t_us, const Vec3& d_mps2, const Vec3& v_follower_mps) {
  if (!d_mps2.allFinite() || !v_follower_mps.allFinite()) return false;
  const Vec3 w = wind_from_disturbance(cfg_, d_mps2, v_follower_mps);
  if (!valid_) {
    w_ = w;
    t_us_ = t_us;
    valid_ = true;
    return true;
  }
  const double dt = std::clamp(airdock::to_seconds(t_us - t_us_), 0.0, 10.0);
  t_us_ = std::max(t_us_, t_us);
  const double a = cfg_.tau_s > 0.0 ? 1.0 - std::exp(-dt / cfg_.tau_s) : 1.0;
  w_ += a * (w - w_);
  return true;
}

}  // namespace airdock::core

// SPDX-License-Identifier: MIT
// A minimal multirotor plant for closed-loop tests: point mass, thrust vector following the
// commanded one through a first-order lag (the autopilot's attitude loop, tau = 0.15 s), a
// constant wind acceleration (or a drag model in a wind) and a thrust-map error (true hover thrust
// != configured).
#pragma once

#include <cmath>

#include "airdock/core/attitude.hpp"
#include "airdock/core/follower_ekf.hpp"
#include "test_util.hpp"

namespace airdock::core::test {

struct MiniPlant {
  double tau_s = 0.15;
  Vec3 wind_mps2 = Vec3(0.4, -0.3, 0.0);
  double true_hover = 0.52;
  Vec3 p = Vec3::Zero();
  Vec3 v = Vec3::Zero();
  Vec3 f_act = Vec3(0.0, 0.0, -kGravity_mps2);  // thrust specific force, world
  double yaw = 0.0;
  double yaw_rate = 0.0;

  Mat3 R() const {
    const Vec3 z_B = -f_act.normalized();
    const Vec3 x_C(std::cos(yaw), std::sin(yaw), 0.0);
    const Vec3 y_B = z_B.cross(x_C).normalized();
    Mat3 r;
    r.col(0) = y_B.cross(z_B);
    r.col(1) = y_B;
    r.col(2) = z_B;
    return r;
  }
  // Optional drag model (per unit mass): with drag_lin_per_s or drag_quad_per_m > 0 the
  // horizontal wind acceleration is the drag in the air-relative velocity v - air_mps instead of
  // the constant wind_mps2 (its vertical part is kept).
  Vec3 air_mps = Vec3::Zero();
  double drag_lin_per_s = 0.0;
  double drag_quad_per_m = 0.0;

  void step(double dt, const AttitudeSetpoint& sp) {
    if (drag_lin_per_s > 0.0 || drag_quad_per_m > 0.0) {
      Vec3 va = v - air_mps;
      va.z() = 0.0;
      const Vec3 d = -drag_lin_per_s * va - drag_quad_per_m * va.norm() * va;
      wind_mps2.x() = d.x();
      wind_mps2.y() = d.y();
    }
    const Vec3 f_cmd =
        thrust_to_specific_force(sp.q_W_B.toRotationMatrix(), sp.thrust_norm, true_hover);
    const double k = 1.0 - std::exp(-dt / tau_s);
    f_act += (f_cmd - f_act) * k;
    const double dyaw = wrap_pi(sp.yaw_rad - yaw) * k;
    yaw_rate = dyaw / dt;
    yaw = wrap_pi(yaw + dyaw);
    const Vec3 a = f_act + gravity_ned() + wind_mps2;
    p += v * dt + 0.5 * a * dt * dt;
    v += a * dt;
  }
  ImuSample imu(airdock::micros_t t_us, Rng& rng, double noise = 0.05) const {
    ImuSample s;
    s.t_us = t_us;
    const Mat3 r = R();
    s.f_B_mps2 = r.transpose() * (f_act + wind_mps2) + rng.gauss3(noise);
    s.omega_B_rps = Vec3(0.0, 0.0, yaw_rate);
    s.q_W_B = Quat(r);
    return s;
  }
  GnssFix fix(airdock::micros_t t_us, Rng& rng, double sigma = 0.01) const {
    GnssFix f;
    f.t_capture_us = t_us;
    f.p_m = p + rng.gauss3(sigma);
    f.v_mps = v + rng.gauss3(0.03);
    f.sigma_p_m = Vec3::Constant(sigma);
    f.sigma_v_mps = Vec3::Constant(0.03);
    return f;
  }
};

}  // namespace airdock::core::test

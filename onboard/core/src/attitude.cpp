// SPDX-License-Identifier: MIT
// g_kin: acceleration -> attitude quaternion + normalised thrust (NED / FRD).
#include "airdock/core/attitude.hpp"

#include <algorithm>
#include <cmath>

namespace airdock::core {

AttitudeSetpoint g_kin(const Vec3& u_W_mps2, double yaw_rad, double hover_thrust,
                       const AttitudeConfig& cfg) {
  AttitudeSetpoint sp;
  sp.yaw_rad = std::isfinite(yaw_rad) ? yaw_rad : 0.0;
  const double th = (std::isfinite(hover_thrust) && hover_thrust > 0.0)
                        ? std::clamp(hover_thrust, 0.05, 1.0)
                        : 0.5;
  Vec3 f = (u_W_mps2.allFinite() ? u_W_mps2 : Vec3::Zero()) - gravity_ned();
  // Keep a minimum upward specific force (f_d < 0 is up in NED).
  if (f.z() > -cfg.f_up_min_mps2) {
    f.z() = -cfg.f_up_min_mps2;
    sp.thrust_limited = true;
  }
  // Tilt limit: scale the horizontal part, keep the vertical part (altitude first).
  const double fh = std::hypot(f.x(), f.y());
  const double fh_max = -f.z() * std::tan(std::clamp(cfg.tilt_max_rad, 0.0, 1.4));
  if (fh > fh_max) {
    f.head<2>() *= fh_max / fh;
    sp.tilt_limited = true;
  }
  double thrust = f.norm() / kGravity_mps2 * th;
  const double clamped = std::clamp(thrust, cfg.thrust_min, cfg.thrust_max);
  if (clamped != thrust) sp.thrust_limited = true;
  thrust = clamped;
  const Vec3 z_B = -f.normalized();
  const Vec3 x_C(std::cos(sp.yaw_rad), std::sin(sp.yaw_rad), 0.0);
  const Vec3 y_B = z_B.cross(x_C).normalized();
  const Vec3 x_B = y_B.cross(z_B);
  Mat3 R;
  R.col(0) = x_B;
  R.col(1) = y_B;
  R.col(2) = z_B;
  sp.q_W_B = Quat(R).normalized();
  sp.thrust_norm = thrust;
  sp.f_W_mps2 = -z_B * thrust / th * kGravity_mps2;
  return sp;
}

Vec3 thrust_to_specific_force(const Mat3& R_W_B, double thrust_norm, double hover_thrust) {
  const double th = hover_thrust > 0.0 ? hover_thrust : 0.5;
  return R_W_B * Vec3(0.0, 0.0, -thrust_norm / th * kGravity_mps2);
}

Vec3 euler_zyx(const Quat& q_W_B) {
  const Mat3 R = q_W_B.normalized().toRotationMatrix();
  return {std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)),
          std::atan2(R(1, 0), R(0, 0))};
}

HoverThrustEstimator::HoverThrustEstimator(double initial, double sigma0, double q_per_s,
                                           double r_mps2)
    : h_(initial), q_(q_per_s), r_(r_mps2) {
  // The filter runs on theta = 1 / h, which makes the measurement linear: f_d = -g T theta.
  const double theta_sigma = sigma0 / (initial * initial);
  var_ = theta_sigma * theta_sigma;
}

void HoverThrustEstimator::update(double dt_s, double thrust_norm, double f_d_W_mps2) {
  if (!std::isfinite(thrust_norm) || !std::isfinite(f_d_W_mps2) || !(thrust_norm > 0.02) ||
      !(dt_s >= 0.0)) {
    return;
  }
  double theta = 1.0 / h_;
  const double p = var_ + q_ * dt_s / (h_ * h_ * h_ * h_);
  const double H = -kGravity_mps2 * thrust_norm;
  const double S = H * p * H + r_ * r_;
  const double K = p * H / S;
  theta += K * (f_d_W_mps2 - H * theta);
  var_ = (1.0 - K * H) * p;
  theta = std::clamp(theta, 1.0 / 0.95, 1.0 / 0.1);
  h_ = 1.0 / theta;
}

double HoverThrustEstimator::sigma() const {
  return std::sqrt(var_) * h_ * h_;
}

}  // namespace airdock::core

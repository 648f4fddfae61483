// SPDX-License-Identifier: MIT
#include "airdock/world/multirotor.hpp"

#include <algorithm>
#include <cmath>

namespace airdock::world {
namespace {
constexpr double kG = 9.80665;
}

PositionHold::PositionHold(const MultirotorParams& vehicle, const PositionHoldParams& p)
    : v_(vehicle), p_(p) {}

AttitudeTarget PositionHold::update(double dt_s, const Eigen::Vector3d& p_hold, double yaw_rad,
                                    const Eigen::Vector3d& p_est, const Eigen::Vector3d& v_est) {
  // Position P -> velocity setpoint, limited (PX4 _positionControl).
  const Eigen::Vector3d dp = p_hold - p_est;
  Eigen::Vector3d v_sp(p_.xy_p * dp.x(), p_.xy_p * dp.y(), p_.z_p * dp.z());
  const double vh = v_sp.head<2>().norm();
  if (vh > p_.xy_vel_max) v_sp.head<2>() *= p_.xy_vel_max / vh;
  v_sp.z() = std::clamp(v_sp.z(), -p_.z_vel_max_up, p_.z_vel_max_dn);
  // Velocity PI -> acceleration setpoint (PX4 _velocityControl).
  const Eigen::Vector3d ev = v_sp - v_est;
  Eigen::Vector3d a(p_.xy_vel_p * ev.x() + int_.x(), p_.xy_vel_p * ev.y() + int_.y(),
                    p_.z_vel_p * ev.z() + int_.z());
  // Thrust from the acceleration (PX4 _accelerationControl): body z along -(a - g), collective
  // thrust scaled by the configured hover thrust.
  const double hover = 1.0 / v_.thrust_to_weight;
  const Eigen::Vector3d f = a - Eigen::Vector3d(0, 0, kG);  // specific force wanted, NED
  Eigen::Vector3d zb = -f;
  if (zb.z() < 0.3 * kG) zb.z() = 0.3 * kG;  // never command the thrust axis below ~17 deg up
  zb.normalize();
  double thr = std::max(0.0, -f.z()) * hover / kG / zb.z();
  const bool sat_hi = thr >= 1.0, sat_lo = thr <= p_.thr_min;
  thr = std::clamp(thr, p_.thr_min, 1.0);
  // Integrate, with PX4's anti-windup: vertically stop when the thrust saturates in the
  // direction of the error; horizontally a bound.
  const bool stop_z = (sat_hi && ev.z() < 0.0) || (sat_lo && ev.z() > 0.0);
  if (!stop_z) int_.z() = std::clamp(int_.z() + p_.z_vel_i * ev.z() * dt_s, -kG, kG);
  int_.head<2>() += p_.xy_vel_i * ev.head<2>() * dt_s;
  const double ih = int_.head<2>().norm();
  if (ih > p_.xy_int_max) int_.head<2>() *= p_.xy_int_max / ih;

  const Eigen::Vector3d xc(std::cos(yaw_rad), std::sin(yaw_rad), 0.0);
  const Eigen::Vector3d yb = zb.cross(xc).normalized();
  const Eigen::Vector3d xb = yb.cross(zb);
  Eigen::Matrix3d R;
  R << xb, yb, zb;
  return AttitudeTarget{Eigen::Quaterniond(R), thr};
}

Multirotor::Multirotor(const MultirotorParams& p) : p_(p) {
  reset_hover(Eigen::Vector3d(0, 0, -2), 0);
}

double Multirotor::max_thrust_n() const {
  return p_.thrust_to_weight * p_.mass_kg * kG * p_.thrust_scale;
}

void Multirotor::reset_hover(const Eigen::Vector3d& p_ned, double yaw_rad) {
  x_ = MultirotorState{};
  x_.p_ned = p_ned;
  x_.q_W_B = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
  x_.thrust_n = p_.mass_kg * kG;
}

Eigen::Quaterniond Multirotor::limit_tilt(const Eigen::Quaterniond& q_sp, double max_tilt) {
  const Eigen::Quaterniond q = q_sp.normalized();
  const Eigen::Vector3d zb = q * Eigen::Vector3d::UnitZ();  // body down in world
  const double tilt = std::acos(std::clamp(zb.z(), -1.0, 1.0));
  if (tilt <= max_tilt) return q;
  // Rotate the thrust axis back towards vertical about the horizontal axis, keeping azimuth and
  // the yaw around it (the autopilot's MPC_TILTMAX behaviour, roughly).
  Eigen::Vector3d axis = zb.cross(Eigen::Vector3d::UnitZ());
  if (axis.norm() < 1e-9) return q;
  axis.normalize();
  const Eigen::Quaterniond back(Eigen::AngleAxisd(tilt - max_tilt, axis));
  return (back * q).normalized();
}

Eigen::Vector3d Multirotor::specific_force_b() const {
  return x_.q_W_B.conjugate() * (x_.a_ned - Eigen::Vector3d(0, 0, kG));
}

void Multirotor::step(double dt_s, const AttitudeTarget& sp, const Eigen::Vector3d& wind_ned,
                      const Eigen::Vector3d& f_ext_ned, const Eigen::Vector3d& r_ext_b,
                      const Eigen::Vector3d& couple_b) {
  // --- autopilot: attitude P -> rate command -> rate loop -> torque
  const Eigen::Quaterniond q_sp = limit_tilt(sp.q_W_Bsp, p_.max_tilt_rad);
  Eigen::Quaterniond q_err = x_.q_W_B.conjugate() * q_sp;  // in body axes
  if (q_err.w() < 0.0) q_err.coeffs() = -q_err.coeffs();
  const Eigen::Vector3d e = 2.0 * q_err.vec();
  Eigen::Vector3d w_cmd(p_.att_p * e.x(), p_.att_p * e.y(), p_.yaw_p * e.z());
  w_cmd.x() = std::clamp(w_cmd.x(), -p_.max_rate_rps, p_.max_rate_rps);
  w_cmd.y() = std::clamp(w_cmd.y(), -p_.max_rate_rps, p_.max_rate_rps);
  w_cmd.z() = std::clamp(w_cmd.z(), -p_.max_yaw_rate_rps, p_.max_yaw_rate_rps);
  const Eigen::Vector3d I = p_.inertia_kgm2;
  Eigen::Vector3d tau = I.cwiseProduct(p_.rate_bw * (w_cmd - x_.w_b)) +
                        x_.w_b.cross(I.cwiseProduct(x_.w_b));  // gyroscopic feed-forward
  const double t_motor = max_thrust_n() / 4.0;
  const double tau_rp = 2.0 * t_motor * p_.arm_m * 0.7071;  // X frame: two motors per side
  tau.x() = std::clamp(tau.x(), -tau_rp, tau_rp);
  tau.y() = std::clamp(tau.y(), -tau_rp, tau_rp);
  tau.z() = std::clamp(tau.z(), -p_.yaw_torque_frac * tau_rp, p_.yaw_torque_frac * tau_rp);

  // --- motors: first-order lag to the commanded thrust
  const double t_cmd = std::clamp(sp.thrust_norm, 0.0, 1.0) * max_thrust_n();
  x_.thrust_n += (t_cmd - x_.thrust_n) * std::min(1.0, dt_s / p_.motor_tau_s);

  // --- forces
  const Eigen::Matrix3d R = x_.q_W_B.toRotationMatrix();
  const Eigen::Vector3d v_rel = x_.v_ned - wind_ned;  // air-relative velocity
  Eigen::Vector3d v_rel_b = R.transpose() * v_rel;
  const Eigen::Vector3d f_rotor_b(-p_.mass_kg * p_.rotor_drag_per_s * v_rel_b.x(),
                                  -p_.mass_kg * p_.rotor_drag_per_s * v_rel_b.y(), 0.0);
  const Eigen::Vector3d f_body =
      -0.5 * p_.air_density_kgpm3 * p_.body_cda_m2 * v_rel.norm() * v_rel;
  const Eigen::Vector3d f = R * (Eigen::Vector3d(0, 0, -x_.thrust_n) + f_rotor_b) + f_body +
                            Eigen::Vector3d(0, 0, p_.mass_kg * kG) + f_ext_ned;
  const Eigen::Vector3d tau_ext = r_ext_b.cross(R.transpose() * f_ext_ned) + couple_b;

  // --- integrate (semi-implicit Euler)
  const Eigen::Vector3d v_prev = x_.v_ned;
  x_.v_ned += f / p_.mass_kg * dt_s;
  x_.p_ned += x_.v_ned * dt_s;
  const Eigen::Vector3d wdot =
      (tau + tau_ext - x_.w_b.cross(I.cwiseProduct(x_.w_b))).cwiseQuotient(I);
  x_.w_b += wdot * dt_s;
  const Eigen::Vector3d dth = x_.w_b * dt_s;
  const double ang = dth.norm();
  if (ang > 1e-12) {
    x_.q_W_B = (x_.q_W_B * Eigen::Quaterniond(Eigen::AngleAxisd(ang, dth / ang))).normalized();
  }

  // --- ground (d = 0): no penetration, no sinking, sliding friction. The speed it hit with is
  // read before the ground stops it (the judge's touchdown speed, any direction).
  const bool was_on_ground = x_.ground_contact;
  x_.ground_contact = false;
  x_.touchdown = false;
  x_.touchdown_v_ned.setZero();
  if (x_.p_ned.z() > 0.0) {
    if (!was_on_ground) {
      x_.touchdown = true;
      x_.touchdown_v_ned = x_.v_ned;
    }
    x_.p_ned.z() = 0.0;
    if (x_.v_ned.z() > 0.0) x_.v_ned.z() = 0.0;
    x_.v_ned.x() *= 0.9;
    x_.v_ned.y() *= 0.9;
    x_.ground_contact = true;
  }
  // The acceleration of the step with every force, the ground's reaction included (what an
  // accelerometer on the frame feels).
  x_.a_ned = (x_.v_ned - v_prev) / dt_s;
}

}  // namespace airdock::world

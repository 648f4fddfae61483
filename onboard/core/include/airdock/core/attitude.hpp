// SPDX-License-Identifier: MIT
// g_kin: acceleration command -> attitude + normalised collective thrust (world NED, body FRD).
//
// The body's thrust acts along -z_B (FRD), so the commanded specific force is f = u - g with
// g = (0, 0, +9.80665). z_B = -f / |f|; the heading is imposed by the yaw reference psi through
// the intermediate axis x_C = (cos psi, sin psi, 0): y_B = z_B x x_C / |.|, x_B = y_B x z_B.
// Normalised thrust T = |f| / g * T_hover (T_hover: the normalised thrust that hovers, from
// the hover-thrust estimate), clamped to [thrust_min, thrust_max]. Tilt limit: if the angle
// between -z_B and up exceeds tilt_max, the horizontal part of f is scaled down keeping the
// vertical part (altitude first); a command with f_d >= -f_d_min (asking for less than a
// minimum upward specific force) is raised to that minimum. Hover: level attitude, thrust =
// T_hover; accelerating north: nose down (negative pitch).
// HoverThrustEstimator: a one-state Kalman filter of T_hover from (commanded thrust, measured
// vertical specific force) (cf. PX4 mc_hover_thrust_estimator): f_d = -g T / T_hover.
#pragma once

#include "airdock/core/types.hpp"

namespace airdock::core {

struct AttitudeConfig {
  double hover_thrust = 0.5;   // normalised thrust that hovers (initial / fixed)
  double tilt_max_rad = 0.6;   // ~34 deg
  double thrust_min = 0.08;    // normalised
  double thrust_max = 0.95;    // normalised
  double f_up_min_mps2 = 2.0;  // minimum upward specific force kept (m/s^2)
};

struct AttitudeSetpoint {
  Quat q_W_B = Quat::Identity();
  double thrust_norm = 0.0;  // [0, 1], for the autopilot
  double yaw_rad = 0.0;
  Vec3 f_W_mps2 = Vec3(0.0, 0.0, -kGravity_mps2);  // specific force actually commanded
  bool tilt_limited = false;
  bool thrust_limited = false;
};

AttitudeSetpoint g_kin(const Vec3& u_W_mps2, double yaw_rad, double hover_thrust,
                       const AttitudeConfig& cfg);

// Specific force (world) the vehicle would get from normalised thrust T at attitude R_W_B.
Vec3 thrust_to_specific_force(const Mat3& R_W_B, double thrust_norm, double hover_thrust);

// Roll, pitch, yaw (ZYX, rad) of a rotation; for tests and logs.
Vec3 euler_zyx(const Quat& q_W_B);

class HoverThrustEstimator {
 public:
  explicit HoverThrustEstimator(double initial = 0.5, double sigma0 = 0.1, double q_per_s = 1e-4,
                                double r_mps2 = 1.0);
  // thrust_norm: applied normalised thrust; f_d_W: measured vertical specific force (NED, <0).
  void update(double dt_s, double thrust_norm, double f_d_W_mps2);
  double hover_thrust() const { return h_; }
  double sigma() const;

 private:
  double h_;
  double var_;
  double q_;
  double r_;
};

}  // namespace airdock::core

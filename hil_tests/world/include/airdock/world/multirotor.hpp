// SPDX-License-Identifier: MIT
// airdock::world::Multirotor: the follower as a 6-DOF rigid body under an autopilot's attitude
// controller, commanded the way the onboard stack commands PX4 offboard / ArduPilot guided
// (SET_ATTITUDE_TARGET): an attitude setpoint (quaternion R_W_Bsp) and a normalised thrust in
// [0, 1]. The autopilot model clamps the tilt, runs a P attitude loop (time constant ~0.15 s,
// PX4's MC_ROLL_P = 6.5 default), a rate loop with rate limits, torque limits from the arm
// length, and first-order motor lag. Thrust maps linearly: T = thrust_norm * T_max (PX4
// THR_MDL_FAC = 0), optionally scaled by thrust_scale (battery sag / thrust-map error).
// Forces: gravity, thrust along -z_B, rotor drag (linear in the body-horizontal air-relative
// velocity), body drag (quadratic), an external force at a body point (the gate contact).
// Frames: world NED, body FRD; R_W_B maps body vectors to world. Ground at d = 0 (NED z <= 0 is
// above ground); touching it sets ground_contact. Units SI. Integration: semi-implicit Euler.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace airdock::world {

// Frozen defaults, each with its source or reason (docs/bench.md §Follower).
struct MultirotorParams {
  double mass_kg = 1.6;                               // DESIGN.md §1/brief: about 1.6 kg
  Eigen::Vector3d inertia_kgm2{0.015, 0.015, 0.028};  // 450 mm quad class; assumed
  double thrust_to_weight = 2.0;                      // brief: T/W about 2
  double motor_tau_s = 0.03;         // 10-inch prop ESC+motor lag; typical 20-40 ms
  double att_p = 6.5;                // PX4 MC_ROLL_P / MC_PITCH_P default (tau 0.15 s)
  double yaw_p = 2.8;                // PX4 MC_YAW_P default
  double rate_bw = 25.0;             // rate loop bandwidth rad/s; assumed (PX4-like)
  double max_rate_rps = 3.84;        // PX4 MC_ROLLRATE_MAX 220 deg/s
  double max_yaw_rate_rps = 3.49;    // PX4 MC_YAWRATE_MAX 200 deg/s
  double max_tilt_rad = 0.61;        // 35 deg autopilot tilt clamp; assumed config
  double arm_m = 0.225;              // 450 mm frame motor arm
  double yaw_torque_frac = 0.1;      // yaw torque authority vs roll; props' drag
  double rotor_drag_per_s = 0.35;    // mass-normalised rotor drag (Faessler 2018 ~0.3-0.5)
  double body_cda_m2 = 0.04;         // body frontal Cd*A; assumed
  double thrust_scale = 1.0;         // actual/nominal thrust (scenario: thrust error)
  double air_density_kgpm3 = 1.225;  // ISA
};

struct AttitudeTarget {
  Eigen::Quaterniond q_W_Bsp{Eigen::Quaterniond::Identity()};
  double thrust_norm = 0.5;  // [0, 1] of T_max (hover = 1 / thrust_to_weight)
};

struct MultirotorState {
  Eigen::Vector3d p_ned{Eigen::Vector3d::Zero()};
  Eigen::Vector3d v_ned{Eigen::Vector3d::Zero()};
  Eigen::Vector3d a_ned{Eigen::Vector3d::Zero()};  // last acceleration (for the IMU)
  Eigen::Quaterniond q_W_B{Eigen::Quaterniond::Identity()};
  Eigen::Vector3d w_b{Eigen::Vector3d::Zero()};  // body rates
  double thrust_n = 0.0;                         // actual total thrust
  bool ground_contact = false;
};

// The autopilot's own position hold (PX4 POSCTL / ArduPilot LOITER), flown before the pilot
// hands over to offboard and whenever the companion sends no setpoints: PD on the autopilot's
// own position estimate (here the truth plus its error, given by the caller), attitude and thrust
// from the acceleration command. Gains: ~1 rad/s position bandwidth, well damped (PX4 MPC_XY_P
// 0.95).
AttitudeTarget autopilot_hold(const MultirotorParams& p, const Eigen::Vector3d& p_hold,
                              double yaw_rad, const Eigen::Vector3d& p_est,
                              const Eigen::Vector3d& v_est);

class Multirotor {
 public:
  explicit Multirotor(const MultirotorParams& p);
  // Places the vehicle in a trimmed hover at p_ned with heading yaw_rad.
  void reset_hover(const Eigen::Vector3d& p_ned, double yaw_rad);
  // One step: wind (NED m/s), external force (NED N) applied at body point r_b (FRD m).
  void step(double dt_s, const AttitudeTarget& sp, const Eigen::Vector3d& wind_ned,
            const Eigen::Vector3d& f_ext_ned, const Eigen::Vector3d& r_ext_b);
  [[nodiscard]] const MultirotorState& state() const { return x_; }
  [[nodiscard]] const MultirotorParams& params() const { return p_; }
  [[nodiscard]] double max_thrust_n() const;
  [[nodiscard]] double hover_thrust_norm() const { return 1.0 / p_.thrust_to_weight; }
  // Specific force in body axes (what an ideal accelerometer measures), m/s^2.
  [[nodiscard]] Eigen::Vector3d specific_force_b() const;
  // The tilt-limited setpoint the autopilot actually tracks (for logs and tests).
  [[nodiscard]] static Eigen::Quaterniond limit_tilt(const Eigen::Quaterniond& q_sp,
                                                     double max_tilt);

 private:
  MultirotorParams p_;
  MultirotorState x_;
};

}  // namespace airdock::world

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
// above ground); touching it sets ground_contact. The ground stops the vehicle within the step
// (a plastic impact, no bounce): the velocity it had just before (touchdown_v_ned, any
// direction) is kept for the judge, and the acceleration the IMU sees includes the ground's
// reaction (the velocity change of the step, so a vehicle at rest on the ground reads +1 g up and
// an impact reads its deceleration). Units SI. Integration: semi-implicit Euler.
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
  // Velocity just before the ground stopped it, on the step contact began (zero otherwise and
  // while it stays on the ground): the impact speed is its norm, in any direction.
  Eigen::Vector3d touchdown_v_ned{Eigen::Vector3d::Zero()};
  bool touchdown = false;  // this step began a ground contact
};

// The autopilot's own position hold (PX4 POSCTL with sticks centred / ArduPilot LOITER), flown
// before the pilot hands over to offboard and whenever the companion sends no setpoints. PX4's
// cascade (PositionControl.cpp, v1.14): position P -> velocity setpoint (limited), velocity PI ->
// acceleration setpoint, then thrust from the acceleration with the configured hover thrust
// (MPC_THR_HOVER: the nominal one; the vehicle does not know a thrust-map error), so the
// integral trims thrust errors (weak motors, battery sag) and steady wind. Gains are PX4's
// defaults; the velocity D term (MPC_*_VEL_D_ACC, on a filtered acceleration) is left out.
// Input: the autopilot's own position and velocity estimate (the truth plus its error, from the
// caller). Stateful (the integral); reset() on a new hold point is not needed (PX4 keeps it).
struct PositionHoldParams {
  double xy_p = 0.95;         // MPC_XY_P
  double z_p = 1.0;           // MPC_Z_P
  double xy_vel_p = 1.8;      // MPC_XY_VEL_P_ACC
  double xy_vel_i = 0.4;      // MPC_XY_VEL_I_ACC
  double z_vel_p = 4.0;       // MPC_Z_VEL_P_ACC
  double z_vel_i = 2.0;       // MPC_Z_VEL_I_ACC
  double xy_vel_max = 3.0;    // hold: well below MPC_XY_VEL_MAX 12; assumed operator config
  double z_vel_max_up = 3.0;  // MPC_Z_VEL_MAX_UP
  double z_vel_max_dn = 1.0;  // MPC_Z_VEL_MAX_DN
  double thr_min = 0.12;      // MPC_THR_MIN
  double xy_int_max = 3.0;    // anti-windup bound on the horizontal integral, m/s^2; assumed
};

class PositionHold {
 public:
  PositionHold(const MultirotorParams& vehicle, const PositionHoldParams& p = {});
  // One autopilot step of dt_s towards p_hold with heading yaw_rad.
  AttitudeTarget update(double dt_s, const Eigen::Vector3d& p_hold, double yaw_rad,
                        const Eigen::Vector3d& p_est, const Eigen::Vector3d& v_est);
  [[nodiscard]] const Eigen::Vector3d& integral() const { return int_; }

 private:
  MultirotorParams v_;
  PositionHoldParams p_;
  Eigen::Vector3d int_{Eigen::Vector3d::Zero()};  // velocity integral, m/s^2 (NED)
};

class Multirotor {
 public:
  explicit Multirotor(const MultirotorParams& p);
  // Places the vehicle in a trimmed hover at p_ned with heading yaw_rad.
  void reset_hover(const Eigen::Vector3d& p_ned, double yaw_rad);
  // One step: wind (NED m/s), external force (NED N) applied at body point r_b (FRD m), and an
  // external couple (body axes, N m; e.g. the closed gate's walls turning with the bar).
  void step(double dt_s, const AttitudeTarget& sp, const Eigen::Vector3d& wind_ned,
            const Eigen::Vector3d& f_ext_ned, const Eigen::Vector3d& r_ext_b,
            const Eigen::Vector3d& couple_b = Eigen::Vector3d::Zero());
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

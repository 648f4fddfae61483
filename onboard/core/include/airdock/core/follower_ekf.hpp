// SPDX-License-Identifier: MIT
// FollowerEkf: the follower's own state, x = [p_n p_e p_d v_n v_e v_d psi] (the seed paper's
// Eq. 5 double integrator), world NED, SI units, time micros_t.
//
// - predict(imu): IMU-driven. The accelerometer's specific force f_B (FRD, m/s^2) is rotated to
//   the world with the autopilot's roll and pitch and the EKF's yaw psi, a = R_W_B f_B + g;
//   p += v dt + a dt^2 / 2, v += a dt; psi += yaw rate (from the gyro, Euler-rate mapped) dt.
//   Process noise from the accelerometer / gyro noise densities (continuous, rate-independent).
//   The first IMU sample only sets the time. dt outside (0, max_imu_gap] re-times without
//   propagating (and counts a gap).
// - update_gnss_position/velocity/heading(): RTK fixes at their capture time t_c <= now.
//   Latency compensation: the history holds the state, covariance and IMU sample of every
//   predict step; a fix captured at t_c is fused into the snapshot at t_c and the IMU samples
//   since are replayed (exact for the EKF, ~1-3 us for 50-150 ms of 200 Hz IMU). Chi-square
//   gated (per-update status). Too old (> max_delay_us or beyond the history) or
//   future-stamped samples are rejected.
// - Disturbance: d = acceleration not explained by the thrust model (wind, thrust-map error).
//   update_disturbance(f_model_W) takes the specific force the commanded thrust should give in
//   the world frame (R_W_B(actual attitude) * (0, 0, -T_norm g / T_hover)) and low-passes the
//   residual R_W_B f_B - f_model_W with a per-axis random-walk Kalman filter; the controller
//   subtracts it. Horizontally the residual is modelled as d0 - k_drag v (rotor drag: a
//   multirotor's blades give a horizontal force linear in the air-relative velocity, Faessler
//   et al. 2018, ~0.3-0.5 /s), one 3-state filter [d0_n, d0_e, k_drag] with the regressor -v:
//   the wind part d0 wanders slowly, k_drag is a vehicle constant learnt whenever the velocity
//   changes, and disturbance_mps2() = d0 - k_drag v follows the velocity at once instead of
//   the random walk's ~0.3 s lag (which left ~0.035 s^2 x a_ref of tracking error).
// No allocation after construction. Not thread-safe (one owner).
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "airdock/core/types.hpp"

namespace airdock::core {

struct ImuSample {
  airdock::micros_t t_us = 0;
  Vec3 f_B_mps2 = Vec3(0.0, 0.0, -kGravity_mps2);  // specific force, body FRD
  Vec3 omega_B_rps = Vec3::Zero();                 // body rates, FRD
  Quat q_W_B = Quat::Identity();                   // autopilot attitude (roll/pitch used)
};

struct GnssFix {
  airdock::micros_t t_capture_us = 0;
  Vec3 p_m = Vec3::Zero();    // antenna position, NED
  Vec3 v_mps = Vec3::Zero();  // velocity, NED
  Vec3 sigma_p_m = Vec3::Constant(0.02);
  Vec3 sigma_v_mps = Vec3::Constant(0.05);
  bool has_velocity = true;
  bool rtk_fixed = true;
};

enum class EkfUpdate : std::uint8_t {
  kFused = 0,
  kRejectNis,
  kRejectTooOld,
  kRejectTooNew,
  kRejectBadInput,
  kNotInitialised,
  kReset,  // max_consecutive_rejects fixes in a row failed the gate: re-initialised on this fix
  kCount
};
const char* to_string(EkfUpdate u);

struct FollowerEkfConfig {
  double acc_noise_mps2_rthz = 0.35;  // accelerometer white noise + vibration, m/s^2/sqrt(Hz)
                                      // (a continuous density: sigma_a = value * sqrt(rate))
  double gyro_noise_rps_rthz = 0.01;  // yaw-rate noise density
  double init_sigma_p_m = 1.0;
  double init_sigma_v_mps = 0.5;
  double init_sigma_psi_rad = 0.3;
  double nis_gate_3dof = 16.27;      // 99.9 %
  double nis_gate_1dof = 10.83;      // 99.9 %
  int max_consecutive_rejects = 10;  // then re-initialise p, v from the fix (divergence)
  airdock::micros_t max_delay_us = 400'000;
  airdock::micros_t max_future_us = 5'000;
  airdock::micros_t max_imu_gap_us = 100'000;
  Vec3 r_antenna_B_m = Vec3::Zero();  // GNSS antenna lever arm, body FRD
  // Disturbance filter: random walk of the disturbance and noise of the residual.
  double dist_q_mps2_rts = 0.3;  // m/s^2 per sqrt(s)
  double dist_r_mps2 = 1.0;      // residual noise (vibration), m/s^2
  double dist_max_mps2 = 5.0;    // clamp of the estimate
  // Rotor-drag coefficient in the horizontal disturbance model (1/s): prior, its sigma, its
  // random walk and bounds. Unknown a priori (0 +- 0.3 /s), learnt in flight.
  bool dist_drag_model = true;
  double drag_init_per_s = 0.0;
  double drag_sigma0_per_s = 0.3;
  double drag_q_per_s2 = 1e-4;  // (1/s)^2 per s
  double drag_max_per_s = 1.5;
};

class FollowerEkf {
 public:
  static constexpr int kN = 7;
  using StateVec = Eigen::Matrix<double, kN, 1>;
  using StateMat = Eigen::Matrix<double, kN, kN>;
  static constexpr int kHistory = 128;  // IMU-rate snapshots (0.64 s at 200 Hz)

  explicit FollowerEkf(const FollowerEkfConfig& cfg = {});
  // Initialise position/velocity/yaw (e.g. from the first RTK fix and the autopilot heading).
  void initialise(airdock::micros_t t_us, const Vec3& p_m, const Vec3& v_mps, double yaw_rad);
  bool initialised() const { return init_; }

  void predict(const ImuSample& imu);
  EkfUpdate update_gnss(const GnssFix& fix, airdock::micros_t now_us);  // position (+velocity)
  EkfUpdate update_heading(airdock::micros_t t_capture_us, double yaw_rad, double sigma_rad,
                           airdock::micros_t now_us);
  void update_disturbance(airdock::micros_t t_us, const Vec3& f_model_W_mps2);
  void reset_disturbance();

  airdock::micros_t time_us() const { return t_us_; }
  Vec3 p_m() const { return x_.head<3>(); }
  Vec3 v_mps() const { return x_.segment<3>(3); }
  double yaw_rad() const { return x_(6); }
  const StateVec& x() const { return x_; }
  const StateMat& P() const { return P_; }
  // The disturbance at the current velocity (horizontal: d0 - k_drag v).
  Vec3 disturbance_mps2() const;
  Vec3 disturbance_sigma_mps2() const { return d_var_.cwiseSqrt(); }
  double drag_per_s() const { return dh_x_(2); }  // learnt rotor-drag coefficient
  // Attitude used for the world rotation: autopilot roll/pitch with the EKF yaw.
  Mat3 R_W_B() const { return R_W_B_; }
  Vec3 last_f_W_mps2() const { return f_W_; }  // last rotated specific force (world)
  std::uint32_t imu_gaps() const { return imu_gaps_; }
  std::uint32_t resets() const { return resets_; }
  double last_nis() const { return last_nis_; }

 private:
  struct Snap {
    airdock::micros_t t_us = 0;
    StateVec x = StateVec::Zero();
    StateMat P = StateMat::Zero();
    ImuSample imu{};  // the sample that propagated the previous snapshot to this one
  };
  EkfUpdate check_time(airdock::micros_t t_c, airdock::micros_t now_us) const;
  // One IMU propagation of (x, P) over dt; also returns the rotation and world specific force.
  void propagate(StateVec& x, StateMat& P, const ImuSample& imu, double dt, Mat3& R,
                 Vec3& f_W) const;
  // Index (0 = oldest) of the newest snapshot at or before t, or -1.
  int snapshot_index(airdock::micros_t t_us) const;
  Snap& snap(int k) {
    return hist_[static_cast<std::size_t>((hist_head_ - hist_n_ + k + 2 * kHistory) % kHistory)];
  }
  const Snap& snap(int k) const {
    return hist_[static_cast<std::size_t>((hist_head_ - hist_n_ + k + 2 * kHistory) % kHistory)];
  }
  // Replays the IMU samples after snapshot k from (x, P) at snapshot k to now.
  void replay_from(int k, const StateVec& x, const StateMat& P);

  FollowerEkfConfig cfg_;
  bool init_ = false;
  bool have_imu_time_ = false;
  airdock::micros_t t_us_ = 0;
  StateVec x_ = StateVec::Zero();
  StateMat P_ = StateMat::Identity();
  Mat3 R_W_B_ = Mat3::Identity();
  Vec3 f_W_ = Vec3(0.0, 0.0, -kGravity_mps2);
  Vec3 d_ = Vec3::Zero();
  Vec3 d_var_ = Vec3::Constant(1.0);
  Eigen::Vector3d dh_x_ = Eigen::Vector3d::Zero();      // [d0_n d0_e k_drag]
  Eigen::Matrix3d dh_P_ = Eigen::Matrix3d::Identity();  // its covariance
  airdock::micros_t d_t_us_ = 0;
  bool d_init_ = false;
  std::array<Snap, kHistory> hist_{};
  int hist_head_ = 0;
  int hist_n_ = 0;
  std::uint32_t imu_gaps_ = 0;
  std::uint32_t resets_ = 0;
  int consecutive_rejects_ = 0;
  double last_nis_ = 0.0;
};

}  // namespace airdock::core

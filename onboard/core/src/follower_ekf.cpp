// SPDX-License-Identifier: MIT
// FollowerEkf: IMU-driven double integrator + yaw (seed paper Eq. 5), latency-compensated RTK.
#include "airdock/core/follower_ekf.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace airdock::core {

const char* to_string(EkfUpdate u) {
  switch (u) {
    case EkfUpdate::kFused:
      return "fused";
    case EkfUpdate::kRejectNis:
      return "reject_nis";
    case EkfUpdate::kRejectTooOld:
      return "reject_too_old";
    case EkfUpdate::kRejectTooNew:
      return "reject_too_new";
    case EkfUpdate::kRejectBadInput:
      return "reject_bad_input";
    case EkfUpdate::kReset:
      return "reset";
    case EkfUpdate::kNotInitialised:
      return "not_initialised";
    case EkfUpdate::kCount:
      break;
  }
  return "?";
}

namespace {

// R_W_B with the autopilot's roll and pitch and the given yaw (ZYX Euler).
Mat3 attitude_with_yaw(const Quat& q_W_B, double yaw_rad, double& roll, double& pitch) {
  const Mat3 R = q_W_B.normalized().toRotationMatrix();
  pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  roll = std::atan2(R(2, 1), R(2, 2));
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  Mat3 Rx;
  Rx << 1, 0, 0, 0, cr, -sr, 0, sr, cr;
  Mat3 Ry;
  Ry << cp, 0, sp, 0, 1, 0, -sp, 0, cp;
  return rot_z(yaw_rad) * Ry * Rx;
}

}  // namespace

FollowerEkf::FollowerEkf(const FollowerEkfConfig& cfg) : cfg_(cfg) {
  dh_x_ << 0.0, 0.0, cfg_.dist_drag_model ? cfg_.drag_init_per_s : 0.0;
  dh_P_ = Eigen::Vector3d(1.0, 1.0, cfg_.drag_sigma0_per_s * cfg_.drag_sigma0_per_s).asDiagonal();
}

Vec3 FollowerEkf::disturbance_mps2() const {
  if (!cfg_.dist_drag_model) return d_;
  const double m = cfg_.dist_max_mps2;
  return Vec3(std::clamp(dh_x_(0) - dh_x_(2) * x_(3), -m, m),
              std::clamp(dh_x_(1) - dh_x_(2) * x_(4), -m, m), d_.z());
}

void FollowerEkf::initialise(airdock::micros_t t_us, const Vec3& p_m, const Vec3& v_mps,
                             double yaw_rad) {
  x_.head<3>() = p_m;
  x_.segment<3>(3) = v_mps;
  x_(6) = wrap_pi(yaw_rad);
  P_.setZero();
  P_.diagonal() << Vec3::Constant(cfg_.init_sigma_p_m * cfg_.init_sigma_p_m),
      Vec3::Constant(cfg_.init_sigma_v_mps * cfg_.init_sigma_v_mps),
      cfg_.init_sigma_psi_rad * cfg_.init_sigma_psi_rad;
  t_us_ = t_us;
  have_imu_time_ = true;
  init_ = true;
  hist_[0] = Snap{t_us, x_, P_, ImuSample{}};
  hist_head_ = 1;
  hist_n_ = 1;
}

void FollowerEkf::propagate(StateVec& x, StateMat& P, const ImuSample& imu, double dt, Mat3& R,
                            Vec3& f_W) const {
  double roll = 0.0;
  double pitch = 0.0;
  R = attitude_with_yaw(imu.q_W_B, x(6), roll, pitch);
  f_W = R * imu.f_B_mps2;
  const Vec3 a = f_W + gravity_ned();
  // Euler yaw rate from body rates: psi_dot = (q sin(roll) + r cos(roll)) / cos(pitch).
  const double cp = std::max(std::cos(pitch), 0.1);
  const double psi_dot =
      (imu.omega_B_rps.y() * std::sin(roll) + imu.omega_B_rps.z() * std::cos(roll)) / cp;
  x.head<3>() += x.segment<3>(3) * dt + 0.5 * a * dt * dt;
  x.segment<3>(3) += a * dt;
  x(6) = wrap_pi(x(6) + psi_dot * dt);
  // F = d x+ / d x: double integrator, plus the yaw dependence of the rotated acceleration
  // (d(Rz(psi) f)/dpsi = e_z x (R f)).
  const Vec3 dadpsi(-f_W.y(), f_W.x(), 0.0);
  // Continuous white acceleration / yaw-rate noise, discretised exactly for the p-v block.
  const double qa = cfg_.acc_noise_mps2_rthz * cfg_.acc_noise_mps2_rthz;
  const double qg = cfg_.gyro_noise_rps_rthz * cfg_.gyro_noise_rps_rthz;
  // P = F P F^T + Q written out by blocks (F is sparse; this keeps the tick cheap).
  StateMat FP = P;
  FP.topRows<3>() += dt * P.middleRows<3>(3) + (0.5 * dt * dt) * dadpsi * P.row(6);
  FP.middleRows<3>(3) += dt * dadpsi * P.row(6);
  StateMat FPFt = FP;
  FPFt.leftCols<3>() += dt * FP.middleCols<3>(3) + (0.5 * dt * dt) * FP.col(6) * dadpsi.transpose();
  FPFt.middleCols<3>(3) += dt * FP.col(6) * dadpsi.transpose();
  P = FPFt;
  const double dt2 = dt * dt;
  for (int i = 0; i < 3; ++i) {
    P(i, i) += qa * dt2 * dt / 3.0;
    P(i, i + 3) += qa * dt2 / 2.0;
    P(i + 3, i) += qa * dt2 / 2.0;
    P(i + 3, i + 3) += qa * dt;
  }
  P(6, 6) += qg * dt;
}

void FollowerEkf::predict(const ImuSample& imu) {
  if (!imu.f_B_mps2.allFinite() || !imu.omega_B_rps.allFinite() ||
      !imu.q_W_B.coeffs().allFinite() || imu.q_W_B.norm() < 0.5) {
    return;
  }
  if (!init_) {
    t_us_ = imu.t_us;
    have_imu_time_ = true;
    double r = 0.0, p = 0.0;
    R_W_B_ = attitude_with_yaw(imu.q_W_B, yaw_of(imu.q_W_B.normalized().toRotationMatrix()), r, p);
    f_W_ = R_W_B_ * imu.f_B_mps2;
    return;
  }
  const airdock::micros_t dt_us = imu.t_us - t_us_;
  if (dt_us <= 0 || dt_us > cfg_.max_imu_gap_us) {
    if (dt_us != 0) {
      ++imu_gaps_;
      if (dt_us > 0) {
        // Re-time without propagating; the history cannot bridge the gap.
        t_us_ = imu.t_us;
        hist_[0] = Snap{t_us_, x_, P_, imu};
        hist_head_ = 1;
        hist_n_ = 1;
      }
    }
    return;
  }
  propagate(x_, P_, imu, airdock::to_seconds(dt_us), R_W_B_, f_W_);
  t_us_ = imu.t_us;
  hist_[static_cast<std::size_t>(hist_head_)] = Snap{t_us_, x_, P_, imu};
  hist_head_ = (hist_head_ + 1) % kHistory;
  hist_n_ = std::min(hist_n_ + 1, kHistory);
}

EkfUpdate FollowerEkf::check_time(airdock::micros_t t_c, airdock::micros_t now_us) const {
  if (!init_) return EkfUpdate::kNotInitialised;
  if (t_c > now_us + cfg_.max_future_us) return EkfUpdate::kRejectTooNew;
  if (t_c < now_us - cfg_.max_delay_us || t_c < t_us_ - cfg_.max_delay_us) {
    return EkfUpdate::kRejectTooOld;
  }
  if (hist_n_ == 0 || t_c < snap(0).t_us) return EkfUpdate::kRejectTooOld;
  return EkfUpdate::kFused;
}

int FollowerEkf::snapshot_index(airdock::micros_t t_us) const {
  for (int k = hist_n_ - 1; k >= 0; --k) {
    if (snap(k).t_us <= t_us) return k;
  }
  return -1;
}

void FollowerEkf::replay_from(int k, const StateVec& x, const StateMat& P) {
  StateVec xr = x;
  StateMat Pr = P;
  snap(k).x = xr;
  snap(k).P = Pr;
  Mat3 R = R_W_B_;
  Vec3 f = f_W_;
  for (int i = k + 1; i < hist_n_; ++i) {
    Snap& s = snap(i);
    propagate(xr, Pr, s.imu, airdock::to_seconds(s.t_us - snap(i - 1).t_us), R, f);
    s.x = xr;
    s.P = Pr;
  }
  x_ = xr;
  P_ = Pr;
}

EkfUpdate FollowerEkf::update_gnss(const GnssFix& fix, airdock::micros_t now_us) {
  if (!fix.p_m.allFinite() || !fix.sigma_p_m.allFinite() || !(fix.sigma_p_m.minCoeff() > 0.0) ||
      (fix.has_velocity && (!fix.v_mps.allFinite() || !fix.sigma_v_mps.allFinite() ||
                            !(fix.sigma_v_mps.minCoeff() > 0.0)))) {
    return EkfUpdate::kRejectBadInput;
  }
  if (!init_) return EkfUpdate::kNotInitialised;
  const EkfUpdate tc = check_time(fix.t_capture_us, now_us);
  if (tc != EkfUpdate::kFused) return tc;
  const int k = snapshot_index(fix.t_capture_us);
  if (k < 0) return EkfUpdate::kRejectTooOld;
  const Snap& s = snap(k);
  // The snapshot is at most one IMU period before t_c: bridge that with the velocity.
  const double gap = airdock::to_seconds(fix.t_capture_us - s.t_us);
  const StateVec& x = s.x;
  const StateMat& P = s.P;
  const int m = fix.has_velocity ? 6 : 3;
  const Vec3 lever = rot_z(x(6)) * cfg_.r_antenna_B_m;
  Eigen::Matrix<double, 6, kN> H = Eigen::Matrix<double, 6, kN>::Zero();
  Eigen::Matrix<double, 6, 1> nu = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> r = Eigen::Matrix<double, 6, 1>::Ones();
  H.block<3, 3>(0, 0) = Mat3::Identity();
  H.block<3, 3>(0, 3) = Mat3::Identity() * gap;
  H.block<3, 1>(0, 6) = Vec3(-lever.y(), lever.x(), 0.0);
  nu.head<3>() = fix.p_m - (x.head<3>() + x.segment<3>(3) * gap + lever);
  r.head<3>() = fix.sigma_p_m.cwiseAbs2();
  if (fix.has_velocity) {
    H.block<3, 3>(3, 3) = Mat3::Identity();
    nu.tail<3>() = fix.v_mps - x.segment<3>(3);
    r.tail<3>() = fix.sigma_v_mps.cwiseAbs2();
  }
  // Fixed 6 rows (no allocation): without velocity the velocity rows of H and nu are zero
  // and their r is 1, which contributes exactly nothing to the update or the NIS.
  const Eigen::Matrix<double, 6, kN>& Hm = H;
  Eigen::Matrix<double, 6, 6> S = Hm * P * Hm.transpose();
  S.diagonal() += r;
  Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(S);
  if (ldlt.info() != Eigen::Success) return EkfUpdate::kRejectBadInput;
  const Eigen::Matrix<double, 6, 1>& nuv = nu;
  last_nis_ = nuv.dot(ldlt.solve(nuv));
  const double gate = m == 6 ? cfg_.nis_gate_3dof * (22.46 / 16.27) : cfg_.nis_gate_3dof;
  if (!(last_nis_ <= gate)) {
    if (++consecutive_rejects_ < cfg_.max_consecutive_rejects) return EkfUpdate::kRejectNis;
    // Every fix disagrees: the estimate diverged (or the vehicle was moved); restart from the
    // fix rather than coast on the IMU for ever.
    consecutive_rejects_ = 0;
    ++resets_;
    const double yaw = x_(6);
    initialise(t_us_, fix.p_m - lever, fix.has_velocity ? fix.v_mps : Vec3::Zero(), yaw);
    return EkfUpdate::kReset;
  }
  consecutive_rejects_ = 0;
  const Eigen::Matrix<double, kN, 6> PHt = P * Hm.transpose();
  const Eigen::Matrix<double, kN, 6> K = ldlt.solve(PHt.transpose()).transpose();
  StateVec xn = x + K * nuv;
  xn(6) = wrap_pi(xn(6));
  // Joseph form keeps P symmetric positive.
  const StateMat IKH = StateMat::Identity() - K * Hm;
  const Eigen::Matrix<double, 6, 6> Rm = r.asDiagonal();
  const StateMat Pn = IKH * P * IKH.transpose() + K * Rm * K.transpose();
  replay_from(k, xn, Pn);
  return EkfUpdate::kFused;
}

EkfUpdate FollowerEkf::update_heading(airdock::micros_t t_capture_us, double yaw_rad,
                                      double sigma_rad, airdock::micros_t now_us) {
  if (!std::isfinite(yaw_rad) || !(sigma_rad > 0.0) || !std::isfinite(sigma_rad)) {
    return EkfUpdate::kRejectBadInput;
  }
  if (!init_) return EkfUpdate::kNotInitialised;
  const EkfUpdate tc = check_time(t_capture_us, now_us);
  if (tc != EkfUpdate::kFused) return tc;
  const int k = snapshot_index(t_capture_us);
  if (k < 0) return EkfUpdate::kRejectTooOld;
  const Snap& s = snap(k);
  const double nu = wrap_pi(yaw_rad - s.x(6));
  const double S = s.P(6, 6) + sigma_rad * sigma_rad;
  last_nis_ = nu * nu / S;
  if (!(last_nis_ <= cfg_.nis_gate_1dof)) return EkfUpdate::kRejectNis;
  const StateVec K = s.P.col(6) / S;
  StateVec xn = s.x + K * nu;
  xn(6) = wrap_pi(xn(6));
  StateMat Pn = s.P - K * s.P.row(6);
  Pn = 0.5 * (Pn + Pn.transpose());
  replay_from(k, xn, Pn);
  return EkfUpdate::kFused;
}

void FollowerEkf::update_disturbance(airdock::micros_t t_us, const Vec3& f_model_W_mps2) {
  if (!f_model_W_mps2.allFinite()) return;
  const Vec3 z = f_W_ - f_model_W_mps2;  // acceleration the thrust model does not explain
  if (!d_init_) {
    d_t_us_ = t_us;
    d_init_ = true;
  }
  const double dt = std::clamp(airdock::to_seconds(t_us - d_t_us_), 0.0, 1.0);
  d_t_us_ = std::max(d_t_us_, t_us);
  const double q = cfg_.dist_q_mps2_rts * cfg_.dist_q_mps2_rts * dt;
  const double r = cfg_.dist_r_mps2 * cfg_.dist_r_mps2;
  for (int i = 0; i < 3; ++i) {
    const double p = d_var_[i] + q;
    const double k = p / (p + r);
    d_[i] = std::clamp(d_[i] + k * (z[i] - d_[i]), -cfg_.dist_max_mps2, cfg_.dist_max_mps2);
    d_var_[i] = (1.0 - k) * p;
  }
  if (!cfg_.dist_drag_model) return;
  // Horizontal: z_h = d0_h - k_drag v_h + noise, two scalar updates with H = [e_i^T, -v_i].
  dh_P_(0, 0) += q;
  dh_P_(1, 1) += q;
  dh_P_(2, 2) += cfg_.drag_q_per_s2 * dt;
  for (int i = 0; i < 2; ++i) {
    Eigen::Vector3d H = Eigen::Vector3d::Zero();
    H(i) = 1.0;
    H(2) = -x_(3 + i);
    const Eigen::Vector3d PH = dh_P_ * H;
    const double S = H.dot(PH) + r;
    const Eigen::Vector3d K = PH / S;
    dh_x_ += K * (z[i] - H.dot(dh_x_));
    dh_P_ -= K * PH.transpose();
    dh_P_ = 0.5 * (dh_P_ + dh_P_.transpose());
  }
  dh_x_(0) = std::clamp(dh_x_(0), -cfg_.dist_max_mps2, cfg_.dist_max_mps2);
  dh_x_(1) = std::clamp(dh_x_(1), -cfg_.dist_max_mps2, cfg_.dist_max_mps2);
  dh_x_(2) = std::clamp(dh_x_(2), 0.0, cfg_.drag_max_per_s);
}

void FollowerEkf::reset_disturbance() {
  d_.setZero();
  d_var_.setConstant(1.0);
  d_init_ = false;
  // The wind part restarts; the drag coefficient is the vehicle's and is kept (with its
  // covariance, decoupled from the restarted wind states).
  dh_x_(0) = dh_x_(1) = 0.0;
  const double pk = dh_P_(2, 2);
  dh_P_.setIdentity();
  dh_P_(2, 2) = pk;
}

}  // namespace airdock::core

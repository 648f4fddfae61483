// SPDX-License-Identifier: MIT
// The seed paper's leader estimators (Eq. 1-4 and its first-order camera/GPS Kalman filter).
#include "airdock/core/leader_ls.hpp"

#include <Eigen/Cholesky>
#include <cmath>

namespace airdock::core {

const char* to_string(PredictError e) {
  switch (e) {
    case PredictError::kNotInitialised:
      return "not_initialised";
    case PredictError::kTooFarAhead:
      return "too_far_ahead";
    case PredictError::kTooOld:
      return "too_old";
    case PredictError::kDegenerate:
      return "degenerate";
  }
  return "?";
}

LeaderPrediction LsFit::predict(airdock::micros_t t_us) const {
  const double s = airdock::to_seconds(t_us - t_ref_us);
  const Vec3 h(1.0, s, s * s);
  const Vec3 hv(0.0, 1.0, 2.0 * s);
  LeaderPrediction out;
  out.t_us = t_us;
  out.cov_p_m2.setZero();
  out.cov_v_m2ps2.setZero();
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    out.p_m[i] = c[k].dot(h);
    out.v_mps[i] = c[k].dot(hv);
    out.a_mps2[i] = 2.0 * c[k][2];
    out.cov_p_m2(i, i) = h.dot(cov[k] * h);
    out.cov_v_m2ps2(i, i) = hv.dot(cov[k] * hv);
  }
  return out;
}

namespace {

// Least squares of D_i = sum_j c_j s_i^j (j < order) for the three axes at once, by the normal
// equations (A^T A) c = A^T D (paper Eq. 2 / Eq. 4); covariance sigma^2 (A^T A)^-1.
Expected<LsFit, LsError> fit_poly(std::span<const TimedPosition> obs, airdock::micros_t t_ref_us,
                                  double sigma_m, int order) {
  if (obs.size() < static_cast<std::size_t>(order)) return unexpected(LsError::kTooFewSamples);
  if (!std::isfinite(sigma_m) || sigma_m < 0.0) return unexpected(LsError::kNonFinite);
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d AtD = Eigen::Matrix3d::Zero();  // column = axis
  double s_min = 1e300;
  double s_max = -1e300;
  for (const TimedPosition& o : obs) {
    if (!o.p_m.allFinite()) return unexpected(LsError::kNonFinite);
    const double s = airdock::to_seconds(o.t_us - t_ref_us);
    s_min = std::min(s_min, s);
    s_max = std::max(s_max, s);
    const Vec3 h(1.0, s, s * s);
    AtA += h * h.transpose();
    AtD += h * o.p_m.transpose();
  }
  if (!(s_max - s_min > 1e-6)) return unexpected(LsError::kDegenerate);
  const int n = order;
  const Eigen::MatrixXd M = AtA.topLeftCorner(n, n);
  Eigen::LDLT<Eigen::MatrixXd> ldlt(M);
  const Eigen::VectorXd d = ldlt.vectorD();
  if (ldlt.info() != Eigen::Success || !(d.minCoeff() > 1e-12 * std::max(1.0, d.maxCoeff()))) {
    return unexpected(LsError::kDegenerate);
  }
  const Eigen::MatrixXd C = ldlt.solve(AtD.topRows(n));                      // n x 3
  const Eigen::MatrixXd Minv = ldlt.solve(Eigen::MatrixXd::Identity(n, n));  // n x n
  LsFit fit;
  fit.t_ref_us = t_ref_us;
  fit.parabolic = order == 3;
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    fit.c[k].setZero();
    fit.c[k].head(n) = C.col(i);
    fit.cov[k].setZero();
    fit.cov[k].topLeftCorner(n, n) = sigma_m * sigma_m * Minv;
  }
  return fit;
}

}  // namespace

Expected<LsFit, LsError> fit_constant_velocity(std::span<const TimedPosition> obs,
                                               airdock::micros_t t_ref_us, double sigma_m) {
  return fit_poly(obs, t_ref_us, sigma_m, 2);
}

Expected<LsFit, LsError> fit_parabolic(std::span<const TimedPosition> obs,
                                       airdock::micros_t t_ref_us, double sigma_m) {
  return fit_poly(obs, t_ref_us, sigma_m, 3);
}

PaperLeaderEstimator::PaperLeaderEstimator(const PaperLeaderConfig& cfg) : cfg_(cfg) {
  samples_.reserve(cfg_.window + 1);
}

void PaperLeaderEstimator::reset() {
  init_ = false;
  samples_.clear();
  fit_ = unexpected(LsError::kTooFewSamples);
}

void PaperLeaderEstimator::kf_update(airdock::micros_t t_us, const Vec3& z, double r_m2) {
  if (!init_) {
    x_ = z;
    P_ = Vec3::Constant(r_m2);
    t_us_ = t_us;
    init_ = true;
  } else {
    // First-order (random-walk) prediction, then one scalar update per axis.
    const double dt = std::max(0.0, airdock::to_seconds(t_us - t_us_));
    t_us_ = std::max(t_us_, t_us);
    for (int i = 0; i < 3; ++i) {
      const double p = P_[i] + cfg_.q_m2ps * dt;
      const double k = p / (p + r_m2);
      x_[i] += k * (z[i] - x_[i]);
      P_[i] = (1.0 - k) * p;
    }
  }
  samples_.push_back(TimedPosition{t_us, x_});
  if (samples_.size() > cfg_.window) samples_.erase(samples_.begin());
  // Per-axis model choice of the paper: CV on some axes, parabola on the others.
  const airdock::micros_t t_ref = samples_.back().t_us;
  auto cv = fit_constant_velocity(samples_, t_ref, cfg_.fit_sigma_m);
  auto pa = fit_parabolic(samples_, t_ref, cfg_.fit_sigma_m);
  if (!cv) {
    fit_ = cv;
    return;
  }
  LsFit out = *cv;
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (cfg_.parabolic_axis[k] && pa) {
      out.c[k] = pa->c[k];
      out.cov[k] = pa->cov[k];
      out.parabolic = true;
    }
  }
  fit_ = out;
}

bool PaperLeaderEstimator::add_gps(airdock::micros_t t_us, const Vec3& p_m) {
  if (!p_m.allFinite()) return false;
  kf_update(t_us, p_m, cfg_.r_gps_m2);
  return true;
}

bool PaperLeaderEstimator::add_camera(airdock::micros_t t_us, const Vec3& p_m) {
  if (!p_m.allFinite()) return false;
  kf_update(t_us, p_m, cfg_.r_cam_m2);
  return true;
}

Expected<LeaderPrediction, PredictError> PaperLeaderEstimator::predict(
    airdock::micros_t t_us) const {
  if (!fit_) {
    return unexpected(fit_.error() == LsError::kDegenerate ? PredictError::kDegenerate
                                                           : PredictError::kNotInitialised);
  }
  if (t_us - fit_->t_ref_us > cfg_.max_ahead_us) return unexpected(PredictError::kTooFarAhead);
  return fit_->predict(t_us);
}

}  // namespace airdock::core

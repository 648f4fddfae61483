// SPDX-License-Identifier: MIT
// Discrete-time LQR: DARE by the structured doubling algorithm, verified by its residual.
#include "airdock/core/lqr.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace airdock::core {

const char* to_string(LqrError e) {
  switch (e) {
    case LqrError::kBadDimensions:
      return "bad_dimensions";
    case LqrError::kNotPositive:
      return "not_positive";
    case LqrError::kNoConvergence:
      return "no_convergence";
    case LqrError::kNonFinite:
      return "non_finite";
  }
  return "?";
}

double dare_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                     const Eigen::MatrixXd& R, const Eigen::MatrixXd& P) {
  const Eigen::MatrixXd BtPA = B.transpose() * P * A;
  const Eigen::MatrixXd S = R + B.transpose() * P * B;
  const Eigen::MatrixXd res =
      A.transpose() * P * A - BtPA.transpose() * S.ldlt().solve(BtPA) + Q - P;
  return res.norm() / std::max(1.0, P.norm());
}

Expected<Eigen::MatrixXd, LqrError> solve_dare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                               const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                                               int max_iter, double tol) {
  const auto n = A.rows();
  const auto m = B.cols();
  if (A.cols() != n || B.rows() != n || Q.rows() != n || Q.cols() != n || R.rows() != m ||
      R.cols() != m || n == 0 || m == 0) {
    return unexpected(LqrError::kBadDimensions);
  }
  if (!A.allFinite() || !B.allFinite() || !Q.allFinite() || !R.allFinite()) {
    return unexpected(LqrError::kNonFinite);
  }
  if ((Q - Q.transpose()).norm() > 1e-9 * std::max(1.0, Q.norm()) ||
      (R - R.transpose()).norm() > 1e-9 * std::max(1.0, R.norm())) {
    return unexpected(LqrError::kNotPositive);
  }
  Eigen::LLT<Eigen::MatrixXd> r_llt(R);
  if (r_llt.info() != Eigen::Success) return unexpected(LqrError::kNotPositive);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> q_eig(Q);
  if (q_eig.eigenvalues().minCoeff() < -1e-12 * std::max(1.0, Q.norm())) {
    return unexpected(LqrError::kNotPositive);
  }
  // Structured doubling algorithm (quadratically convergent):
  //   W = I + G H; A+ = A W^-1 A; G+ = G + A W^-1 G A^T; H+ = H + A^T H W^-1 A; H -> P.
  Eigen::MatrixXd Ak = A;
  Eigen::MatrixXd Gk = B * r_llt.solve(B.transpose());
  Eigen::MatrixXd Hk = Q;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const int iters = std::min(max_iter, 200);
  for (int it = 0; it < iters; ++it) {
    Eigen::PartialPivLU<Eigen::MatrixXd> W(I + Gk * Hk);
    const Eigen::MatrixXd WiA = W.solve(Ak);
    const Eigen::MatrixXd WiG = W.solve(Gk);
    const Eigen::MatrixXd Hn = Hk + Ak.transpose() * Hk * WiA;
    const Eigen::MatrixXd Gn = Gk + Ak * WiG * Ak.transpose();
    const Eigen::MatrixXd An = Ak * WiA;
    if (!Hn.allFinite()) return unexpected(LqrError::kNoConvergence);
    const double change = (Hn - Hk).norm() / std::max(1.0, Hn.norm());
    Hk = 0.5 * (Hn + Hn.transpose());
    Gk = 0.5 * (Gn + Gn.transpose());
    Ak = An;
    if (change < tol) {
      if (dare_residual(A, B, Q, R, Hk) > 1e-8) return unexpected(LqrError::kNoConvergence);
      return Hk;
    }
  }
  return unexpected(LqrError::kNoConvergence);
}

Expected<Eigen::MatrixXd, LqrError> dlqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                         const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  auto P = solve_dare(A, B, Q, R);
  if (!P) return unexpected(P.error());
  const Eigen::MatrixXd S = R + B.transpose() * (*P) * B;
  return Eigen::MatrixXd(S.ldlt().solve(B.transpose() * (*P) * A));
}

Expected<LqrController, LqrError> LqrController::create(const LqrConfig& cfg) {
  if (!(cfg.dt_s > 0.0) || !(cfg.q_pos > 0.0) || !(cfg.q_vel >= 0.0) || !(cfg.r_acc > 0.0)) {
    return unexpected(LqrError::kNotPositive);
  }
  const double dt = cfg.dt_s;
  Eigen::MatrixXd A(2, 2);
  A << 1.0, dt, 0.0, 1.0;
  Eigen::MatrixXd B(2, 1);
  B << 0.5 * dt * dt, dt;
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(2, 2);
  Q(0, 0) = cfg.q_pos;
  Q(1, 1) = cfg.q_vel;
  Eigen::MatrixXd R(1, 1);
  R(0, 0) = cfg.r_acc;
  auto K = dlqr(A, B, Q, R);
  if (!K) return unexpected(K.error());
  LqrController c;
  c.cfg_ = cfg;
  c.k_p_ = (*K)(0, 0);
  c.k_v_ = (*K)(0, 1);
  return c;
}

LqrOutput LqrController::compute(const Vec3& p_hat, const Vec3& v_hat, const RefState& ref,
                                 const Vec3& d_hat) const {
  LqrOutput out;
  out.u_raw_mps2 = -k_p_ * (p_hat - ref.p_m) - k_v_ * (v_hat - ref.v_mps) + ref.a_mps2 - d_hat;
  Vec3 u = out.u_raw_mps2;
  if (!u.allFinite()) {
    u.setZero();  // never pass a NaN on: hover
    out.saturated = true;
  }
  const double h = std::hypot(u.x(), u.y());
  if (h > cfg_.a_max_h_mps2) {
    u.head<2>() *= cfg_.a_max_h_mps2 / h;
    out.saturated = true;
  }
  const double ud = std::clamp(u.z(), -cfg_.a_max_up_mps2, cfg_.a_max_down_mps2);
  if (ud != u.z()) out.saturated = true;
  u.z() = ud;
  out.u_mps2 = u;
  return out;
}

}  // namespace airdock::core

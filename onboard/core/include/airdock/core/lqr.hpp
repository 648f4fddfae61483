// SPDX-License-Identifier: MIT
// Discrete LQR. solve_dare() solves the discrete algebraic Riccati equation
//   P = A^T P A - A^T P B (R + B^T P B)^-1 B^T P A + Q
// by fixed-point (value) iteration from P = Q with a convergence test on the relative change
// (robust for stabilisable (A, B), Q >= 0, R > 0; Eigen LDLT for the inner solve), and
// dlqr() returns K = (R + B^T P B)^-1 B^T P A, so that u = -K x minimises
// sum x^T Q x + u^T R u. No gains are typed by hand anywhere in airdock.
//
// LqrController: the outer loop of the follower on the per-axis double integrator
//   x = [p, v], x+ = [[1, dt], [0, 1]] x + [dt^2/2, dt] u
// (all three NED axes share one gain row K = [k_p, k_v]), with
//   u = -K (x_hat - x_ref) + a_ref - d_hat
// then saturated: horizontal norm <= a_max_h, vertical in [-a_max_up, a_max_down] (NED).
// Errors: kBadDimensions, kNotPositive (R not > 0 / Q not symmetric PSD), kNoConvergence,
// kNonFinite.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "airdock/core/types.hpp"
#include "airdock/expected.hpp"

namespace airdock::core {

enum class LqrError : std::uint8_t { kBadDimensions, kNotPositive, kNoConvergence, kNonFinite };
const char* to_string(LqrError e);

Expected<Eigen::MatrixXd, LqrError> solve_dare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                               const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                                               int max_iter = 100000, double tol = 1e-12);
Expected<Eigen::MatrixXd, LqrError> dlqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                         const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R);
// || residual of the DARE || / max(1, ||P||) (for tests and self-checks).
double dare_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                     const Eigen::MatrixXd& R, const Eigen::MatrixXd& P);

struct LqrConfig {
  double dt_s = 0.01;  // control period the gains are designed for
  // Weights on position and velocity error (1/m^2, s^2/m^2 scaled; r_acc = 1). 200 / 20
  // give k_p 13.7 /s^2, k_v 6.8 /s (damping 0.92). The bench's tracking error was mostly the
  // attitude loop's lag (tau ~0.15 s) under the min-jerk accelerations: 40 / 6 (k_p ~6.3)
  // tracked with p80 0.063 m, 200 / 20 with 0.049 m (docs/results/core.md).
  double q_pos = 200.0;
  double q_vel = 20.0;
  double r_acc = 1.0;            // weight on acceleration command
  double a_max_h_mps2 = 6.0;     // horizontal acceleration command limit
  double a_max_up_mps2 = 5.0;    // upward (-d) acceleration command limit
  double a_max_down_mps2 = 4.0;  // downward (+d) acceleration command limit
};

struct LqrOutput {
  Vec3 u_mps2 = Vec3::Zero();  // saturated acceleration command (world NED)
  Vec3 u_raw_mps2 = Vec3::Zero();
  bool saturated = false;
};

class LqrController {
 public:
  // Designs the gains (dlqr) for the given period and weights.
  static Expected<LqrController, LqrError> create(const LqrConfig& cfg);
  LqrController() = default;
  LqrOutput compute(const Vec3& p_hat, const Vec3& v_hat, const RefState& ref,
                    const Vec3& d_hat) const;
  double k_p() const { return k_p_; }
  double k_v() const { return k_v_; }
  const LqrConfig& config() const { return cfg_; }

 private:
  LqrConfig cfg_{};
  double k_p_ = 0.0;
  double k_v_ = 0.0;
};

}  // namespace airdock::core

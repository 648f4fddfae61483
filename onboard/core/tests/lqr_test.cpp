// SPDX-License-Identifier: MIT
// LQR: gains satisfy the Riccati equation, match the scalar closed form, stabilise; errors.
#include "airdock/core/lqr.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

namespace airdock::core {
namespace {

TEST(Lqr, ScalarClosedForm) {
  // x+ = a x + b u: P solves b^2 P^2 + (r - a^2 r - q b^2) P - q r = 0.
  const double a = 1.1, b = 0.5, q = 2.0, r = 0.3;
  Eigen::MatrixXd A(1, 1), B(1, 1), Q(1, 1), R(1, 1);
  A << a;
  B << b;
  Q << q;
  R << r;
  auto P = solve_dare(A, B, Q, R);
  ASSERT_TRUE(P);
  const double bb = b * b, c1 = r - a * a * r - q * bb;
  const double p = (-c1 + std::sqrt(c1 * c1 + 4 * bb * q * r)) / (2 * bb);
  EXPECT_NEAR((*P)(0, 0), p, 1e-9);
  auto K = dlqr(A, B, Q, R);
  ASSERT_TRUE(K);
  EXPECT_NEAR((*K)(0, 0), b * p * a / (r + b * p * b), 1e-9);
}

TEST(Lqr, DoubleIntegratorGainsSatisfyRiccatiAndStabilise) {
  for (double dt : {0.005, 0.01, 0.02, 0.05}) {
    Eigen::MatrixXd A(2, 2), B(2, 1), Q = Eigen::MatrixXd::Zero(2, 2), R(1, 1);
    A << 1, dt, 0, 1;
    B << dt * dt / 2, dt;
    Q(0, 0) = 40;
    Q(1, 1) = 6;
    R << 1;
    auto P = solve_dare(A, B, Q, R);
    ASSERT_TRUE(P);
    EXPECT_LT(dare_residual(A, B, Q, R, *P), 1e-10);
    auto K = dlqr(A, B, Q, R);
    ASSERT_TRUE(K);
    const Eigen::MatrixXd Acl = A - B * (*K);
    const Eigen::VectorXcd ev = Acl.eigenvalues();
    for (int i = 0; i < ev.size(); ++i) EXPECT_LT(std::abs(ev[i]), 1.0);
    // Continuous-time limit of the gains: k_p -> sqrt(q_p / r), k_v -> sqrt(q_v/r + 2 k_p).
    if (dt <= 0.005) {
      EXPECT_NEAR((*K)(0, 0), std::sqrt(40.0), 0.15);
      EXPECT_NEAR((*K)(0, 1), std::sqrt(6.0 + 2.0 * std::sqrt(40.0)), 0.15);
    }
  }
}

TEST(Lqr, MultiInputRiccatiResidual) {
  // A 4-state, 2-input system (two coupled double integrators).
  const double dt = 0.02;
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(4, 4);
  A(0, 1) = dt;
  A(2, 3) = dt;
  A(1, 3) = 0.01;
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(4, 2);
  B(0, 0) = dt * dt / 2;
  B(1, 0) = dt;
  B(2, 1) = dt * dt / 2;
  B(3, 1) = dt;
  const Eigen::MatrixXd Q = Eigen::Vector4d(10, 1, 5, 2).asDiagonal();
  const Eigen::MatrixXd R = Eigen::Vector2d(0.5, 2.0).asDiagonal();
  auto P = solve_dare(A, B, Q, R);
  ASSERT_TRUE(P);
  EXPECT_LT(dare_residual(A, B, Q, R, *P), 1e-10);
}

TEST(Lqr, Errors) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(2, 2), B(2, 1), Q = A, R(1, 1);
  B << 0, 1;
  R << -1;
  EXPECT_EQ(solve_dare(A, B, Q, R).error(), LqrError::kNotPositive);
  R << 1;
  EXPECT_EQ(solve_dare(A, Eigen::MatrixXd::Zero(3, 1), Q, R).error(), LqrError::kBadDimensions);
  Q(0, 0) = std::nan("");
  EXPECT_EQ(solve_dare(A, B, Q, R).error(), LqrError::kNonFinite);
  LqrConfig cfg;
  cfg.r_acc = 0.0;
  EXPECT_FALSE(LqrController::create(cfg));
}

TEST(Lqr, ControllerLawAndSaturation) {
  auto c = LqrController::create(LqrConfig{});
  ASSERT_TRUE(c);
  EXPECT_GT(c->k_p(), 0.0);
  EXPECT_GT(c->k_v(), 0.0);
  RefState ref;
  ref.p_m = Vec3(1, 0, -5);
  ref.a_mps2 = Vec3(0.1, 0, 0);
  const Vec3 d(0, 0.2, 0);
  const LqrOutput o = c->compute(Vec3(0.9, 0, -5), Vec3::Zero(), ref, d);
  EXPECT_NEAR(o.u_mps2.x(), c->k_p() * 0.1 + 0.1, 1e-12);
  EXPECT_NEAR(o.u_mps2.y(), -0.2, 1e-12);
  EXPECT_FALSE(o.saturated);
  const LqrOutput big = c->compute(Vec3(-100, 0, 100), Vec3::Zero(), ref, Vec3::Zero());
  EXPECT_TRUE(big.saturated);
  EXPECT_LE(big.u_mps2.head<2>().norm(), LqrConfig{}.a_max_h_mps2 + 1e-12);
  EXPECT_GE(big.u_mps2.z(), -LqrConfig{}.a_max_up_mps2 - 1e-12);
  const LqrOutput nan = c->compute(Vec3(std::nan(""), 0, 0), Vec3::Zero(), ref, Vec3::Zero());
  EXPECT_TRUE(nan.u_mps2.allFinite());
}

}  // namespace
}  // namespace airdock::core

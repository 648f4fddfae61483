// SPDX-License-Identifier: MIT
// The seed paper's leader estimators (Shankar, Elbaum, Detweiler, "Multirotor Docking with an
// Airborne Platform", ISER 2020), kept exactly as the baseline every improvement is measured
// against.
//
// - fit_constant_velocity(): Eq. 1-2. Stack k observations D_i at times t_i as
//   D_i = D_0 + V (t_i - t_ref), solve [1 (t_i - t_ref)] [D_0; V] = D_i by least squares (normal
//   equations per axis; the three axes share the design matrix), predict D(t) = D_0 + V (t-t_ref).
// - fit_parabolic(): Eq. 3-4. Per axis D(t) = c0 + c1 s + c2 s^2, s = t - t_ref, by least squares;
//   D(t) and its velocity c1 + 2 c2 s.
// - Both give the prediction covariance sigma^2 h^T (A^T A)^-1 h for an i.i.d. measurement
//   noise sigma (per axis), the standard LS result; sigma is the caller's value (not estimated
//   from residuals) so that noise-free data can be tested exactly.
// - PaperLeaderEstimator: the paper's first-order Kalman filter that fuses camera and GPS into
//   one position stream (state = bar position, random-walk prediction with q * dt, one
//   measurement update per source, GPS with the lower variance), stores the fused positions,
//   and predicts D(T_f) with the LS fit chosen per axis (CV or parabola). Measurement times are
//   the receive order; the paper had no latency compensation, no gating and no lever arms.
// Units SI, world NED, time micros_t. Errors: kTooFewSamples (< 2 for CV, < 3 for parabola),
// kDegenerate (all samples at one time), kNonFinite.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "airdock/core/leader_prediction.hpp"

namespace airdock::core {

enum class LsError : std::uint8_t { kTooFewSamples, kDegenerate, kNonFinite };

struct TimedPosition {
  airdock::micros_t t_us = 0;
  Vec3 p_m = Vec3::Zero();
};

struct LsFit {
  airdock::micros_t t_ref_us = 0;
  // Per axis coefficients c0 + c1 s + c2 s^2 (c2 = 0 for the CV model), s in seconds.
  std::array<Vec3, 3> c{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};    // c[axis] = (c0, c1, c2)
  std::array<Mat3, 3> cov{Mat3::Zero(), Mat3::Zero(), Mat3::Zero()};  // covariance of c[axis]
  bool parabolic = false;
  // Prediction at t (covariances diagonal across axes).
  LeaderPrediction predict(airdock::micros_t t_us) const;
};

// Eq. 1-2. sigma_m: per-axis measurement standard deviation (m) for the covariance.
Expected<LsFit, LsError> fit_constant_velocity(std::span<const TimedPosition> obs,
                                               airdock::micros_t t_ref_us, double sigma_m);
// Eq. 3-4.
Expected<LsFit, LsError> fit_parabolic(std::span<const TimedPosition> obs,
                                       airdock::micros_t t_ref_us, double sigma_m);

struct PaperLeaderConfig {
  double q_m2ps = 0.05;           // random-walk intensity of the first-order KF (m^2/s)
  double r_gps_m2 = 0.02 * 0.02;  // GPS variance per axis (trusted more)
  double r_cam_m2 = 0.05 * 0.05;  // camera variance per axis
  std::size_t window = 200;       // k: fused samples kept for the fit (paper: the whole
                                  // observation window)
  std::array<bool, 3> parabolic_axis{false, false, true};  // N, E: CV; D: parabola (sag)
  double fit_sigma_m = 0.03;                               // sigma used for the LS covariance
  airdock::micros_t max_ahead_us = 30'000'000;
};

class PaperLeaderEstimator final : public LeaderPredictor {
 public:
  explicit PaperLeaderEstimator(const PaperLeaderConfig& cfg = {});
  void reset();
  // One KF update per source; returns false on a non-finite input (ignored).
  bool add_gps(airdock::micros_t t_us, const Vec3& p_m);
  bool add_camera(airdock::micros_t t_us, const Vec3& p_m);
  std::size_t sample_count() const { return samples_.size(); }
  const std::vector<TimedPosition>& samples() const { return samples_; }
  // Fit over the stored samples with the per-axis model choice, reference time = last sample
  // (recomputed after every add, O(window)).
  const Expected<LsFit, LsError>& fit() const { return fit_; }
  Expected<LeaderPrediction, PredictError> predict(airdock::micros_t t_us) const override;

 private:
  void kf_update(airdock::micros_t t_us, const Vec3& z, double r_m2);
  PaperLeaderConfig cfg_;
  bool init_ = false;
  airdock::micros_t t_us_ = 0;
  Vec3 x_ = Vec3::Zero();
  Vec3 P_ = Vec3::Zero();  // per-axis variance (the paper's filter is diagonal)
  std::vector<TimedPosition> samples_;
  Expected<LsFit, LsError> fit_{unexpected(LsError::kTooFewSamples)};  // refreshed on each add
};

}  // namespace airdock::core

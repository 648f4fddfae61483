// SPDX-License-Identifier: MIT
// What every leader (platform) estimator offers the planner: the bar's predicted position and
// velocity at an absolute time, with the covariance of the prediction. World frame local NED.
// The bar point is the middle of the bar's contact surface (lever arms already removed).
#pragma once

#include <cstdint>

#include "airdock/core/types.hpp"
#include "airdock/expected.hpp"

namespace airdock::core {

struct LeaderPrediction {
  airdock::micros_t t_us = 0;        // the time the prediction is for
  Vec3 p_m = Vec3::Zero();           // bar position (NED, m)
  Vec3 v_mps = Vec3::Zero();         // bar velocity (NED, m/s)
  Vec3 a_mps2 = Vec3::Zero();        // bar acceleration (zero for constant-velocity models)
  Mat3 cov_p_m2 = Mat3::Identity();  // covariance of p_m (m^2)
  Mat3 cov_v_m2ps2 = Mat3::Identity();
};

enum class PredictError : std::uint8_t {
  kNotInitialised,  // no (or too few) measurements yet
  kTooFarAhead,     // the prediction horizon exceeds the estimator's configured maximum
  kTooOld,          // the time is before the estimator's data
  kDegenerate       // the fit is singular (e.g. all samples at one time)
};

const char* to_string(PredictError e);

// Interface used by the planner's horizon search; implemented by LeaderFilter (ours) and by
// PaperLeaderEstimator (the baseline). predict() is const and cheap (no allocation).
class LeaderPredictor {
 public:
  virtual ~LeaderPredictor() = default;
  virtual Expected<LeaderPrediction, PredictError> predict(airdock::micros_t t_us) const = 0;
};

}  // namespace airdock::core

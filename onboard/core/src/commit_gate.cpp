// SPDX-License-Identifier: MIT
// The commit gate (commit_gate.hpp): uncertainty at T_f on the gate's axes, and its verdict.
#include "airdock/core/commit_gate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace airdock::core {

const char* to_string(PlanRefusal r) {
  switch (r) {
    case PlanRefusal::kNone:
      return "none";
    case PlanRefusal::kNoPrediction:
      return "no_prediction";
    case PlanRefusal::kLeaderUncertain:
      return "leader_uncertain";
    case PlanRefusal::kOwnUncertain:
      return "own_uncertain";
    case PlanRefusal::kInputInfeasible:
      return "input_infeasible";
    case PlanRefusal::kPositionInfeasible:
      return "position_infeasible";
    case PlanRefusal::kKeepout:
      return "keepout";
    case PlanRefusal::kTiltMargin:
      return "tilt_margin";
    case PlanRefusal::kThrustMargin:
      return "thrust_margin";
    case PlanRefusal::kRateMargin:
      return "rate_margin";
    case PlanRefusal::kTrackingError:
      return "tracking_error";
    case PlanRefusal::kCount:
      break;
  }
  return "?";
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Standard deviation of a covariance along a unit direction (0 for non-finite or negative).
double sigma_along(const Mat3& C, const Vec3& e) {
  const double v = e.dot(C * e);
  return std::isfinite(v) && v > 0.0 ? std::sqrt(v) : (std::isfinite(v) ? 0.0 : kInf);
}

AxisSigma axes(const Mat3& C, double bar_yaw_rad) {
  const Vec3 e_along(std::cos(bar_yaw_rad), std::sin(bar_yaw_rad), 0.0);
  const Vec3 e_across(-std::sin(bar_yaw_rad), std::cos(bar_yaw_rad), 0.0);
  return AxisSigma{sigma_along(C, e_across), sigma_along(C, e_along),
                   sigma_along(C, Vec3(0.0, 0.0, 1.0))};
}

}  // namespace

Mat3 own_position_cov(const Mat3& ekf_cov_p_m2, bool rtk_fixed, const Vec3& sigma_fix_m) {
  Mat3 C = ekf_cov_p_m2;
  if (rtk_fixed) return C;
  for (int i = 0; i < 3; ++i) {
    const double floor = sigma_fix_m(i) * sigma_fix_m(i);
    // A non-finite accuracy says nothing trustworthy: the gate refuses (infinite variance).
    C(i, i) = std::isfinite(floor) ? std::max(C(i, i), floor) : kInf;
  }
  return C;
}

CommitUncertainty commit_uncertainty(const Mat3& bar_cov_tf_m2, const Mat3& own_cov_m2,
                                     double bar_yaw_rad) {
  CommitUncertainty u;
  u.leader = axes(bar_cov_tf_m2, bar_yaw_rad);
  u.own = axes(own_cov_m2, bar_yaw_rad);
  // The two estimates are independent (the leader's GNSS and vision vs the own RTK and IMU;
  // the tag's own-pose share is in the leader filter's vision variance).
  u.total = axes(bar_cov_tf_m2 + own_cov_m2, bar_yaw_rad);
  return u;
}

PlanRefusal commit_check(const CommitUncertainty& u, double tol_across_m,
                         const CommitGateConfig& cfg) {
  if (!cfg.enabled) return PlanRefusal::kNone;
  const double k = std::max(0.0, cfg.k_sigma);
  auto misfit = [&](double total, double tolerance) { return !(k * total <= tolerance); };
  auto cause = [](double leader, double own) {
    return own > leader ? PlanRefusal::kOwnUncertain : PlanRefusal::kLeaderUncertain;
  };
  if (misfit(u.total.across_m, tol_across_m)) return cause(u.leader.across_m, u.own.across_m);
  if (misfit(u.total.vertical_m, cfg.tol_vertical_m)) {
    return cause(u.leader.vertical_m, u.own.vertical_m);
  }
  if (misfit(u.total.along_m, cfg.tol_along_m)) return cause(u.leader.along_m, u.own.along_m);
  return PlanRefusal::kNone;
}

}  // namespace airdock::core

// SPDX-License-Identifier: MIT
// The commit gate: may the approach start now? (issue 14 "commit gate in every mode", issue 15
// "automatic windows that dock"). Pure, no clocks, no allocation.
//   CommitUncertainty u = commit_uncertainty(bar_at_tf, own_cov, bar_yaw);
//   PlanRefusal r = commit_check(u, tol_across_m, cfg);   // kNone: fits
// Inputs: the bar's predicted position covariance at T_f (LeaderPrediction::cov_p_m2, m^2, world
// NED: the planner passes the leader estimate propagated over CommitGateConfig::lookahead_s, the
// look-ahead of the approach's last aim correction before the freeze); the
// follower's own position covariance (the EKF's position block, m^2, NED; own_position_cov()
// floors it with the fix's reported accuracy while the fix is RTK float: a float solution's error
// is correlated over seconds, so fusing many float fixes does not shrink it the way the EKF's
// white-noise model assumes); the bar's heading (rad, NED yaw of its axis).
// Output: the standard deviation of the gate-vs-bar error at T_f on the gate's three axes (across
// the bar horizontally, along it, vertical), leader and own parts apart, and the verdict: the
// approach commits only when k_sigma x sigma fits the gate's capture tolerance on every axis
// (k_sigma is the margin; across, the tolerance is the gate's geometry). A
// refusal names its cause: kLeaderUncertain or kOwnUncertain, whichever part is the larger on
// the first axis that does not fit (across, vertical, along).
// PlanRefusal is also the planner's account of a failed horizon search (Planner::search_horizon:
// the most advanced check any candidate reached), reported in StackDiagnostics, the mission's
// refusal and the bench's per-trial summary.
#pragma once

#include <cstdint>

#include "airdock/core/types.hpp"

namespace airdock::core {

// Why the approach does not start (yet). Ordered by how far a candidate horizon got through the
// checks (the horizon search reports the largest): prediction, uncertainty at T_f, hard input
// limits, position constraints, body keep-out, tracking margin.
enum class PlanRefusal : std::uint8_t {
  kNone = 0,
  kNoPrediction,        // the leader estimator cannot predict T_f
  kLeaderUncertain,     // the bar's predicted position at T_f does not fit the gate (commit gate)
  kOwnUncertain,        // the own position estimate does not fit the gate (commit gate; float)
  kInputInfeasible,     // thrust / tilt-rate limits or the terminal acceleration bound
  kPositionInfeasible,  // ground, geofence, "no overflight" plane
  kKeepout,             // the rotor disc would come too close to the bar's path
  kTiltMargin,          // tilt above (1 - horizon_margin) of the attitude's tilt limit
  kThrustMargin,        // thrust outside the limits tightened by horizon_margin
  kRateMargin,          // tilt rate above (1 - horizon_margin) of its limit
  kTrackingError,       // predicted tracking error at T_f above the tracking tolerance
  kCount
};
const char* to_string(PlanRefusal r);
constexpr bool is_uncertainty(PlanRefusal r) {
  return r == PlanRefusal::kLeaderUncertain || r == PlanRefusal::kOwnUncertain;
}

// The gate's capture tolerance (how far the bar may be from the planned capture point at T_f)
// and the margin. Across, the tolerance is the gate's geometry (Planner: BodyGeometry's channel
// inner half-width 0.0575 - the bar's half-width 0.01 = 0.0475 m).
struct CommitGateConfig {
  bool enabled = true;  // false: the approach commits whatever the uncertainty (tests only)
  // Margin: k_sigma standard deviations of the error must fit the tolerance. The leader part is
  // the commit-time prediction over the whole horizon; the replans during the approach shrink it
  // further before the freeze (0.3 s before T_f), so 1 sigma here is more than 1 sigma at contact.
  double k_sigma = 1.0;
  // The leader's part is its estimate's covariance propagated this far ahead (the planner's
  // freeze_s + blend_s: the approach's replans move the aim until then, so the bar's error at
  // contact is that of a prediction over the last correction's look-ahead, with the measurements
  // continuing as they come now; a float leader GNSS or a lost tag shows in it now). The whole
  // horizon's prediction (commit-time, no further measurements) refused the bench's zipline at
  // every feasible horizon (sigma 4.9 cm across at 5 s; the issue-15 search picked 3.4-3.8 s to
  // fit the former 4 cm bound on it).
  double lookahead_s = 1.0;
  double tol_along_m = 0.15;     // the 0.5 m bar spans the 0.4 m channel; its ends keep clear
  double tol_vertical_m = 0.04;  // the rise starts 0.10 m under the bar, rims 0.06 m: 4 cm low
                                 // puts the bar on a rim
};

// Standard deviations (m) at T_f on the gate's axes: the leader's prediction, the own estimate,
// and the total (root sum of squares).
struct AxisSigma {
  double across_m = 0.0, along_m = 0.0, vertical_m = 0.0;
};
struct CommitUncertainty {
  AxisSigma leader{}, own{}, total{};
};

// The own position covariance the gate uses: the EKF's (m^2), with each axis at least the fix's
// reported variance while the fix is not RTK fixed (sigma_fix_m, per NED axis).
Mat3 own_position_cov(const Mat3& ekf_cov_p_m2, bool rtk_fixed, const Vec3& sigma_fix_m);

CommitUncertainty commit_uncertainty(const Mat3& bar_cov_tf_m2, const Mat3& own_cov_m2,
                                     double bar_yaw_rad);

// kNone when k_sigma x total fits tol on every axis (or the gate is disabled).
PlanRefusal commit_check(const CommitUncertainty& u, double tol_across_m,
                         const CommitGateConfig& cfg);

}  // namespace airdock::core

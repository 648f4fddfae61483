// SPDX-License-Identifier: MIT
// Planner: interception of the bar with closed-form minimum-jerk primitives (world NED, SI,
// time micros_t). Plans the follower's centre of mass (CoM) so that the gate's capture point
// p + R_W_B r_gate reaches the bar's predicted point D(T_f) at T_f, moving with the bar's
// predicted velocity plus v_eps (free terminal acceleration, paper of Mueller et al. Eq. 24).
// R_W_B at T_f follows from the terminal acceleration (thrust direction) and the yaw reference,
// so the target is refined by a fixed-point iteration (two passes).
// Yaw reference: the bar's heading + gate_yaw_offset, taken modulo pi (the bar is symmetric)
// nearest to the current yaw, reached by a 1-D full min-jerk yaw primitive over yaw_time_s.
//
// - search_horizon(): candidates T = T_min .. T_max (n_candidates, ascending); returns the
//   shortest T that passes, in this order: the commit gate (commit_gate.hpp: the bar's position
//   uncertainty at T_f as the approach's last aim correction sees it - the current estimate's
//   covariance propagated over commit.lookahead_s, the replans carrying the aim to the freeze -
//   plus the own position covariance, on the gate's axes, k_sigma x sigma within the gate's
//   tolerance; one verdict for all candidates), the input and position checks, the keep-out,
//   and - when it is a search (T_min < T_max, or a retry) - the tracking margin: tilt, thrust and
//   tilt rate over the primitive within (1 - horizon_margin) of their limits, and the predicted
//   tracking error at T_f (tracking_lag_s2 x the largest |a_ref| in the primitive's last
//   tracking_window_s) within tracking_tol_m. A fixed horizon (T_min = T_max, the paper's) needs
//   the commit gate and the hard limits only. Observation ends when it succeeds (the seed paper's
//   future work); on failure HorizonReport says why (PlanRefusal: the most advanced check any
//   candidate reached) with the uncertainty of the shortest candidate.
// - start_approach(): first plan from a reference state to T_f.
// - replan(): fixed T_f, from the current plan's reference at now (not from the estimate, so the
//   reference stays continuous). Frozen in the last freeze_s (no change); in the blend_s before
//   that, the correction of the aim point is weighted down linearly to zero at the freeze. A
//   replan that fails its checks keeps the last valid plan (ReplanStatus::kKeptLast).
// - Validity: a plan is valid until valid_until_us = last successful (re)plan + validity_us; a
//   plan that enters the freeze window is valid until tf + coast_us. Plan::valid(now) says if
//   it may be followed; nothing in airdock follows an expired plan.
// - plan_escape(): go-around after a miss, in two stages (drop first, then back off):
//   stage 1 (escape_drop_T_s) drops level, moving with the bar horizontally, until the CoM is
//   escape_drop_first_m below the bar's lowest predicted point (the gate's rims and the rotor
//   disc leave the bar downwards, with no tilt that would lift the disc's edge into it); stage 2
//   (escape_T_s) backs off escape_back_m away from the bar's path (horizontally, on the
//   follower's side, 45 deg ahead along the bar's travel) and down to escape_drop_m in all (stage
//   1 never drops more than that), to rest. Both stages stop at the ground limit (ground_d_m -
//   ground_clearance_m: the configured ground and clearance against the follower's own height
//   estimate; lower only by the braking distance of a descent already under way). Checked like
//   an approach: input limits (thrust, tilt rates), the tilt (escape_tilt_max_rad), the ground,
//   the geofence, a plane escape_clearance_m below the bar's highest predicted height (the CoM
//   never over the bar) and the body keep-out (below). Durations are tried shortest first.
//   Fallback when no go-around passes: a stop (stop_plan: brake to rest, never climbing, never
//   below the ground limit, over escape_stop_T_s, checked the same way, Plan::stop); if no stop
//   keeps the body's clearance either, the input-feasible candidate (go-around or stop) with the
//   smallest keep-out deficit is flown (better than braking blind next to the bar) and reported
//   by Plan::keepout_ok = false; with no input-feasible candidate at all, kInputInfeasible /
//   kPositionInfeasible (the mission aborts to the hold, itself such a stop).
// - Body keep-out (body_bar_clearance): the bar (a 2 w square segment, half length L) must stay
//   clear of the rotor disc (a cylinder around the rotor plane) and of the gate's walls, with the
//   attitude the plan's acceleration asks for (thrust along a - g) and the bar's predicted position
//   at every sample (keepout_sample_s). The required clearance is min(margin, clearance at the
//   plan's start [, at the approach primitive's end]): a plan may start with the bar in the channel
//   (clearance 0) but never bring any part closer (escapes: per solid, less the braking
//   distance of the follower's velocity relative to the bar).
// Position constraints of approach plans: the ground (ground_d_m - ground_clearance_m), the
// geofence planes (including the zipline's poles and string, given by the caller), the
// keep-out above the bar's path (the gate point may not rise above the bar's highest predicted
// point minus overflight_tol_m: cannot pass over the bar), and the body keep-out below the
// bar's path over the primitive (until the terminal rise; the rotor disc): approach_keepout_m.
// - Retries (search_horizon(..., retry = true)): the horizon is searched in
//   [retry_T_min_s, retry_T_max_s] whatever the first attempt's horizon was, so that a retry
//   fits the mission's time (the leader estimate has converged by then).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "airdock/core/commit_gate.hpp"
#include "airdock/core/feasibility.hpp"
#include "airdock/core/leader_prediction.hpp"
#include "airdock/core/min_jerk.hpp"

namespace airdock::core {

enum class PlanError : std::uint8_t {
  kNoPrediction = 0,    // the leader predictor failed
  kBadInput,            // non-finite state, T_f in the past or shorter than min_T_s
  kInputInfeasible,     // thrust / rate limits (incl. indeterminable)
  kPositionInfeasible,  // a half-plane (incl. indeterminable)
  kCovarianceTooLarge,  // no candidate passed the commit gate (uncertainty at T_f)
  kNoFeasibleHorizon,   // candidates passed the commit gate but none was feasible
  kNoPlan,              // replan() without a current plan
  kCount
};
const char* to_string(PlanError e);

enum class ReplanStatus : std::uint8_t {
  kReplanned = 0,  // new plan adopted
  kBlended,        // new plan adopted with a down-weighted correction
  kFrozen,         // in the freeze window: plan unchanged
  kKeptLast,       // the new plan failed a check: last valid plan kept
  kNoPlan,
  kCount
};
const char* to_string(ReplanStatus s);

struct GateGeometry {
  Vec3 r_gate_B_m = Vec3(0.0, 0.0, -0.15);  // capture point from the CoM, body FRD (above)
  double gate_yaw_offset_rad = 0.0;         // body yaw minus bar heading when aligned
};

// The vehicle's body around the bar (body FRD, from the CoM; measured on the airframe). The
// defaults are the bench vehicle's: arms 0.225 m + 10-inch props, rotor plane 4 cm above the CoM,
// a U channel 0.115 m wide inside with 15 mm walls 6 cm high, 0.4 m long, along gate_axis.
struct BodyGeometry {
  Vec3 rotor_centre_B_m = Vec3(0.0, 0.0, -0.04);
  double rotor_radius_m = 0.35;
  double rotor_half_thickness_m = 0.03;
  double channel_inner_half_m = 0.0575;  // opening / 2
  double channel_outer_half_m = 0.0725;  // opening / 2 + wall
  double channel_depth_m = 0.06;         // floor to rim top
  double channel_half_length_m = 0.2;
  double bar_half_width_m = 0.01;   // the bar: 20 mm square
  double bar_half_length_m = 0.25;  // 0.5 m long
};

struct PlannerConfig {
  InputLimits limits{3.0, 18.0, 4.0, 0.02, 0.1};
  GateGeometry gate{};
  Vec3 v_eps_mps = Vec3(0.0, 0.0, -0.1);  // relative velocity at contact (NED): rise into bar
  // |a(T_f)| bound: at contact the follower should be nearly level and steady (a free terminal
  // acceleration grows quickly for short horizons); a plan above it is kInputInfeasible.
  double terminal_acc_max_mps2 = 2.5;
  // Terminal rise: the primitive ends terminal_rise_s before T_f at the point from which the
  // gate reaches the bar moving with the bar's velocity + v_eps (relative to the bar: straight
  // up, v_eps_up * terminal_rise_s below it, i.e. below the channel's rims), with zero
  // acceleration; the last terminal_rise_s are that straight segment. A free-acceleration
  // primitive straight to the bar arrives on a diagonal, so with a few cm of across error the
  // bar lands on the rim (bench: prop strikes at across -0.072 m). Shortened when less than
  // rise_min_prim_s + terminal_rise_s remain (0: the plan of Mueller et al., Eq. 24).
  double terminal_rise_s = 1.0;
  double rise_min_prim_s = 0.5;
  // After T_f the rise continues (bar velocity + v_eps) until the capture point is this far
  // past the bar's predicted point, then moves with the bar: the bar bobs on the string
  // (~2 cm at 0.7 Hz) and the prediction has cm errors, so stopping exactly at the prediction
  // leaves the floor short of the bar (bench: misses with the gate 4 cm below it, no contact).
  // The rotor plane stays > 5 cm below the bar (gate floor 0.1 m above the rotors).
  double rise_overshoot_m = 0.06;
  // Horizon search.
  double T_min_s = 2.0;
  double T_max_s = 12.0;
  int n_candidates = 100;
  // The commit gate, for every candidate (fixed windows included): leader + own uncertainty at
  // T_f within the gate's tolerance (across: body's channel inner half-width - bar half-width).
  CommitGateConfig commit{};
  // Tracking margin of a searched horizon (T_min_s < T_max_s, retries): the shortest feasible
  // horizon met the tilt clamp and tracked 0.5-1 m off (issue 15). Limits tightened by
  // horizon_margin (tilt: of tilt_max_rad, the attitude's clamp, which DockingStack copies in;
  // thrust: limits.f_min / f_max; rate: limits.omega_max), and the predicted tracking error at
  // T_f: tracking_lag_s2 x max |a_ref| over the primitive's last tracking_window_s (the bench's
  // regression of the tracking error on a_ref over the paper campaign's approaches, docs/core.md
  // "LQR weights") within tracking_tol_m. horizon_margin < 0: off.
  double horizon_margin = 0.3;
  double tilt_max_rad = 0.6;
  double tracking_lag_s2 = 0.035;
  double tracking_window_s = 0.5;
  double tracking_tol_m = 0.025;
  // Replanning.
  double min_T_s = 0.05;  // shortest remaining time a plan may be built for
  double freeze_s = 0.3;
  double blend_s = 0.7;
  airdock::micros_t validity_us = 500'000;
  airdock::micros_t coast_us = 1'000'000;  // frozen plan validity beyond tf
  double yaw_time_s = 2.0;
  // Position constraints.
  double ground_d_m = 0.0;  // NED d of the ground
  double ground_clearance_m = 0.5;
  double overflight_tol_m = 0.02;
  std::vector<HalfPlane> geofence;  // world half-planes, active over the whole plan
  // Go-around (plan_escape) and the stops of aborts (hold_plan).
  double escape_drop_m = 1.0;
  double escape_back_m = 2.0;
  double escape_clearance_m = 0.1;  // CoM this far below the bar's highest predicted point
  std::vector<double> escape_T_s{2.0, 3.0, 4.0, 6.0};  // stage 2 (back off) durations
  // The back-off direction: away from the bar's path plus this much of the bar's travel
  // direction (1: 45 deg ahead). Bench, Monte Carlo 200: behind (-0.5) 126 docked, across only
  // (0) 134, +0.5 139, +1.0 143 (500 trials: +0.5 337, +1.0 341).
  double escape_ahead = 1.0;
  // The bar's predicted path is sampled every escape_lookahead_step_s over escape_lookahead_s
  // (its highest point bounds the CoM from above, its lowest sets stage 1's drop).
  double escape_lookahead_s = 4.0;
  double escape_lookahead_step_s = 0.5;
  // What the follower can do at the miss: brake at escape_brake_mps2 after escape_reaction_s
  // (the primitive starts at zero jerk). A follower rising into the bar may climb its braking
  // distance + escape_brake_margin_m (else a miss after the terminal rise has no escape); the
  // body keep-out may shrink by the braking distance of the velocity relative to the bar +
  // escape_keepout_tol_m.
  double escape_brake_mps2 = 2.0;
  double escape_reaction_s = 0.1;
  double escape_brake_margin_m = 0.02;
  double escape_keepout_tol_m = 0.005;
  // A descent brakes at up to this (vertical, 60 % of the thrust margin the limits allow:
  // f_max 18 - g = 8.2 m/s^2; the rest for tracking): a follower sinking towards the ground limit
  // faster than it can stop above it may go below it by that braking distance, no more.
  double escape_sink_brake_mps2 = 5.0;
  double escape_yaw_time_s = 1.0;  // the yaw is held (brought to rest) over this long
  // Tilt of the thrust axis an escape may ask for (check_tilt): the attitude's clamp is 0.6 rad
  // (attitude.hpp tilt_max_rad); 0.1 rad of it stays for the LQR's corrections.
  double escape_tilt_max_rad = 0.5;
  // The fallback when no go-around is feasible, and the stop of an abort's hold: brake to rest
  // (never climbing, never below the ground limit) over these durations, the first that passes
  // every check (input, tilt, ground, geofence, body keep-out) is flown; none: the one that
  // keeps the most clearance among the input-feasible ones (Plan::keepout_ok false). 2 s first:
  // the hold that was flown before these checks.
  std::vector<double> escape_stop_T_s{2.0, 1.5, 3.0, 4.0, 1.0};
  // Stage 1 (drop): the CoM ends this far below the bar's lowest predicted point: the rims' top
  // is 0.20 m above the CoM, the disc's edge rises 0.35 sin(tilt) at the tilt of stage 2.
  double escape_drop_first_m = 0.45;
  std::vector<double> escape_drop_T_s{0.6, 0.8, 1.0, 1.3, 1.8};
  // Body keep-out: clearance of the bar to the rotor disc / gate (see body_bar_clearance).
  BodyGeometry body{};
  double escape_keepout_m = 0.06;  // the bench's vertical tracking + prediction error ~ 5 cm
  // Rotor disc vs the bar over the approach primitive (before the terminal rise).
  double approach_keepout_m = 0.06;
  double keepout_sample_s = 0.02;
  // Retry horizons (attempt >= 2): searched over this range, shortest feasible first. Bench
  // (Monte Carlo 200): retry_T_min 4 s docks 118, 5 s 126, 6 s 122 (the third attempt no
  // longer fits the 45 s trial).
  double retry_T_min_s = 5.0;
  double retry_T_max_s = 8.0;
  int retry_n_candidates = 31;
};

struct Plan {
  std::uint32_t id = 0;
  bool escape = false;
  bool frozen = false;
  Primitive3 prim{};    // CoM, primitive time 0 at t0_us (escapes: stage 1, the drop)
  Primitive3 prim2{};   // escapes: stage 2 (back off), from t0_us + prim.T_s
  bool staged = false;  // prim2 follows prim (two-stage escape)
  MinJerkAxis yaw{};    // yaw (rad) over [0, yaw.T], then held
  airdock::micros_t t0_us = 0;
  airdock::micros_t tf_us = 0;  // end of the primitive (= T_f for approaches)
  airdock::micros_t valid_until_us = 0;
  LeaderPrediction aim{};          // the bar's predicted state at tf (approaches)
  Vec3 p_gate_f_m = Vec3::Zero();  // where the capture point is planned to be at tf
  double rise_s = 0.0;             // terminal straight segment: prim ends rise_s before tf
  Vec3 v_rise_mps = Vec3::Zero();  // its (constant) velocity, bar velocity + v_eps
  double post_rise_s = 0.0;        // the rise continues this long after tf (overshoot)
  double yaw_ref_rad = 0.0;
  InputFeasibility input = InputFeasibility::kIndeterminable;
  PositionFeasibility position = PositionFeasibility::kIndeterminable;
  double keepout_m = 1e9;  // smallest body-bar clearance over the checked span (m)
  bool keepout_ok = true;  // the body keep-out held (escapes may fly a best-effort one)
  bool stop = false;       // escapes: a stop (the fallback, or an abort's hold), not a go-around

  bool valid(airdock::micros_t now_us) const { return now_us <= valid_until_us; }
  // Reference at time t: the primitive (clamped); after tf the terminal velocity is held with
  // zero acceleration for approaches (moving with the bar) and the end point for escapes.
  RefState sample(airdock::micros_t t_us) const;
  double duration_s() const { return staged ? prim.T_s + prim2.T_s : prim.T_s; }

 private:
  RefState sample_escape(double tau) const;
};

// R_W_B whose thrust axis produces specific force f (NED, a - g) with heading yaw (as g_kin).
Mat3 attitude_for_force(const Vec3& f_mps2, double yaw_rad);

// Signed clearance (m) between the bar and the vehicle's body (rotor disc, gate walls) for a CoM
// at p_com with attitude R_W_B: the smallest distance from the bar's axis (sampled along its
// length) to those solids minus the bar's half width; < 0 when they intersect. The walls run
// from the rim tops down to the rotor slab (the frame under them); between them (in the channel,
// or under the floor, where the bar cannot be: estimate error) the clearance is the sideways
// distance to their inner faces. The gate floor is no keep-out (the bar is meant to rest on it).
// bar_axis: unit vector along the bar (world). The gate channel lies along
// rot_z(-gate.gate_yaw_offset_rad) * x_B, its floor at gate.r_gate_B_m.
double body_bar_clearance(const Vec3& p_com_m, const Mat3& R_W_B, const Vec3& bar_centre_m,
                          const Vec3& bar_axis, const BodyGeometry& body, const GateGeometry& gate);
struct BodyClearance {
  double disc_m = 0.0;  // to the rotor disc
  double gate_m = 0.0;  // to the gate's walls
};
BodyClearance body_bar_clearances(const Vec3& p_com_m, const Mat3& R_W_B, const Vec3& bar_centre_m,
                                  const Vec3& bar_axis, const BodyGeometry& body,
                                  const GateGeometry& gate);

// A horizon search's account of itself (success or not).
struct HorizonReport {
  PlanRefusal refusal = PlanRefusal::kNone;  // failure: the most advanced check reached
  CommitUncertainty commit{};  // what the commit gate judged (leader at its look-ahead, own)
  bool have_commit = false;
  AxisSigma leader_tf{};  // success: the bar's prediction sigma over the whole chosen horizon
  int n_cov_ok = 0;       // candidates that passed the commit gate
  int n_checked = 0;      // candidates fully checked
};

struct HorizonChoice {
  double T_s = 0.0;
  airdock::micros_t tf_us = 0;
  int index = -1;     // candidate index
  int n_cov_ok = 0;   // candidates that passed the commit gate
  int n_checked = 0;  // candidates fully checked
  Plan plan{};        // the plan for that horizon (not yet adopted)
  HorizonReport report{};
};

// Geofence half-planes of a zipline test range: stay between the two poles (a clearance
// inside each, measured along the line a -> b, horizontally) and below the string (its lowest
// point, NED d, plus a clearance). The result goes into PlannerConfig::geofence.
std::vector<HalfPlane> zipline_fence(const Vec3& pole_a_m, const Vec3& pole_b_m,
                                     double string_lowest_d_m, double clearance_m);

class Planner {
 public:
  explicit Planner(const PlannerConfig& cfg = {});
  const PlannerConfig& config() const { return cfg_; }
  // Heading of the bar's axis (rad); sets the yaw reference.
  void set_bar_yaw(double bar_yaw_rad) { bar_yaw_rad_ = bar_yaw_rad; }
  double bar_yaw() const { return bar_yaw_rad_; }
  // The wind (NED m/s, horizontal) and the follower's drag per unit mass (linear rotor drag,
  // 1/s; quadratic body drag, 1/m: WindPriorConfig's figures). In wind the follower holds its
  // path tilted into it (thrust = a - d - g, d = its drag at its air-relative velocity), which
  // moves the gate (above the CoM) upwind by |r_gate| sin(tilt): 3.6 cm at 6 m/s with
  // r_gate 0.14 m. The terminal attitude that maps the bar point to the CoM target then
  // includes the drag at the rise's velocity, and the body keep-out (min_keepout) tilts the
  // rotor disc by the wind's part of that drag. Zero (the default): as without wind.
  void set_wind(const Vec3& wind_mps, double rotor_drag_per_s, double body_drag_per_m);
  // The follower's drag acceleration at velocity v in the wind set above (zero without wind).
  Vec3 drag_at(const Vec3& v_mps) const;
  // The same drag in calm air (the part of drag_at that is the follower's own airspeed).
  Vec3 drag_calm(const Vec3& v_mps) const;

  // Pure: builds and checks a plan to the bar at tf, without adopting it.
  Expected<Plan, PlanError> build_approach(airdock::micros_t now_us, airdock::micros_t tf_us,
                                           const RefState& from,
                                           const LeaderPredictor& leader) const;
  // retry: a later attempt (horizons in [retry_T_min_s, retry_T_max_s]). own_cov_m2: the own
  // position covariance for the commit gate (own_position_cov; zero: the leader's part only).
  // report (optional): why it failed, and the uncertainty at T_f.
  Expected<HorizonChoice, PlanError> search_horizon(airdock::micros_t now_us, const RefState& from,
                                                    const LeaderPredictor& leader,
                                                    bool retry = false,
                                                    const Mat3& own_cov_m2 = Mat3::Zero(),
                                                    HorizonReport* report = nullptr) const;
  // The tracking margin of an approach plan (see PlannerConfig::horizon_margin): kNone or the
  // first margin it violates (tilt, thrust, rate, tracking error).
  PlanRefusal tracking_margin(const Plan& plan) const;
  // The gate's capture tolerance across the bar (body geometry).
  double across_tolerance_m() const;
  // Smallest body-bar clearances (disc, gate) of a plan over plan time [t_from_s, t_to_s],
  // sampled every keepout_sample_s (at most 200 samples; the bar at its predicted position at
  // each sample); +inf without a prediction.
  BodyClearance min_keepout(const Plan& plan, double t_from_s, double t_to_s,
                            const LeaderPredictor& leader) const;
  // Adopt a plan (from build_approach / search_horizon) as the current one.
  void adopt(const Plan& p);
  Expected<Plan, PlanError> start_approach(airdock::micros_t now_us, airdock::micros_t tf_us,
                                           const RefState& from, const LeaderPredictor& leader);
  ReplanStatus replan(airdock::micros_t now_us, const LeaderPredictor& leader);
  Expected<Plan, PlanError> plan_escape(airdock::micros_t now_us, const RefState& from,
                                        const LeaderPredictor& leader);
  // A hover plan at a point (used after an abort / when no approach exists): a stop to rest from
  // `from` (stop_plan), without the body keep-out (no leader) ...
  Plan hold_plan(airdock::micros_t now_us, const RefState& from) const;
  // ... or with it (the bar's predicted path, when the leader predicts).
  Plan hold_plan(airdock::micros_t now_us, const RefState& from,
                 const LeaderPredictor& leader) const;

  bool has_plan() const { return has_plan_; }
  const Plan& current() const { return plan_; }
  void clear() { has_plan_ = false; }
  PlanError last_error() const { return last_error_; }
  std::uint32_t failed_replans() const { return failed_replans_; }
  std::uint32_t consecutive_failed_replans() const { return consecutive_failed_; }

 private:
  Expected<Plan, PlanError> build_to(airdock::micros_t now_us, airdock::micros_t tf_us,
                                     const RefState& from, const LeaderPrediction& aim,
                                     double top_bar_d_m) const;
  double yaw_reference(double current_yaw_rad) const;
  // The body keep-out over an approach primitive; sets plan.keepout_m / keepout_ok (and
  // position = kInfeasible when it fails).
  bool approach_keepout(Plan& plan, const LeaderPredictor& leader) const;
  double highest_bar_d(airdock::micros_t now_us, airdock::micros_t tf_us,
                       const LeaderPredictor& leader) const;
  // The lowest point (NED d) an escape or stop from `from` may reach: the configured ground
  // (ground_d_m - ground_clearance_m), or lower only by the braking distance of a descent that is
  // already under way towards or below it.
  double ground_limit_d(const RefState& from) const;
  // Input (thrust, rates), tilt, ground, geofence (and the plane `under`, when given) of one
  // escape stage; nullopt when feasible, else the first failure (plan.input / position: the
  // verdicts).
  std::optional<PlanError> check_escape_stage(const Primitive3& prim, double ground_d,
                                              const HalfPlane* under, Plan& plan) const;
  // The keep-out deficit of an escape plan (m; <= tol: kept): per solid, how much closer than
  // min(escape_keepout_m, its clearance at the start) the bar comes. 0 without a prediction.
  double keepout_deficit(Plan& plan, const LeaderPredictor* leader) const;
  // The fallback / abort stop (see escape_stop_T_s); leader may be null (no keep-out check).
  Plan stop_plan(airdock::micros_t now_us, const RefState& from,
                 const LeaderPredictor* leader) const;

  PlannerConfig cfg_;
  double bar_yaw_rad_ = 0.0;
  Vec3 wind_mps_ = Vec3::Zero();
  double drag_lin_per_s_ = 0.0;
  double drag_quad_per_m_ = 0.0;
  bool has_plan_ = false;
  Plan plan_{};
  std::uint32_t next_id_ = 1;
  PlanError last_error_ = PlanError::kNoPlan;
  std::uint32_t failed_replans_ = 0;
  std::uint32_t consecutive_failed_ = 0;
};

}  // namespace airdock::core

// SPDX-License-Identifier: MIT
// Interception planner: aim at the gate capture point, horizon search, replanning, go-around.
#include "airdock/core/planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace airdock::core {

const char* to_string(PlanError e) {
  switch (e) {
    case PlanError::kNoPrediction:
      return "no_prediction";
    case PlanError::kBadInput:
      return "bad_input";
    case PlanError::kInputInfeasible:
      return "input_infeasible";
    case PlanError::kPositionInfeasible:
      return "position_infeasible";
    case PlanError::kCovarianceTooLarge:
      return "covariance_too_large";
    case PlanError::kNoFeasibleHorizon:
      return "no_feasible_horizon";
    case PlanError::kNoPlan:
      return "no_plan";
    case PlanError::kCount:
      break;
  }
  return "?";
}

const char* to_string(ReplanStatus s) {
  switch (s) {
    case ReplanStatus::kReplanned:
      return "replanned";
    case ReplanStatus::kBlended:
      return "blended";
    case ReplanStatus::kFrozen:
      return "frozen";
    case ReplanStatus::kKeptLast:
      return "kept_last";
    case ReplanStatus::kNoPlan:
      return "no_plan";
    case ReplanStatus::kCount:
      break;
  }
  return "?";
}

namespace {

// R_W_B whose thrust axis produces specific force f and whose heading follows yaw (as g_kin).
Mat3 attitude_for(const Vec3& f, double yaw_rad) {
  Vec3 z_B = -f;
  if (!(z_B.norm() > 1e-6) || !z_B.allFinite()) z_B = Vec3(0.0, 0.0, 1.0);
  z_B.normalize();
  const Vec3 x_C(std::cos(yaw_rad), std::sin(yaw_rad), 0.0);
  Vec3 y_B = z_B.cross(x_C);
  if (!(y_B.norm() > 1e-6)) return rot_z(yaw_rad);
  y_B.normalize();
  Mat3 R;
  R.col(0) = y_B.cross(z_B);
  R.col(1) = y_B;
  R.col(2) = z_B;
  return R;
}

bool finite_ref(const RefState& r) {
  return r.p_m.allFinite() && r.v_mps.allFinite() && r.a_mps2.allFinite() &&
         std::isfinite(r.yaw_rad) && std::isfinite(r.yaw_rate_rps);
}

// Signed distance from q to an axis-aligned box (centre c, half extents h); < 0 inside.
double box_sd(const Vec3& q, const Vec3& c, const Vec3& h) {
  const Vec3 d = (q - c).cwiseAbs() - h;
  return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
}

// Signed distance from q to a cylinder about z (centre c, radius r, half height h).
double cyl_sd(const Vec3& q, const Vec3& c, double r, double h) {
  const Vec3 l = q - c;
  const double dr = std::hypot(l.x(), l.y()) - r;
  const double dz = std::abs(l.z()) - h;
  return std::hypot(std::max(dr, 0.0), std::max(dz, 0.0)) + std::min(std::max(dr, dz), 0.0);
}

}  // namespace

Mat3 attitude_for_force(const Vec3& f_mps2, double yaw_rad) {
  return attitude_for(f_mps2, yaw_rad);
}

double body_bar_clearance(const Vec3& p_com_m, const Mat3& R_W_B, const Vec3& bar_centre_m,
                          const Vec3& bar_axis, const BodyGeometry& b, const GateGeometry& gate) {
  const BodyClearance c = body_bar_clearances(p_com_m, R_W_B, bar_centre_m, bar_axis, b, gate);
  return std::min(c.disc_m, c.gate_m);
}

BodyClearance body_bar_clearances(const Vec3& p_com_m, const Mat3& R_W_B, const Vec3& bar_centre_m,
                                  const Vec3& bar_axis, const BodyGeometry& b,
                                  const GateGeometry& gate) {
  // Gate frame G in the body: x along the channel, y across, z down, origin at the gate floor.
  const Mat3 R_B_G = rot_z(-gate.gate_yaw_offset_rad);
  // The walls run from the rim tops down to the rotor slab (the channel's sides, the gauge
  // arm's mount and the frame under them): a bar beside the gate below the floor is as far from
  // them as it is sideways, so dropping past it (retracing the rise) keeps the clearance.
  const double col_bottom =
      std::max(0.0, (b.rotor_centre_B_m.z() - b.rotor_half_thickness_m) - gate.r_gate_B_m.z());
  const double wall_half = 0.5 * (b.channel_outer_half_m - b.channel_inner_half_m);
  const double wall_y = 0.5 * (b.channel_outer_half_m + b.channel_inner_half_m);
  const Vec3 wall_h(b.channel_half_length_m, wall_half, 0.5 * (col_bottom + b.channel_depth_m));
  const double wall_z = 0.5 * (col_bottom - b.channel_depth_m);
  const Mat3 R_B_W = R_W_B.transpose();
  double disc = 1e300;
  double walls = 1e300;
  constexpr int kN = 10;  // bar samples: 2 kN + 1 points, 2.5 cm apart for a 0.5 m bar
  for (int i = -kN; i <= kN; ++i) {
    const Vec3 x_W = bar_centre_m + bar_axis * (b.bar_half_length_m * i / kN);
    const Vec3 q_B = R_B_W * (x_W - p_com_m);
    disc =
        std::min(disc, cyl_sd(q_B, b.rotor_centre_B_m, b.rotor_radius_m, b.rotor_half_thickness_m));
    const Vec3 q_G = R_B_G.transpose() * (q_B - gate.r_gate_B_m);
    // Between the walls below the rim tops (in the channel; under the floor it would be inside
    // the airframe: the estimate is off there) only a sideways motion closes on a wall.
    const double ay = std::abs(q_G.y());
    if (std::abs(q_G.x()) < b.channel_half_length_m && ay < b.channel_inner_half_m &&
        q_G.z() > -b.channel_depth_m && q_G.z() < col_bottom) {
      walls = std::min(walls, b.channel_inner_half_m - ay);
    } else {
      walls = std::min(walls, box_sd(q_G, Vec3(0.0, wall_y, wall_z), wall_h));
      walls = std::min(walls, box_sd(q_G, Vec3(0.0, -wall_y, wall_z), wall_h));
    }
  }
  return BodyClearance{disc - b.bar_half_width_m, walls - b.bar_half_width_m};
}

RefState Plan::sample_escape(double tau) const {
  RefState r;
  if (tau <= prim.T_s) {
    r = prim.sample(tau);
  } else if (!staged) {
    r.p_m = prim.pos(prim.T_s);
  } else if (tau <= prim.T_s + prim2.T_s) {
    r = prim2.sample(tau - prim.T_s);
  } else {
    r.p_m = prim2.pos(prim2.T_s);
  }
  return r;
}

RefState Plan::sample(airdock::micros_t t_us) const {
  const double tau = std::max(0.0, airdock::to_seconds(t_us - t0_us));
  RefState r;
  if (escape) {
    r = sample_escape(tau);
  } else if (tau <= prim.T_s) {
    r = prim.sample(tau);
  } else {
    const RefState end = prim.sample(prim.T_s);
    if (tau <= prim.T_s + rise_s + post_rise_s) {
      // Terminal rise into the bar (and the bounded overshoot past T_f): constant velocity.
      r.p_m = end.p_m + v_rise_mps * (tau - prim.T_s);
      r.v_mps = v_rise_mps;
    } else {
      // Then move on with the bar's predicted velocity (no acceleration).
      const double tr = rise_s + post_rise_s;
      r.p_m = end.p_m + v_rise_mps * tr + aim.v_mps * (tau - prim.T_s - tr);
      r.v_mps = aim.v_mps;
    }
  }
  const double ty = std::min(tau, yaw.T);
  r.yaw_rad = yaw.pos(ty);
  r.yaw_rate_rps = tau < yaw.T ? yaw.vel(ty) : 0.0;
  return r;
}

std::vector<HalfPlane> zipline_fence(const Vec3& pole_a_m, const Vec3& pole_b_m,
                                     double string_lowest_d_m, double clearance_m) {
  std::vector<HalfPlane> out;
  Vec3 u = pole_b_m - pole_a_m;
  u.z() = 0.0;
  if (!(u.norm() > 1e-6) || !u.allFinite()) return out;
  u.normalize();
  out.push_back(HalfPlane{pole_a_m + u * clearance_m, u});
  out.push_back(HalfPlane{pole_b_m - u * clearance_m, -u});
  out.push_back(HalfPlane{Vec3(0.0, 0.0, string_lowest_d_m + clearance_m), Vec3(0.0, 0.0, 1.0)});
  return out;
}

Planner::Planner(const PlannerConfig& cfg) : cfg_(cfg) {}

double Planner::yaw_reference(double current_yaw_rad) const {
  // The bar is symmetric: of the two headings that line the gate up, take the nearer one.
  double target = bar_yaw_rad_ + cfg_.gate.gate_yaw_offset_rad;
  double d = wrap_pi(target - current_yaw_rad);
  if (std::abs(d) > std::numbers::pi / 2.0) d = wrap_pi(d + std::numbers::pi);
  return current_yaw_rad + d;
}

double Planner::highest_bar_d(airdock::micros_t now_us, airdock::micros_t tf_us,
                              const LeaderPredictor& leader) const {
  // Smallest d (highest point) of the bar's predicted path over [now, tf], at 5 points.
  double top = 1e300;
  for (int k = 0; k <= 4; ++k) {
    const airdock::micros_t t = now_us + (tf_us - now_us) * k / 4;
    auto p = leader.predict(t);
    if (p) top = std::min(top, p->p_m.z());
  }
  return top;
}

Expected<Plan, PlanError> Planner::build_to(airdock::micros_t now_us, airdock::micros_t tf_us,
                                            const RefState& from, const LeaderPrediction& aim,
                                            double top_bar_d_m) const {
  const double T = airdock::to_seconds(tf_us - now_us);
  if (!(T >= cfg_.min_T_s) || !finite_ref(from) || !aim.p_m.allFinite() || !aim.v_mps.allFinite() ||
      !std::isfinite(top_bar_d_m)) {
    return unexpected(PlanError::kBadInput);
  }
  Plan plan;
  plan.t0_us = now_us;
  plan.tf_us = tf_us;
  plan.aim = aim;
  plan.yaw_ref_rad = yaw_reference(from.yaw_rad);
  const double Ty = std::max(kMinDuration_s, std::min(cfg_.yaw_time_s, T));
  auto yaw = min_jerk_full(AxisState{from.yaw_rad, from.yaw_rate_rps, 0.0}, plan.yaw_ref_rad, 0.0,
                           0.0, Ty);
  if (!yaw) return unexpected(PlanError::kBadInput);
  plan.yaw = *yaw;

  // CoM target: bar point minus the rotated gate offset; the attitude at T_f depends on the
  // terminal acceleration, so iterate (the correction is a few mm after the second pass). In
  // wind the thrust also carries the drag at the terminal velocity (set_wind): tilted into it.
  const Vec3 v_f = aim.v_mps + cfg_.v_eps_mps;
  const Vec3 d_f = drag_at(v_f);
  Mat3 R_f = d_f.squaredNorm() > 0.0 ? attitude_for(-d_f - gravity_ned(), plan.yaw_ref_rad)
                                     : rot_z(plan.yaw_ref_rad);
  Primitive3 prim;
  const double rise =
      std::clamp(T - cfg_.rise_min_prim_s, 0.0, std::max(0.0, cfg_.terminal_rise_s));
  const double Tp = T - rise;  // primitive duration
  if (rise > 0.0) {
    // Zero acceleration at the start of the rise: level attitude at the gate's yaw (tilted
    // into the wind by the drag, R_f above).
    const Vec3 p_f = aim.p_m - R_f * cfg_.gate.r_gate_B_m;
    auto pr =
        min_jerk_full(from.p_m, from.v_mps, from.a_mps2, p_f - v_f * rise, v_f, Vec3::Zero(), Tp);
    if (!pr) return unexpected(PlanError::kBadInput);
    prim = *pr;
  } else {
    for (int pass = 0; pass < 3; ++pass) {
      const Vec3 p_f = aim.p_m - R_f * cfg_.gate.r_gate_B_m;
      auto pr = min_jerk_free_acc(from.p_m, from.v_mps, from.a_mps2, p_f, v_f, T);
      if (!pr) return unexpected(PlanError::kBadInput);
      prim = *pr;
      R_f = attitude_for(prim.acc(T) - d_f - gravity_ned(), plan.yaw_ref_rad);
    }
  }
  plan.prim = prim;
  plan.rise_s = rise;
  plan.v_rise_mps = v_f;
  const double v_eps = cfg_.v_eps_mps.norm();
  plan.post_rise_s = v_eps > 1e-3 ? std::max(0.0, cfg_.rise_overshoot_m) / v_eps : 0.0;
  plan.p_gate_f_m = prim.pos(Tp) + v_f * rise + R_f * cfg_.gate.r_gate_B_m;

  plan.input = check_input(prim, cfg_.limits);
  if (!is_feasible(plan.input)) return unexpected(PlanError::kInputInfeasible);
  if (!(prim.acc(Tp).norm() <= cfg_.terminal_acc_max_mps2)) {
    return unexpected(PlanError::kInputInfeasible);
  }
  // Ground and "no overflight" (the gate point stays under the bar's highest predicted point;
  // for a level body the gate is highest, so the level offset is the conservative one).
  const HalfPlane ground{Vec3(0.0, 0.0, cfg_.ground_d_m - cfg_.ground_clearance_m),
                         Vec3(0.0, 0.0, -1.0)};
  const HalfPlane over{
      Vec3(0.0, 0.0, top_bar_d_m - cfg_.overflight_tol_m - cfg_.gate.r_gate_B_m.z()),
      Vec3(0.0, 0.0, 1.0)};
  plan.position = check_half_plane(prim, ground);
  if (is_feasible(plan.position)) plan.position = check_half_plane(prim, over);
  if (is_feasible(plan.position)) plan.position = check_half_planes(prim, cfg_.geofence);
  if (!is_feasible(plan.position)) return unexpected(PlanError::kPositionInfeasible);
  plan.valid_until_us = now_us + cfg_.validity_us;
  return plan;
}

void Planner::set_wind(const Vec3& wind_mps, double rotor_drag_per_s, double body_drag_per_m) {
  if (!wind_mps.allFinite() || !std::isfinite(rotor_drag_per_s) ||
      !std::isfinite(body_drag_per_m)) {
    return;
  }
  wind_mps_ = Vec3(wind_mps.x(), wind_mps.y(), 0.0);
  drag_lin_per_s_ = std::max(0.0, rotor_drag_per_s);
  drag_quad_per_m_ = std::max(0.0, body_drag_per_m);
}

Vec3 Planner::drag_calm(const Vec3& v_mps) const {
  if (wind_mps_.squaredNorm() == 0.0) return Vec3::Zero();
  const Vec3 va(v_mps.x(), v_mps.y(), 0.0);
  return -drag_lin_per_s_ * va - drag_quad_per_m_ * va.norm() * va;
}

Vec3 Planner::drag_at(const Vec3& v_mps) const {
  if (wind_mps_.squaredNorm() == 0.0) return Vec3::Zero();
  Vec3 va = v_mps - wind_mps_;
  va.z() = 0.0;
  return -drag_lin_per_s_ * va - drag_quad_per_m_ * va.norm() * va;
}

BodyClearance Planner::min_keepout(const Plan& plan, double t_from_s, double t_to_s,
                                   const LeaderPredictor& leader) const {
  const Vec3 axis(std::cos(bar_yaw_rad_), std::sin(bar_yaw_rad_), 0.0);
  const double dt = std::max(1e-3, cfg_.keepout_sample_s);
  // At most 200 samples (long approach primitives: ~5 cm of travel between samples).
  const int n = std::clamp(static_cast<int>(std::ceil((t_to_s - t_from_s) / dt)), 1, 200);
  BodyClearance best{std::numeric_limits<double>::infinity(),
                     std::numeric_limits<double>::infinity()};
  const Vec3 d_keep = drag_at(plan.v_rise_mps) - drag_calm(plan.v_rise_mps);
  for (int k = 0; k <= n; ++k) {
    const double tau = t_from_s + (t_to_s - t_from_s) * k / n;
    const airdock::micros_t t = plan.t0_us + airdock::from_seconds(tau);
    const auto bar = leader.predict(t);
    if (!bar) continue;
    const RefState r = plan.sample(t);
    // The attitude the reference asks for, tilted into the wind (set_wind) as the vehicle holds
    // the terminal rise: the disc's upwind edge rises by its radius x sin(tilt) (6 cm at 6 m/s),
    // and the terminal CoM target was placed with that tilt (with a level disc here that target
    // failed the keep-out and a 5 m/s wind kept the stack observing). Only the wind's part of the
    // drag at the rise's velocity, throughout: the drag of the follower's own airspeed, which
    // helps a hard braking at speed, is not counted on (counted, the keep-out let 4 s
    // interceptions of a 2-3 m/s bar through in calm air, and the follower's tracking turned
    // them into prop strikes: bench envelope 79/96 docked but 10 strikes instead of 5).
    const Mat3 R = attitude_for(r.a_mps2 - d_keep - gravity_ned(), r.yaw_rad);
    const BodyClearance c = body_bar_clearances(r.p_m, R, bar->p_m, axis, cfg_.body, cfg_.gate);
    best.disc_m = std::min(best.disc_m, c.disc_m);
    best.gate_m = std::min(best.gate_m, c.gate_m);
  }
  return best;
}

bool Planner::approach_keepout(Plan& plan, const LeaderPredictor& leader) const {
  // Over the primitive (until the terminal rise): the rotor disc may not come closer to the
  // bar's predicted path than approach_keepout_m, or than it is at the primitive's start or end
  // (a retry may start near it). The gate's walls are left to the terminal rise's design: the
  // rise starts with the rims a few cm under the bar.
  // Inside the terminal window (the rise already shortened) the gate is at the bar by design:
  // the terminal rise's own rules apply there.
  if (!(cfg_.approach_keepout_m > 0.0) || plan.rise_s < cfg_.terminal_rise_s - 1e-6) return true;
  const double T = plan.prim.T_s;
  const double c0 = min_keepout(plan, 0.0, 0.0, leader).disc_m;
  const double c1 = min_keepout(plan, T, T, leader).disc_m;
  const double need = std::min({cfg_.approach_keepout_m, c0, c1}) - 1e-3;
  plan.keepout_m = min_keepout(plan, 0.0, T, leader).disc_m;
  plan.keepout_ok = plan.keepout_m >= need;
  if (!plan.keepout_ok) plan.position = PositionFeasibility::kInfeasible;
  return plan.keepout_ok;
}

Expected<Plan, PlanError> Planner::build_approach(airdock::micros_t now_us, airdock::micros_t tf_us,
                                                  const RefState& from,
                                                  const LeaderPredictor& leader) const {
  auto aim = leader.predict(tf_us);
  if (!aim) return unexpected(PlanError::kNoPrediction);
  auto plan = build_to(now_us, tf_us, from, *aim, highest_bar_d(now_us, tf_us, leader));
  if (plan && !approach_keepout(*plan, leader)) return unexpected(PlanError::kPositionInfeasible);
  return plan;
}

double Planner::across_tolerance_m() const {
  return std::max(0.0, cfg_.body.channel_inner_half_m - cfg_.body.bar_half_width_m);
}

PlanRefusal Planner::tracking_margin(const Plan& plan) const {
  if (!(cfg_.horizon_margin >= 0.0)) return PlanRefusal::kNone;
  const double keep = 1.0 - std::clamp(cfg_.horizon_margin, 0.0, 0.9);
  const InputLimits& L = cfg_.limits;
  // Margins on top of the hard limits (check_input already tightened those by limits.margin).
  const double f_lo = L.f_min_mps2 / keep, f_hi = L.f_max_mps2 * keep;
  const double tan_tilt = std::tan(std::clamp(cfg_.tilt_max_rad * keep, 0.0, 1.5));
  const double w_hi = L.omega_max_rps * keep;
  const Primitive3& pr = plan.prim;
  const double T = pr.T_s;
  const double t_track = std::max(0.0, T - std::max(0.0, cfg_.tracking_window_s));
  constexpr int kN = 100;  // 100 samples: the min-jerk profiles are quintics (smooth)
  double a_track = pr.acc(t_track).norm();  // the window's start exactly, then the grid
  for (int k = 0; k <= kN; ++k) {
    const double t = T * k / kN;
    const Vec3 a = pr.acc(t);
    const Vec3 f = a - gravity_ned();  // specific force (NED; -z is up)
    const double fn = f.norm();
    if (!(fn >= f_lo && fn <= f_hi)) return PlanRefusal::kThrustMargin;
    // Tilt of the thrust axis: the controller's g_kin clamps at tilt_max and then cannot track.
    const double f_up = -f.z();
    if (!(f_up > 0.0) || !(std::hypot(f.x(), f.y()) <= tan_tilt * f_up)) {
      return PlanRefusal::kTiltMargin;
    }
    // Tilt rate |omega_xy| = |j x n| / f (Mueller et al. Eq. 32 bounds it by |j| / f).
    const Vec3 n = f / fn;
    const Vec3 j = pr.jerk(t);
    if (!((j - n * n.dot(j)).norm() / fn <= w_hi)) return PlanRefusal::kRateMargin;
    if (t >= t_track) a_track = std::max(a_track, a.norm());
  }
  if (!(cfg_.tracking_lag_s2 * a_track <= cfg_.tracking_tol_m)) return PlanRefusal::kTrackingError;
  return PlanRefusal::kNone;
}

Expected<HorizonChoice, PlanError> Planner::search_horizon(airdock::micros_t now_us,
                                                           const RefState& from,
                                                           const LeaderPredictor& leader,
                                                           bool retry, const Mat3& own_cov_m2,
                                                           HorizonReport* report) const {
  HorizonChoice out;
  HorizonReport& rep = out.report;
  auto done = [&](PlanError e) -> Expected<HorizonChoice, PlanError> {
    if (report) *report = rep;
    return unexpected(e);
  };
  const int n = std::max(1, retry ? cfg_.retry_n_candidates : cfg_.n_candidates);
  const double T_lo = retry ? cfg_.retry_T_min_s : cfg_.T_min_s;
  const double T_hi = retry ? std::max(cfg_.retry_T_min_s, cfg_.retry_T_max_s) : cfg_.T_max_s;
  // A search (not the user's fixed horizon) also needs the tracking margin.
  const bool searched = n > 1 && T_hi > T_lo;
  const double tol_across = across_tolerance_m();
  auto reached = [&](PlanRefusal r) { rep.refusal = std::max(rep.refusal, r); };
  auto now_pred = leader.predict(now_us);
  if (!now_pred) {
    rep.refusal = PlanRefusal::kNoPrediction;
    return done(PlanError::kNoPrediction);
  }
  // The commit gate (commit_gate.hpp): the bar's uncertainty at T_f as the approach's last aim
  // correction sees it - the current estimate propagated over the correction's look-ahead
  // (CommitGateConfig::lookahead_s; the replans carry the aim until the freeze) - plus the own
  // position's. The same for every candidate.
  auto contact =
      leader.predict(now_us + airdock::from_seconds(std::max(0.0, cfg_.commit.lookahead_s)));
  if (!contact) {
    rep.refusal = PlanRefusal::kNoPrediction;
    return done(PlanError::kNoPrediction);
  }
  rep.commit = commit_uncertainty(contact->cov_p_m2, own_cov_m2, bar_yaw_rad_);
  rep.have_commit = true;
  const PlanRefusal gate = commit_check(rep.commit, tol_across, cfg_.commit);
  if (gate != PlanRefusal::kNone) {
    rep.refusal = gate;
    return done(PlanError::kCovarianceTooLarge);
  }
  bool any_prediction = false;
  for (int k = 0; k < n; ++k) {
    const double T = n == 1 ? T_lo : T_lo + (T_hi - T_lo) * k / (n - 1);
    const airdock::micros_t tf = now_us + airdock::from_seconds(T);
    auto aim = leader.predict(tf);
    if (!aim) {
      reached(PlanRefusal::kNoPrediction);
      continue;
    }
    any_prediction = true;
    ++rep.n_cov_ok;
    ++rep.n_checked;
    // Highest point of the path: the current and terminal predictions and the midpoint.
    double top = std::min(now_pred->p_m.z(), aim->p_m.z());
    auto mid = leader.predict(now_us + (tf - now_us) / 2);
    if (mid) top = std::min(top, mid->p_m.z());
    auto plan = build_to(now_us, tf, from, *aim, top);
    if (!plan) {
      reached(plan.error() == PlanError::kPositionInfeasible ? PlanRefusal::kPositionInfeasible
                                                             : PlanRefusal::kInputInfeasible);
      continue;
    }
    if (!approach_keepout(*plan, leader)) {
      reached(PlanRefusal::kKeepout);
      continue;
    }
    const PlanRefusal margin = searched ? tracking_margin(*plan) : PlanRefusal::kNone;
    if (margin != PlanRefusal::kNone) {
      reached(margin);
      continue;
    }
    out.T_s = T;
    out.tf_us = tf;
    out.index = k;
    out.plan = *plan;
    out.n_cov_ok = rep.n_cov_ok;
    out.n_checked = rep.n_checked;
    rep.refusal = PlanRefusal::kNone;
    rep.leader_tf = commit_uncertainty(aim->cov_p_m2, Mat3::Zero(), bar_yaw_rad_).leader;
    if (report) *report = rep;
    return out;
  }
  if (!any_prediction) return done(PlanError::kNoPrediction);
  if (rep.n_cov_ok == 0) return done(PlanError::kCovarianceTooLarge);
  return done(PlanError::kNoFeasibleHorizon);
}

void Planner::adopt(const Plan& p) {
  plan_ = p;
  plan_.id = next_id_++;
  has_plan_ = true;
  consecutive_failed_ = 0;
}

Expected<Plan, PlanError> Planner::start_approach(airdock::micros_t now_us, airdock::micros_t tf_us,
                                                  const RefState& from,
                                                  const LeaderPredictor& leader) {
  auto p = build_approach(now_us, tf_us, from, leader);
  if (!p) {
    last_error_ = p.error();
    return p;
  }
  adopt(*p);
  return plan_;
}

ReplanStatus Planner::replan(airdock::micros_t now_us, const LeaderPredictor& leader) {
  if (!has_plan_) return ReplanStatus::kNoPlan;
  if (plan_.escape) return ReplanStatus::kFrozen;
  const double T_rem = airdock::to_seconds(plan_.tf_us - now_us);
  if (T_rem <= cfg_.freeze_s) {
    // Frozen: a late correction of a free-terminal-acceleration primitive would ask for huge
    // accelerations; the plan is followed as it is, and stays valid to T_f + coast.
    if (!plan_.frozen) {
      plan_.frozen = true;
      // (The bounded overshoot runs after tf: coast from its end.)
      plan_.valid_until_us =
          std::max(plan_.valid_until_us,
                   plan_.tf_us + airdock::from_seconds(plan_.post_rise_s) + cfg_.coast_us);
    }
    return ReplanStatus::kFrozen;
  }
  auto fail = [&](PlanError e) {
    last_error_ = e;
    ++failed_replans_;
    ++consecutive_failed_;
    return ReplanStatus::kKeptLast;
  };
  auto pred = leader.predict(plan_.tf_us);
  if (!pred) return fail(PlanError::kNoPrediction);
  double w = 1.0;
  if (cfg_.blend_s > 0.0 && T_rem < cfg_.freeze_s + cfg_.blend_s) {
    w = std::clamp((T_rem - cfg_.freeze_s) / cfg_.blend_s, 0.0, 1.0);
  }
  LeaderPrediction aim = *pred;
  aim.p_m = plan_.aim.p_m + w * (pred->p_m - plan_.aim.p_m);
  aim.v_mps = plan_.aim.v_mps + w * (pred->v_mps - plan_.aim.v_mps);
  const RefState from = plan_.sample(now_us);
  auto p = build_to(now_us, plan_.tf_us, from, aim, highest_bar_d(now_us, plan_.tf_us, leader));
  if (!p) return fail(p.error());
  if (!approach_keepout(*p, leader)) return fail(PlanError::kPositionInfeasible);
  const std::uint32_t id = next_id_++;
  plan_ = *p;
  plan_.id = id;
  consecutive_failed_ = 0;
  return w < 1.0 ? ReplanStatus::kBlended : ReplanStatus::kReplanned;
}

double Planner::ground_limit_d(const RefState& from) const {
  const double floor_d = cfg_.ground_d_m - cfg_.ground_clearance_m;
  const double v_down = std::max(0.0, from.v_mps.z());
  const double brake_d = v_down * v_down / (2.0 * cfg_.escape_sink_brake_mps2) +
                         v_down * cfg_.escape_reaction_s + cfg_.escape_brake_margin_m;
  // Already at or below the limit, or sinking into it faster than it can stop above it: the
  // lowest point is where the braking ends (it keeps as much height as it can).
  return std::max(floor_d,
                  v_down > 0.0 || from.p_m.z() > floor_d ? from.p_m.z() + brake_d : floor_d);
}

std::optional<PlanError> Planner::check_escape_stage(const Primitive3& prim, double ground_d,
                                                     const HalfPlane* under, Plan& plan) const {
  plan.input = check_input(prim, cfg_.limits);
  if (is_feasible(plan.input)) plan.input = check_tilt(prim, cfg_.escape_tilt_max_rad, cfg_.limits);
  if (!is_feasible(plan.input)) return PlanError::kInputInfeasible;
  const HalfPlane ground{Vec3(0.0, 0.0, ground_d), Vec3(0.0, 0.0, -1.0)};
  plan.position = check_half_plane(prim, ground);
  if (is_feasible(plan.position) && under) plan.position = check_half_plane(prim, *under);
  if (is_feasible(plan.position)) plan.position = check_half_planes(prim, cfg_.geofence);
  if (!is_feasible(plan.position)) return PlanError::kPositionInfeasible;
  return std::nullopt;
}

double Planner::keepout_deficit(Plan& plan, const LeaderPredictor* leader) const {
  if (!leader) return 0.0;
  // Per solid: never closer than the margin, or than at the start if already closer.
  const BodyClearance c0 = min_keepout(plan, 0.0, 0.0, *leader);
  const BodyClearance cm = min_keepout(plan, 0.0, plan.duration_s(), *leader);
  const double m = cfg_.escape_keepout_m;
  plan.keepout_m = std::min(cm.disc_m, cm.gate_m);
  if (!std::isfinite(plan.keepout_m)) return 0.0;  // no prediction over the plan
  return std::max(std::min(m, c0.disc_m) - cm.disc_m, std::min(m, c0.gate_m) - cm.gate_m);
}

namespace {
// Directions shorter than this are no direction (m/s for the bar's travel, m for an offset).
constexpr double kMinDirection = 0.05;
// End points are placed this far inside the ground limit: a primitive that comes to rest exactly
// on a plane touches it tangentially, which the plane check cannot tell from a crossing.
constexpr double kGroundTarget_m = 0.01;
}  // namespace

Expected<Plan, PlanError> Planner::plan_escape(airdock::micros_t now_us, const RefState& from,
                                               const LeaderPredictor& leader) {
  if (!finite_ref(from)) return unexpected(PlanError::kBadInput);
  Vec3 bar_p = from.p_m;
  Vec3 bar_v = Vec3::Zero();
  auto bar = leader.predict(now_us);
  if (bar) {
    bar_p = bar->p_m;
    bar_v = bar->v_mps;
  }
  // Horizontal direction away from the bar's path: the follower's offset from the path line,
  // or (directly under it) the across-bar direction opposite to the bar's travel side.
  Vec3 path(bar_v.x(), bar_v.y(), 0.0);
  if (path.norm() < kMinDirection)
    path = Vec3(std::cos(bar_yaw_rad_ + std::numbers::pi / 2.0),
                std::sin(bar_yaw_rad_ + std::numbers::pi / 2.0), 0.0);
  path.normalize();
  Vec3 off = from.p_m - bar_p;
  off.z() = 0.0;
  off -= path * path.dot(off);
  Vec3 away = off.norm() > kMinDirection ? Vec3(off.normalized()) : Vec3(-path.y(), path.x(), 0.0);
  // And ahead along the bar's travel: the bar then comes towards the follower while it
  // re-observes (the tag stays in the camera's view, the retry intercepts it head-on).
  away = (away + cfg_.escape_ahead * path).normalized();
  // Bar heights over the next seconds: highest (for the plane the CoM stays under) and lowest
  // (stage 1 drops below it).
  double top = bar ? bar_p.z() : from.p_m.z();
  double low = top;
  const double step = std::max(0.05, cfg_.escape_lookahead_step_s);
  for (double dt = step; dt <= cfg_.escape_lookahead_s + 1e-9; dt += step) {
    auto p = leader.predict(now_us + airdock::from_seconds(dt));
    if (p) {
      top = std::min(top, p->p_m.z());
      low = std::max(low, p->p_m.z());
    }
  }
  // The CoM stays below the bar's path (never over it); never asks more than where it is now.
  // A follower that was rising into the bar cannot stop at once: the bound above it allows
  // its braking climb (else a miss after the terminal rise has no feasible escape), but never
  // more than the bar's height + clearance allows anyway.
  const double v_up = std::max(0.0, -from.v_mps.z());
  const double brake_climb_m = v_up * v_up / (2.0 * cfg_.escape_brake_mps2) +
                               cfg_.escape_reaction_s * v_up + cfg_.escape_brake_margin_m;
  const double under_d = std::min(top + cfg_.escape_clearance_m, from.p_m.z() - brake_climb_m);
  const HalfPlane under{Vec3(0.0, 0.0, under_d), Vec3(0.0, 0.0, 1.0)};
  const double ground_d = ground_limit_d(from);
  // Stage 1 ends escape_drop_first_m below the bar's lowest point (or where it is, if lower).
  // Never more than the whole go-around's drop: a bar predicted to fall further (a leader
  // estimate that jumped) would make every candidate infeasible and leave only the hold. Neither
  // stage goes below the ground limit (it drops less instead: near the ground the keep-out
  // decides whether that is still an escape).
  const double z1 = std::min(
      std::min(std::max(from.p_m.z(), (bar ? low : from.p_m.z()) + cfg_.escape_drop_first_m),
               from.p_m.z() + std::max(cfg_.escape_drop_m, cfg_.escape_drop_first_m)),
      std::max(ground_d - kGroundTarget_m, from.p_m.z()));
  const double z2 = std::min(std::max(z1, from.p_m.z() + cfg_.escape_drop_m),
                             std::max(ground_d - kGroundTarget_m, z1));
  // A follower still moving relative to the bar at the miss (rising into it, drifting across)
  // cannot stop at once: the clearance may shrink by its braking distance, no more.
  const double v_rel = (from.v_mps - bar_v).norm();
  const double keepout_tol = cfg_.escape_keepout_tol_m +
                             v_rel * v_rel / (2.0 * cfg_.escape_brake_mps2) +
                             cfg_.escape_reaction_s * v_rel;
  PlanError err = PlanError::kInputInfeasible;
  Plan best;
  double best_deficit = 0.0;
  bool have_best = false;
  for (double T2 : cfg_.escape_T_s) {
    for (double T1 : cfg_.escape_drop_T_s) {
      // Stage 1: level drop, keeping the horizontal offset to the bar (moving with it).
      Vec3 p1 = from.p_m;
      Vec3 v1 = Vec3::Zero();
      if (bar) {
        auto b1 = leader.predict(now_us + airdock::from_seconds(T1));
        if (b1) {
          p1 += b1->p_m - bar_p;
          v1 = b1->v_mps;
        }
      }
      p1.z() = z1;
      v1.z() = 0.0;
      auto s1 = min_jerk_full(from.p_m, from.v_mps, from.a_mps2, p1, v1, Vec3::Zero(), T1);
      // Stage 2: back off and down, to rest.
      Vec3 p2 = p1 + away * cfg_.escape_back_m;
      p2.z() = z2;
      auto s2 = min_jerk_full(p1, v1, Vec3::Zero(), p2, Vec3::Zero(), Vec3::Zero(), T2);
      if (!s1 || !s2) {
        err = PlanError::kBadInput;
        continue;
      }
      Plan plan;
      plan.escape = true;
      plan.staged = true;
      plan.prim = *s1;
      plan.prim2 = *s2;
      plan.t0_us = now_us;
      plan.tf_us = now_us + airdock::from_seconds(T1 + T2);
      plan.yaw_ref_rad = from.yaw_rad;
      auto yaw = min_jerk_full(AxisState{from.yaw_rad, from.yaw_rate_rps, 0.0}, from.yaw_rad, 0.0,
                               0.0, std::min(T1 + T2, cfg_.escape_yaw_time_s));
      if (yaw) plan.yaw = *yaw;
      auto e = check_escape_stage(plan.prim, ground_d, &under, plan);
      if (!e) e = check_escape_stage(plan.prim2, ground_d, &under, plan);
      if (e) {
        err = *e;
        continue;
      }
      const double deficit = keepout_deficit(plan, &leader);
      plan.keepout_ok = deficit <= keepout_tol;
      plan.p_gate_f_m = p2;
      plan.valid_until_us = plan.tf_us + cfg_.coast_us;
      if (plan.keepout_ok) {
        adopt(plan);
        return plan_;
      }
      if (!have_best || deficit < best_deficit) {
        best = plan;
        best_deficit = deficit;
        have_best = true;
      }
    }
  }
  // No go-around passes: the fallback stop, checked the same way.
  Plan stop = stop_plan(now_us, from, &leader);
  stop.valid_until_us = stop.tf_us + cfg_.coast_us;  // as a go-around: the mission re-observes
  if (is_feasible(stop.input) && is_feasible(stop.position)) {
    const double deficit = keepout_deficit(stop, &leader);
    stop.keepout_ok = deficit <= keepout_tol;
    if (stop.keepout_ok || !have_best || deficit < best_deficit) {
      adopt(stop);
      return plan_;
    }
  }
  if (have_best) {
    // Neither keeps the full clearance: fly the one that keeps the most (braking in place
    // would keep the body where it is, next to the bar).
    adopt(best);
    return plan_;
  }
  last_error_ = err;
  return unexpected(err);
}

Plan Planner::stop_plan(airdock::micros_t now_us, const RefState& from,
                        const LeaderPredictor* leader) const {
  const Vec3 p = from.p_m.allFinite() ? from.p_m : Vec3::Zero();
  const Vec3 v = from.v_mps.allFinite() ? from.v_mps : Vec3::Zero();
  const Vec3 a = from.a_mps2.allFinite() ? from.a_mps2 : Vec3::Zero();
  const double yaw0 = std::isfinite(from.yaw_rad) ? from.yaw_rad : 0.0;
  RefState start;
  start.p_m = p;
  start.v_mps = v;
  const double ground_d = ground_limit_d(start);
  Vec3 bar_v = Vec3::Zero();
  if (leader) {
    auto b = leader->predict(now_us);
    if (b) bar_v = b->v_mps;
  }
  const double v_rel = (v - bar_v).norm();
  const double keepout_tol = cfg_.escape_keepout_tol_m +
                             v_rel * v_rel / (2.0 * cfg_.escape_brake_mps2) +
                             cfg_.escape_reaction_s * v_rel;
  Plan best;
  bool have_best = false;
  int best_rank = 0;
  double best_deficit = 0.0;
  std::vector<double> Ts = cfg_.escape_stop_T_s;
  if (Ts.empty()) Ts.push_back(2.0);
  // Sinking towards the ground limit: also the stop that ends exactly on it. Braking to rest
  // over v T / 2 is the min-jerk stop without overshoot; a shorter distance over the same T
  // (the clamped candidates) undershoots first and sinks past its end point.
  if (v.z() > 0.0 && ground_d - kGroundTarget_m - p.z() > 0.0) {
    const double T_ground = 2.0 * (ground_d - kGroundTarget_m - p.z()) / v.z();
    if (std::isfinite(T_ground)) Ts.push_back(std::clamp(T_ground, 0.3, 6.0));
  }
  for (const double T : Ts) {
    Plan plan;
    plan.escape = true;
    plan.stop = true;
    // Brake smoothly to a stop (rest-to-rest full primitive), then hold that point.
    Vec3 stop = p + v * (T / 2.0);
    // Never climb on: an upward velocity (e.g. rising into the bar when the mission aborts) is
    // braked towards a point as far below as it would have carried the vehicle above, so the
    // stop cannot take the rotors up through the bar (bench: prop strikes after aborts).
    if (v.z() < 0.0) stop.z() = p.z() - v.z() * (T / 2.0);
    // Never below the ground limit (a descent stops above it; a sinking follower at its braking).
    stop.z() = std::min(stop.z(), std::max(ground_d - kGroundTarget_m, p.z()));
    auto pr = min_jerk_full(p, v, a, stop, Vec3::Zero(), Vec3::Zero(), T);
    if (!pr) continue;
    plan.prim = *pr;
    auto yaw = min_jerk_full(AxisState{yaw0, 0.0, 0.0}, yaw0, 0.0, 0.0, cfg_.escape_yaw_time_s);
    if (yaw) plan.yaw = *yaw;
    plan.t0_us = now_us;
    plan.tf_us = now_us + airdock::from_seconds(T);
    plan.valid_until_us = INT64_MAX / 2;
    plan.yaw_ref_rad = yaw0;
    plan.p_gate_f_m = plan.prim.pos(T);
    const auto e = check_escape_stage(plan.prim, ground_d, nullptr, plan);
    const double deficit = keepout_deficit(plan, leader);
    plan.keepout_ok = deficit <= keepout_tol;
    // Rank: everything holds (0); only the keep-out fails (1); the ground / geofence fails (2);
    // the inputs fail (3). Ties: the smaller keep-out deficit.
    const int rank =
        !e ? (plan.keepout_ok ? 0 : 1) : (*e == PlanError::kPositionInfeasible ? 2 : 3);
    if (rank == 0) return plan;
    if (!have_best || rank < best_rank || (rank == best_rank && deficit < best_deficit)) {
      best = plan;
      best_rank = rank;
      best_deficit = deficit;
      have_best = true;
    }
  }
  if (!have_best) {
    // No primitive at all (non-finite durations in the configuration): hold where it is.
    best.escape = best.stop = true;
    best.t0_us = now_us;
    best.tf_us = now_us;
    best.valid_until_us = INT64_MAX / 2;
    best.yaw_ref_rad = yaw0;
    auto pr = min_jerk_full(p, Vec3::Zero(), Vec3::Zero(), p, Vec3::Zero(), Vec3::Zero(), 1.0);
    if (pr) best.prim = *pr;
    best.p_gate_f_m = p;
  }
  return best;
}

Plan Planner::hold_plan(airdock::micros_t now_us, const RefState& from) const {
  return stop_plan(now_us, from, nullptr);
}

Plan Planner::hold_plan(airdock::micros_t now_us, const RefState& from,
                        const LeaderPredictor& leader) const {
  return stop_plan(now_us, from, &leader);
}

}  // namespace airdock::core

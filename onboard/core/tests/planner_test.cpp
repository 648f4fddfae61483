// SPDX-License-Identifier: MIT
// Planner: gate capture point aiming, yaw alignment, horizon search (shortest T passing the
// commit gate, the hard checks and - searched - the tracking margin), replanning (freeze / blend /
// keep last valid), validity, go-around.
#include "airdock/core/planner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "test_util.hpp"

namespace airdock::core {
namespace {

// A bar moving at constant velocity whose prediction uncertainty grows with the horizon.
class FakeLeader final : public LeaderPredictor {
 public:
  Vec3 p0{10.0, 0.0, -6.0};
  Vec3 v{0.0, 0.5, 0.0};
  airdock::micros_t t_obs_us = 0;  // time of the last "measurement"
  double sigma0_m = 0.005;
  double growth_mps = 0.004;  // sigma grows linearly with the horizon
  bool fail = false;
  Expected<LeaderPrediction, PredictError> predict(airdock::micros_t t_us) const override {
    if (fail) return unexpected(PredictError::kNotInitialised);
    LeaderPrediction p;
    const double t = airdock::to_seconds(t_us);
    p.t_us = t_us;
    p.p_m = p0 + v * t;
    p.v_mps = v;
    const double h = std::max(0.0, airdock::to_seconds(t_us - t_obs_us));
    const double s = sigma0_m + growth_mps * h;
    p.cov_p_m2 = Mat3::Identity() * s * s;
    p.cov_v_m2ps2 = Mat3::Identity() * 1e-4;
    return p;
  }
};

RefState hover_at(const Vec3& p, double yaw = 0.0) {
  RefState r;
  r.p_m = p;
  r.yaw_rad = yaw;
  return r;
}

TEST(Planner, WindTiltsTheTerminalAttitudeAndMovesTheCoMDownwind) {
  // 6 m/s of wind blowing south (-x, across the bar): the follower holds the rise tilted into it
  // (thrust = -drag - g), so with the gate 0.15 m above the CoM the CoM sits |r_gate| sin(tilt)
  // downwind (south) of where a level body would put it, and the gate still meets the bar.
  PlannerConfig cfg;
  FakeLeader lead;
  lead.v = Vec3::Zero();
  const airdock::micros_t tf = 8'000'000;
  Planner level(cfg), windy(cfg);
  level.set_bar_yaw(std::numbers::pi / 2);
  windy.set_bar_yaw(std::numbers::pi / 2);
  const Vec3 wind(-6.0, 0.0, 0.0);
  windy.set_wind(wind, 0.35, 0.0153);
  const Vec3 drag = windy.drag_at(cfg.v_eps_mps);  // at the rise's velocity (bar at rest)
  EXPECT_NEAR(drag.x(), -(0.35 * 6.0 + 0.0153 * 36.0), 0.02);
  EXPECT_EQ(level.drag_at(Vec3(1, 2, 0)).norm(), 0.0);
  auto pl = level.start_approach(0, tf, hover_at(Vec3(8, -1, -4)), lead);
  auto pw = windy.start_approach(0, tf, hover_at(Vec3(8, -1, -4)), lead);
  ASSERT_TRUE(pl && pw) << to_string(pl ? pw.error() : pl.error());
  const double tilt = std::atan2(drag.norm(), kGravity_mps2);
  const double shift = pw->sample(tf).p_m.x() - pl->sample(tf).p_m.x();
  EXPECT_NEAR(shift, -std::abs(cfg.gate.r_gate_B_m.z()) * std::sin(tilt), 2e-3);
  EXPECT_LT(shift, -0.03);
  EXPECT_LT((pw->p_gate_f_m - lead.predict(tf)->p_m).norm(), 1e-3);
  // Bad input is ignored (the wind stays as it was).
  windy.set_wind(Vec3(NAN, 0, 0), 0.35, 0.0);
  EXPECT_NEAR((windy.drag_at(cfg.v_eps_mps) - drag).norm(), 0.0, 1e-12);
}

TEST(Planner, AimsTheGateCapturePointAtTheBar) {
  PlannerConfig cfg;
  Planner pl(cfg);
  pl.set_bar_yaw(std::numbers::pi / 2);  // bar along east, moving east
  FakeLeader lead;
  const airdock::micros_t tf = 8'000'000;
  auto p = pl.start_approach(0, tf, hover_at(Vec3(8, -1, -4)), lead);
  ASSERT_TRUE(p) << to_string(p.error());
  const LeaderPrediction bar = *lead.predict(tf);
  // The gate point (CoM + R_W_B(T_f) r_gate) meets the bar; terminal velocity = bar + v_eps.
  EXPECT_LT((p->p_gate_f_m - bar.p_m).norm(), 1e-3);
  EXPECT_LT((p->prim.vel(p->prim.T_s) - (bar.v_mps + cfg.v_eps_mps)).norm(), 1e-9);
  // The CoM is below the bar by about the gate height at T_f.
  EXPECT_NEAR(p->sample(tf).p_m.z() - bar.p_m.z(), -cfg.gate.r_gate_B_m.z(), 0.01);
  // Terminal rise: the primitive ends terminal_rise_s before T_f, level (zero acceleration),
  // with the capture point v_eps * rise below the bar's predicted point (under the rims), and
  // the reference then rises straight into the bar at bar velocity + v_eps.
  ASSERT_NEAR(p->rise_s, cfg.terminal_rise_s, 1e-12);
  const airdock::micros_t t_rise = tf - airdock::from_seconds(p->rise_s);
  const RefState r0 = p->sample(t_rise);
  const LeaderPrediction bar0 = *lead.predict(t_rise);
  EXPECT_LT(r0.a_mps2.norm(), 1e-9);
  const Vec3 gate0 = r0.p_m + rot_z(p->yaw_ref_rad) * cfg.gate.r_gate_B_m;
  EXPECT_LT((gate0 - (bar0.p_m - cfg.v_eps_mps * p->rise_s)).norm(), 1e-3);
  EXPECT_GT(gate0.z() - bar0.p_m.z(), 0.06);  // below the 6 cm rims
  const RefState mid = p->sample(t_rise + airdock::from_seconds(p->rise_s / 2));
  EXPECT_LT((mid.v_mps - (bar.v_mps + cfg.v_eps_mps)).norm(), 1e-12);
  EXPECT_TRUE(is_feasible(p->input));
  EXPECT_TRUE(is_feasible(p->position));
  EXPECT_EQ(p->valid_until_us, cfg.validity_us);
  // Yaw lines the gate up with the bar (gate offset 0: body yaw = bar heading, mod pi).
  EXPECT_NEAR(wrap_pi(p->yaw_ref_rad - std::numbers::pi / 2), 0.0, 1e-12);
  const RefState end = p->sample(tf);
  EXPECT_NEAR(end.yaw_rad, p->yaw_ref_rad, 1e-9);
  // After T_f the rise goes on until the capture point is rise_overshoot_m past the predicted
  // bar (the bar bobs; contact must happen), then the reference moves on with the bar.
  const RefState over = p->sample(tf + airdock::from_seconds(p->post_rise_s));
  const Vec3 gate_over = over.p_m + rot_z(p->yaw_ref_rad) * cfg.gate.r_gate_B_m;
  const LeaderPrediction bar_over = *lead.predict(tf + airdock::from_seconds(p->post_rise_s));
  EXPECT_NEAR((gate_over - bar_over.p_m).norm(), cfg.rise_overshoot_m, 1e-3);
  const RefState after = p->sample(tf + airdock::from_seconds(p->post_rise_s) + 100'000);
  EXPECT_LT((after.v_mps - bar.v_mps).norm(), 1e-12);
}

TEST(Planner, YawReferenceTakesTheNearerOfTheTwoAlignedHeadings) {
  Planner pl;
  pl.set_bar_yaw(0.3);
  FakeLeader lead;
  auto p = pl.build_approach(0, 8'000'000, hover_at(Vec3(8, -1, -4), 3.0), lead);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->yaw_ref_rad, 0.3 + std::numbers::pi, 1e-12);
}

TEST(Planner, HorizonSearchReturnsTheShortestHorizonPassingEveryCheck) {
  PlannerConfig cfg;
  cfg.T_min_s = 1.0;
  cfg.T_max_s = 12.0;
  Planner pl(cfg);
  pl.set_bar_yaw(std::numbers::pi / 2);
  FakeLeader lead;
  const RefState from = hover_at(Vec3(4, -1, -3));
  HorizonReport rep;
  auto hc = pl.search_horizon(0, from, lead, false, Mat3::Zero(), &rep);
  ASSERT_TRUE(hc) << to_string(hc.error());
  EXPECT_EQ(rep.refusal, PlanRefusal::kNone);
  EXPECT_TRUE(rep.have_commit);
  // Brute force over the same candidates: commit gate, hard checks, then the tracking margin.
  int expect = -1;
  for (int k = 0; k < cfg.n_candidates && expect < 0; ++k) {
    const double T = cfg.T_min_s + (cfg.T_max_s - cfg.T_min_s) * k / (cfg.n_candidates - 1);
    const airdock::micros_t tf = airdock::from_seconds(T);
    auto p = pl.build_approach(0, tf, from, lead);
    if (p && pl.tracking_margin(*p) == PlanRefusal::kNone) expect = k;
  }
  EXPECT_EQ(hc->index, expect);
  EXPECT_GT(hc->index, 0);  // the shortest candidates are infeasible (too far in 1 s)
  EXPECT_TRUE(is_feasible(hc->plan.input));
  // The gate judged the bar at its look-ahead (1 s: sigma 0.009 m); the whole horizon's sigma
  // is reported beside it.
  const auto at_lookahead = lead.predict(airdock::from_seconds(cfg.commit.lookahead_s));
  EXPECT_NEAR(rep.commit.leader.across_m, std::sqrt(at_lookahead->cov_p_m2(0, 0)), 1e-12);
  EXPECT_NEAR(rep.leader_tf.across_m, std::sqrt(hc->plan.aim.cov_p_m2(0, 0)), 1e-12);
  // A margin no prediction can meet: the commit gate refuses, and says it is the leader.
  PlannerConfig tight = cfg;
  tight.commit.k_sigma = 100.0;
  EXPECT_EQ(Planner(tight).search_horizon(0, from, lead, false, Mat3::Zero(), &rep).error(),
            PlanError::kCovarianceTooLarge);
  EXPECT_EQ(rep.refusal, PlanRefusal::kLeaderUncertain);
  // Limits nothing can meet: no feasible horizon, for the input limits.
  PlannerConfig weak = cfg;
  weak.limits.f_max_mps2 = 9.0;
  EXPECT_EQ(Planner(weak).search_horizon(0, from, lead, false, Mat3::Zero(), &rep).error(),
            PlanError::kNoFeasibleHorizon);
  EXPECT_EQ(rep.refusal, PlanRefusal::kInputInfeasible);
  lead.fail = true;
  EXPECT_EQ(pl.search_horizon(0, from, lead, false, Mat3::Zero(), &rep).error(),
            PlanError::kNoPrediction);
  EXPECT_EQ(rep.refusal, PlanRefusal::kNoPrediction);
}

// The automatic horizon keeps tilt, thrust and rates below their limits by the margin and the
// predicted tracking error within its tolerance: it is longer than the shortest feasible one, and
// the shortest feasible one violates the margin.
TEST(Planner, AutomaticHorizonKeepsTrackingMargin) {
  PlannerConfig cfg;
  cfg.T_min_s = 2.0;
  cfg.T_max_s = 12.0;
  PlannerConfig bare = cfg;
  bare.horizon_margin = -1.0;  // off: the shortest feasible horizon (before issue 15)
  FakeLeader lead;
  lead.v = Vec3(0.0, 1.5, 0.0);  // a fast bar, 6 m away
  lead.growth_mps = 0.002;
  Planner pl(cfg), pb(bare);
  pl.set_bar_yaw(std::numbers::pi / 2);
  pb.set_bar_yaw(std::numbers::pi / 2);
  const RefState from = hover_at(Vec3(4, -1, -3));
  auto with = pl.search_horizon(0, from, lead);
  auto without = pb.search_horizon(0, from, lead);
  ASSERT_TRUE(with);
  ASSERT_TRUE(without);
  EXPECT_GT(with->T_s, without->T_s + 0.3);
  EXPECT_NE(pl.tracking_margin(without->plan), PlanRefusal::kNone);
  EXPECT_EQ(pl.tracking_margin(with->plan), PlanRefusal::kNone);
  // Check the margins on dense samples of the chosen primitive.
  const Primitive3& pr = with->plan.prim;
  const double keep = 1.0 - cfg.horizon_margin;
  double a_end = 0.0;
  for (int k = 0; k <= 1000; ++k) {
    const double t = pr.T_s * k / 1000;
    const Vec3 f = pr.acc(t) - gravity_ned();
    EXPECT_LE(f.norm(), cfg.limits.f_max_mps2 * keep + 1e-6);
    EXPECT_GE(f.norm(), cfg.limits.f_min_mps2 / keep - 1e-6);
    EXPECT_LE(std::atan2(std::hypot(f.x(), f.y()), -f.z()), cfg.tilt_max_rad * keep + 0.01);
    if (t >= pr.T_s - cfg.tracking_window_s) a_end = std::max(a_end, pr.acc(t).norm());
  }
  EXPECT_LE(cfg.tracking_lag_s2 * a_end, cfg.tracking_tol_m * 1.02);
  // A margin that cannot be met names itself.
  PlannerConfig strict = cfg;
  strict.tracking_tol_m = 1e-6;
  HorizonReport rep;
  EXPECT_FALSE(Planner(strict).search_horizon(0, from, lead, false, Mat3::Zero(), &rep));
  EXPECT_EQ(rep.refusal, PlanRefusal::kTrackingError);
  PlannerConfig low_tilt = cfg;
  low_tilt.tilt_max_rad = 0.02;
  EXPECT_FALSE(Planner(low_tilt).search_horizon(0, from, lead, false, Mat3::Zero(), &rep));
  EXPECT_EQ(rep.refusal, PlanRefusal::kTiltMargin);
}

// The commit gate holds for the paper's fixed horizon too (no search, no tracking margin): the
// own estimate on RTK float, or a leader prediction wider than the gate, refuses the approach.
TEST(Planner, CommitGateAppliesToAFixedHorizon) {
  PlannerConfig cfg;
  cfg.T_min_s = cfg.T_max_s = 7.0;
  cfg.n_candidates = 1;
  cfg.tracking_tol_m = 1e-6;  // not applied to a fixed horizon
  Planner pl(cfg);
  pl.set_bar_yaw(std::numbers::pi / 2);
  FakeLeader lead;
  lead.growth_mps = 0.002;
  const RefState from = hover_at(Vec3(8, -1, -4), std::numbers::pi / 2);
  const Mat3 rtk = Vec3(0.01, 0.01, 0.015).cwiseAbs2().asDiagonal();
  HorizonReport rep;
  auto ok = pl.search_horizon(0, from, lead, false, rtk, &rep);
  ASSERT_TRUE(ok) << to_string(rep.refusal);
  EXPECT_NEAR(ok->T_s, 7.0, 1e-9);
  EXPECT_GT(rep.commit.own.across_m, 0.0);
  const Mat3 flt = own_position_cov(rtk, false, Vec3(0.15, 0.15, 0.22));
  EXPECT_EQ(pl.search_horizon(0, from, lead, false, flt, &rep).error(),
            PlanError::kCovarianceTooLarge);
  EXPECT_EQ(rep.refusal, PlanRefusal::kOwnUncertain);
  lead.sigma0_m = 0.05;  // a leader estimate 5 cm across now (e.g. its GNSS on float)
  EXPECT_EQ(pl.search_horizon(0, from, lead, false, rtk, &rep).error(),
            PlanError::kCovarianceTooLarge);
  EXPECT_EQ(rep.refusal, PlanRefusal::kLeaderUncertain);
}

TEST(Planner, ReplanFreezesBlendsAndKeepsTheLastValidPlan) {
  PlannerConfig cfg;
  Planner pl(cfg);
  pl.set_bar_yaw(std::numbers::pi / 2);
  FakeLeader lead;
  const airdock::micros_t tf = 6'000'000;
  ASSERT_TRUE(pl.start_approach(0, tf, hover_at(Vec3(8, -1, -4)), lead));
  const std::uint32_t id0 = pl.current().id;
  // A normal replan with a 5 cm correction: adopted, continuous reference.
  lead.p0.x() += 0.05;
  const RefState before = pl.current().sample(2'000'000);
  EXPECT_EQ(pl.replan(2'000'000, lead), ReplanStatus::kReplanned);
  EXPECT_NE(pl.current().id, id0);
  const RefState after = pl.current().sample(2'000'000);
  EXPECT_LT((after.p_m - before.p_m).norm(), 1e-12);
  EXPECT_LT((after.v_mps - before.v_mps).norm(), 1e-12);
  EXPECT_LT((after.a_mps2 - before.a_mps2).norm(), 1e-12);
  EXPECT_EQ(pl.current().valid_until_us, 2'000'000 + cfg.validity_us);
  // A replan whose target jumped 30 m: infeasible, the last valid plan is kept.
  const std::uint32_t id1 = pl.current().id;
  lead.p0.x() += 30.0;
  EXPECT_EQ(pl.replan(2'500'000, lead), ReplanStatus::kKeptLast);
  EXPECT_EQ(pl.current().id, id1);
  EXPECT_EQ(pl.last_error(), PlanError::kInputInfeasible);
  EXPECT_EQ(pl.consecutive_failed_replans(), 1u);
  lead.p0.x() -= 30.0;
  // In the blend window the correction is weighted down.
  lead.p0.x() += 0.05;
  const airdock::micros_t t_blend = tf - airdock::from_seconds(cfg.freeze_s + 0.5 * cfg.blend_s);
  EXPECT_EQ(pl.replan(t_blend, lead), ReplanStatus::kBlended);
  const Vec3 full = lead.predict(tf)->p_m;
  EXPECT_NEAR(pl.current().aim.p_m.x(), full.x() - 0.025, 1e-9);
  // In the freeze window nothing changes, and the plan stays valid to the end of the rise's
  // overshoot (T_f + post_rise) + coast.
  const std::uint32_t id2 = pl.current().id;
  lead.p0.x() += 0.05;
  const airdock::micros_t t_freeze = tf - airdock::from_seconds(0.5 * cfg.freeze_s);
  EXPECT_EQ(pl.replan(t_freeze, lead), ReplanStatus::kFrozen);
  EXPECT_EQ(pl.current().id, id2);
  EXPECT_TRUE(pl.current().frozen);
  const airdock::micros_t rise_end = tf + airdock::from_seconds(pl.current().post_rise_s);
  EXPECT_GT(rise_end, tf);
  EXPECT_TRUE(pl.current().valid(rise_end + cfg.coast_us));
  EXPECT_FALSE(pl.current().valid(rise_end + cfg.coast_us + 1));
}

TEST(Planner, PlanExpiresWithoutReplans) {
  Planner pl;
  FakeLeader lead;
  ASSERT_TRUE(pl.start_approach(0, 8'000'000, hover_at(Vec3(8, -1, -4)), lead));
  EXPECT_TRUE(pl.current().valid(pl.config().validity_us));
  EXPECT_FALSE(pl.current().valid(pl.config().validity_us + 1));
  lead.fail = true;
  EXPECT_EQ(pl.replan(300'000, lead), ReplanStatus::kKeptLast);
  EXPECT_EQ(pl.last_error(), PlanError::kNoPrediction);
}

TEST(Planner, RejectsAPlanThatPassesOverTheBar) {
  Planner pl;
  FakeLeader lead;
  // Starting 1 m above the bar: the keep-out above the bar's path is violated.
  auto p = pl.build_approach(0, 8'000'000, hover_at(Vec3(8, -1, -7)), lead);
  ASSERT_FALSE(p);
  EXPECT_EQ(p.error(), PlanError::kPositionInfeasible);
  // The geofence too.
  PlannerConfig cfg;
  cfg.geofence.push_back(HalfPlane{Vec3(0, 2.0, 0), Vec3(0, -1, 0)});  // stay west of e = 2
  auto q = Planner(cfg).build_approach(0, 8'000'000, hover_at(Vec3(8, -1, -4)), lead);
  ASSERT_FALSE(q);
  EXPECT_EQ(q.error(), PlanError::kPositionInfeasible);
}

TEST(Planner, GoAroundStaysUnderTheBarsPathAndStops) {
  Planner pl;
  pl.set_bar_yaw(std::numbers::pi / 2);
  FakeLeader lead;
  // At the miss: the CoM is under the bar, moving with it.
  const airdock::micros_t t = 8'000'000;
  const LeaderPrediction bar = *lead.predict(t);
  RefState from = hover_at(bar.p_m + Vec3(0.05, 0, 0.15), std::numbers::pi / 2);
  from.v_mps = bar.v_mps;
  auto e = pl.plan_escape(t, from, lead);
  ASSERT_TRUE(e) << to_string(e.error());
  EXPECT_TRUE(e->escape);
  EXPECT_TRUE(e->staged);
  EXPECT_TRUE(e->keepout_ok);
  EXPECT_TRUE(is_feasible(e->input));
  const double T = e->duration_s();
  EXPECT_NEAR(airdock::to_seconds(e->tf_us - e->t0_us), T, 1e-6);
  EXPECT_LT(e->sample(e->tf_us).v_mps.norm(), 1e-9);
  for (int i = 0; i <= 1000; ++i) {
    const airdock::micros_t ti = t + airdock::from_seconds(T * i / 1000.0);
    EXPECT_GE(e->sample(ti).p_m.z(), bar.p_m.z() + 0.1 - 1e-9);  // below the bar's height
  }
  // Stage 1 drops straight (relative to the bar) to escape_drop_first_m below it.
  const airdock::micros_t t1 = t + airdock::from_seconds(e->prim.T_s);
  const Vec3 rel0 = from.p_m - bar.p_m;
  const Vec3 rel1 = e->sample(t1).p_m - lead.predict(t1)->p_m;
  EXPECT_LT((rel1 - rel0).head<2>().norm(), 0.01);
  EXPECT_NEAR(rel1.z(), pl.config().escape_drop_first_m, 1e-6);
  // It ends away from the bar's path (across it) and lower.
  const Vec3 end = e->sample(e->tf_us).p_m;
  EXPECT_GT(end.z(), from.p_m.z() + 0.9);
  EXPECT_GT(std::abs(end.x() - bar.p_m.x()), 1.0);
  // Ahead along the bar's travel (east): the bar comes towards it while it re-observes.
  EXPECT_GT(end.y() - bar.p_m.y(), 1.0);
  EXPECT_TRUE(pl.current().escape);
  EXPECT_TRUE(pl.current().valid(e->tf_us));
}

TEST(Planner, ZiplineFenceKeepsBetweenThePolesAndUnderTheString) {
  // Poles 17 m apart along east, the string's lowest point at d = -7 m.
  const auto planes = zipline_fence(Vec3(10, -8.5, -8), Vec3(10, 8.5, -8), -7.0, 0.5);
  ASSERT_EQ(planes.size(), 3u);
  auto inside = [&](const Vec3& p) {
    for (const HalfPlane& h : planes) {
      if (h.normal.dot(p - h.point_m) < 0.0) return false;
    }
    return true;
  };
  EXPECT_TRUE(inside(Vec3(8, 0, -5)));
  EXPECT_FALSE(inside(Vec3(8, 8.2, -5)));   // too close to pole b
  EXPECT_FALSE(inside(Vec3(8, -9.0, -5)));  // beyond pole a
  EXPECT_FALSE(inside(Vec3(8, 0, -6.8)));   // too close under the string
  PlannerConfig cfg;
  cfg.geofence = planes;
  FakeLeader lead;  // its bar moves east from e = 0: the plan stays inside
  EXPECT_TRUE(Planner(cfg).build_approach(0, 8'000'000, hover_at(Vec3(8, -1, -4)), lead));
  EXPECT_TRUE(zipline_fence(Vec3::Zero(), Vec3(0, 0, -3), -7, 0.5).empty());  // degenerate
}

// A hold that starts while rising (an abort during the terminal rise) brakes and settles
// below its start: it never carries the rotors up through the bar.
TEST(Planner, HoldPlanNeverClimbsOn) {
  Planner pl;
  RefState r = hover_at(Vec3(0, 0, -3));
  r.v_mps = Vec3(0.3, 0.0, -0.3);  // rising at 0.3 m/s
  const Plan h = pl.hold_plan(0, r);
  double highest = 0.0;
  for (int k = 0; k <= 300; ++k) {
    highest = std::max(highest, -(h.sample(k * 10'000).p_m.z() - r.p_m.z()));
  }
  EXPECT_LT(highest, 0.1);  // braking climb only (was 0.3 m: the stop point 1 s ahead)
  EXPECT_GT(h.sample(3'000'000).p_m.z(), r.p_m.z());    // ends below the start
  EXPECT_NEAR(h.sample(3'000'000).p_m.x(), 0.3, 1e-9);  // horizontal braking unchanged
}

TEST(Planner, BadInput) {
  Planner pl;
  FakeLeader lead;
  RefState bad = hover_at(Vec3(std::nan(""), 0, 0));
  EXPECT_EQ(pl.build_approach(0, 8'000'000, bad, lead).error(), PlanError::kBadInput);
  EXPECT_EQ(pl.build_approach(8'000'000, 8'000'000, hover_at(Vec3::Zero()), lead).error(),
            PlanError::kBadInput);
  EXPECT_EQ(pl.replan(0, lead), ReplanStatus::kNoPlan);
  const Plan h = pl.hold_plan(0, bad);
  EXPECT_TRUE(h.sample(1'000'000).p_m.allFinite());
}

// The body model: the bar resting on the gate floor, inside the channel, next to the disc; and
// a tilt that lifts the disc's edge into a bar that is clear of a level disc.
TEST(Planner, BodyBarClearanceOfTheDiscAndTheRims) {
  const PlannerConfig cfg;  // gate along body x (offset 0), floor 0.15 m above the CoM
  const BodyGeometry& b = cfg.body;
  const Vec3 x(1, 0, 0);
  const Mat3 I = Mat3::Identity();
  const double floor_z = cfg.gate.r_gate_B_m.z();
  // On the floor, centred: the walls' inner faces are opening/2 - w/2 away.
  BodyClearance c =
      body_bar_clearances(Vec3::Zero(), I, Vec3(0, 0, floor_z - 0.01), x, b, cfg.gate);
  EXPECT_NEAR(c.gate_m, b.channel_inner_half_m - b.bar_half_width_m, 1e-9);
  EXPECT_NEAR(
      c.disc_m,
      -floor_z + 0.01 - (-b.rotor_centre_B_m.z() + b.rotor_half_thickness_m) - b.bar_half_width_m,
      1e-9);
  // 3 cm across: closer to one wall.
  c = body_bar_clearances(Vec3::Zero(), I, Vec3(0, 0.03, floor_z - 0.01), x, b, cfg.gate);
  EXPECT_NEAR(c.gate_m, b.channel_inner_half_m - 0.03 - b.bar_half_width_m, 1e-9);
  // Resting on a rim top: touching.
  c = body_bar_clearances(Vec3::Zero(), I,
                          Vec3(0, 0.065, floor_z - b.channel_depth_m - b.bar_half_width_m), x, b,
                          cfg.gate);
  EXPECT_NEAR(c.gate_m, 0.0, 1e-9);
  // In the rotor plane 0.2 m away: inside the disc.
  EXPECT_LT(
      body_bar_clearance(Vec3::Zero(), I, Vec3(0, 0.2, b.rotor_centre_B_m.z()), x, b, cfg.gate),
      0.0);
  // 0.15 m above the CoM, 0.3 m to the side: clear of a level disc by 7 cm; a 0.3 rad roll one
  // way lifts the disc's edge 0.3 sin(0.3) = 9 cm into it, the other way lowers it.
  const Vec3 side_bar(0, 0.3, -0.15);
  const double level = body_bar_clearances(Vec3::Zero(), I, side_bar, x, b, cfg.gate).disc_m;
  EXPECT_NEAR(level, 0.15 - 0.07 - 0.01, 1e-9);
  const Mat3 Rp = Eigen::AngleAxisd(0.3, Vec3::UnitX()).toRotationMatrix();
  const Mat3 Rm = Eigen::AngleAxisd(-0.3, Vec3::UnitX()).toRotationMatrix();
  const double cp = body_bar_clearances(Vec3::Zero(), Rp, side_bar, x, b, cfg.gate).disc_m;
  const double cm = body_bar_clearances(Vec3::Zero(), Rm, side_bar, x, b, cfg.gate).disc_m;
  EXPECT_LT(std::min(cp, cm), 0.0);
  EXPECT_GT(std::max(cp, cm), level);
}

// The go-around never brings the rotor disc or the rims closer to the bar (its predicted path)
// than the keep-out margin, or than they were at the miss, over a sampled set of miss
// geometries (the bar in the channel, beside the gate up to 12 cm across with the gate from 6 cm
// below to 6 cm above it, or above the rims; 15 cm along; rising up to 0.2 m/s and drifting
// 0.1 m/s across; the bar moving 0-0.65 m/s), less the braking distance of that relative speed. The
// clearance is recomputed here from the plan's reference (attitude from its acceleration) every 10
// ms. A single diagonal back-off (the previous design) violates it in most of the same geometries.
TEST(Planner, GoAroundKeepsTheRotorDiscAndRimsClearOfTheBar) {
  test::Rng rng(7);
  int n_ok = 0, n_diag_bad = 0;
  double worst = 1e9;
  const int n = 150;
  for (int i = 0; i < n; ++i) {
    Planner pl;
    const double bar_yaw = std::numbers::pi / 2;  // bar along east, moving east
    pl.set_bar_yaw(bar_yaw);
    FakeLeader lead;
    lead.v = Vec3(0.0, rng.uni(0.0, 0.65), 0.0);
    const airdock::micros_t t = 8'000'000;
    const LeaderPrediction bar = *lead.predict(t);
    // Physically possible geometries: the bar in the channel (on or above the floor), beside
    // the gate (outside its walls, from 6 cm above to 6 cm below the floor) or above the rims.
    const BodyGeometry& bg = pl.config().body;
    const double w = bg.bar_half_width_m;
    double gate_above = 0.0, across = 0.0;  // gate point above the bar; bar across the gate
    const double side = rng.uni(0.0, 1.0) < 0.5 ? -1.0 : 1.0;
    switch (i % 3) {
      case 0:
        across = rng.uni(-(bg.channel_inner_half_m - w), bg.channel_inner_half_m - w);
        gate_above = rng.uni(-0.06, -w);
        break;
      case 1:
        across = side * rng.uni(bg.channel_outer_half_m + w + 0.002, 0.12);
        gate_above = rng.uni(-0.06, 0.06);
        break;
      default:
        across = rng.uni(-0.12, 0.12);
        gate_above = rng.uni(-0.10, -(bg.channel_depth_m + w));
        break;
    }
    const Vec3 off(across, rng.uni(-0.15, 0.15), 0.0);
    RefState from = hover_at(
        bar.p_m + off + Vec3(0, 0, -pl.config().gate.r_gate_B_m.z()) - Vec3(0, 0, gate_above),
        bar_yaw);
    from.v_mps = bar.v_mps + Vec3(rng.uni(-0.1, 0.1), 0.0, -rng.uni(0.0, 0.2));
    auto e = pl.plan_escape(t, from, lead);
    ASSERT_TRUE(e) << to_string(e.error());
    n_ok += e->keepout_ok;
    const Vec3 axis(std::cos(bar_yaw), std::sin(bar_yaw), 0.0);
    auto clearance = [&](const RefState& r, airdock::micros_t ti) {
      const Mat3 R = attitude_for_force(r.a_mps2 - gravity_ned(), r.yaw_rad);
      return body_bar_clearances(r.p_m, R, lead.predict(ti)->p_m, axis, pl.config().body,
                                 pl.config().gate);
    };
    const BodyClearance c0 = clearance(e->sample(t), t);
    const double m = pl.config().escape_keepout_m;
    double deficit = -1e9;
    for (double tau = 0.0; tau <= e->duration_s(); tau += 0.01) {
      const airdock::micros_t ti = t + airdock::from_seconds(tau);
      const BodyClearance c = clearance(e->sample(ti), ti);
      deficit =
          std::max({deficit, std::min(m, c0.disc_m) - c.disc_m, std::min(m, c0.gate_m) - c.gate_m});
    }
    worst = std::min(worst, -deficit);
    // Less the braking distance of the relative velocity at the miss (it cannot stop at once).
    const double vr = (from.v_mps - bar.v_mps).norm();
    const double tol = 0.006 + vr * vr / 4.0 + 0.1 * vr;
    EXPECT_LE(deficit, tol) << "geometry " << i;
    // The previous design: one primitive straight to the back-off point in 2 s.
    const Vec3 target = e->sample(e->tf_us).p_m;
    auto diag =
        min_jerk_full(from.p_m, from.v_mps, from.a_mps2, target, Vec3::Zero(), Vec3::Zero(), 2.0);
    ASSERT_TRUE(diag);
    double diag_deficit = -1e9;
    for (double tau = 0.0; tau <= 2.0; tau += 0.01) {
      const airdock::micros_t ti = t + airdock::from_seconds(tau);
      RefState r = diag->sample(tau);
      r.yaw_rad = bar_yaw;
      const BodyClearance c = clearance(r, ti);
      diag_deficit = std::max(
          {diag_deficit, std::min(m, c0.disc_m) - c.disc_m, std::min(m, c0.gate_m) - c.gate_m});
    }
    n_diag_bad += diag_deficit > tol;
  }
  EXPECT_EQ(n_ok, n);
  EXPECT_GT(n_diag_bad, n / 2);
  std::printf(
      "go-around keep-out: %d/%d clear (largest shrink %.4f m); diagonal back-off "
      "violates %d/%d\n",
      n_ok, n, -worst, n_diag_bad, n);
}

// A leader estimate that jumped (the bar predicted falling metres within seconds) must not make
// every go-around infeasible: stage 1 drops no more than the whole go-around's drop.
TEST(Planner, GoAroundExistsWhenTheBarIsPredictedToFallAway) {
  Planner pl;
  pl.set_bar_yaw(std::numbers::pi / 2);
  FakeLeader lead;
  lead.v = Vec3(0.3, 0.5, 2.0);    // 2 m/s downwards: metres below within the escape
  lead.p0.z() = -6.0 - 2.0 * 8.0;  // at -6 m (6 m above the ground) at the miss
  const airdock::micros_t t = 8'000'000;
  const LeaderPrediction bar = *lead.predict(t);
  RefState from = hover_at(bar.p_m + Vec3(1.2, 1.5, -0.3), std::numbers::pi / 2);
  from.v_mps = Vec3(0.4, -0.6, -0.3);  // rising
  auto e = pl.plan_escape(t, from, lead);
  ASSERT_TRUE(e) << to_string(e.error());
  EXPECT_TRUE(is_feasible(e->input));
  EXPECT_LE(e->sample(e->tf_us).p_m.z() - from.p_m.z(),
            std::max(pl.config().escape_drop_m, pl.config().escape_drop_first_m) + 1e-9);
}

// The approach's keep-out: a primitive that brakes hard next to the bar tilts the disc's edge
// up into it; with the keep-out the plan is refused, without it accepted.
TEST(Planner, ApproachKeepsTheRotorDiscUnderTheBarsPath) {
  FakeLeader lead;
  lead.v = Vec3(0.0, 0.5, 0.0);
  PlannerConfig off_cfg;
  off_cfg.approach_keepout_m = 0.0;
  Planner off(off_cfg);
  off.set_bar_yaw(std::numbers::pi / 2);
  Planner on;
  on.set_bar_yaw(std::numbers::pi / 2);
  const airdock::micros_t t0 = 2'000'000;
  const LeaderPrediction bar = *lead.predict(t0);
  // Just under the bar's height (the gate 3 cm below it), 0.6 m across, flying at it.
  RefState from = hover_at(bar.p_m + Vec3(0.6, 0.0, 0.18), std::numbers::pi / 2);
  from.v_mps = Vec3(-2.0, 0.5, 0.0);
  int refused = 0;
  for (double T : {2.6, 3.0, 3.5, 4.0}) {
    const airdock::micros_t tf = t0 + airdock::from_seconds(T);
    auto p_off = off.build_approach(t0, tf, from, lead);
    if (!p_off) continue;
    const double c = on.min_keepout(*p_off, 0.0, p_off->prim.T_s, lead).disc_m;
    auto p_on = on.build_approach(t0, tf, from, lead);
    if (c < on.config().approach_keepout_m - 1e-3) {
      ASSERT_FALSE(p_on) << T;
      EXPECT_EQ(p_on.error(), PlanError::kPositionInfeasible);
      ++refused;
    } else {
      EXPECT_TRUE(p_on) << T;
    }
  }
  EXPECT_GT(refused, 0);
}

// What an escape plan does, sampled every 5 ms: the keep-out deficit against the bar's predicted
// path (per solid, as plan_escape counts it), the lowest point, the largest tilt, thrust and tilt
// rate of the reference.
struct EscapeTrace {
  double deficit = -1e9, lowest_d = -1e9, tilt = 0.0, f_min = 1e9, f_max = 0.0, rate = 0.0;
};
EscapeTrace trace_escape(const Plan& e, const Planner& pl, const LeaderPredictor& lead,
                         double bar_yaw) {
  EscapeTrace tr;
  const Vec3 axis(std::cos(bar_yaw), std::sin(bar_yaw), 0.0);
  auto clearance = [&](airdock::micros_t ti) {
    const RefState r = e.sample(ti);
    const Mat3 R = attitude_for_force(r.a_mps2 - gravity_ned(), r.yaw_rad);
    return body_bar_clearances(r.p_m, R, lead.predict(ti)->p_m, axis, pl.config().body,
                               pl.config().gate);
  };
  const BodyClearance c0 = clearance(e.t0_us);
  const double m = pl.config().escape_keepout_m;
  for (double tau = 0.0; tau <= e.duration_s() + 1e-9; tau += 0.005) {
    const airdock::micros_t ti = e.t0_us + airdock::from_seconds(tau);
    const BodyClearance c = clearance(ti);
    tr.deficit = std::max(
        {tr.deficit, std::min(m, c0.disc_m) - c.disc_m, std::min(m, c0.gate_m) - c.gate_m});
    const RefState r = e.sample(ti);
    tr.lowest_d = std::max(tr.lowest_d, r.p_m.z());
    const Vec3 f = r.a_mps2 - gravity_ned();
    tr.tilt = std::max(tr.tilt, std::atan2(f.head<2>().norm(), -f.z()));
    tr.f_min = std::min(tr.f_min, f.norm());
    tr.f_max = std::max(tr.f_max, f.norm());
    const bool second = e.staged && tau > e.prim.T_s;
    const Primitive3& pr = second ? e.prim2 : e.prim;
    const double tp = std::min(second ? tau - e.prim.T_s : tau, pr.T_s);
    tr.rate = std::max(tr.rate, tilt_rate_at(pr, tp));
  }
  return tr;
}

// Issue 14: an escape from a fast approach (interception of a 0.65-2 m/s bar in 3-5 s, the
// miss declared in the terminal rise) low over the ground (the bar 1.4-2.0 m up) never enters the
// body keep-out, never goes below the minimum height (ground + ground_clearance_m) and is
// feasible (thrust, tilt rate, tilt). The drop of the go-around alone (1 m) would take most of
// these below the minimum height: before the ground limit every such candidate failed and the
// miss became an abort braking next to the bar.
TEST(Planner, EscapeFromAFastApproachKeepsTheKeepOutTheGroundAndTheLimits) {
  test::Rng rng(14);
  const double bar_yaw = std::numbers::pi / 2;
  int n = 0, n_stop = 0, n_drop_too_deep = 0;
  double worst_deficit = -1e9, worst_height = 1e9, worst_tilt = 0.0;
  for (int i = 0; i < 60; ++i) {
    Planner pl;
    pl.set_bar_yaw(bar_yaw);
    FakeLeader lead;
    lead.v = Vec3(0.0, rng.uni(0.65, 2.0), 0.0);
    lead.p0 = Vec3(10.0, 0.0, -rng.uni(1.4, 2.0));
    const PlannerConfig& cfg = pl.config();
    const airdock::micros_t t0 = 4'000'000;
    const LeaderPrediction b0 = *lead.predict(t0);
    RefState start = hover_at(b0.p_m + Vec3(rng.uni(2.0, 3.0), rng.uni(-1.0, 1.0), 0.0), bar_yaw);
    start.p_m.z() = std::min(-0.7, b0.p_m.z() + rng.uni(0.6, 1.0));
    const airdock::micros_t tf = t0 + airdock::from_seconds(rng.uni(3.0, 5.0));
    auto ap = pl.build_approach(t0, tf, start, lead);
    if (!ap) continue;  // not every fast interception is feasible: those are refused, not flown
    // The miss: somewhere in the terminal rise (rising into the bar at speed).
    const airdock::micros_t t_miss = tf - airdock::from_seconds(rng.uni(0.0, 0.8));
    const RefState from = ap->sample(t_miss);
    n_drop_too_deep += from.p_m.z() + cfg.escape_drop_m > cfg.ground_d_m - cfg.ground_clearance_m;
    auto e = pl.plan_escape(t_miss, from, lead);
    ASSERT_TRUE(e) << "case " << i << ": " << to_string(e.error());
    ++n;
    n_stop += e->stop;
    EXPECT_TRUE(e->keepout_ok) << "case " << i << ": bar " << -lead.p0.z() << " m up at "
                               << lead.v.y() << " m/s, CoM " << -from.p_m.z() << " m up, v "
                               << from.v_mps.transpose() << ", stop " << e->stop;
    EXPECT_TRUE(is_feasible(e->input)) << "case " << i;
    const EscapeTrace tr = trace_escape(*e, pl, lead, bar_yaw);
    const double vr = (from.v_mps - lead.predict(t_miss)->v_mps).norm();
    const double tol = cfg.escape_keepout_tol_m + 0.001 + vr * vr / (2 * cfg.escape_brake_mps2) +
                       cfg.escape_reaction_s * vr;
    EXPECT_LE(tr.deficit, tol) << "case " << i;
    EXPECT_LE(tr.lowest_d, cfg.ground_d_m - cfg.ground_clearance_m + 1e-6) << "case " << i;
    EXPECT_LE(tr.tilt, cfg.escape_tilt_max_rad + 1e-6) << "case " << i;
    EXPECT_GE(tr.f_min, cfg.limits.f_min_mps2 - 1e-6) << "case " << i;
    EXPECT_LE(tr.f_max, cfg.limits.f_max_mps2 + 1e-6) << "case " << i;
    EXPECT_LE(tr.rate, cfg.limits.omega_max_rps + 1e-6) << "case " << i;
    worst_deficit = std::max(worst_deficit, tr.deficit - tol);
    worst_height = std::min(worst_height, cfg.ground_d_m - tr.lowest_d);
    worst_tilt = std::max(worst_tilt, tr.tilt);
  }
  EXPECT_GE(n, 30);
  EXPECT_GT(n_drop_too_deep, n / 4);  // the ground limit mattered
  std::printf(
      "fast-approach escapes: %d planned (%d stops), %d would have dropped below the minimum "
      "height; worst keep-out margin %.4f m, lowest %.3f m above the ground, largest tilt %.1f "
      "deg\n",
      n, n_stop, n_drop_too_deep, -worst_deficit, worst_height,
      worst_tilt * 180 / std::numbers::pi);
}

// The fallback: with the back-off walled in (a geofence box 0.6 m around the follower) no
// go-around is feasible; the stop is flown instead, inside the fence, keeping the bar's clearance
// and the ground. With no input-feasible candidate at all the escape is refused (the mission
// then aborts to the hold, itself such a stop).
TEST(Planner, EscapeFallsBackToAStopThatKeepsTheClearance) {
  const double bar_yaw = std::numbers::pi / 2;
  FakeLeader lead;
  lead.v = Vec3(0.0, 0.4, 0.0);
  const airdock::micros_t t = 8'000'000;
  const LeaderPrediction bar = *lead.predict(t);
  RefState from = hover_at(bar.p_m + Vec3(0.3, 0.0, 0.6), bar_yaw);  // 0.6 m under, beside
  from.v_mps = bar.v_mps;
  PlannerConfig cfg;
  for (int ax = 0; ax < 2; ++ax) {
    for (double sgn : {-1.0, 1.0}) {
      Vec3 nrm = Vec3::Zero();
      nrm[ax] = -sgn;  // feasible on the inside
      cfg.geofence.push_back(HalfPlane{from.p_m + sgn * 0.6 * Vec3::Unit(ax), nrm});
    }
  }
  Planner pl(cfg);
  pl.set_bar_yaw(bar_yaw);
  auto e = pl.plan_escape(t, from, lead);
  ASSERT_TRUE(e) << to_string(e.error());
  EXPECT_TRUE(e->stop);
  EXPECT_FALSE(e->staged);
  EXPECT_TRUE(e->keepout_ok);
  EXPECT_TRUE(is_feasible(e->input));
  EXPECT_TRUE(is_feasible(check_half_planes(e->prim, cfg.geofence)));
  EXPECT_LT(e->sample(e->tf_us).v_mps.norm(), 1e-9);
  EXPECT_EQ(e->valid_until_us, e->tf_us + cfg.coast_us);  // then the mission re-observes
  const EscapeTrace tr = trace_escape(*e, pl, lead, bar_yaw);
  EXPECT_LE(tr.deficit, cfg.escape_keepout_tol_m);
  EXPECT_LE(tr.lowest_d, cfg.ground_d_m - cfg.ground_clearance_m);
  EXPECT_LE(tr.lowest_d, from.p_m.z() + 1e-9 + 0.0);  // a stop never climbs ...
  EXPECT_GE(tr.lowest_d, from.p_m.z() - 1e-9);        // ... and here needs no drop
  // Without the fence the go-around itself is flown.
  Planner free_pl;
  free_pl.set_bar_yaw(bar_yaw);
  auto g = free_pl.plan_escape(t, from, lead);
  ASSERT_TRUE(g);
  EXPECT_FALSE(g->stop);
  EXPECT_TRUE(g->staged);
  // Nothing input-feasible (a vehicle that can only hover, moving at 1.5 m/s): refused.
  PlannerConfig weak;
  weak.limits.f_min_mps2 = 9.7;
  weak.limits.f_max_mps2 = 9.9;
  Planner wpl(weak);
  wpl.set_bar_yaw(bar_yaw);
  RefState fast = from;
  fast.v_mps = Vec3(1.5, 0.0, 0.0);
  auto w = wpl.plan_escape(t, fast, lead);
  ASSERT_FALSE(w);
  EXPECT_EQ(w.error(), PlanError::kInputInfeasible);
}

// An abort's hold is the same stop: sinking at 2 m/s 1.2 m over the ground it brakes above the
// minimum height (the hold before stopped v T / 2 = 2 m lower: into the ground); hovering it is
// the old hold exactly; below the minimum height it never sinks further than its braking.
TEST(Planner, HoldStopsAboveTheGround) {
  Planner pl;
  const PlannerConfig& cfg = pl.config();
  RefState sink = hover_at(Vec3(0.0, 0.0, -1.2));
  sink.v_mps = Vec3(0.3, 0.0, 2.0);
  const Plan h = pl.hold_plan(0, sink);
  EXPECT_TRUE(h.stop);
  EXPECT_TRUE(is_feasible(h.input));
  double lowest = -1e9;
  for (double tau = 0.0; tau <= h.prim.T_s; tau += 0.005)
    lowest = std::max(lowest, h.prim.pos(tau).z());
  const double v = 2.0;
  const double allowed = std::max(cfg.ground_d_m - cfg.ground_clearance_m,
                                  -1.2 + v * v / (2 * cfg.escape_sink_brake_mps2) +
                                      v * cfg.escape_reaction_s + cfg.escape_brake_margin_m);
  EXPECT_LE(lowest, allowed + 1e-6);
  EXPECT_LT(lowest, cfg.ground_d_m - 0.2);  // well above the ground itself
  EXPECT_LT(h.sample(h.tf_us).v_mps.norm(), 1e-9);
  // Hovering: the stop is where it is, as before.
  const Plan still = pl.hold_plan(0, hover_at(Vec3(1.0, 2.0, -3.0)));
  EXPECT_NEAR((still.sample(still.tf_us).p_m - Vec3(1.0, 2.0, -3.0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(still.prim.T_s, 2.0, 1e-12);
}

// A retry searches its own horizon range, whatever the first attempt's (fixed) horizon was.
TEST(Planner, RetrySearchesTheRetryHorizons) {
  PlannerConfig cfg;
  cfg.T_min_s = cfg.T_max_s = 9.5;  // the paper's fixed horizon
  cfg.n_candidates = 1;
  Planner pl(cfg);
  pl.set_bar_yaw(std::numbers::pi / 2);
  FakeLeader lead;
  lead.growth_mps = 0.002;  // the commit gate passes at 9.5 s
  const RefState from = hover_at(Vec3(8, -1, -4), std::numbers::pi / 2);
  auto first = pl.search_horizon(0, from, lead);
  ASSERT_TRUE(first);
  EXPECT_NEAR(first->T_s, 9.5, 1e-9);
  auto retry = pl.search_horizon(0, from, lead, true);
  ASSERT_TRUE(retry);
  EXPECT_GE(retry->T_s, cfg.retry_T_min_s - 1e-9);
  EXPECT_LE(retry->T_s, cfg.retry_T_max_s + 1e-9);
}

}  // namespace
}  // namespace airdock::core

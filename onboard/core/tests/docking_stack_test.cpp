// SPDX-License-Identifier: MIT
// DockingStack end to end on a minimal world: a zipline bar (constant speed, sagging path),
// tag and GNSS measurements with latency, the follower as the minimal plant (0.15 s lag, wind),
// and an emulated gate (arms on ARM, closes when the capture point is inside the gate).
#include "airdock/core/docking_stack.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <numbers>
#include <vector>

#include "mini_plant.hpp"

namespace airdock::core {
namespace {

struct World {
  test::Rng rng{31};
  test::MiniPlant plant;
  DockingStackConfig cfg;
  Vec3 bar_offset = Vec3::Zero();  // a sudden shift of the true bar (bob, swing)
  // The bar's steady wind deflection from under the antenna (a pendulum of swing_length_m): the
  // tag, 0.2 m above the bar on the tilted platform, moves by (l - 0.2) / l of it, the antenna
  // (on the trolley) not at all.
  Vec3 swing_defl = Vec3::Zero();
  GateState gate = GateState::kOpen;
  bool attached = false;
  Vec3 attach_rel = Vec3::Zero();
  airdock::micros_t t = 0;
  struct Delayed {
    airdock::micros_t t_rx;
    int kind;  // 0 follower GNSS, 1 leader GNSS, 2 tag
    GnssFix fix;
    Vec3 z;
    airdock::micros_t t_cap;
  };
  std::deque<Delayed> queue;
  MissionPhase max_phase_seen = MissionPhase::kPreflight;
  bool aborted = false;
  AbortCause cause = AbortCause::kNone;
  Vec3 capture_err = Vec3::Constant(1e9);
  double t_capture_s = 0.0;
  bool disarm = false;
  bool limits_ok = true;
  bool shifted = false;
  bool gate_never_closes = false;  // the gate stays armed (a contact it does not feel)
  bool closes_beside_bar = false;  // the gate reports CLOSED + latch but the bar is not in it
  // Consecutive status frames with the latch / the hanging load / closed empty.
  int latch_run = 0, hang_run = 0, empty_run = 0;
  int empty_closes = 0;                // the stack's recognised empty closes (diag)
  double min_alt_after_abort_m = 1e9;  // -z of the plant after an abort
  // An own-fix outage (capture times in (from, to]) with an IMU bias meanwhile (dead reckoning
  // drifts), and what the hold does after it: |p_hat - ref| and |ref velocity| after `to`.
  airdock::micros_t outage_from = -1, outage_to = -1;
  Vec3 outage_imu_bias = Vec3::Zero();
  double outage_drift_m = 0.0, after_outage_max_err_m = 0.0, after_outage_max_ref_v = 0.0;
  double after_outage_max_u = 0.0;  // horizontal LQR acceleration command, m/s^2
  struct StepRecord {
    airdock::micros_t t;
    MissionPhase phase;
    bool terminal;
    airdock::micros_t tf_us;  // current approach plan's tf (0: none / escape)
    double post_rise_s;
    double tag_bearing_rad;  // the true tag from the plant's nose (the camera's axis)
  };
  std::vector<StepRecord> steps;

  Vec3 bar(airdock::micros_t tt) const {
    const double s = airdock::to_seconds(tt);
    return Vec3(10.0, -6.0 + 0.5 * s, -6.0 + 0.004 * (s - 12.0) * (s - 12.0)) + bar_offset;
  }
  Vec3 bar_v(airdock::micros_t tt) const {
    const double s = airdock::to_seconds(tt);
    return Vec3(0.0, 0.5, 0.008 * (s - 12.0));
  }

  World() {
    cfg.bar_yaw_rad = std::numbers::pi / 2;  // the zipline runs east
    cfg.leader.r_marker_P_m = Vec3(0.0, 0.0, -0.2);
    cfg.leader.r_antenna_P_m = Vec3(0.0, 0.0, -0.3);
    cfg.planner.ground_d_m = 0.0;
    plant.p = Vec3(7.0, -7.0, -4.5);
    plant.yaw = std::numbers::pi / 2;
  }

  void run(DockingStack& st, airdock::micros_t t_end, airdock::micros_t shift_before_tf = -1) {
    AttitudeSetpoint sp = g_kin(Vec3::Zero(), plant.yaw, cfg.attitude.hover_thrust, cfg.attitude);
    bool send = false;
    while (t < t_end) {
      // Plant (the autopilot holds position by itself until setpoints come).
      if (attached) {
        plant.p = bar(t) + attach_rel;
        plant.v = bar_v(t);
      } else if (send) {
        plant.step(0.005, sp);
      }
      t += 5000;
      ImuSample imu = plant.imu(t, rng);
      const bool outage = t > outage_from && t <= outage_to;
      if (outage) imu.f_B_mps2 += plant.R().transpose() * outage_imu_bias;
      if (attached) {  // hanging on the bar: the accelerometer feels the bar's motion only
        imu.f_B_mps2 = plant.R().transpose() * (-gravity_ned()) + rng.gauss3(0.05);
      }
      st.on_imu(imu);
      const Vec3 b = bar(t);
      if (t % 100'000 == 0) {
        if (!outage) queue.push_back({t + 50'000, 0, plant.fix(t, rng), Vec3::Zero(), t});
        queue.push_back({t + 100'000, 1, GnssFix{},
                         b + Vec3(0, 0, -0.3) + Vec3(0.03, -0.02, 0.01) + rng.gauss3(0.015), t});
      }
      if (t % 35'000 == 0) {
        const double l = cfg.leader.swing_length_m;
        const Vec3 tag_defl = l > 0.0 ? Vec3((l - 0.2) / l * swing_defl) : Vec3::Zero();
        queue.push_back(
            {t + 40'000, 2, GnssFix{}, b + tag_defl + Vec3(0, 0, -0.2) + rng.gauss3(0.01), t});
      }
      while (!queue.empty() && queue.front().t_rx <= t) {
        const Delayed& d = queue.front();
        if (d.kind == 0) st.on_follower_gnss(d.fix, t);
        if (d.kind == 1) st.on_leader_gnss(d.t_cap, d.z, Vec3::Constant(0.015), t);
        if (d.kind == 2) st.on_leader_tag(d.t_cap, d.z, Vec3::Constant(0.01), t);
        queue.pop_front();
      }
      if (t % 20'000 == 0) {
        GateInput g;
        g.t_us = t;
        g.state = gate;
        g.self_test_ok = true;
        g.config_hash_ok = true;
        // Capture geometry: the gate point within the opening across the bar, on the bar's
        // usable length, and at the bar's height (within 3 cm).
        const Vec3 gp = plant.p + plant.R() * cfg.planner.gate.r_gate_B_m;
        const Vec3 rel = gp - (b + swing_defl);
        if (!gate_never_closes && gate == GateState::kArmed && std::abs(rel.x()) < 0.047 &&
            std::abs(rel.y()) < 0.2 && std::abs(rel.z()) < 0.03) {
          gate = GateState::kClosed;
          g.state = gate;
          g.events = kGateEvContact | kGateEvClosed | kGateEvLatchConfirmed;
          attached = !closes_beside_bar;
          attach_rel = plant.p - (b + swing_defl);
          capture_err = rel;
          t_capture_s = airdock::to_seconds(t);
        }
        // The gate's repeated status: the latch switch once closed; the gauge's hanging load
        // when the bar is in the gate and the follower thrusts below its weight.
        const bool closed = gate == GateState::kClosed;
        const bool hang =
            closed && attached && send && sp.thrust_norm < 0.95 * cfg.attitude.hover_thrust;
        latch_run = closed ? latch_run + 1 : 0;
        hang_run = hang ? hang_run + 1 : 0;
        empty_run = closed && !attached ? empty_run + 1 : 0;
        g.latch_frames = latch_run;
        g.hanging_frames = hang_run;
        g.empty_frames = empty_run;
        g.hanging_load = !closed ? HangingLoad::kUnknown
                         : hang  ? HangingLoad::kYes
                                 : HangingLoad::kNo;
        st.on_gate(g);
      }
      if (t % 10'000 == 0) {
        st.on_vehicle(VehicleStatus{t, true, true});
        const StackOutput out = st.step(t);
        if (shift_before_tf >= 0 && !shifted && out.phase == MissionPhase::kApproach &&
            out.diag.have_plan && out.diag.plan.tf_us - t <= shift_before_tf) {
          bar_offset = Vec3(0.05, 0.0, 0.0);  // 5 cm across the bar, late
          shifted = true;
        }
        if (getenv("DBG") && t % 1'000'000 == 0) {
          auto pr = st.leader().predict(t + 5'000'000);
          std::printf(
              "t %.1f phase %s err %s ref %s T %.2f sig5 %.3f %.3f %.3f p %.2f %.2f %.2f truth "
              "%.2f %.2f "
              "%.2f\n",
              airdock::to_seconds(t), to_string(out.phase), to_string(out.diag.last_plan_error),
              to_string(out.diag.last_search.refusal), out.diag.last_search_T_s,
              pr ? std::sqrt(pr->cov_p_m2(0, 0)) : -1.0, pr ? std::sqrt(pr->cov_p_m2(1, 1)) : -1.0,
              pr ? std::sqrt(pr->cov_p_m2(2, 2)) : -1.0, out.diag.p_hat_m.x(), out.diag.p_hat_m.y(),
              out.diag.p_hat_m.z(), plant.p.x(), plant.p.y(), plant.p.z());
        }
        if (t == outage_to) outage_drift_m = (out.diag.p_hat_m - plant.p).norm();
        if (outage_to >= 0 && t > outage_to) {
          after_outage_max_err_m =
              std::max(after_outage_max_err_m, (out.diag.p_hat_m - out.diag.ref.p_m).norm());
          after_outage_max_ref_v = std::max(after_outage_max_ref_v, out.diag.ref.v_mps.norm());
          after_outage_max_u = std::max(after_outage_max_u, out.diag.lqr.u_mps2.head<2>().norm());
        }
        const bool approach_plan = out.diag.have_plan && !out.diag.plan.escape;
        const Vec3 to_tag = b + Vec3(0, 0, -0.2) - plant.p;
        steps.push_back({t, out.phase, out.terminal_rise, approach_plan ? out.diag.plan.tf_us : 0,
                         approach_plan ? out.diag.plan.post_rise_s : 0.0,
                         wrap_pi(std::atan2(to_tag.y(), to_tag.x()) - plant.yaw)});
        send = out.send_setpoint;
        if (send) sp = out.setpoint;
        limits_ok = limits_ok && (!send || (sp.thrust_norm >= cfg.attitude.thrust_min - 1e-12 &&
                                            sp.thrust_norm <= cfg.attitude.thrust_max + 1e-12));
        if (out.gate_command == GateCommand::kArm && gate == GateState::kOpen) {
          gate = GateState::kArmed;
        }
        if (out.gate_command == GateCommand::kDisarmGate && gate == GateState::kArmed) {
          gate = GateState::kOpen;
        }
        // The gate refuses to reopen with the bar in it.
        if (out.gate_command == GateCommand::kReopenEmpty && gate == GateState::kClosed &&
            !attached) {
          gate = GateState::kOpen;
        }
        empty_closes = out.diag.empty_closes;
        EXPECT_NE(out.gate_command, GateCommand::kRelease);
        if (out.phase == MissionPhase::kAbort && !aborted) {
          aborted = true;
          cause = out.diag.cause;
          std::printf("abort at %.2f s: %s (phase before %s)\n", airdock::to_seconds(t),
                      to_string(cause), to_string(max_phase_seen));
        }
        if (aborted) min_alt_after_abort_m = std::min(min_alt_after_abort_m, -plant.p.z());
        disarm = disarm || out.request_disarm;
        if (static_cast<int>(out.phase) > static_cast<int>(max_phase_seen)) {
          max_phase_seen = out.phase;
        }
        if (out.phase == MissionPhase::kDocked) break;
      }
    }
  }
};

TEST(DockingStack, CreateValidatesTheConfiguration) {
  DockingStackConfig bad;
  bad.attitude.hover_thrust = 1.5;
  EXPECT_EQ(DockingStack::create(bad).error(), StackError::kBadConfig);
  DockingStackConfig bad_lqr;
  bad_lqr.lqr.r_acc = 0.0;
  EXPECT_EQ(DockingStack::create(bad_lqr).error(), StackError::kLqrDesign);
  EXPECT_TRUE(DockingStack::create(DockingStackConfig{}));
}

TEST(DockingStack, WholeMissionDocksOnTheZipline) {
  World w;
  auto st = DockingStack::create(w.cfg);
  ASSERT_TRUE(st);
  w.run(*st, 60'000'000);
  std::printf("capture at %.2f s, gate-bar error across %.3f along %.3f vertical %.3f m\n",
              w.t_capture_s, w.capture_err.x(), w.capture_err.y(), w.capture_err.z());
  EXPECT_FALSE(w.aborted) << to_string(w.cause);
  EXPECT_EQ(st->mission().phase, MissionPhase::kDocked);
  EXPECT_TRUE(w.disarm);
  EXPECT_TRUE(w.limits_ok);
  EXPECT_EQ(st->mission().attempt, 1);
}

// The yaw policy (issue 15) in the whole mission: the bar passes the follower, which keeps the
// tag inside the 90-degree view (true bearing within 45 deg of the nose) while observing and
// approaching before the rise; with the policy off it loses it; both dock (the gate aligned).
TEST(DockingStack, YawPolicyKeepsTheTagInViewAndStillDocks) {
  auto in_view_fraction = [](const World& w) {
    int n = 0, in = 0;
    for (const auto& r : w.steps) {
      if (r.phase != MissionPhase::kObserve && !(r.phase == MissionPhase::kApproach && !r.terminal))
        continue;
      ++n;
      if (std::abs(r.tag_bearing_rad) <= std::numbers::pi / 4.0) ++in;
    }
    return n > 0 ? static_cast<double>(in) / n : -1.0;
  };
  World on;
  auto st = DockingStack::create(on.cfg);
  ASSERT_TRUE(st);
  on.run(*st, 60'000'000);
  World off;
  off.cfg.yaw.enabled = false;
  auto st_off = DockingStack::create(off.cfg);
  ASSERT_TRUE(st_off);
  off.run(*st_off, 60'000'000);
  const double f_on = in_view_fraction(on), f_off = in_view_fraction(off);
  std::printf("tag in view (observe + approach): policy %.3f, fixed heading %.3f\n", f_on, f_off);
  EXPECT_GE(f_on, 0.9);  // 0.93: the first second turns from 72 deg off at the rate limit
  EXPECT_LT(f_off, 0.6);
  EXPECT_EQ(st->mission().phase, MissionPhase::kDocked);
  EXPECT_EQ(st_off->mission().phase, MissionPhase::kDocked);
  EXPECT_LT(std::abs(on.capture_err.x()), 0.047);
}

TEST(DockingStack, LateFiveCentimetreUpdateDoesNotAbort) {
  World w;
  auto st = DockingStack::create(w.cfg);
  ASSERT_TRUE(st);
  w.run(*st, 60'000'000, 700'000);
  EXPECT_TRUE(w.shifted);
  std::printf("late shift: capture at %.2f s (attempt %d), across %.3f along %.3f vertical %.3f\n",
              w.t_capture_s, st->mission().attempt, w.capture_err.x(), w.capture_err.y(),
              w.capture_err.z());
  EXPECT_FALSE(w.aborted) << to_string(w.cause);
  // Docked on the first pass, or missed and docked after a go-around: never an abort.
  EXPECT_EQ(st->mission().phase, MissionPhase::kDocked);
  EXPECT_TRUE(w.limits_ok);
}

TEST(DockingStack, LostLeaderAbortsToHold) {
  World w;
  w.cfg.mission.observe_min_us = 10'000'000;  // still observing when the leader goes silent
  auto st = DockingStack::create(w.cfg);
  ASSERT_TRUE(st);
  // Run into the observation, then stop every leader measurement.
  w.run(*st, 4'000'000);
  ASSERT_EQ(st->mission().phase, MissionPhase::kObserve);
  // Feed the follower only. The estimate coasts on its prediction through a dropout burst
  // (up to 2 s in the bench's radio model) and is declared lost only after the coast limit
  // (leader_coast_max_us) plus the mission's timeout, or earlier if its sigma grows too large.
  const airdock::micros_t silent_from = w.t;
  for (int k = 0; k < 600; ++k) {
    w.t += 10'000;
    st->on_imu(w.plant.imu(w.t, w.rng));
    if (w.t % 100'000 == 0) st->on_follower_gnss(w.plant.fix(w.t, w.rng), w.t);
    GateInput g;
    g.t_us = w.t;
    g.state = GateState::kArmed;
    g.self_test_ok = g.config_hash_ok = true;
    st->on_gate(g);
    st->on_vehicle(VehicleStatus{w.t, true, true});
    const StackOutput out = st->step(w.t);
    if (out.phase == MissionPhase::kAbort) {
      EXPECT_GT(w.t - silent_from, 2'000'000) << "no coasting through a 2 s dropout";
      EXPECT_LE(w.t - silent_from,
                w.cfg.leader_coast_max_us + w.cfg.mission.leader_timeout_us + 20'000);
      EXPECT_EQ(out.diag.cause, AbortCause::kLeaderLost);
      EXPECT_EQ(out.control, ControlMode::kHold);
      EXPECT_TRUE(out.send_setpoint);
      return;
    }
  }
  FAIL() << "no abort on a lost leader";
}

// IMU / attitude stream freshness: the IMU stops while observing -> the stack hands over to the
// autopilot's hold within imu_timeout_us (no setpoint from then on, hold mode requested), and
// nothing re-engages when the stream returns: the operator must start again.
TEST(DockingStack, StaleImuHandsOverAndNeverReengages) {
  World w;
  w.cfg.mission.observe_min_us = 10'000'000;  // still observing when the IMU stops
  auto st = DockingStack::create(w.cfg);
  ASSERT_TRUE(st);
  w.run(*st, 4'000'000);
  ASSERT_EQ(st->mission().phase, MissionPhase::kObserve);
  auto tick = [&](bool imu) {
    w.t += 10'000;
    if (imu) st->on_imu(w.plant.imu(w.t, w.rng));
    if (w.t % 100'000 == 0) st->on_follower_gnss(w.plant.fix(w.t, w.rng), w.t);
    GateInput g;
    g.t_us = w.t;
    g.state = GateState::kArmed;
    g.self_test_ok = g.config_hash_ok = true;
    st->on_gate(g);
    st->on_vehicle(VehicleStatus{w.t, true, true, BatteryState::kOk});
    return st->step(w.t);
  };
  const airdock::micros_t stopped = w.t;
  StackOutput out;
  for (int k = 0; k < 100; ++k) {
    out = tick(false);
    if (out.phase == MissionPhase::kAbort) break;
    EXPECT_TRUE(out.send_setpoint);  // within the detection time: still in control
  }
  ASSERT_EQ(out.phase, MissionPhase::kAbort);
  EXPECT_EQ(out.diag.cause, AbortCause::kImuStale);
  EXPECT_GT(w.t - stopped, w.cfg.mission.failsafe.imu_timeout_us - 20'000);
  EXPECT_LE(w.t - stopped, w.cfg.mission.failsafe.imu_timeout_us + 20'000);
  EXPECT_EQ(out.diag.failsafe, FailsafeAction::kHandOver);
  EXPECT_FALSE(out.send_setpoint);
  EXPECT_EQ(out.autopilot_request, AutopilotRequest::kHold);
  EXPECT_TRUE(out.needs_operator_start);
  // The stream comes back, offboard still active: nothing is streamed again.
  for (int k = 0; k < 200; ++k) {
    out = tick(true);
    ASSERT_FALSE(out.send_setpoint) << k;
    ASSERT_TRUE(out.needs_operator_start);
  }
}

TEST(ReferenceShift, AbsorbsJumpsAboveTheThresholdAndReturnsAtTheRate) {
  const Vec3 z = Vec3::Zero();
  ReferenceShift sh;
  sh.absorb(Vec3(0.005, 0, 0), Vec3(0.02, 0, 0), 0.01, 0.05);  // normal corrections: ignored
  EXPECT_EQ(sh.offset(), z);
  EXPECT_EQ(sh.velocity(), z);
  sh.absorb(Vec3(-0.3, 0.4, 0), Vec3(0.0, 0.3, 0.0), 0.01, 0.05);  // 0.5 m and 0.3 m/s
  EXPECT_NEAR(sh.offset().norm(), 0.5, 1e-12);
  EXPECT_NEAR(sh.velocity().norm(), 0.3, 1e-12);
  Vec3 v_prev = sh.velocity();
  double max_speed_after_1s = 0.0;
  int k = 0;
  for (; k < 1000 && (sh.offset().norm() > 0.0 || sh.velocity().norm() > 0.0); ++k) {
    sh.step(0.01, 0.25, 1.0);
    EXPECT_LE((sh.velocity() - v_prev).norm(), 1.0 * 0.01 + 1e-12);  // bounded acceleration
    v_prev = sh.velocity();
    if (k >= 100) max_speed_after_1s = std::max(max_speed_after_1s, sh.velocity().norm());
  }
  EXPECT_EQ(sh.offset(), z);  // back at the hold point
  EXPECT_LT(k, 1000);
  EXPECT_LE(max_speed_after_1s, 0.25 + 1e-9);  // the jump's velocity braked, then at the rate
  sh.absorb(Vec3(1, 0, 0), z, 0.01, 0.05);
  sh.step(0.01, 0.0, 1.0);  // rate 0: off
  EXPECT_EQ(sh.offset(), z);
  sh.absorb(Vec3(NAN, 0, 0), Vec3(0, NAN, 0), 0.01, 0.05);  // never a NaN into the reference
  EXPECT_TRUE(sh.offset().allFinite());
  EXPECT_TRUE(sh.velocity().allFinite());
}

// Re-acquisition without a jump: the own fix is lost for 0.7 s (under the 1 s own-fix timeout)
// while the IMU carries a 0.6 m/s^2 bias, so the estimate drifts; when the fix returns, the hold
// reference follows the corrected estimate and comes back at reacquire_rate_mps. Without the
// shift the position error the LQR sees steps by the whole drift.
TEST(DockingStack, OwnFixReturnMovesTheHoldBackAtABoundedRate) {
  auto run = [](double rate_mps) {
    World w;
    w.cfg.mission.observe_min_us = 20'000'000;  // holding while observing
    w.cfg.reacquire_rate_mps = rate_mps;
    w.outage_from = 4'000'000;
    w.outage_to = 4'700'000;
    w.outage_imu_bias = Vec3(0.6, 0.0, 0.0);
    auto st = DockingStack::create(w.cfg);
    EXPECT_TRUE(st);
    w.run(*st, 8'000'000);
    EXPECT_EQ(st->mission().phase, MissionPhase::kObserve) << to_string(w.cause);
    return w;
  };
  const World off = run(0.0);
  const World on = run(0.25);
  std::printf(
      "drift %.3f m; after: |p_hat - ref| off %.3f on %.3f m, |u| off %.2f on %.2f m/s^2, ref "
      "speed on %.3f m/s\n",
      on.outage_drift_m, off.after_outage_max_err_m, on.after_outage_max_err_m,
      off.after_outage_max_u, on.after_outage_max_u, on.after_outage_max_ref_v);
  ASSERT_GT(on.outage_drift_m, 0.1);           // the outage did build an error worth re-acquiring
  EXPECT_GT(off.after_outage_max_err_m, 0.2);  // without the shift: the jump
  // With it the jump itself is absorbed (the remaining error is the lag behind a reference that
  // brakes the dead-reckoned velocity at reacquire_acc_mps2) and the command is under half.
  EXPECT_LT(on.after_outage_max_err_m, 0.1);
  EXPECT_LT(on.after_outage_max_u, 0.5 * off.after_outage_max_u);
  EXPECT_LE(on.after_outage_max_ref_v, 0.6 * 0.7 + 0.05);
}

// A gate that reports CLOSED and the latch with the bar not in it (closed beside the bar): the
// hang check pulls, the follower sinks with no hanging load, the close is recognised as empty,
// the gate reopened, the mission goes around and re-arms; never a ramp-down, never a disarm,
// no open-loop sink (the check's 0.12 m and the escape's drop only).
TEST(DockingStack, GateClosedBesideTheBarIsRecognisedAndGoneAround) {
  World w;
  w.closes_beside_bar = true;
  w.cfg.mission.max_attempts = 2;
  auto st = DockingStack::create(w.cfg);
  ASSERT_TRUE(st);
  w.run(*st, 40'000'000);
  EXPECT_GE(w.empty_closes, 1);
  EXPECT_FALSE(w.disarm);
  EXPECT_NE(w.max_phase_seen, MissionPhase::kDocked);
  for (const auto& r : w.steps) ASSERT_NE(r.phase, MissionPhase::kRampDown);
  // After the go-around the reopened gate is armed again for the next attempt.
  bool missed = false, rearmed = false;
  for (const auto& r : w.steps) {
    missed = missed || r.phase == MissionPhase::kMissed;
    rearmed = rearmed || (missed && r.phase == MissionPhase::kArmGate);
  }
  EXPECT_TRUE(rearmed);
  ASSERT_TRUE(w.aborted);
  const StackOutput out = st->step(w.t);
  EXPECT_TRUE(out.send_setpoint);
  std::printf("lowest altitude after the abort %.2f m (start 4.5 m)\n", w.min_alt_after_abort_m);
  EXPECT_GT(w.min_alt_after_abort_m, 4.5 - 0.6);  // no open-loop sink
}

// The gate's terminal-rise flag: on only while an approach is tracked, from the nominal start
// of the straight rise (tf - terminal_rise_s), off terminal_flag_lead_us before the mission
// declares the miss (core::miss_deadline: without a contact the rise's end = tf + post-rise, +
// the miss margin), never during the go-around; the miss itself comes only after the rise's
// bounded overshoot.
TEST(DockingStack, TerminalRiseFlagCoversTheRiseAndEndsBeforeTheGoAround) {
  World w;
  w.gate_never_closes = true;
  w.cfg.mission.max_attempts = 1;
  auto st = DockingStack::create(w.cfg);
  ASSERT_TRUE(st);
  w.run(*st, 40'000'000);
  ASSERT_GE(st->mission().attempt, 1);
  bool seen_on = false;
  airdock::micros_t first_on = -1, last_on = -1, missed_at = -1, tf = 0;
  double post = 0.0;
  for (const auto& r : w.steps) {
    if (r.terminal) {
      EXPECT_EQ(r.phase, MissionPhase::kApproach) << airdock::to_seconds(r.t);
      if (!seen_on) first_on = r.t;
      seen_on = true;
      last_on = r.t;
      tf = r.tf_us;
      post = r.post_rise_s;
    }
    if (missed_at < 0 && seen_on && r.phase != MissionPhase::kApproach) missed_at = r.t;
  }
  ASSERT_TRUE(seen_on);
  ASSERT_GT(missed_at, 0);
  EXPECT_GT(post, 0.0);
  EXPECT_GE(first_on, tf - airdock::from_seconds(w.cfg.planner.terminal_rise_s));
  EXPECT_LE(first_on, tf - airdock::from_seconds(w.cfg.planner.terminal_rise_s) + 10'000);
  // Miss after tf + overshoot + margin (no contact); the flag went off the lead before it.
  EXPECT_GT(missed_at, tf + airdock::from_seconds(post) + w.cfg.mission.miss_margin_us);
  EXPECT_LE(last_on, missed_at - w.cfg.terminal_flag_lead_us);
  EXPECT_GE(last_on, missed_at - w.cfg.terminal_flag_lead_us - 20'000);
}

// A tag is placed in the world with the vehicle's own pose at its capture: before the own EKF
// has a position (or for a frame captured before it had one) that pose is meaningless, and one
// such sample used to initialise the leader filter metres off (the bench's first frames).
TEST(DockingStack, TagBeforeTheOwnEstimateIsRejected) {
  DockingStack st;
  const Vec3 tag(8.5, 0.0, -3.35);
  EXPECT_EQ(st.on_leader_tag(10'000, tag, Vec3::Constant(0.01), 50'000),
            FusionStatus::kRejectBadInput);
  EXPECT_FALSE(st.leader_filter().initialised());
  GnssFix f;
  f.t_capture_us = 100'000;
  f.p_m = Vec3(8.5, 5.0, -2.0);
  ASSERT_EQ(st.on_follower_gnss(f, 200'000), EkfUpdate::kFused);  // initialises the EKF
  // Captured before the estimate existed (the frame's latency overlaps the first fix).
  EXPECT_EQ(st.on_leader_tag(180'000, tag, Vec3::Constant(0.01), 220'000),
            FusionStatus::kRejectBadInput);
  EXPECT_FALSE(st.leader_filter().initialised());
  EXPECT_TRUE(is_fused(st.on_leader_tag(210'000, tag, Vec3::Constant(0.01), 250'000)));
  EXPECT_TRUE(st.leader_filter().initialised());
}

// Issue 13: the paper's estimator fits the bar from antenna fixes and tag positions moved there
// with the platform's lever arms (before, it fitted a blend of points 0.2-0.65 m above it).
TEST(DockingStack, PaperEstimatorGetsTheLeverArms) {
  for (const bool arms : {true, false}) {
    DockingStackConfig c;
    c.use_paper_leader = true;
    c.paper_lever_arms = arms;
    c.bar_yaw_rad = 0.3;
    c.leader.r_antenna_P_m = Vec3(0.0, 0.0, -0.65);
    c.leader.r_marker_P_m = Vec3(0.05, 0.0, -0.2);
    DockingStack st(c);
    GnssFix f;
    f.t_capture_us = 100'000;
    f.p_m = Vec3(8.5, 5.0, -2.0);
    ASSERT_EQ(st.on_follower_gnss(f, 200'000), EkfUpdate::kFused);
    const Vec3 bar(8.5, 0.0, -3.15);
    const Vec3 marker = bar + rot_z(0.3) * c.leader.r_marker_P_m;
    const Vec3 antenna = bar + rot_z(0.3) * c.leader.r_antenna_P_m;
    for (int k = 0; k < 40; ++k) {
      const airdock::micros_t t = 300'000 + k * 100'000;
      st.on_leader_gnss(t, antenna, Vec3::Constant(0.01), t + 50'000);
      st.on_leader_tag(t + 30'000, marker, Vec3::Constant(0.02), t + 70'000);
    }
    const auto p = st.leader().predict(4'500'000);
    ASSERT_TRUE(p.has_value());
    if (arms) {
      EXPECT_LT((p->p_m - bar).norm(), 0.01) << p->p_m.transpose();
    } else {
      EXPECT_GT((p->p_m - bar).norm(), 0.15) << p->p_m.transpose();
    }
  }
}

TEST(DockingStack, BadInputsAreRejected) {
  DockingStack st;
  EXPECT_EQ(st.on_leader_tag(0, Vec3(std::nan(""), 0, 0), Vec3::Constant(0.01), 0),
            FusionStatus::kRejectBadInput);
  GnssFix f;
  f.p_m.x() = std::nan("");
  EXPECT_EQ(st.on_follower_gnss(f, 0), EkfUpdate::kRejectBadInput);
  ImuSample imu;
  imu.f_B_mps2.x() = std::nan("");
  st.on_imu(imu);
  const StackOutput out = st.step(0);
  EXPECT_FALSE(out.send_setpoint);  // nothing initialised, pilot not handed over
  EXPECT_EQ(out.phase, MissionPhase::kPreflight);
}

// The wind prior end to end: the follower in a 5 m/s wind from the north (its drag in the
// air-relative velocity, as the bench vehicle's), the bar 4.9 cm downwind (south) of its
// antenna, the leader GNSS with its 3 cm / -2 cm offset. At the end of the observation the
// stack's wind estimate (from its own disturbance estimate) is near the true wind, and the leader
// filter's deflection is near l F / (m g) only with the prior: without it the static GNSS-vision
// difference leaves the deflection to the priors' split. Both leave the observation for the
// approach (the docking itself in this wind is not asserted: the mini world's point-mass plant and
// gate check are too crude for a 5 m/s dock; the bench measures that, docs/results/core.md).
struct WindRun {
  Vec3 wind = Vec3::Zero();
  double defl_x_m = 0.0;
  double d_true_x_m = 0.0;
};
WindRun wind_observation(bool prior) {
  World w;
  w.cfg.leader.swing_length_m = 0.5;
  w.cfg.wind.enabled = prior;
  w.cfg.wind.platform_mass_kg = 0.8;
  w.cfg.wind.platform_cda_m2 = 0.05;
  w.cfg.wind.follower_rotor_drag_per_s = 0.35;
  w.cfg.wind.follower_body_drag_per_m = 0.0153;
  w.cfg.mission.observe_min_us = 4'000'000;
  w.plant.air_mps = Vec3(-5.0, 0.0, 0.0);  // from the north, blowing south
  w.plant.drag_lin_per_s = 0.35;
  w.plant.drag_quad_per_m = 0.0153;
  // The platform (moving east at 0.5 m/s) in that wind: F / m = rho CdA |w - v| (w - v) / (2 m).
  const Vec3 vr = w.plant.air_mps - w.bar_v(0);
  const Vec3 u = 0.5 * 1.225 * 0.05 / 0.8 * vr.norm() * Vec3(vr.x(), vr.y(), 0.0);
  w.swing_defl = 0.5 * u / kGravity_mps2;
  WindRun r;
  r.d_true_x_m = w.swing_defl.x();
  auto st = DockingStack::create(w.cfg);
  EXPECT_TRUE(st.has_value());
  if (!st) return r;
  while (w.max_phase_seen < MissionPhase::kApproach && w.t < 20'000'000) {
    w.run(*st, w.t + 100'000);
  }
  // The tilt into the wind is also in the planner's body keep-out: with a level disc there the
  // tilted terminal target made every horizon that met the covariance bound infeasible and the
  // observation never ended (fixed in Planner::min_keepout).
  EXPECT_EQ(w.max_phase_seen, MissionPhase::kApproach);
  r.wind = st->wind_prior().valid() ? st->wind_prior().wind_mps() : Vec3::Zero();
  r.defl_x_m = st->leader_filter().deflection_m().x();
  std::printf("wind prior %s at %.1f s: wind (%.2f, %.2f) m/s, deflection x %.4f m (true %.4f)\n",
              prior ? "on" : "off", airdock::to_seconds(w.t), r.wind.x(), r.wind.y(), r.defl_x_m,
              r.d_true_x_m);
  return r;
}

TEST(DockingStack, WindPriorEstimatesTheWindAndTheDeflection) {
  const WindRun off = wind_observation(false);
  const WindRun on = wind_observation(true);
  EXPECT_NEAR(on.d_true_x_m, -0.049, 0.001);
  EXPECT_NEAR(on.wind.x(), -5.0, 0.75);  // the follower's own estimate of the air, NED
  EXPECT_NEAR(on.wind.y(), 0.0, 0.75);
  EXPECT_LT(std::abs(on.defl_x_m - on.d_true_x_m), 0.012);
  EXPECT_GT(std::abs(off.defl_x_m - off.d_true_x_m), 0.025);
}

}  // namespace
}  // namespace airdock::core

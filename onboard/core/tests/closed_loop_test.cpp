// SPDX-License-Identifier: MIT
// Closed loop on a minimal plant (0.15 s attitude lag, constant wind, thrust-map error):
// EKF (IMU 200 Hz, RTK 10 Hz with 50 ms latency) + LQR + disturbance estimate + g_kin.
// Hold: the error settles with no steady offset. Approach: a late 5 cm target update near
// T_f is absorbed (blended / frozen), never aborts the plan, never exceeds the limits.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>

#include "airdock/core/attitude.hpp"
#include "airdock/core/follower_ekf.hpp"
#include "airdock/core/lqr.hpp"
#include "airdock/core/planner.hpp"
#include "mini_plant.hpp"

namespace airdock::core {
namespace {

class ConstantVelocityBar final : public LeaderPredictor {
 public:
  Vec3 p0{6.0, -3.0, -6.0};
  Vec3 v{0.0, 0.5, 0.0};
  Vec3 offset = Vec3::Zero();
  Expected<LeaderPrediction, PredictError> predict(airdock::micros_t t_us) const override {
    LeaderPrediction p;
    p.t_us = t_us;
    p.p_m = p0 + offset + v * airdock::to_seconds(t_us);
    p.v_mps = v;
    p.cov_p_m2 = Mat3::Identity() * 1e-4;
    return p;
  }
};

struct Loop {
  test::Rng rng{21};
  test::MiniPlant plant;
  FollowerEkf ekf;
  LqrController lqr = *LqrController::create(LqrConfig{});
  AttitudeConfig att;
  AttitudeSetpoint sp = g_kin(Vec3::Zero(), 0.0, att.hover_thrust, att);
  std::deque<GnssFix> pending;
  airdock::micros_t t = 0;
  double max_tilt = 0.0;
  bool limits_ok = true;

  Loop() { ekf.initialise(0, plant.p, plant.v, 0.0); }

  // One 10 ms control period: 2 IMU samples (200 Hz), RTK at 10 Hz, control at 100 Hz.
  LqrOutput tick(const RefState& ref) {
    for (int i = 0; i < 2; ++i) {
      plant.step(0.005, sp);
      t += 5000;
      const ImuSample imu = plant.imu(t, rng);
      ekf.predict(imu);
      ekf.update_disturbance(
          t, thrust_to_specific_force(ekf.R_W_B(), sp.thrust_norm, att.hover_thrust));
      if (t % 100'000 == 0) pending.push_back(plant.fix(t, rng));
      while (!pending.empty() && pending.front().t_capture_us + 50'000 <= t) {
        ekf.update_gnss(pending.front(), t);
        pending.pop_front();
      }
    }
    const LqrOutput u = lqr.compute(ekf.p_m(), ekf.v_mps(), ref, ekf.disturbance_mps2());
    sp = g_kin(u.u_mps2, ref.yaw_rad, att.hover_thrust, att);
    limits_ok = limits_ok && sp.thrust_norm >= att.thrust_min && sp.thrust_norm <= att.thrust_max;
    const double tilt = std::acos(std::clamp((sp.q_W_B * Vec3(0, 0, 1)).z(), -1.0, 1.0));
    max_tilt = std::max(max_tilt, tilt);
    return u;
  }
};

TEST(ClosedLoop, HoldWithWindAndAttitudeLagHasNoSteadyOffset) {
  Loop L;
  L.plant.p = Vec3(1.0, -0.5, -5.0);  // starts 1.1 m away from the hold point
  L.ekf.initialise(0, L.plant.p, Vec3::Zero(), 0.0);
  RefState ref;
  ref.p_m = Vec3(0.0, 0.0, -5.5);
  Vec3 mean_err = Vec3::Zero();
  double max_err_late = 0.0;
  for (int k = 0; k < 2000; ++k) {  // 20 s
    L.tick(ref);
    if (k >= 1500) {
      const Vec3 e = L.plant.p - ref.p_m;
      mean_err += e / 500.0;
      max_err_late = std::max(max_err_late, e.norm());
    }
  }
  // The disturbance estimate took the wind and the thrust-map error.
  // The disturbance estimate took the wind and (vertically) the thrust-map error: at thrust T
  // the model expects g T / T_hover_cfg, the plant gives g T / T_hover_true.
  const double T = L.sp.thrust_norm;
  const double d_z = L.plant.wind_mps2.z() - kGravity_mps2 * T / L.plant.true_hover +
                     kGravity_mps2 * T / L.att.hover_thrust;
  const Vec3 d_true(L.plant.wind_mps2.x(), L.plant.wind_mps2.y(), d_z);
  EXPECT_LT((L.ekf.disturbance_mps2() - d_true).norm(), 0.1) << L.ekf.disturbance_mps2();
  EXPECT_LT(mean_err.norm(), 0.01) << mean_err.transpose();
  EXPECT_LT(max_err_late, 0.03);
  EXPECT_TRUE(L.limits_ok);
  EXPECT_LE(L.max_tilt, L.att.tilt_max_rad + 1e-9);
}

TEST(ClosedLoop, ApproachAbsorbsALateTargetUpdate) {
  Loop L;
  L.plant.p = Vec3(4.0, -4.0, -4.5);
  L.ekf.initialise(0, L.plant.p, Vec3::Zero(), 0.0);
  PlannerConfig pc;
  Planner pl(pc);
  pl.set_bar_yaw(std::numbers::pi / 2);
  ConstantVelocityBar bar;
  RefState from;
  from.p_m = L.plant.p;
  const airdock::micros_t tf = 8'000'000;
  ASSERT_TRUE(pl.start_approach(0, tf, from, bar));
  int kept_last = 0;
  int frozen = 0;
  int blended = 0;
  bool always_valid = true;
  double max_u = 0.0;
  Vec3 err_at_tf = Vec3::Zero();
  while (L.t < tf) {
    if (L.t == tf - 600'000) bar.offset = Vec3(0.05, 0.0, 0.0);  // late 5 cm correction
    if (L.t % 100'000 == 0 && L.t > 0) {
      const ReplanStatus s = pl.replan(L.t, bar);
      kept_last += s == ReplanStatus::kKeptLast;
      frozen += s == ReplanStatus::kFrozen;
      blended += s == ReplanStatus::kBlended;
    }
    always_valid = always_valid && pl.current().valid(L.t);
    const RefState ref = pl.current().sample(L.t);
    const LqrOutput u = L.tick(ref);
    max_u = std::max(max_u, u.u_mps2.norm());
    if (L.t == tf) err_at_tf = L.plant.p - pl.current().prim.pos(pl.current().prim.T_s);
  }
  EXPECT_EQ(kept_last, 0);
  EXPECT_GT(blended, 0);
  EXPECT_GT(frozen, 0);
  EXPECT_TRUE(always_valid);
  EXPECT_TRUE(L.limits_ok);
  EXPECT_LT(max_u, 6.0);
  // Where the gate point ends vs the bar's true (shifted) position: the part of the 5 cm that
  // arrived before the freeze is flown; tracking error of the CoM vs its reference < 5 cm.
  EXPECT_LT(err_at_tf.norm(), 0.05) << err_at_tf.transpose();
  const Vec3 gate = pl.current().p_gate_f_m;
  const Vec3 truth = bar.predict(tf)->p_m;
  EXPECT_LT((gate - truth).norm(), 0.05);
}

}  // namespace
}  // namespace airdock::core

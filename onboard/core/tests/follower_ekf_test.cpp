// SPDX-License-Identifier: MIT
// FollowerEkf: NEES consistency over many seeds with delayed RTK fixes, latency compensation,
// heading update, disturbance estimate, input rejection.
#include "airdock/core/follower_ekf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <deque>

#include "test_util.hpp"

namespace airdock::core {
namespace {

struct Truth {
  // Smooth manoeuvres: sinusoidal accelerations, yaw swinging.
  Vec3 pos(double t) const {
    return {2.0 * std::sin(0.4 * t), 1.5 * std::cos(0.3 * t) - 1.5, -5.0 + 0.3 * std::sin(0.7 * t)};
  }
  Vec3 vel(double t) const {
    return {0.8 * std::cos(0.4 * t), -0.45 * std::sin(0.3 * t), 0.21 * std::cos(0.7 * t)};
  }
  Vec3 acc(double t) const {
    return {-0.32 * std::sin(0.4 * t), -0.135 * std::cos(0.3 * t), -0.147 * std::sin(0.7 * t)};
  }
  double yaw(double t) const { return 0.3 * std::sin(0.5 * t); }
  double yaw_rate(double t) const { return 0.15 * std::cos(0.5 * t); }
};

struct RunResult {
  double nees = 0.0;
  double pos_err = 0.0;
  int fixes = 0;
  int rejected = 0;
};

RunResult run(std::uint32_t seed, airdock::micros_t gps_latency_us, bool init_error = true) {
  test::Rng rng(seed);
  FollowerEkfConfig cfg;
  FollowerEkf ekf(cfg);
  Truth tr;
  const double rate = 200.0;
  const double sa = cfg.acc_noise_mps2_rthz * std::sqrt(rate);
  const double sg = cfg.gyro_noise_rps_rthz * std::sqrt(rate);
  const Vec3 p0 = tr.pos(0) + (init_error ? rng.gauss3(cfg.init_sigma_p_m) : Vec3::Zero());
  const Vec3 v0 = tr.vel(0) + (init_error ? rng.gauss3(cfg.init_sigma_v_mps) : Vec3::Zero());
  const double y0 = tr.yaw(0) + (init_error ? rng.gauss(cfg.init_sigma_psi_rad) : 0.0);
  ekf.initialise(0, p0, v0, y0);
  RunResult res;
  std::deque<GnssFix> pending;
  const int n = static_cast<int>(20.0 * rate);
  for (int k = 1; k <= n; ++k) {
    const airdock::micros_t t = k * 5000;
    const double ts = airdock::to_seconds(t);
    // IMU sample over the last interval (midpoint truth): f_B = R^T (a - g) + noise.
    const double tm = ts - 0.0025;
    ImuSample imu;
    imu.t_us = t;
    const Mat3 R = rot_z(tr.yaw(tm));
    imu.f_B_mps2 = R.transpose() * (tr.acc(tm) - gravity_ned()) + rng.gauss3(sa);
    imu.omega_B_rps = Vec3(0, 0, tr.yaw_rate(tm) + rng.gauss(sg));
    imu.q_W_B = Quat(R);  // roll and pitch are what the EKF takes from it (level here)
    ekf.predict(imu);
    if (k % 10 == 0) {  // the autopilot's heading at 20 Hz (sigma 0.05 rad), as the stack does
      ekf.update_heading(t, tr.yaw(ts) + rng.gauss(0.05), 0.05, t);
    }
    if (k % 20 == 0) {  // 10 Hz RTK, captured now, delivered after the latency
      GnssFix fix;
      fix.t_capture_us = t;
      fix.p_m = tr.pos(ts) + rng.gauss3(0.02);
      fix.v_mps = tr.vel(ts) + rng.gauss3(0.05);
      pending.push_back(fix);
    }
    while (!pending.empty() && pending.front().t_capture_us + gps_latency_us <= t) {
      const EkfUpdate u = ekf.update_gnss(pending.front(), t);
      ++res.fixes;
      res.rejected += u != EkfUpdate::kFused;
      pending.pop_front();
    }
  }
  const double te = airdock::to_seconds(ekf.time_us());
  FollowerEkf::StateVec e;
  e.head<3>() = ekf.p_m() - tr.pos(te);
  e.segment<3>(3) = ekf.v_mps() - tr.vel(te);
  e(6) = wrap_pi(ekf.yaw_rad() - tr.yaw(te));
  res.nees = e.dot(ekf.P().ldlt().solve(e));
  res.pos_err = e.head<3>().norm();
  return res;
}

TEST(FollowerEkf, ConsistentOverManySeedsWithDelayedFixes) {
  const int runs = 60;
  double nees = 0.0;
  double err = 0.0;
  int fixes = 0;
  int rejected = 0;
  for (int r = 0; r < runs; ++r) {
    const RunResult rr = run(static_cast<std::uint32_t>(200 + r), 60'000);
    nees += rr.nees;
    err += rr.pos_err;
    fixes += rr.fixes;
    rejected += rr.rejected;
  }
  nees /= runs;
  err /= runs;
  std::printf("mean NEES %.2f (7 dof), mean |p error| %.4f m, rejected %d of %d fixes\n", nees, err,
              rejected, fixes);
  // A 99.9 % gate on a consistent filter rejects about 0.1 % of the fixes.
  EXPECT_LT(rejected, fixes / 200);
  // 7 dof; the mean of 60 chi-square(7) draws is within [5.4, 8.8] with 99 % probability
  // (the delayed update is exact only without process noise between capture and fusion).
  EXPECT_GT(nees, 7.0 * 0.65);
  EXPECT_LT(nees, 7.0 * 1.35);
  EXPECT_LT(err, 0.03);
}

TEST(FollowerEkf, LatencyCompensationMatchesOnTimeFusion) {
  double err_on_time = 0.0;
  double err_late = 0.0;
  for (int r = 0; r < 20; ++r) {
    err_on_time += run(static_cast<std::uint32_t>(900 + r), 0, false).pos_err;
    err_late += run(static_cast<std::uint32_t>(900 + r), 150'000, false).pos_err;
  }
  // Same noise draws: 150 ms latency costs little once compensated.
  EXPECT_LT(err_late, 1.5 * err_on_time + 0.01 * 20);
}

TEST(FollowerEkf, HeadingUpdateAndRejections) {
  FollowerEkf ekf;
  GnssFix fix;
  EXPECT_EQ(ekf.update_gnss(fix, 0), EkfUpdate::kNotInitialised);
  ekf.initialise(1'000'000, Vec3(0, 0, -5), Vec3::Zero(), 0.2);
  ImuSample imu;
  for (int k = 1; k <= 100; ++k) {
    imu.t_us = 1'000'000 + k * 5000;
    ekf.predict(imu);
  }
  const airdock::micros_t now = ekf.time_us();
  EXPECT_EQ(ekf.update_heading(now - 10'000, 0.0, 0.02, now), EkfUpdate::kFused);
  EXPECT_LT(std::abs(ekf.yaw_rad()), 0.05);
  fix.t_capture_us = now + 100'000;
  fix.p_m = Vec3(0, 0, -5);
  EXPECT_EQ(ekf.update_gnss(fix, now), EkfUpdate::kRejectTooNew);
  fix.t_capture_us = now - 2'000'000;
  EXPECT_EQ(ekf.update_gnss(fix, now), EkfUpdate::kRejectTooOld);
  fix.t_capture_us = now;
  fix.p_m = Vec3(50, 0, -5);
  EXPECT_EQ(ekf.update_gnss(fix, now), EkfUpdate::kRejectNis);
  fix.p_m = Vec3(std::nan(""), 0, 0);
  EXPECT_EQ(ekf.update_gnss(fix, now), EkfUpdate::kRejectBadInput);
  // A NaN IMU sample is ignored, a gap re-times without propagating.
  ImuSample bad = imu;
  bad.t_us = now + 5000;
  bad.f_B_mps2.x() = std::nan("");
  ekf.predict(bad);
  EXPECT_EQ(ekf.time_us(), now);
  imu.t_us = now + 1'000'000;
  ekf.predict(imu);
  EXPECT_EQ(ekf.imu_gaps(), 1u);
  EXPECT_TRUE(ekf.x().allFinite());
}

TEST(FollowerEkf, DisturbanceEstimateConvergesToTheWind) {
  // The residual accelerates the vehicle without bound here (no controller), which no drag law
  // explains: this case tests the random-walk part alone.
  FollowerEkfConfig cfg;
  cfg.dist_drag_model = false;
  FollowerEkf ekf(cfg);
  ekf.initialise(0, Vec3(0, 0, -5), Vec3::Zero(), 0.0);
  test::Rng rng(5);
  const Vec3 wind(0.0, 0.6, -0.2);  // m/s^2 not explained by the thrust model
  const Vec3 f_model(0, 0, -kGravity_mps2);
  Vec3 mean = Vec3::Zero();
  for (int k = 1; k <= 4000; ++k) {
    ImuSample imu;
    imu.t_us = k * 5000;
    imu.f_B_mps2 = f_model + wind + rng.gauss3(0.5);  // level, yaw 0: body = world
    ekf.predict(imu);
    ekf.update_disturbance(imu.t_us, f_model);
    if (k > 1000) mean += ekf.disturbance_mps2() / 3000.0;
  }
  EXPECT_LT((mean - wind).norm(), 0.05);
  EXPECT_LT((ekf.disturbance_mps2() - wind).norm(), 0.2);
  ekf.reset_disturbance();
  EXPECT_EQ(ekf.disturbance_mps2().norm(), 0.0);
}

// Rotor drag: flying back and forth (v = 2 sin t m/s along north) in a 0.3 m/s^2 wind with a
// drag of 0.4 /s, the residual is 0.3 - 0.4 v. The drag model learns k and follows the
// velocity at once; the random walk alone lags it (the bench's tracking error ~0.035 s^2 x a).
TEST(FollowerEkf, DragModelFollowsTheVelocity) {
  const double k_true = 0.4, wind = 0.3;
  auto run = [&](bool drag_model, double& k_out) {
    FollowerEkfConfig cfg;
    cfg.dist_drag_model = drag_model;
    FollowerEkf ekf(cfg);
    ekf.initialise(0, Vec3(0, 0, -5), Vec3::Zero(), 0.0);
    test::Rng rng(21);
    double se = 0.0;
    int n = 0;
    for (int k = 1; k <= 6000; ++k) {  // 30 s at 200 Hz
      const double t = k * 0.005;
      const double v = 2.0 * std::sin(t), a = 2.0 * std::cos(t);
      ImuSample imu;
      imu.t_us = k * 5000;
      imu.f_B_mps2 = Vec3(a, 0.0, -kGravity_mps2) + rng.gauss3(0.3);  // level, yaw 0
      ekf.predict(imu);
      const Vec3 f_model(a - (wind - k_true * v), 0.0, -kGravity_mps2);  // the thrust's share
      ekf.update_disturbance(imu.t_us, f_model);
      if (t > 20.0) {
        const double e = ekf.disturbance_mps2().x() - (wind - k_true * ekf.v_mps().x());
        se += e * e;
        ++n;
      }
    }
    k_out = ekf.drag_per_s();
    ekf.reset_disturbance();  // the wind restarts, the vehicle's drag coefficient is kept
    EXPECT_NEAR(ekf.drag_per_s(), k_out, 1e-12);
    return std::sqrt(se / n);
  };
  double k_drag = 0.0, k_rw = 0.0;
  const double rms_drag = run(true, k_drag);
  const double rms_rw = run(false, k_rw);
  std::printf("disturbance rms error: drag model %.3f (k %.3f /s), random walk only %.3f m/s^2\n",
              rms_drag, k_drag, rms_rw);
  EXPECT_NEAR(k_drag, k_true, 0.05);
  EXPECT_LT(rms_drag, 0.08);
  EXPECT_LT(rms_drag, 0.5 * rms_rw);
}

}  // namespace
}  // namespace airdock::core

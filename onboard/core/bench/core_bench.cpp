// SPDX-License-Identifier: MIT
// Google Benchmarks of the onboard core's hot paths (figures in docs/results/core.md).
// The primitive cases follow the published measurement of the reference implementation
// (shared/reference/measured-baselines.md §1): 4096 pre-generated random cases, docking case
// (position + velocity fixed, acceleration free), limits f 5..30 m/s^2, 20 rad/s, 0.02 s,
// floor plane through the origin; written in NED (up = -d).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "airdock/core/attitude.hpp"
#include "airdock/core/feasibility.hpp"
#include "airdock/core/follower_ekf.hpp"
#include "airdock/core/leader_filter.hpp"
#include "airdock/core/lqr.hpp"
#include "airdock/core/min_jerk.hpp"
#include "airdock/core/planner.hpp"

namespace ac = airdock::core;
using ac::Vec3;

namespace {

struct Case {
  Vec3 p0, v0, a0, pf, vf, af;
  double T;
};

const std::vector<Case>& cases() {
  static const std::vector<Case> cs = [] {
    std::mt19937 g(12345);
    auto u = [&](double lo, double hi) {
      return std::uniform_real_distribution<double>(lo, hi)(g);
    };
    std::vector<Case> v(4096);
    for (Case& c : v) {
      c.p0 = Vec3(u(-5, 5), u(-5, 5), -u(0.5, 5));
      c.v0 = Vec3(u(-2, 2), u(-2, 2), u(-1, 1));
      c.a0 = Vec3(u(-2, 2), u(-2, 2), u(-2, 2));
      c.pf = Vec3(u(-5, 5), u(-5, 5), -u(0.1, 3));
      c.vf = Vec3(u(-2, 2), u(-2, 2), u(-0.5, 0.5));
      c.af = Vec3(u(-1, 1), u(-1, 1), u(-1, 1));
      c.T = u(1, 10);
    }
    return v;
  }();
  return cs;
}

ac::InputLimits ref_limits() {
  ac::InputLimits l;
  l.f_min_mps2 = 5;
  l.f_max_mps2 = 30;
  l.omega_max_rps = 20;
  l.min_section_s = 0.02;
  l.margin = 0.0;
  return l;
}

const ac::HalfPlane kFloor{Vec3::Zero(), Vec3(0, 0, -1)};  // altitude >= 0

void BM_GenerateFreeAcc(benchmark::State& st) {
  const auto& cs = cases();
  std::size_t i = 0;
  for (auto _ : st) {
    const Case& c = cs[i++ & 4095];
    auto p = ac::min_jerk_free_acc(c.p0, c.v0, c.a0, c.pf, c.vf, c.T);
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_GenerateFreeAcc);

void BM_GenerateFull(benchmark::State& st) {
  const auto& cs = cases();
  std::size_t i = 0;
  for (auto _ : st) {
    const Case& c = cs[i++ & 4095];
    auto p = ac::min_jerk_full(c.p0, c.v0, c.a0, c.pf, c.vf, c.af, c.T);
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_GenerateFull);

std::vector<ac::Primitive3> prims() {
  std::vector<ac::Primitive3> v;
  for (const Case& c : cases())
    v.push_back(*ac::min_jerk_free_acc(c.p0, c.v0, c.a0, c.pf, c.vf, c.T));
  return v;
}

void BM_InputCheck(benchmark::State& st) {
  const auto ps = prims();
  const ac::InputLimits lim = ref_limits();
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(ac::check_input(ps[i++ & 4095], lim));
}
BENCHMARK(BM_InputCheck);

void BM_PlaneCheck(benchmark::State& st) {
  const auto ps = prims();
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(ac::check_half_plane(ps[i++ & 4095], kFloor));
}
BENCHMARK(BM_PlaneCheck);

// The trio of the reference measurement: generation + input check + plane check (the plane
// check only if the input check passed).
void BM_Trio(benchmark::State& st) {
  const auto& cs = cases();
  const ac::InputLimits lim = ref_limits();
  std::size_t i = 0;
  std::int64_t feasible = 0;
  for (auto _ : st) {
    const Case& c = cs[i++ & 4095];
    auto p = ac::min_jerk_free_acc(c.p0, c.v0, c.a0, c.pf, c.vf, c.T);
    if (ac::is_feasible(ac::check_input(*p, lim))) {
      feasible += ac::is_feasible(ac::check_half_plane(*p, kFloor));
    }
    benchmark::DoNotOptimize(feasible);
  }
  st.counters["feasible_frac"] =
      benchmark::Counter(static_cast<double>(feasible) / static_cast<double>(st.iterations()));
}
BENCHMARK(BM_Trio);

// A leader filter that has observed a zipline bar for 5 s (GNSS 10 Hz, tag 30 Hz).
ac::LeaderFilter observed_leader(airdock::micros_t& t_end) {
  ac::LeaderFilter f;
  std::mt19937 g(7);
  std::normal_distribution<double> n(0.0, 0.01);
  airdock::micros_t t = 0;
  for (int k = 0; k < 150; ++k) {
    t = k * 33'333;
    const double s = airdock::to_seconds(t);
    const Vec3 bar(10.0, -6.0 + 0.5 * s, -6.0);
    f.fuse_vision(t, bar + Vec3(0, 0, -0.2) + Vec3(n(g), n(g), n(g)), Vec3::Constant(0.01), t);
    if (k % 3 == 0) f.fuse_gnss(t, bar + Vec3(n(g), n(g), n(g)), Vec3::Constant(0.015), t);
  }
  t_end = t;
  return f;
}

void BM_HorizonSearch100(benchmark::State& st) {
  airdock::micros_t t = 0;
  const ac::LeaderFilter lead = observed_leader(t);
  ac::PlannerConfig cfg;
  cfg.n_candidates = 100;
  cfg.commit.enabled = false;  // all pass the commit gate
  const bool full_scan = st.range(0) != 0;
  if (full_scan) cfg.terminal_acc_max_mps2 = 1e-6;  // none feasible: all 100 checked
  ac::Planner pl(cfg);
  pl.set_bar_yaw(1.5707963267948966);
  ac::RefState from;
  from.p_m = Vec3(7.0, -7.0, -4.5);
  int checked = 0;
  for (auto _ : st) {
    auto hc = pl.search_horizon(t, from, lead);
    benchmark::DoNotOptimize(hc);
    checked = hc ? hc->n_checked : cfg.n_candidates;
  }
  st.counters["candidates_checked"] = checked;
}
BENCHMARK(BM_HorizonSearch100)->Arg(0)->Arg(1)->ArgNames({"full_scan"});

void BM_LeaderUpdate(benchmark::State& st) {
  airdock::micros_t t = 0;
  ac::LeaderFilter f = observed_leader(t);
  const bool oosm = st.range(0) != 0;
  for (auto _ : st) {
    t += 33'333;
    const double s = airdock::to_seconds(t);
    const Vec3 bar(10.0, -6.0 + 0.5 * s, -6.0);
    if (oosm) {  // a GNSS sample 120 ms late, behind ~4 buffered vision samples
      f.fuse_vision(t, bar + Vec3(0, 0, -0.2), Vec3::Constant(0.01), t);
      benchmark::DoNotOptimize(f.fuse_gnss(t - 120'000, bar, Vec3::Constant(0.015), t));
    } else {
      benchmark::DoNotOptimize(f.fuse_vision(t, bar + Vec3(0, 0, -0.2), Vec3::Constant(0.01), t));
    }
  }
}
BENCHMARK(BM_LeaderUpdate)->Arg(0)->Arg(1)->ArgNames({"oosm"});

void BM_LeaderPredict(benchmark::State& st) {
  airdock::micros_t t = 0;
  const ac::LeaderFilter f = observed_leader(t);
  for (auto _ : st) benchmark::DoNotOptimize(f.predict(t + 5'000'000));
}
BENCHMARK(BM_LeaderPredict);

// One control tick: EKF predict (IMU) + RTK update (Arg 1: 50 ms late, replaying 10 IMU
// samples; Arg 0: no fix this tick) + trajectory sample + LQR + g_kin.
void BM_ControlTick(benchmark::State& st) {
  ac::FollowerEkf ekf;
  ekf.initialise(0, Vec3(7, -7, -4.5), Vec3::Zero(), 0.0);
  ac::ImuSample imu;
  airdock::micros_t t = 0;
  for (int k = 0; k < 200; ++k) {
    t += 5000;
    imu.t_us = t;
    ekf.predict(imu);
  }
  const auto lqr = *ac::LqrController::create(ac::LqrConfig{});
  const ac::AttitudeConfig att;
  ac::Plan plan;
  plan.prim = *ac::min_jerk_free_acc(Vec3(7, -7, -4.5), Vec3::Zero(), Vec3::Zero(),
                                     Vec3(10, -3, -5.8), Vec3(0, 0.5, -0.1), 4.0);
  plan.t0_us = t;
  plan.tf_us = t + 4'000'000;
  const bool with_fix = st.range(0) != 0;
  ac::GnssFix fix;
  fix.p_m = Vec3(7, -7, -4.5);
  for (auto _ : st) {
    t += 5000;
    imu.t_us = t;
    ekf.predict(imu);
    if (with_fix) {
      fix.t_capture_us = t - 50'000;
      benchmark::DoNotOptimize(ekf.update_gnss(fix, t));
    }
    const ac::RefState ref = plan.sample(plan.t0_us + (t % 4'000'000));
    const ac::LqrOutput u = lqr.compute(ekf.p_m(), ekf.v_mps(), ref, ekf.disturbance_mps2());
    const ac::AttitudeSetpoint sp = ac::g_kin(u.u_mps2, ref.yaw_rad, 0.5, att);
    benchmark::DoNotOptimize(sp);
  }
}
BENCHMARK(BM_ControlTick)->Arg(0)->Arg(1)->ArgNames({"rtk_fix"});

}  // namespace

BENCHMARK_MAIN();

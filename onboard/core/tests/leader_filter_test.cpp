// SPDX-License-Identifier: MIT
// LeaderFilter: consistency (NEES within chi-square bounds over many seeds), fusion status of
// late / future / outlier samples, OOSM equals in-order fusion, bias and lever arms, coasting,
// model choice, divergence.
#include "airdock/core/leader_filter.hpp"

#include <algorithm>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "airdock/core/leader_ls.hpp"
#include "test_util.hpp"

namespace airdock::core {
namespace {

struct Truth {
  Vec3 p0{2, -1, -6};
  Vec3 v{0.5, 0.1, 0.0};
  Vec3 a{0.0, 0.0, 0.0};
  Vec3 pos(double t) const { return p0 + v * t + 0.5 * a * t * t; }
  Vec3 vel(double t) const { return v + a * t; }
};

TEST(LeaderFilter, ConsistentOverManySeeds) {
  // Constant-velocity truth, GNSS 10 Hz (sigma 2 cm, bias 5 cm) and vision 30 Hz (sigma 3 cm).
  // NEES of position+velocity (6 dof) at the end of each run, averaged over the runs.
  const int runs = 200;
  double nees = 0.0;
  for (int r = 0; r < runs; ++r) {
    test::Rng rng(static_cast<std::uint32_t>(1000 + r));
    // The truth moves at constant velocity, so the filter's process noise is made negligible
    // (with a real q the truth would have to be drawn from the same noise model).
    LeaderFilterConfig cfg;
    cfg.q_acc_m2ps3 = 1e-9;
    cfg.q_jerk_m2ps5 = 1e-9;
    cfg.q_bias_m2ps = 1e-12;
    cfg.r_marker_P_m.setZero();
    LeaderFilter f(cfg);
    Truth tr;
    tr.v = rng.uni3(Vec3(-0.7, -0.7, -0.05), Vec3(0.7, 0.7, 0.05));
    const Vec3 bias(0.05, -0.03, 0.02);
    for (int k = 0; k < 300; ++k) {  // 10 s at 30 Hz
      const airdock::micros_t t = k * 33'333;
      const double ts = airdock::to_seconds(t);
      f.fuse_vision(t, tr.pos(ts) + rng.gauss3(0.03), Vec3::Constant(0.03), t);
      if (k % 3 == 0) f.fuse_gnss(t, tr.pos(ts) + bias + rng.gauss3(0.02), Vec3::Constant(0.02), t);
    }
    auto p = f.predict(f.state_time_us());
    ASSERT_TRUE(p);
    const double ts = airdock::to_seconds(f.state_time_us());
    const Vec3 ep = p->p_m - tr.pos(ts);
    const Vec3 ev = p->v_mps - tr.vel(ts);
    for (int i = 0; i < 3; ++i) {
      nees += ep[i] * ep[i] / p->cov_p_m2(i, i) + ev[i] * ev[i] / p->cov_v_m2ps2(i, i);
    }
  }
  nees /= runs;
  std::printf("leader filter mean NEES (p, v; 6 dof) over %d seeds: %.2f\n", runs, nees);
  // 6 dof: the mean of 200 chi-square(6) draws lies in [5.2, 6.9] with 99 % probability;
  // the two models' fused choice and the per-axis diagonal (no p-v cross term) widen it a bit.
  EXPECT_GT(nees, 6.0 * 0.7);
  EXPECT_LT(nees, 6.0 * 1.3);
}

TEST(LeaderFilter, PredictionCovarianceCoversTheError) {
  // Prediction 5 s ahead of a CV target: normalised error averages ~1 per axis.
  const int runs = 200;
  double nees = 0.0;
  for (int r = 0; r < runs; ++r) {
    test::Rng rng(static_cast<std::uint32_t>(5000 + r));
    LeaderFilterConfig cfg;
    cfg.q_acc_m2ps3 = 1e-9;
    cfg.use_ca_model = false;
    cfg.r_marker_P_m.setZero();
    LeaderFilter f(cfg);
    Truth tr;
    for (int k = 0; k < 100; ++k) {
      const airdock::micros_t t = k * 100'000;
      f.fuse_vision(t, tr.pos(airdock::to_seconds(t)) + rng.gauss3(0.05), Vec3::Constant(0.05), t);
    }
    const airdock::micros_t tf = f.state_time_us() + 5'000'000;
    auto p = f.predict(tf);
    ASSERT_TRUE(p);
    const Vec3 e = p->p_m - tr.pos(airdock::to_seconds(tf));
    for (int i = 0; i < 3; ++i) nees += e[i] * e[i] / p->cov_p_m2(i, i);
  }
  nees /= 3.0 * runs;
  std::printf("5 s prediction: mean normalised squared error per axis %.3f\n", nees);
  EXPECT_GT(nees, 0.7);
  EXPECT_LT(nees, 1.3);
}

TEST(LeaderFilter, FusionStatusesAndCounters) {
  LeaderFilter f;
  const Vec3 s = Vec3::Constant(0.02);
  EXPECT_EQ(f.fuse_gnss(1'000'000, Vec3(0, 0, -5), s, 1'000'000), FusionStatus::kFusedInit);
  EXPECT_EQ(f.fuse_gnss(1'100'000, Vec3(0, 0, -5), s, 1'100'000), FusionStatus::kFusedCurrent);
  EXPECT_EQ(f.fuse_gnss(1'300'000, Vec3(0, 0, -5), s, 1'200'000), FusionStatus::kRejectTooNew);
  EXPECT_EQ(f.fuse_gnss(500'000, Vec3(0, 0, -5), s, 1'200'000), FusionStatus::kRejectTooOld);
  EXPECT_EQ(f.fuse_gnss(1'050'000, Vec3(0, 0, -5), s, 1'200'000), FusionStatus::kFusedOosm);
  EXPECT_EQ(f.fuse_gnss(1'200'000, Vec3(5, 0, -5), s, 1'200'000), FusionStatus::kRejectNis);
  EXPECT_EQ(f.fuse_gnss(1'200'000, Vec3(std::nan(""), 0, -5), s, 1'200'000),
            FusionStatus::kRejectBadInput);
  EXPECT_EQ(f.fuse_gnss(1'200'000, Vec3(0, 0, -5), Vec3::Zero(), 1'200'000),
            FusionStatus::kRejectBadInput);
  // Before the first sample: too old for the history.
  EXPECT_EQ(f.fuse_vision(990'000, Vec3(0, 0, -5), s, 1'200'000), FusionStatus::kRejectTooOld);
  const FusionCounters& c = f.counters();
  EXPECT_EQ(c.count(LeaderSource::kGnss, FusionStatus::kFusedInit), 1u);
  EXPECT_EQ(c.count(LeaderSource::kGnss, FusionStatus::kFusedOosm), 1u);
  EXPECT_EQ(c.count(LeaderSource::kGnss, FusionStatus::kRejectNis), 1u);
  EXPECT_EQ(c.count(LeaderSource::kGnss, FusionStatus::kRejectBadInput), 2u);
  EXPECT_EQ(c.count(LeaderSource::kVision, FusionStatus::kRejectTooOld), 1u);
  EXPECT_GT(f.last_report().nis, 0.0);
}

TEST(LeaderFilter, OutOfSequenceFusionEqualsInOrderFusion) {
  test::Rng rng(9);
  Truth tr;
  struct M {
    airdock::micros_t t;
    bool gnss;
    Vec3 z;
  };
  std::vector<M> ms;
  for (int k = 0; k < 40; ++k) {
    const airdock::micros_t t = 1'000'000 + k * 50'000;
    ms.push_back({t, k % 2 == 1, tr.pos(airdock::to_seconds(t)) + rng.gauss3(0.02)});
  }
  // The samples carry no lever arms (bar = tag = antenna); with the default tag offset the two
  // sources would disagree by 0.2 m, more than the default GNSS-vision bias prior admits.
  LeaderFilterConfig cfg;
  cfg.r_marker_P_m = Vec3::Zero();
  LeaderFilter a(cfg), b(cfg);
  for (const M& m : ms) {
    if (m.gnss)
      a.fuse_gnss(m.t, m.z, Vec3::Constant(0.02), m.t);
    else
      a.fuse_vision(m.t, m.z, Vec3::Constant(0.03), m.t);
  }
  // b gets the GNSS samples 120 ms late (after the vision samples that follow them).
  std::vector<M> late;
  int oosm = 0;
  for (const M& m : ms) {
    if (m.gnss) {
      late.push_back(m);
    } else {
      const FusionStatus sv = b.fuse_vision(m.t, m.z, Vec3::Constant(0.03), m.t);
      EXPECT_TRUE(is_fused(sv)) << to_string(sv) << " at " << m.t;
    }
    while (!late.empty() && late.front().t + 120'000 <= m.t) {
      const FusionStatus s = b.fuse_gnss(late.front().t, late.front().z, Vec3::Constant(0.02), m.t);
      oosm += s == FusionStatus::kFusedOosm;
      EXPECT_TRUE(is_fused(s)) << to_string(s) << " at " << late.front().t;
      late.erase(late.begin());
    }
  }
  for (const M& m : late) b.fuse_gnss(m.t, m.z, Vec3::Constant(0.02), ms.back().t + 200'000);
  EXPECT_GT(oosm, 10);
  auto pa = a.predict(3'000'000);
  auto pb = b.predict(3'000'000);
  ASSERT_TRUE(pa && pb);
  EXPECT_LT((pa->p_m - pb->p_m).norm(), 1e-9);
  EXPECT_LT((pa->v_mps - pb->v_mps).norm(), 1e-9);
  EXPECT_LT((pa->cov_p_m2 - pb->cov_p_m2).norm(), 1e-12);
}

TEST(LeaderFilter, EstimatesBiasAndCoastsOnGnss) {
  test::Rng rng(11);
  LeaderFilterConfig cfg;
  cfg.r_marker_P_m = Vec3(0, 0, -0.2);  // tag 0.2 m above the bar
  cfg.r_antenna_P_m = Vec3(0.1, 0, -0.3);
  cfg.init_sigma_bias_m = 0.3;  // a platform whose GNSS-vision offset is not known a priori
  LeaderFilter f(cfg);
  f.set_platform_yaw(0.5);
  const Mat3 R = rot_z(0.5);
  Truth tr;
  const Vec3 bias(0.15, -0.1, 0.05);
  airdock::micros_t t = 0;
  for (int k = 0; k < 300; ++k) {
    t = k * 33'333;
    const Vec3 bar = tr.pos(airdock::to_seconds(t));
    f.fuse_vision(t, bar + R * cfg.r_marker_P_m + rng.gauss3(0.01), Vec3::Constant(0.01), t);
    if (k % 3 == 0) {
      f.fuse_gnss(t, bar + R * cfg.r_antenna_P_m + bias + rng.gauss3(0.01), Vec3::Constant(0.01),
                  t);
    }
  }
  EXPECT_LT((f.bias_m() - bias).norm(), 0.02);
  // Tag out of view for 2 s: GNSS only, corrected by the bias estimate.
  for (int k = 1; k <= 20; ++k) {
    const airdock::micros_t tg = t + k * 100'000;
    const Vec3 bar = tr.pos(airdock::to_seconds(tg));
    EXPECT_TRUE(is_fused(f.fuse_gnss(tg, bar + R * cfg.r_antenna_P_m + bias + rng.gauss3(0.01),
                                     Vec3::Constant(0.01), tg)));
  }
  const airdock::micros_t tend = t + 2'000'000;
  auto p = f.predict(tend);
  ASSERT_TRUE(p);
  EXPECT_LT((p->p_m - tr.pos(airdock::to_seconds(tend))).norm(), 0.03);
  EXPECT_GE(f.last_fused_us(LeaderSource::kGnss),
            f.last_fused_us(LeaderSource::kVision) + 1'900'000);
}

TEST(LeaderFilter, ChoosesTheAccelerationModelForAParabola) {
  test::Rng rng(12);
  LeaderFilterConfig cfg;
  cfg.r_marker_P_m.setZero();
  cfg.q_jerk_m2ps5 = 1e-3;
  LeaderFilter f(cfg);
  Truth tr;
  tr.a = Vec3(0.0, 0.0, 0.3);  // the sagging zipline's vertical parabola, exaggerated
  for (int k = 0; k < 400; ++k) {
    const airdock::micros_t t = k * 33'333;
    f.fuse_vision(t, tr.pos(airdock::to_seconds(t)) + rng.gauss3(0.01), Vec3::Constant(0.01), t);
  }
  EXPECT_EQ(f.model(2), MotionModel::kConstantAcceleration);
  const airdock::micros_t tf = f.state_time_us() + 3'000'000;
  auto p = f.predict(tf);
  ASSERT_TRUE(p);
  EXPECT_LT(std::abs(p->p_m.z() - tr.pos(airdock::to_seconds(tf)).z()), 0.2);
}

TEST(LeaderFilter, ReinitialisesAfterConsecutiveRejects) {
  LeaderFilterConfig cfg;
  cfg.max_consecutive_rejects = 5;
  LeaderFilter f(cfg);
  const Vec3 s = Vec3::Constant(0.02);
  airdock::micros_t t = 0;
  for (int k = 0; k < 20; ++k, t += 100'000) f.fuse_vision(t, Vec3(0, 0, -5), s, t);
  EXPECT_FALSE(f.diverged());
  // The platform "jumps" 3 m (e.g. a wrong tag association or a reset of the leader's frame).
  int rejects = 0;
  FusionStatus last = FusionStatus::kRejectNis;
  for (int k = 0; k < 6; ++k, t += 100'000) {
    last = f.fuse_vision(t, Vec3(3, 0, -5), s, t);
    rejects += last == FusionStatus::kRejectNis;
  }
  EXPECT_EQ(rejects, 5);
  EXPECT_EQ(last, FusionStatus::kFusedInit);
  EXPECT_TRUE(f.diverged());
  EXPECT_EQ(f.reinit_count(), 1u);
}

// A speed change the CV model did not expect (the operator sets a new trolley speed; the
// bench's ramp / swing do the same on a smaller scale): the overconfident filter rejects the
// first fixes; fading memory (covariance inflation from the second consecutive reject) lets it
// re-acquire the new velocity without a re-initialisation (which the mission would treat as a
// diverged leader). Without inflation the same data forces the re-initialisation.
TEST(LeaderFilter, FadingMemoryReacquiresASpeedChange) {
  auto run = [](const LeaderFilterConfig& cfg, LeaderFilter& f) {
    const Vec3 s(0.01, 0.01, 0.015);
    double x = 0.0;
    double v = 0.5;
    for (int k = 0; k < 100; ++k) {  // 20 s at 5 Hz
      const airdock::micros_t t = static_cast<airdock::micros_t>(k) * 200'000;
      if (k == 60) v = 1.0;  // abrupt +0.5 m/s
      if (k > 0) x += v * 0.2;
      f.fuse_gnss(t, Vec3(x, 0, -5) + cfg.r_antenna_P_m, s, t);
    }
    return v;
  };
  LeaderFilterConfig cfg;
  cfg.use_ca_model = false;
  LeaderFilter fading(cfg);
  const double v = run(cfg, fading);
  EXPECT_EQ(fading.reinit_count(), 0u);
  const auto pr = fading.predict(fading.state_time_us());
  ASSERT_TRUE(pr);
  EXPECT_NEAR(pr->v_mps.x(), v, 0.05);
  LeaderFilterConfig no_fade = cfg;
  no_fade.inflate_after_rejects = 0;
  LeaderFilter stiff(no_fade);
  run(no_fade, stiff);
  EXPECT_GE(stiff.reinit_count(), 1u);
}

// The same speed change with the GNSS 120 ms late behind 30 Hz tags seen from 5 m (the
// bench's observation: every fix arrives out of sequence, the far tag carries little weight):
// the fading memory must work for late samples too (it is applied to the snapshot the fix is
// fused into), else the GNSS stays rejected while the tags keep the filter alive.
TEST(LeaderFilter, FadingMemoryWorksForLateGnss) {
  LeaderFilterConfig cfg;
  cfg.use_ca_model = false;
  cfg.r_marker_P_m = Vec3::Zero();
  LeaderFilter f(cfg);
  test::Rng rng(3);
  auto x_at = [](double t) { return t < 12.0 ? 0.5 * t : 6.0 + 1.0 * (t - 12.0); };
  const Vec3 cam_off(0.0, 5.0, 1.0);
  std::vector<std::pair<airdock::micros_t, Vec3>> late;  // (capture, z) of pending fixes
  int oosm = 0;
  for (airdock::micros_t t = 0; t <= 20'000'000; t += 1000) {
    const double ts = airdock::to_seconds(t);
    const Vec3 bar(x_at(ts), 0.0, -5.0);
    if (t % 200'000 == 0) late.emplace_back(t, bar + rng.gauss3(0.01));
    while (!late.empty() && late.front().first + 120'000 <= t) {
      const FusionStatus s =
          f.fuse_gnss(late.front().first, late.front().second, Vec3::Constant(0.01), t);
      oosm += s == FusionStatus::kFusedOosm;
      late.erase(late.begin());
    }
    if (t % 33'000 == 0) {
      f.fuse_vision(t, bar + rng.gauss3(0.01), Vec3::Constant(0.01), t, bar + cam_off);
    }
  }
  EXPECT_GT(oosm, 50);
  EXPECT_EQ(f.reinit_count(), 0u);
  const auto pr = f.predict(f.state_time_us());
  ASSERT_TRUE(pr);
  EXPECT_NEAR(pr->v_mps.x(), 1.0, 0.05);
  EXPECT_NEAR(pr->p_m.x(), x_at(airdock::to_seconds(f.state_time_us())), 0.03);
  EXPECT_LE(f.counters().count(LeaderSource::kGnss, FusionStatus::kRejectNis), 10u);
}

TEST(LeaderFilter, PredictErrors) {
  LeaderFilter f;
  EXPECT_EQ(f.predict(0).error(), PredictError::kNotInitialised);
  f.fuse_vision(0, Vec3::Zero(), Vec3::Constant(0.1), 0);
  EXPECT_EQ(f.predict(100'000'000).error(), PredictError::kTooFarAhead);
  EXPECT_EQ(f.predict(-10'000'000).error(), PredictError::kTooOld);
}

}  // namespace
}  // namespace airdock::core

namespace airdock::core {
namespace {

// Ours vs the paper's estimator on the same measurement streams: a zipline bar (0.5 m/s,
// sagging path), GNSS 10 Hz with 100 ms latency, an antenna 0.3 m above the bar and a 3 cm
// GNSS-vision offset; tag 30 Hz with 40 ms latency, 0.2 m above the bar. 10 s of
// observation, prediction 7 s ahead (the paper's horizons are 5-9.5 s).
TEST(LeaderFilter, BeatsThePaperBaselineOnTheSameData) {
  std::vector<double> e_ours, e_paper, e_paper_lever;
  for (int r = 0; r < 40; ++r) {
    test::Rng rng(static_cast<std::uint32_t>(7000 + r));
    LeaderFilterConfig cfg;
    cfg.r_marker_P_m = Vec3(0, 0, -0.2);
    cfg.r_antenna_P_m = Vec3(0, 0, -0.3);
    LeaderFilter ours(cfg);
    ours.set_platform_yaw(std::numbers::pi / 2);
    PaperLeaderEstimator paper;
    PaperLeaderEstimator paper_lever;  // the paper's filter given lever-arm corrected inputs
    const double v = rng.uni(0.3, 0.65);
    auto bar = [&](double t) {
      return Vec3(10.0, -6.0 + v * t, -6.0 + 0.004 * (t - 12.0) * (t - 12.0));
    };
    const Vec3 bias(0.03, -0.02, 0.01);
    struct Meas {
      airdock::micros_t t_rx, t_cap;
      bool gnss;
      Vec3 z;
    };
    std::vector<Meas> q;
    for (airdock::micros_t t = 0; t <= 10'000'000; t += 5000) {
      const double s = airdock::to_seconds(t);
      if (t % 100'000 == 0) {
        q.push_back({t + 100'000, t, true, bar(s) + Vec3(0, 0, -0.3) + bias + rng.gauss3(0.015)});
      }
      if (t % 35'000 == 0) {
        q.push_back({t + 40'000, t, false, bar(s) + Vec3(0, 0, -0.2) + rng.gauss3(0.01)});
      }
    }
    std::stable_sort(q.begin(), q.end(),
                     [](const Meas& a, const Meas& b) { return a.t_rx < b.t_rx; });
    for (const Meas& m : q) {
      if (m.t_rx > 10'000'000) break;
      if (m.gnss) {
        ours.fuse_gnss(m.t_cap, m.z, Vec3::Constant(0.015), m.t_rx);
        paper.add_gps(m.t_rx, m.z);  // the paper: receive order, no lever arm, no latency
        paper_lever.add_gps(m.t_rx, m.z - Vec3(0, 0, -0.3));
      } else {
        ours.fuse_vision(m.t_cap, m.z, Vec3::Constant(0.01), m.t_rx);
        paper.add_camera(m.t_rx, m.z);
        paper_lever.add_camera(m.t_rx, m.z - Vec3(0, 0, -0.2));
      }
    }
    const airdock::micros_t tf = 17'000'000;
    auto po = ours.predict(tf);
    auto pp = paper.predict(tf);
    ASSERT_TRUE(po && pp);
    e_ours.push_back((po->p_m - bar(17.0)).norm());
    e_paper.push_back((pp->p_m - bar(17.0)).norm());
    e_paper_lever.push_back((paper_lever.predict(tf)->p_m - bar(17.0)).norm());
  }
  std::sort(e_ours.begin(), e_ours.end());
  std::sort(e_paper.begin(), e_paper.end());
  std::sort(e_paper_lever.begin(), e_paper_lever.end());
  const double med_o = e_ours[e_ours.size() / 2], med_p = e_paper[e_paper.size() / 2];
  const double p90_o = e_ours[e_ours.size() * 9 / 10], p90_p = e_paper[e_paper.size() * 9 / 10];
  std::printf("7 s prediction error: ours median %.3f p90 %.3f m; paper median %.3f p90 %.3f m\n",
              med_o, p90_o, med_p, p90_p);
  std::printf("paper with lever-arm corrected inputs: median %.3f p90 %.3f m\n",
              e_paper_lever[e_paper_lever.size() / 2],
              e_paper_lever[e_paper_lever.size() * 9 / 10]);
  EXPECT_LT(med_o, 0.5 * med_p);
  EXPECT_LT(med_o, e_paper_lever[e_paper_lever.size() / 2]);
  EXPECT_LT(p90_o, p90_p);
}

// The vision error model's geometry: an attitude error delta_theta moves the tag by
// delta_theta x r, so a tag 5 m away along +y gets the yaw error along x, the roll error along
// z, and nothing along the line of sight (y) from roll or yaw.
TEST(LeaderFilter, VisionAttitudeVarianceIsAcrossTheLineOfSight) {
  LeaderFilterConfig cfg;
  cfg.vision_att_sigma_rad = Vec3(0.008, 0.008, 0.02);
  cfg.vision_att_corr_factor = 1.0;
  const LeaderFilter f(cfg);
  const Vec3 v = f.vision_attitude_variance(Vec3(0.0, 5.0, 0.0));
  EXPECT_NEAR(v.x(), 0.02 * 0.02 * 25.0, 1e-12);    // yaw x range
  EXPECT_NEAR(v.y(), 0.0, 1e-12);                   // along the line of sight
  EXPECT_NEAR(v.z(), 0.008 * 0.008 * 25.0, 1e-12);  // roll x range
  cfg.vision_att_corr_factor = 150.0;
  EXPECT_NEAR(LeaderFilter(cfg).vision_attitude_variance(Vec3(0.0, 5.0, 0.0)).x(), 150.0 * v.x(),
              1e-12);
  cfg.vision_att_corr_factor = 0.0;  // disabled
  EXPECT_EQ(LeaderFilter(cfg).vision_attitude_variance(Vec3(0.0, 5.0, 0.0)), Vec3::Zero());
}

// Finding 3 of the bench (paper-s01/s07): a stationary bar watched from 5 m by a camera whose
// yaw estimate is 1.4 deg off. The tag then sits ~12 cm along the bar from the truth, frame
// after frame, while the RTK antenna is right. The old treatment (isotropic range * 0.02 rad
// sigma, white, a loose 0.3 m GNSS-vision bias prior) follows the tag and learns a wrong bias;
// the attitude-error model keeps the estimate on the GNSS at range, then trusts the tag close
// in (where the same error moves it by < 1 cm) and coasts on GNSS with a right bias.
TEST(LeaderFilter, CameraAttitudeErrorDoesNotBiasTheEstimate) {
  const Vec3 bar(8.5, 0.0, -3.15);
  LeaderFilterConfig cfg;
  cfg.r_marker_P_m = Vec3(0, 0, -0.2);
  cfg.r_antenna_P_m = Vec3(0, 0, -0.65);
  LeaderFilterConfig old_cfg = cfg;
  old_cfg.init_sigma_bias_m = 0.3;
  old_cfg.vision_att_corr_factor = 0.0;
  std::vector<double> e_new_far, e_old_far, e_new_end, e_old_end;
  for (int r = 0; r < 20; ++r) {
    test::Rng rng(static_cast<std::uint32_t>(500 + r));
    LeaderFilter ours(cfg), old(old_cfg);
    const double yaw_err = (r % 2 ? 1.0 : -1.0) * rng.uni(0.02, 0.03);
    const Mat3 R_err = rot_z(yaw_err);
    const Vec3 tag = bar + cfg.r_marker_P_m;
    auto step = [&](airdock::micros_t t, const Vec3& cam, bool tag_in_view) {
      if (t % 200'000 == 0) {  // RTK 5 Hz, 1 cm
        const Vec3 z = bar + cfg.r_antenna_P_m + rng.gauss3(0.01);
        ours.fuse_gnss(t, z, Vec3::Constant(0.01), t);
        old.fuse_gnss(t, z, Vec3::Constant(0.01), t);
      }
      if (tag_in_view && t % 33'000 == 0) {  // 30 Hz, 1 cm detection noise, rotated about cam
        const Vec3 z = cam + R_err * (tag - cam) + rng.gauss3(0.01);
        const double range = (z - cam).norm();
        ours.fuse_vision(t, z, Vec3::Constant(0.01), t, cam);
        old.fuse_vision(t, z, Vec3::Constant(std::hypot(0.01, 0.02 * range)), t);
      }
    };
    airdock::micros_t t = 0;
    for (; t <= 8'000'000; t += 1000) step(t, bar + Vec3(0.0, 5.0, 1.0), true);  // observe at 5 m
    e_new_far.push_back((ours.predict(t)->p_m - bar).norm());
    e_old_far.push_back((old.predict(t)->p_m - bar).norm());
    // Approach to 0.6 m in 3 s, then the tag leaves the view for the last 2 s (GNSS only).
    const airdock::micros_t t0 = t;
    for (; t <= t0 + 5'000'000; t += 1000) {
      const double f = std::min(1.0, airdock::to_seconds(t - t0) / 3.0);
      const Vec3 cam = bar + (1.0 - f) * Vec3(0.0, 5.0, 1.0) + f * Vec3(0.0, 0.6, 0.1);
      step(t, cam, t - t0 < 3'000'000);
    }
    e_new_end.push_back((ours.predict(t)->p_m - bar).norm());
    e_old_end.push_back((old.predict(t)->p_m - bar).norm());
  }
  auto med = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::printf(
      "camera yaw error 1.1-1.7 deg: at 5 m old %.3f new %.3f m; coasting at the end old "
      "%.3f new %.3f m (medians)\n",
      med(e_old_far), med(e_new_far), med(e_old_end), med(e_new_end));
  EXPECT_GT(med(e_old_far), 0.07);  // the finding: ~10 cm along the line at range
  EXPECT_LT(med(e_new_far), 0.025);
  EXPECT_LT(med(e_new_end), 0.02);
  EXPECT_LT(med(e_new_end), 0.5 * med(e_old_end));
}

// One source rejected again and again while the other keeps fusing: the per-source run of
// rejects inflates the motion states and the GNSS-vision bias (up to its prior) until the
// GNSS is accepted again. A single global run would be reset by every accepted tag and leave
// the GNSS rejected for the rest of the mission (seen on the bench: paper-m13, 700+ NIS).
TEST(LeaderFilter, RecoversWhenOneSourceKeepsBeingRejected) {
  test::Rng rng(77);
  LeaderFilterConfig cfg;
  cfg.r_marker_P_m = Vec3::Zero();
  LeaderFilter f(cfg);
  const Vec3 bar(1.0, 2.0, -3.0);
  airdock::micros_t t = 0;
  for (; t < 3'000'000; t += 33'000) {
    f.fuse_vision(t, bar + rng.gauss3(0.005), Vec3::Constant(0.005), t);
    if ((t / 33'000) % 6 == 0) f.fuse_gnss(t, bar + rng.gauss3(0.01), Vec3::Constant(0.01), t);
  }
  // The GNSS now reads 6 cm off (3 sigma of the bias prior): rejected at first, then accepted.
  const Vec3 offset(0.06, 0.0, 0.0);
  int n_gnss = 0, first_fused = -1;
  for (; t < 8'000'000; t += 33'000) {
    f.fuse_vision(t, bar + rng.gauss3(0.005), Vec3::Constant(0.005), t);
    if ((t / 33'000) % 6 == 0) {
      const FusionStatus s =
          f.fuse_gnss(t, bar + offset + rng.gauss3(0.01), Vec3::Constant(0.01), t);
      if (is_fused(s) && first_fused < 0) first_fused = n_gnss;
      ++n_gnss;
    }
  }
  EXPECT_GE(first_fused, 0) << "GNSS never accepted again";
  EXPECT_LE(first_fused, 6);
  EXPECT_FALSE(f.diverged());
  EXPECT_NEAR(f.bias_m().x(), 0.06, 0.02);
  EXPECT_LT((f.predict(t)->p_m - bar).norm(), 0.02);  // the tag stays the reference
}

// The A-frame pendulum in a steady wind (hil_tests/world zipline): the bar hangs 5 cm downwind
// of the antenna and swings +-2 cm about it at sqrt(g / l); the platform tilts with the swing,
// so the tag (0.2 m above the bar, l = 0.5 m) moves by only (l - 0.2) / l of the bar's
// displacement. The rigid lever-arm model (swing_length_m = 0) must explain the GNSS-vision
// difference with its bias (prior 2 cm) and maps the tag back with an untilted lever arm; the
// pendulum state carries the deflection and the tag's reduced motion.
double pendulum_bar_error(double swing_length_m, double* err_ahead_m) {
  test::Rng rng(21);
  constexpr double l = 0.5;
  LeaderFilterConfig cfg;
  cfg.r_marker_P_m = Vec3(0, 0, -0.2);
  cfg.r_antenna_P_m = Vec3(0, 0, -(l + 0.1));
  cfg.swing_length_m = swing_length_m;
  // The deflection prior this test was designed with; the shipped default (0.015 m) is tighter
  // because of the tag's attitude error at range in the bench (docs/core.md), which this
  // synthetic stream does not have.
  cfg.init_sigma_deflection_m = 0.02;
  LeaderFilter f(cfg);
  const double wn = std::sqrt(9.80665 / l);
  const Vec3 antenna(3.0, 1.0, -6.0);
  auto disp = [&](double t) {  // bar - (antenna point), horizontal
    return Vec3(0.0, 0.05 + 0.02 * std::exp(-0.05 * wn * t) * std::sin(wn * t), 0.0);
  };
  const Vec3 bar0 = antenna - cfg.r_antenna_P_m;  // the bar hanging straight
  double err = 0.0;
  int n = 0;
  for (int k = 0; k < 600; ++k) {  // 20 s: tag 30 Hz, GNSS 10 Hz, 1 cm each
    const airdock::micros_t t = k * 33'333;
    const double ts = airdock::to_seconds(t);
    const Vec3 tag = bar0 + (1.0 - 0.2 / l) * disp(ts) + cfg.r_marker_P_m;
    f.fuse_vision(t, tag + rng.gauss3(0.01), Vec3::Constant(0.01), t);
    if (k % 3 == 0) f.fuse_gnss(t, antenna + rng.gauss3(0.01), Vec3::Constant(0.01), t);
    if (k >= 450) {  // the last 5 s
      const auto p = f.predict(t);
      err += (p->p_m - (bar0 + disp(ts))).head<2>().norm();
      ++n;
    }
  }
  const airdock::micros_t t_ahead = f.state_time_us() + 3'000'000;  // a prediction at T_f
  const auto p = f.predict(t_ahead);
  *err_ahead_m = (p->p_m - (bar0 + disp(airdock::to_seconds(t_ahead)))).head<2>().norm();
  return err / n;
}

TEST(LeaderFilter, PendulumStateCarriesTheWindDeflection) {
  double rigid_ahead = 0.0, pend_ahead = 0.0;
  const double rigid = pendulum_bar_error(0.0, &rigid_ahead);
  const double pend = pendulum_bar_error(0.5, &pend_ahead);
  std::printf("bar error, last 5 s mean: rigid %.4f m, pendulum %.4f m; 3 s ahead: %.4f / %.4f\n",
              rigid, pend, rigid_ahead, pend_ahead);
  EXPECT_GT(rigid, 0.015);  // the rigid model sits short of the deflection
  // A static GNSS-vision difference cannot tell the receiver bias from the steady deflection
  // (both priors 2 cm): the gain is the share the deflection takes plus the tag's tilt factor,
  // ~22 % here (rigid 2.1 cm, pendulum 1.6 cm; 1.8 / 1.35 cm 3 s ahead).
  EXPECT_LT(pend, 0.85 * rigid);
  EXPECT_LT(pend_ahead, 0.85 * rigid_ahead);
}

// Constant wind, stationary platform: the bar hangs 5 cm downwind of the antenna point
// (l F / (m g) with F / m = 0.96 m/s^2, l = 0.5 m, as 5 m/s on the bench's platform) and the
// leader's GNSS reads 1.5 cm beyond it on that axis (a receiver bias the same way as the
// deflection, the hard case). A static GNSS-vision difference cannot tell the two apart: without
// the prior the deflection estimate takes only its prior's share of the difference. With the
// known input u = F / m (set_swing_input) it converges to l u / g.
struct PriorRun {
  double defl_err_m = 0.0;  // |d_hat - d_true| on the deflection axis, mean of the last 5 s
  double bar_err_m = 0.0;   // horizontal bar error, mean of the last 5 s
};
PriorRun wind_prior_run(bool with_input, double input_scale = 1.0) {
  test::Rng rng(33);
  constexpr double l = 0.5;
  LeaderFilterConfig cfg;
  cfg.r_marker_P_m = Vec3(0, 0, -0.2);
  cfg.r_antenna_P_m = Vec3(0, 0, -(l + 0.15));
  cfg.swing_length_m = l;
  LeaderFilter f(cfg);
  const double u = 0.957;                 // F / m, m/s^2 (east)
  const double d_true = l * u / 9.80665;  // 4.9 cm
  const Vec3 gnss_bias(0.0, 0.015, 0.0);  // receiver bias, m
  const Vec3 antenna(3.0, 1.0, -6.0);
  const Vec3 bar0 = antenna - cfg.r_antenna_P_m;  // the bar hanging straight
  const Vec3 bar = bar0 + Vec3(0.0, d_true, 0.0);
  const Vec3 tag = bar0 + (1.0 - 0.2 / l) * Vec3(0.0, d_true, 0.0) + cfg.r_marker_P_m;
  PriorRun r;
  int n = 0;
  for (int k = 0; k < 600; ++k) {  // 20 s: tag 30 Hz, GNSS 10 Hz (1 cm), input 10 Hz
    const airdock::micros_t t = k * 33'333;
    if (with_input && k % 3 == 0) f.set_swing_input(t, Vec3(0.0, input_scale * u, 0.0));
    f.fuse_vision(t, tag + rng.gauss3(0.01), Vec3::Constant(0.01), t);
    if (k % 3 == 0) f.fuse_gnss(t, antenna + gnss_bias + rng.gauss3(0.01), Vec3::Constant(0.01), t);
    if (k >= 450) {
      const auto p = f.predict(t);
      r.bar_err_m += (p->p_m - bar).head<2>().norm();
      r.defl_err_m += std::abs(f.deflection_m().y() - d_true);
      ++n;
    }
  }
  r.bar_err_m /= n;
  r.defl_err_m /= n;
  return r;
}

TEST(LeaderFilter, WindPriorGivesTheSteadyDeflection) {
  const PriorRun without = wind_prior_run(false);
  const PriorRun with = wind_prior_run(true);
  std::printf("deflection error without / with the wind prior: %.4f / %.4f m; bar %.4f / %.4f m\n",
              without.defl_err_m, with.defl_err_m, without.bar_err_m, with.bar_err_m);
  EXPECT_GT(without.defl_err_m, 0.03);  // the ambiguity: most of the 4.9 cm is missing
  EXPECT_LT(with.defl_err_m, 0.008);    // converges to l F / (m g)
  EXPECT_LT(with.bar_err_m, 0.5 * without.bar_err_m);
  // A drag figure 30 % off still leaves the bar closer than no prior at all (the remainder
  // state takes part of the difference).
  const PriorRun low = wind_prior_run(true, 0.7);
  std::printf("input 30 %% low: deflection error %.4f m, bar %.4f m\n", low.defl_err_m,
              low.bar_err_m);
  EXPECT_LT(low.bar_err_m, 0.6 * without.bar_err_m);
}

TEST(LeaderFilter, WindInputReplaysExactlyOutOfSequence) {
  // Inputs changing every 100 ms (a gusty wind), GNSS 120 ms late: the same state as in order.
  LeaderFilterConfig cfg;
  cfg.swing_length_m = 0.5;
  cfg.r_marker_P_m = Vec3(0, 0, -0.2);
  cfg.r_antenna_P_m = Vec3(0, 0, -0.7);  // the tag 0.5 m under the antenna
  LeaderFilter a(cfg), b(cfg);
  test::Rng rng(4);
  const Vec3 ant(0.0, 0.0, -4.0);
  struct M {
    airdock::micros_t t;
    bool gnss;
    Vec3 z;
  };
  std::vector<M> ms;
  for (int k = 0; k < 120; ++k) {  // 40 Hz: every 4th sample coincides with an input change
    const airdock::micros_t t = 1'000'000 + k * 25'000;
    // GNSS on every third frame from the second on (b initialises on the first tag: a GNSS fix
    // older than the initialising sample would be too old for it).
    ms.push_back({t, k % 3 == 1, (k % 3 == 1 ? ant : ant + Vec3(0, 0, 0.5)) + rng.gauss3(0.01)});
  }
  auto input_at = [](airdock::micros_t t) {
    return Vec3(0.2, 0.9 + 0.3 * std::sin(airdock::to_seconds(t)), 0.0);
  };
  airdock::micros_t next_in = 0;
  std::vector<M> late;
  int oosm = 0;
  for (const M& m : ms) {
    while (next_in <= m.t) {  // both get the same input stream, ahead of the samples
      a.set_swing_input(next_in, input_at(next_in));
      b.set_swing_input(next_in, input_at(next_in));
      next_in += 100'000;
    }
    if (m.gnss) {
      a.fuse_gnss(m.t, m.z, Vec3::Constant(0.01), m.t);
      late.push_back(m);
    } else {
      a.fuse_vision(m.t, m.z, Vec3::Constant(0.01), m.t);
      b.fuse_vision(m.t, m.z, Vec3::Constant(0.01), m.t);
    }
    while (!late.empty() && late.front().t + 120'000 <= m.t) {
      oosm += b.fuse_gnss(late.front().t, late.front().z, Vec3::Constant(0.01), m.t) ==
              FusionStatus::kFusedOosm;
      late.erase(late.begin());
    }
  }
  for (const M& m : late) b.fuse_gnss(m.t, m.z, Vec3::Constant(0.01), ms.back().t + 200'000);
  EXPECT_GT(oosm, 10);
  const auto pa = a.predict(5'000'000);
  const auto pb = b.predict(5'000'000);
  ASSERT_TRUE(pa && pb);
  EXPECT_LT((pa->p_m - pb->p_m).norm(), 1e-9);
  EXPECT_LT((pa->cov_p_m2 - pb->cov_p_m2).norm(), 1e-12);
  EXPECT_LT((a.deflection_m() - b.deflection_m()).norm(), 1e-9);
  // The input drives the deflection: ~l u / g = 4.6 cm east, 1 cm north.
  EXPECT_NEAR(a.deflection_m().y(), 0.5 * 0.9 / 9.80665, 0.03);
  // Rejected inputs.
  EXPECT_FALSE(a.set_swing_input(0, Vec3(0, 1, 0)));  // older than the newest
  EXPECT_FALSE(a.set_swing_input(next_in, Vec3(NAN, 0, 0)));
}

}  // namespace
}  // namespace airdock::core

// ---- Line waves (issue 15): a trolley on a waving line (world zipline.cpp's three modes).
namespace airdock::core {
namespace {

struct WaveLine {
  double amp_m = 0.06;  // first mode; mode n has amp / n at n f
  double freq_hz = 0.85;
  double lateral = 0.5;  // sideways share
  std::array<double, 6> phase{};
  Vec3 p0{2.0, 0.0, -3.5};
  Vec3 v{0.5, 0.0, 0.0};
  Vec3 wave(double t) const {
    Vec3 w = Vec3::Zero();
    for (int n = 1; n <= 3; ++n) {
      const double om = 2.0 * std::numbers::pi * n * freq_hz;
      w.z() += amp_m / n * std::sin(om * t + phase[static_cast<std::size_t>(n - 1)]);
      w.y() += lateral * amp_m / n * std::sin(om * t + phase[static_cast<std::size_t>(n + 2)]);
    }
    return w;
  }
  Vec3 mean(double t) const { return p0 + v * t; }
  Vec3 pos(double t) const { return mean(t) + wave(t); }
};

struct WaveRun {
  double err_1s_m = 0.0;             // |prediction 1 s ahead - truth|, mean over the runs
  double err_9s_m = 0.0;             // 9.5 s ahead (the paper's longest horizon)
  double nees_9s = 0.0;              // 3-dof NEES of the 9.5 s prediction, mean over the runs
  Vec3 wave_sigma_m = Vec3::Zero();  // the filter's estimate at the end, mean over the runs
};

// 10 s of GNSS (5 Hz, 2 cm, 100 ms late) and tags (30 Hz, 3 cm) on a waving line, then the
// predictions 1 s and 9.5 s ahead against the true (waving) position.
WaveRun wave_run(double amp_m, double freq_hz, bool adapt, int runs = 20) {
  WaveRun out;
  for (int r = 0; r < runs; ++r) {
    test::Rng rng(static_cast<std::uint32_t>(700 + r));
    WaveLine line;
    line.amp_m = amp_m;
    line.freq_hz = freq_hz;
    for (double& ph : line.phase) ph = rng.uni(0.0, 2.0 * std::numbers::pi);
    LeaderFilterConfig cfg;
    cfg.r_marker_P_m.setZero();
    cfg.wave_adapt = adapt;
    LeaderFilter f(cfg);
    std::vector<std::pair<airdock::micros_t, Vec3>> late;
    const airdock::micros_t t_end = 10'000'000;
    for (airdock::micros_t t = 0; t <= t_end; t += 33'333) {
      const double ts = airdock::to_seconds(t);
      f.fuse_vision(t, line.pos(ts) + rng.gauss3(0.03), Vec3::Constant(0.03), t);
      if ((t / 33'333) % 6 == 0) late.emplace_back(t, line.pos(ts) + rng.gauss3(0.02));
      while (!late.empty() && late.front().first + 100'000 <= t) {
        f.fuse_gnss(late.front().first, late.front().second, Vec3::Constant(0.02), t);
        late.erase(late.begin());
      }
    }
    const auto p1 = f.predict(t_end + 1'000'000);
    const auto p9 = f.predict(t_end + 9'500'000);
    if (!p1 || !p9) return WaveRun{1e9, 1e9, 1e9, Vec3::Zero()};
    out.err_1s_m += (p1->p_m - line.pos(11.0)).norm() / runs;
    const Vec3 e9 = p9->p_m - line.pos(19.5);
    out.err_9s_m += e9.norm() / runs;
    out.nees_9s += e9.dot(p9->cov_p_m2.inverse() * e9) / runs;
    out.wave_sigma_m += f.wave_sigma_m() / runs;
  }
  return out;
}

TEST(LeaderFilterWaves, EstimatesTheWaveAndPredictsTheMeanPath) {
  const WaveRun on = wave_run(0.06, 0.85, true);
  const WaveRun off = wave_run(0.06, 0.85, false);
  std::printf(
      "waves 6 cm 0.85 Hz: err 1 s %.3f / %.3f m, 9.5 s %.3f / %.3f m (adapt / off), "
      "NEES %.1f / %.1f, sigma_w %.3f %.3f %.3f m\n",
      on.err_1s_m, off.err_1s_m, on.err_9s_m, off.err_9s_m, on.nees_9s, off.nees_9s,
      on.wave_sigma_m.x(), on.wave_sigma_m.y(), on.wave_sigma_m.z());
  // The wave's RMS: vertical sqrt(sum (a/n)^2 / 2) = 4.7 cm, sideways half of it, along none.
  EXPECT_NEAR(on.wave_sigma_m.z(), 0.047, 0.02);
  EXPECT_NEAR(on.wave_sigma_m.y(), 0.023, 0.015);
  EXPECT_LT(on.wave_sigma_m.x(), 0.01);
  EXPECT_LT(on.err_9s_m, 0.7 * off.err_9s_m);
  EXPECT_LT(on.err_1s_m, off.err_1s_m);
  // Honest covariance: the error at 9.5 s is within it (3 dof: mean NEES ~3), not overconfident.
  EXPECT_LT(on.nees_9s, 6.0);
}

TEST(LeaderFilterWaves, AStillLineAddsNothing) {
  const WaveRun on = wave_run(0.0, 0.85, true);
  const WaveRun off = wave_run(0.0, 0.85, false);
  EXPECT_LT(on.wave_sigma_m.maxCoeff(), 0.005);
  EXPECT_LT(on.err_9s_m, 1.1 * off.err_9s_m + 0.005);
}

}  // namespace
}  // namespace airdock::core

// SPDX-License-Identifier: MIT
// The realistic-sensor profile (realism.hpp) and the world sensors' realistic errors.
#include "airdock/bench/realism.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <numbers>
#include <set>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "airdock/bench/setup.hpp"
#include "airdock/world/sensors.hpp"

namespace airdock::bench {
namespace {

Scenario base(SensorProfile p) {
  auto s = parse_scenario_text("name: t\nseed: 5\n", "t");
  EXPECT_TRUE(s.has_value());
  s->sensors = p;
  return *s;
}

TEST(Realism, NominalScenarioIsUnchanged) {
  Scenario s = base(SensorProfile::kNominal);
  const Scenario before = s;
  apply_realistic_sensors(s, world::Rng(1));
  EXPECT_EQ(s.leader_gnss.sigma_h_m, before.leader_gnss.sigma_h_m);
  EXPECT_EQ(s.leader_gnss.float_rate_hz, 0.0);
  EXPECT_EQ(s.follower_gnss.dropout_rate_hz, 0.0);
  EXPECT_EQ(s.camera.stamp_bias_s, 0.0);
  EXPECT_FALSE(s.imu.attitude_from_gyro);
  EXPECT_FALSE(camera_realism(s, world::Rng(1)).enabled);
}

TEST(Realism, RealisticDrawsAroundNominalAndIsDeterministic) {
  Scenario a = base(SensorProfile::kRealistic), b = a, c = a;
  apply_realistic_sensors(a, world::Rng(7));
  apply_realistic_sensors(b, world::Rng(7));
  apply_realistic_sensors(c, world::Rng(8));
  EXPECT_EQ(a.leader_gnss.sigma_h_m, b.leader_gnss.sigma_h_m);
  EXPECT_NE(a.leader_gnss.sigma_h_m, c.leader_gnss.sigma_h_m);
  EXPECT_GE(a.leader_gnss.sigma_h_m, 0.008);
  EXPECT_LE(a.leader_gnss.sigma_h_m, 0.016);
  EXPECT_GT(a.leader_gnss.float_rate_hz, 0.0);
  EXPECT_GT(a.follower_gnss.false_fix_rate_hz, 0.0);
  EXPECT_GT(a.follower_gnss.dropout_rate_hz, 0.0);
  EXPECT_GE(a.camera.stamp_bias_s, 0.005);
  EXPECT_LE(a.camera.stamp_bias_s, 0.025);
  EXPECT_TRUE(a.imu.attitude_from_gyro);
  EXPECT_GE(a.leader_gnss.latency_max_s, a.leader_gnss.latency_min_s);
  const CameraRealism cr = camera_realism(a, world::Rng(3));
  EXPECT_TRUE(cr.enabled);
  EXPECT_LT(cr.dist[0], 0.0);  // barrel
  EXPECT_GE(cr.effects.motion_blur_subframes, 2);
  EXPECT_GE(cr.mjpg_quality, 70);
  EXPECT_EQ(world_calibration(cr).dist[0], cr.dist[0]);
  EXPECT_EQ(world_calibration(CameraRealism{}).dist[0], 0.0);
}

TEST(Realism, RtkFloatAndFalseFixEpisodesAndReportedAccuracy) {
  world::GnssParams p;
  p.dropout_rate_hz = 0.0;
  p.outlier_prob = 0.0;
  world::Gnss nominal(p, world::Rng(4));
  world::Gnss forced(p, world::Rng(4));
  const Eigen::Vector3d truth(1, 2, -3);
  int n_float = 0, n_false = 0;
  double max_false_err = 0.0;
  for (int k = 1; k <= 50; ++k) {
    const micros_t t = k * 200'000;
    world::GnssForce f;
    f.rtk_float = k > 10 && k <= 20;
    f.false_fix = k > 30 && k <= 40;
    f.false_fix_offset_m = 0.4;
    nominal.sample(t, truth, Eigen::Vector3d::Zero());
    forced.sample(t, truth, Eigen::Vector3d::Zero(), f);
    f.outage = false;
    while (auto a = nominal.pop(t + 1'000'000)) {
      auto b = forced.pop(t + 1'000'000);
      ASSERT_TRUE(b.has_value());
      EXPECT_TRUE(a->rtk_fixed);
      if (!b->rtk_fixed) {
        ++n_float;
        EXPECT_GT(b->sigma_h_m, 0.1);  // float reports its large accuracy
      } else if ((b->p_ned - a->p_ned).norm() > 0.1) {
        ++n_false;
        EXPECT_LT(b->sigma_h_m, 0.02);  // a false fix still claims centimetres
        max_false_err = std::max(max_false_err, (b->p_ned - a->p_ned).norm());
      } else {
        EXPECT_EQ(b->p_ned, a->p_ned);  // outside the episodes: the very same fix
      }
    }
  }
  EXPECT_EQ(n_float, 10);
  EXPECT_EQ(n_false, 10);
  EXPECT_NEAR(max_false_err, 0.4, 1e-9);
  // Reported accuracy that is not the true sigma.
  p.accuracy_log_sigma = 0.4;
  world::Gnss noisy(p, world::Rng(4));
  double lo = 1, hi = 0;
  for (int k = 1; k <= 50; ++k) {
    noisy.sample(k * 200'000, truth, Eigen::Vector3d::Zero());
    while (auto a = noisy.pop(k * 200'000 + 1'000'000)) {
      lo = std::min(lo, a->sigma_h_m);
      hi = std::max(hi, a->sigma_h_m);
    }
  }
  EXPECT_LT(lo, 0.8 * p.sigma_h_m);
  EXPECT_GT(hi, 1.25 * p.sigma_h_m);
  // A forced outage: no fixes.
  world::Gnss out(p, world::Rng(4));
  world::GnssForce o;
  o.outage = true;
  out.sample(5'000'000, truth, Eigen::Vector3d::Zero(), o);
  EXPECT_FALSE(out.pop(10'000'000).has_value());
}

TEST(Realism, StampsAndGyroAttitude) {
  world::CameraTimingParams cp;
  world::CameraClock nominal(cp, world::Rng(2));
  EXPECT_EQ(nominal.stamp_us(1'000'000), 1'000'000);
  cp.stamp_bias_s = 0.015;
  cp.stamp_jitter_s = 0.001;
  world::CameraClock uvc(cp, world::Rng(2));
  double sum = 0;
  for (int i = 0; i < 100; ++i) sum += static_cast<double>(uvc.stamp_us(1'000'000) - 1'000'000);
  EXPECT_NEAR(sum / 100.0, 15'000.0, 500.0);

  world::ImuParams ip;
  ip.att_sigma_rad = 0.0;
  ip.yaw_sigma_rad = 0.0;
  ip.gyro_sigma_rps = 0.0;
  ip.gyro_bias_rps = 0.01;
  ip.stamp_offset_s = 0.002;
  world::Imu plain(ip, world::Rng(9));
  ip.attitude_from_gyro = true;
  world::Imu gyro(ip, world::Rng(9));
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  double err_plain = 0, err_gyro = 0;
  for (int k = 0; k < 1000; ++k) {
    const micros_t t = k * 10'000;
    plain.sample(t, Eigen::Vector3d(0, 0, -9.8), Eigen::Vector3d::Zero(), q);
    gyro.sample(t, Eigen::Vector3d(0, 0, -9.8), Eigen::Vector3d::Zero(), q);
    while (auto a = plain.pop(t + 100'000)) {
      err_plain = a->q_W_B.angularDistance(q);
      EXPECT_EQ(a->t_valid_us % 10'000, 2'000);  // the TIMESYNC offset
    }
    while (auto b = gyro.pop(t + 100'000)) err_gyro = b->q_W_B.angularDistance(q);
  }
  EXPECT_LT(err_plain, 1e-9);
  // The bias integrates and is pulled back with tau 5 s: ~ |b| tau = 0.05 rad at most.
  EXPECT_GT(err_gyro, 0.003);
  EXPECT_LT(err_gyro, 0.1);
}

TEST(Realism, MjpgAndRollingShutter) {
  cv::Mat img(48, 64, CV_8UC1);
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c) img.at<std::uint8_t>(r, c) = (r / 5 + c / 3) % 2 ? 220 : 30;
  MjpgRoundtrip mjpg;
  cv::Mat same = img.clone();
  mjpg.apply(same, 0);
  EXPECT_EQ(cv::norm(same, img, cv::NORM_INF), 0.0);
  cv::Mat jpg = img.clone();
  mjpg.apply(jpg, 75);
  ASSERT_EQ(jpg.size(), img.size());
  ASSERT_EQ(jpg.type(), CV_8UC1);
  EXPECT_GT(cv::norm(jpg, img, cv::NORM_INF), 0.0);  // lossy
  EXPECT_LT(cv::norm(jpg, img, cv::NORM_L1) / static_cast<double>(img.total()), 15.0);
  // Exactly a fresh encode + decode, frame after frame, in the same two buffers: the frame's
  // memory alternates between the caller's and the one kept inside (no image allocated per frame).
  std::vector<std::uint8_t> bytes;
  ASSERT_TRUE(cv::imencode(".jpg", img, bytes, {cv::IMWRITE_JPEG_QUALITY, 75}));
  const cv::Mat fresh = cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
  EXPECT_EQ(cv::norm(jpg, fresh, cv::NORM_INF), 0.0);
  const std::uint8_t* const first = jpg.data;
  std::set<const std::uint8_t*> buffers{first};
  for (int k = 0; k < 4; ++k) {
    img.copyTo(jpg);  // as render_into fills the trial's frame in place
    mjpg.apply(jpg, 75);
    EXPECT_EQ(cv::norm(jpg, fresh, cv::NORM_INF), 0.0) << "frame " << k;
    buffers.insert(jpg.data);
  }
  EXPECT_EQ(buffers.size(), 2U);
  // A frame the codec refuses (an empty one) stays as it was.
  cv::Mat empty;
  mjpg.apply(empty, 75);
  EXPECT_TRUE(empty.empty());

  auto cam_e = camera::SyntheticCamera::create(bench_calibration(), camera::PlatformGeometry{},
                                               camera::ImageEffects{});
  ASSERT_TRUE(cam_e.has_value());
  const auto& cam = *cam_e;
  // Camera 3 m in front of an upright tag, looking at it, moving sideways at 2 m/s.
  const Eigen::Vector3d tag_c(3.0, 0.0, -2.0);
  const perception::RigidPose tag = camera::upright_tag_pose(tag_c, Eigen::Vector3d(-1, 0, 0));
  perception::RigidPose cam_pose;
  cam_pose.p = Eigen::Vector3d(0.0, 0.0, -2.0);
  cam_pose.R.col(0) = Eigen::Vector3d(0, 1, 0);  // x right = east
  cam_pose.R.col(1) = Eigen::Vector3d(0, 0, 1);  // y down
  cam_pose.R.col(2) = Eigen::Vector3d(1, 0, 0);  // z forward = north
  camera::Twist tw;
  tw.v_W_mps = Eigen::Vector3d(0, 2.0, 0);
  const auto g = rolling_shutter_corners(cam, cam_pose, tw, tag, {}, 0, 0.0, 0.0);
  const auto rs = rolling_shutter_corners(cam, cam_pose, tw, tag, {}, 0, 0.0, 0.03);
  ASSERT_TRUE(g.in_view);
  ASSERT_TRUE(rs.in_view);
  // Rows below the middle are read later: the camera moved east, the tag moves left (-u) there.
  for (int i = 0; i < 4; ++i) {
    const double dt = (g.corners_true_px[i].y() / 480.0 - 0.5) * 0.03;
    const double du = rs.corners_px[i].x() - g.corners_px[i].x();
    EXPECT_NEAR(du, -dt * 2.0 / 3.0 * bench_calibration().fx_px, 1.0) << i;
  }
}

}  // namespace
}  // namespace airdock::bench

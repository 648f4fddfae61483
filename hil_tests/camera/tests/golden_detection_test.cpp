// SPDX-License-Identifier: MIT
// Golden-image tests of the perception pipeline on rendered frames with known truth (label
// perception): detection rate, corner RMS in OpenCV's convention, position error as a fraction of
// range, flipped poses, world position under fast rotation with latency, false detections on
// clutter and other IDs, and ROI tracking. Every figure is printed and asserted with a margin.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "airdock/camera/synthetic_camera.hpp"
#include "airdock/perception/tag_detector.hpp"

namespace ac = airdock::camera;
namespace ap = airdock::perception;

namespace {

constexpr double kDeg = M_PI / 180.0;

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(
      std::min<double>(v.size() - 1, std::floor(q * (v.size() - 1) + 0.5)));
  return v[k];
}

double angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// Level camera (no roll) at `eye` looking at `target`: z_C along the sight line, x_C horizontal.
ap::RigidPose look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  ap::RigidPose c;
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = Eigen::Vector3d::UnitZ().cross(z);  // NED down x forward = right
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitY();
  x.normalize();
  c.R.col(0) = x;
  c.R.col(1) = z.cross(x);
  c.R.col(2) = z;
  c.p = eye;
  return c;
}

// The detector takes the vehicle pose; with identity extrinsics the vehicle IS the camera here.
ap::CameraCalibration golden_calibration() {
  ap::CameraCalibration c = ac::default_calibration();
  c.R_F_C.setIdentity();
  c.t_F_C.setZero();
  return c;
}

ac::ImageEffects golden_effects() {
  ac::ImageEffects fx;
  fx.blur_sigma_px = 0.8;  // as in measured-baselines.md section 2
  fx.noise_sigma = 3.0;
  return fx;
}

struct Stats {
  int frames = 0, detected = 0, flips = 0;
  std::vector<double> corner_err2;  // squared corner errors, px^2
  std::vector<double> pos_rel;      // |t - t_true| / range
  std::vector<double> normal_err;   // rad
};

}  // namespace

TEST(GoldenDetection, RangeAndTiltSweep) {
  const ap::CameraCalibration calib = golden_calibration();
  const ac::PlatformGeometry geom = ac::default_geometry();
  auto cam = ac::SyntheticCamera::create(calib, geom, golden_effects());
  ASSERT_TRUE(cam.has_value());
  auto det = ap::TagDetector::create(ac::detector_config_for(geom), calib);
  ASSERT_TRUE(det.has_value());
  const ap::RigidPose tag = ac::upright_tag_pose({0.0, 0.0, -3.0}, -Eigen::Vector3d::UnitX());
  const Eigen::Vector3d n_out = -tag.R.col(2);  // out of the print
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> az(0.0, 2.0 * M_PI);
  std::uniform_real_distribution<double> off(-0.3, 0.3);
  const std::vector<double> ranges{0.5, 1.0, 2.0, 4.0, 6.0, 8.0};
  const std::vector<double> tilts{0.0, 30.0, 60.0};
  Stats all;
  Stats near;
  std::printf("range  tilt  det  cornerRMS  pos%%  normal(deg)\n");
  for (double r : ranges) {
    Stats bin;
    for (double tilt : tilts) {
      for (int v = 0; v < 2; ++v) {
        // Camera on a cone of half-angle `tilt` around the tag normal, random azimuth, and the
        // tag placed off the image centre by up to 30 % of the half field.
        const double a = az(rng);
        const Eigen::Vector3d perp = std::cos(a) * tag.R.col(0) + std::sin(a) * tag.R.col(1);
        const Eigen::Vector3d dir = std::cos(tilt * kDeg) * n_out + std::sin(tilt * kDeg) * perp;
        const Eigen::Vector3d eye = tag.p + r * dir;
        ap::RigidPose c = look_at(eye, tag.p);
        const double half_fov = std::atan(0.5 * calib.height_px / calib.fx_px);
        const double scale = std::max(0.0, 1.0 - 1.2 * geom.tag_size_m / r / std::tan(half_fov));
        c = look_at(eye, tag.p + scale * r * std::tan(half_fov) *
                                     (off(rng) * c.R.col(0) + off(rng) * c.R.col(1)));
        const cv::Mat img = cam->render(c, tag, 0);
        const ac::GeometricObservation truth = cam->project_corners(c, tag, 0, 0.0);
        (*det)->reset();
        const auto res = (*det)->detect(ac::view_of(img), 0, c);
        ASSERT_TRUE(res.has_value());
        ++bin.frames;
        if (res->detections.empty()) continue;
        ASSERT_EQ(res->detections.size(), 1U);
        const ap::TagDetection& d = res->detections.front();
        ++bin.detected;
        for (std::size_t i = 0; i < 4; ++i) {
          bin.corner_err2.push_back((d.corners_px[i] - truth.corners_true_px[i]).squaredNorm());
        }
        const Eigen::Vector3d t_true = c.R.transpose() * (tag.p - c.p);
        bin.pos_rel.push_back((d.pose.chosen.t_C_T - t_true).norm() / t_true.norm());
        const Eigen::Vector3d n_true = tag.R.col(2);
        const double e_chosen = angle(d.normal_W, n_true);
        const double e_other = angle(c.R * d.pose.other.R_C_T.col(2), n_true);
        bin.normal_err.push_back(e_chosen);
        if (d.pose.has_other && e_chosen > e_other + 2.0 * kDeg) ++bin.flips;
      }
    }
    double s2 = 0.0;
    for (double e : bin.corner_err2) s2 += e;
    if (r <= 2.0) {
      near.corner_err2.insert(near.corner_err2.end(), bin.corner_err2.begin(),
                              bin.corner_err2.end());
      near.normal_err.insert(near.normal_err.end(), bin.normal_err.begin(), bin.normal_err.end());
    }
    std::printf("%4.1f m  0-60  %d/%d  %.3f px  %.3f  median %.2f p99 %.2f  flips %d\n", r,
                bin.detected, bin.frames,
                bin.corner_err2.empty() ? 0.0 : std::sqrt(s2 / bin.corner_err2.size()),
                100.0 * percentile(bin.pos_rel, 0.5), percentile(bin.normal_err, 0.5) / kDeg,
                percentile(bin.normal_err, 0.99) / kDeg, bin.flips);
    all.frames += bin.frames;
    all.detected += bin.detected;
    all.flips += bin.flips;
    all.corner_err2.insert(all.corner_err2.end(), bin.corner_err2.begin(), bin.corner_err2.end());
    all.pos_rel.insert(all.pos_rel.end(), bin.pos_rel.begin(), bin.pos_rel.end());
    all.normal_err.insert(all.normal_err.end(), bin.normal_err.begin(), bin.normal_err.end());
  }
  double s2 = 0.0;
  for (double e : all.corner_err2) s2 += e;
  const double rms = std::sqrt(s2 / std::max<std::size_t>(1, all.corner_err2.size()));
  double n2 = 0.0;
  for (double e : near.corner_err2) n2 += e;
  const double near_rms = std::sqrt(n2 / std::max<std::size_t>(1, near.corner_err2.size()));
  const double near_normal_p99 = percentile(near.normal_err, 0.99);
  std::printf("0.5-2 m: corner RMS %.3f px, normal p99 %.2f deg\n", near_rms,
              near_normal_p99 / kDeg);
  std::printf(
      "ALL: detected %d/%d, corner RMS %.3f px, position median %.3f %% of range, "
      "normal p99 %.2f deg, flips %d\n",
      all.detected, all.frames, rms, 100.0 * percentile(all.pos_rel, 0.5),
      percentile(all.normal_err, 0.99) / kDeg, all.flips);
  // Margins: detection of the 24 px tags at 60 deg is not expected (a 12 px foreshortened edge).
  EXPECT_GE(all.detected, all.frames * 8 / 10);
  EXPECT_LE(near_rms, 0.1);  // tags >= 96 px (0.5-2 m): the <= 0.1 px target
  EXPECT_LE(rms, 0.2);       // all ranges, 24 px tags at 8 m included
  EXPECT_LE(percentile(all.pos_rel, 0.5), 0.003);
  EXPECT_LE(near_normal_p99, 2.0 * kDeg);
  EXPECT_EQ(all.flips, 0);
}

TEST(GoldenDetection, ApproachSequenceTracksWithRoiAndPrior) {
  // 30 Hz approach from 6 m to 1 m, platform swinging +-5 deg about the bar (A-frame pendulum),
  // vehicle yawing slowly: the ROI search keeps the tag; the previous-normal prior holds.
  const ap::CameraCalibration calib = golden_calibration();
  const ac::PlatformGeometry geom = ac::default_geometry();
  auto cam = ac::SyntheticCamera::create(calib, geom, golden_effects());
  ASSERT_TRUE(cam.has_value());
  auto det = ap::TagDetector::create(ac::detector_config_for(geom), calib);
  ASSERT_TRUE(det.has_value());
  int roi_frames = 0, detected = 0, flips = 0;
  std::vector<double> corner_err2, pos_rel, normal_err;
  const int n = 30;
  for (int k = 0; k < n; ++k) {
    const airdock::micros_t t = k * 33'333;
    const double ts = airdock::to_seconds(t);
    const double range = 6.0 - 5.0 * k / (n - 1);
    ap::RigidPose tag = ac::upright_tag_pose({0.0, 0.0, -3.0}, -Eigen::Vector3d::UnitX());
    const double swing = 5.0 * kDeg * std::sin(2.0 * M_PI * ts / 1.6);
    tag.R = Eigen::AngleAxisd(swing, tag.R.col(0)).toRotationMatrix() * tag.R;
    const Eigen::Vector3d eye = tag.p + range * Eigen::Vector3d(-0.95, 0.25, 0.18).normalized();
    ap::RigidPose c = look_at(eye, tag.p + Eigen::Vector3d(0.0, 0.1 * std::sin(3.0 * ts), 0.0));
    const cv::Mat img = cam->render(c, tag, t);
    const ac::GeometricObservation truth = cam->project_corners(c, tag, t, 0.0);
    const auto res = (*det)->detect(ac::view_of(img), t, c);
    ASSERT_TRUE(res.has_value());
    if (res->mode == ap::SearchMode::kRoi) ++roi_frames;
    if (res->detections.empty()) continue;
    ++detected;
    const ap::TagDetection& d = res->detections.front();
    for (std::size_t i = 0; i < 4; ++i) {
      corner_err2.push_back((d.corners_px[i] - truth.corners_true_px[i]).squaredNorm());
    }
    const Eigen::Vector3d t_true = c.R.transpose() * (tag.p - c.p);
    pos_rel.push_back((d.pose.chosen.t_C_T - t_true).norm() / t_true.norm());
    const double e_chosen = angle(d.normal_W, tag.R.col(2));
    const double e_other = angle(c.R * d.pose.other.R_C_T.col(2), tag.R.col(2));
    normal_err.push_back(e_chosen);
    if (d.pose.has_other && e_chosen > e_other + 2.0 * kDeg) ++flips;
  }
  double s2 = 0.0;
  for (double e : corner_err2) s2 += e;
  const double rms = std::sqrt(s2 / std::max<std::size_t>(1, corner_err2.size()));
  std::printf(
      "approach 6->1 m: detected %d/%d, ROI frames %d, corner RMS %.3f px, position median "
      "%.3f %%, normal median %.2f p99 %.2f deg, flips %d\n",
      detected, n, roi_frames, rms, 100.0 * percentile(pos_rel, 0.5),
      percentile(normal_err, 0.5) / kDeg, percentile(normal_err, 0.99) / kDeg, flips);
  EXPECT_EQ(detected, n);
  EXPECT_GE(roi_frames, n - 2);  // all but the acquisition frame
  EXPECT_LE(rms, 0.1);
  EXPECT_LE(percentile(pos_rel, 0.5), 0.003);
  EXPECT_EQ(flips, 0);
}

TEST(GoldenDetection, WorldPositionUnderFastRotationWithLatency) {
  // The vehicle yaws at 1 rad/s; frames are processed 40 ms after capture. The caller passes
  // the pose AT CAPTURE (from its pose history); using the pose at processing time instead would
  // rotate the measurement by 40 mrad (16 cm at 4 m). Default mount and lens, motion blur on.
  const ap::CameraCalibration calib = ac::default_calibration();
  const ac::PlatformGeometry geom = ac::default_geometry();
  ac::ImageEffects fx = golden_effects();
  fx.motion_blur_subframes = 4;
  fx.exposure_s = 0.002;
  auto cam = ac::SyntheticCamera::create(calib, geom, fx);
  ASSERT_TRUE(cam.has_value());
  auto det = ap::TagDetector::create(ac::detector_config_for(geom), calib);
  ASSERT_TRUE(det.has_value());
  const Eigen::Vector3d bar(8.0, 1.0, -4.0);
  const ap::RigidPose tag =
      ac::upright_tag_pose(bar + Eigen::Vector3d(0.0, 0.0, -0.2), -Eigen::Vector3d::UnitX());
  const double yaw_rate = 1.0;
  const airdock::micros_t latency_us = 40'000;
  auto vehicle_at = [&](airdock::micros_t t) {
    ap::RigidPose v;
    const double yaw = -0.3 + yaw_rate * airdock::to_seconds(t);
    v.R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    v.p = Eigen::Vector3d(4.0, 1.2, -3.9);  // 4 m south of the tag, hovering
    return v;
  };
  std::vector<double> err_right, err_naive;
  for (int k = 0; k < 18; ++k) {
    const airdock::micros_t t_c = k * 33'333;
    const ap::RigidPose veh = vehicle_at(t_c);
    const ap::RigidPose cw = ap::camera_pose_in_world(veh, calib);
    ac::Twist cam_twist;
    cam_twist.w_W_radps = Eigen::Vector3d(0.0, 0.0, yaw_rate);
    cam_twist.v_W_mps = cam_twist.w_W_radps.cross(veh.R * calib.t_F_C);
    const cv::Mat img = cam->render(cw, cam_twist, tag, ac::Twist{}, t_c);
    // Processing happens at t_c + latency; the detector is given the capture time and pose.
    const auto res = (*det)->detect(ac::view_of(img), t_c, veh);
    ASSERT_TRUE(res.has_value());
    if (res->detections.empty()) continue;
    const ap::TagDetection& d = res->detections.front();
    err_right.push_back((d.p_W_tag - tag.p).norm());
    EXPECT_LT((d.p_W_bar - bar).norm(), 0.05);
    // The naive use of the newest pose (at processing time) for the same camera measurement.
    const ap::RigidPose late = ap::camera_pose_in_world(vehicle_at(t_c + latency_us), calib);
    err_naive.push_back((late.p + late.R * d.pose.chosen.t_C_T - tag.p).norm());
  }
  std::printf(
      "1 rad/s, 40 ms latency: %zu/18 detected, world error with pose at t_c median %.4f m "
      "max %.4f m; with the late pose median %.4f m\n",
      err_right.size(), percentile(err_right, 0.5), percentile(err_right, 1.0),
      percentile(err_naive, 0.5));
  EXPECT_GE(err_right.size(), 16U);
  EXPECT_LT(percentile(err_right, 1.0), 0.01);  // 0.25 % of the 4 m range
  EXPECT_GT(percentile(err_naive, 0.5), 5.0 * percentile(err_right, 0.5));
}

TEST(GoldenDetection, NoFalseDetectionsOnClutterOrOtherIds) {
  const ap::CameraCalibration calib = golden_calibration();
  ac::ImageEffects fx = golden_effects();
  fx.clutter_rectangles = 60;
  int false_detections = 0;
  int rejected_id = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    fx.seed = seed;
    auto cam = ac::SyntheticCamera::create(calib, ac::default_geometry(), fx);
    ASSERT_TRUE(cam.has_value());
    auto det = ap::TagDetector::create(ac::detector_config_for(ac::default_geometry()), calib);
    ASSERT_TRUE(det.has_value());
    const auto res = (*det)->detect(ac::view_of(cam->render_background(0)), 0, ap::RigidPose{});
    ASSERT_TRUE(res.has_value());
    false_detections += static_cast<int>(res->detections.size());
  }
  // Other IDs of the same family, in clutter: decoded and rejected by ID, never accepted.
  for (int id : {1, 7, 42, 300}) {
    ac::PlatformGeometry g = ac::default_geometry();
    g.tag_id = id;
    fx.seed = static_cast<std::uint64_t>(100 + id);
    auto cam = ac::SyntheticCamera::create(calib, g, fx);
    ASSERT_TRUE(cam.has_value());
    auto det = ap::TagDetector::create(ac::detector_config_for(ac::default_geometry()), calib);
    ASSERT_TRUE(det.has_value());
    const ap::RigidPose tag = ac::upright_tag_pose({0.0, 0.0, 0.0}, -Eigen::Vector3d::UnitX());
    const ap::RigidPose c = look_at(Eigen::Vector3d(-2.5, 0.4, 0.2), tag.p);
    const auto res = (*det)->detect(ac::view_of(cam->render(c, tag, 0)), 0, c);
    ASSERT_TRUE(res.has_value());
    false_detections += static_cast<int>(res->detections.size());
    rejected_id += res->rejected_id;
  }
  std::printf(
      "clutter: 6 tag-free frames + 4 other-ID frames: %d false detections, %d rejected "
      "by ID\n",
      false_detections, rejected_id);
  EXPECT_EQ(false_detections, 0);
  EXPECT_EQ(rejected_id, 4);  // each other-ID tag was seen, decoded and refused
}

TEST(GoldenDetection, BadInputsGiveErrors) {
  const ap::CameraCalibration calib = golden_calibration();
  ap::DetectorConfig cfg;
  cfg.family = "tag99";
  EXPECT_EQ(ap::TagDetector::create(cfg, calib).error(), ap::DetectorConfigError::kUnknownFamily);
  cfg = {};
  cfg.threads = 0;
  EXPECT_EQ(ap::TagDetector::create(cfg, calib).error(), ap::DetectorConfigError::kBadThreads);
  cfg = {};
  cfg.accepted_ids = {5000};
  EXPECT_EQ(ap::TagDetector::create(cfg, calib).error(), ap::DetectorConfigError::kNoAcceptedIds);
  EXPECT_EQ(ap::TagDetector::create({}, ap::CameraCalibration{}).error(),
            ap::DetectorConfigError::kBadCalibration);
  auto det = ap::TagDetector::create({}, calib);
  ASSERT_TRUE(det.has_value());
  EXPECT_EQ((*det)->detect({}, 0, {}).error(), ap::DetectError::kNullImage);
  cv::Mat small(10, 10, CV_8UC1, cv::Scalar(0));
  EXPECT_EQ((*det)->detect(ac::view_of(small), 0, {}).error(), ap::DetectError::kSizeMismatch);
  cv::Mat ok(calib.height_px, calib.width_px, CV_8UC1, cv::Scalar(128));
  ap::RigidPose bad;
  bad.R(0, 0) = 3.0;
  EXPECT_EQ((*det)->detect(ac::view_of(ok), 0, bad).error(), ap::DetectError::kBadPose);
  ap::ImageView v = ac::view_of(ok);
  v.stride_bytes = 5;
  EXPECT_EQ((*det)->detect(v, 0, {}).error(), ap::DetectError::kBadStride);
  EXPECT_TRUE((*det)->detect(ac::view_of(ok), 0, {}).has_value());
}

// SPDX-License-Identifier: MIT
// The detector's range policy (issue 15) on rendered frames of the bench's camera (640x480, 90 deg
// horizontal field, the 0.30 m tag36h11): the decode rate at 2, 4, 6, 8 (and 10) m of
//   - the policy before issue 15: no track, full frame at decimation 2;
//   - a region of interest around a predicted tag position (0.1 m off, the flight code's leader
//     estimate), decimation 1, no upsampling;
//   - the range policy: that ROI, upsampled when the tag is expected under 24 px;
//   - the geometric camera's acceptance before (the bench's projected corners: longest edge
//     >= 10 px) and now (shortest edge >= 10 px, matched to the measured curve);
// for the nominal image effects and for the realistic profile's backlit, noisy MJPG frame. Prints
// the table (docs/perception.md "Range" quotes it) and the decode rate by the tag's shortest
// edge in pixels (the curve the bench's geometric camera is matched to). Label perception.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>

#include "airdock/camera/synthetic_camera.hpp"
#include "airdock/perception/tag_detector.hpp"
#include "airdock/perception/tag_fix.hpp"

namespace ac = airdock::camera;
namespace ap = airdock::perception;

namespace {

constexpr double kDeg = M_PI / 180.0;

ap::RigidPose look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  ap::RigidPose c;
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = Eigen::Vector3d::UnitZ().cross(z);
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitY();
  x.normalize();
  c.R.col(0) = x;
  c.R.col(1) = z.cross(x);
  c.R.col(2) = z;
  c.p = eye;
  return c;
}

// The bench camera (640x480, 90 deg) with the vehicle = the camera (identity extrinsics).
ap::CameraCalibration bench_like_calibration() {
  return ap::pinhole(640, 480, 90.0 * kDeg);
}

struct Counts {
  int frames = 0, old_policy = 0, roi = 0, range_policy = 0, geometric = 0, geometric_now = 0;
};

struct SideBin {
  int frames = 0, decoded = 0;
};
constexpr int kBins = 10;  // 2 px wide from 2 px; the last one open

cv::Mat mjpg(const cv::Mat& img, int quality) {
  std::vector<unsigned char> buf;
  cv::imencode(".jpg", img, buf, {cv::IMWRITE_JPEG_QUALITY, quality});
  return cv::imdecode(buf, cv::IMREAD_GRAYSCALE);
}

int decodes(ap::TagDetector& det, const cv::Mat& img, const ap::RigidPose& cam,
            const Eigen::Vector3d* prediction) {
  det.reset();
  if (prediction != nullptr) {
    det.set_prediction(0, *prediction, 0.1);
  } else {
    det.set_prediction(0, Eigen::Vector3d::Zero(), 0.0);  // none
  }
  const auto res = det.detect(ac::view_of(img), 0, cam);
  return res && !res->detections.empty() ? 1 : 0;
}

void sweep(bool realistic, std::vector<std::pair<double, Counts>>& table, SideBin (&bins)[kBins]) {
  const ap::CameraCalibration calib = bench_like_calibration();
  const ac::PlatformGeometry geom = ac::default_geometry();
  ac::ImageEffects fx;
  if (realistic) {
    // The realistic profile's frame (docs/bench.md): backlit, under-exposed plate, noisier.
    fx.gain = 0.7;
    fx.noise_sigma = 3.0;
  }
  auto cam = ac::SyntheticCamera::create(calib, geom, fx);
  ASSERT_TRUE(cam.has_value());
  ap::DetectorConfig old_cfg = ac::detector_config_for(geom);
  old_cfg.upsample_below_side_px = 0.0;  // before issue 15
  ap::DetectorConfig new_cfg = ac::detector_config_for(geom);
  auto old_det = ap::TagDetector::create(old_cfg, calib);
  auto new_det = ap::TagDetector::create(new_cfg, calib);
  ASSERT_TRUE(old_det.has_value() && new_det.has_value());
  ap::TagFixParams tfp;
  tfp.tag_size_m = geom.tag_size_m;
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> off(-0.6, 0.6), err(-0.1, 0.1);
  const ap::RigidPose tag = ac::upright_tag_pose({0.0, 0.0, -3.0}, -Eigen::Vector3d::UnitX());
  const Eigen::Vector3d n_out = -tag.R.col(2);
  const Eigen::Vector3d side = tag.R.col(0);  // horizontal, along the print
  for (double r : {2.0, 4.0, 6.0, 8.0, 10.0}) {
    Counts c;
    for (double obl : {0.0, 30.0, 50.0}) {
      for (int v = 0; v < 8; ++v) {
        // Seen from the side by `obl` (the trolley passing the follower), the camera 0.3-1 m
        // below the tag, the tag anywhere in the middle 60 % of the image.
        const double s = (v % 2 == 0 ? 1.0 : -1.0) * std::sin(obl * kDeg);
        const Eigen::Vector3d dir = (std::cos(obl * kDeg) * n_out + s * side).normalized();
        const Eigen::Vector3d eye = tag.p + r * dir + Eigen::Vector3d(0, 0, 0.3 + 0.1 * v);
        ap::RigidPose camp = look_at(eye, tag.p);
        const double half = r * std::tan(36.0 * kDeg);
        camp = look_at(eye, tag.p + half * (off(rng) * camp.R.col(0) + off(rng) * camp.R.col(1)));
        const ac::GeometricObservation g = cam->project_corners(camp, tag, 0, 0.0);
        if (!g.in_view) continue;
        cv::Mat img = cam->render(camp, tag, static_cast<airdock::micros_t>(v) * 33'333);
        if (realistic) img = mjpg(img, 80);
        ++c.frames;
        const Eigen::Vector3d predicted = tag.p + Eigen::Vector3d(err(rng), err(rng), err(rng));
        c.old_policy += decodes(**old_det, img, camp, nullptr);
        c.roi += decodes(**old_det, img, camp, &predicted);
        const int d = decodes(**new_det, img, camp, &predicted);
        c.range_policy += d;
        if (ap::tag_fix(g.corners_px, calib, camp, tfp)) ++c.geometric;
        double shortest = 1e9;
        for (std::size_t i = 0; i < 4; ++i) {
          shortest = std::min(shortest, (g.corners_px[(i + 1) % 4] - g.corners_px[i]).norm());
        }
        if (shortest >= 10.0 && ap::tag_fix(g.corners_px, calib, camp, tfp)) ++c.geometric_now;
        const int b = std::clamp(static_cast<int>(shortest / 2.0) - 1, 0, kBins - 1);
        ++bins[b].frames;
        bins[b].decoded += d;
      }
    }
    table.emplace_back(r, c);
  }
}

void print(const char* what, const std::vector<std::pair<double, Counts>>& t) {
  std::printf(
      "%s\nrange | frames | before (full frame, dec 2) | ROI at the prediction | range "
      "policy (ROI + upsampling) | geometric acceptance | geometric, shortest edge >= 10 px\n",
      what);
  for (const auto& [r, c] : t) {
    std::printf("%4.0f m | %d | %d (%.0f %%) | %d (%.0f %%) | %d (%.0f %%) | %d (%.0f %%) | %d\n",
                r, c.frames, c.old_policy, 100.0 * c.old_policy / c.frames, c.roi,
                100.0 * c.roi / c.frames, c.range_policy, 100.0 * c.range_policy / c.frames,
                c.geometric, 100.0 * c.geometric / c.frames, c.geometric_now);
  }
}

}  // namespace

TEST(RangeDetection, DecodesTheTagOutToEightMetres) {
  for (bool realistic : {false, true}) {
    std::vector<std::pair<double, Counts>> t;
    SideBin bins[kBins];
    sweep(realistic, t, bins);
    print(realistic ? "realistic frame (gain 0.7, noise 3, MJPG q80)" : "nominal frame", t);
    std::printf("decode rate (range policy) by the tag's shortest edge:\n");
    int big = 0, big_decoded = 0;
    for (int b = 0; b < kBins; ++b) {
      if (bins[b].frames == 0) continue;
      std::printf("  %2d-%2d px: %d/%d\n", 2 * (b + 1), b + 1 < kBins ? 2 * (b + 2) : 999,
                  bins[b].decoded, bins[b].frames);
      if (b >= 5) big += bins[b].frames, big_decoded += bins[b].decoded;  // >= 12 px
    }
    // Measured: no decode below a 10 px shortest edge, ~80 % at 10-12 px, all from 12 px on
    // (the bench's geometric camera accepts from 10 px: trial.cpp).
    EXPECT_GE(big_decoded, big * 95 / 100);
    for (const auto& [r, c] : t) {
      ASSERT_GT(c.frames, 12);
      EXPECT_GE(c.range_policy, c.old_policy) << r << " m";
      if (r <= 6.0) {
        EXPECT_GE(c.range_policy, c.frames * 9 / 10) << r << " m";
      }
      if (r == 8.0) {
        // The 50 deg views' cells are under 1 px across at 8 m: no policy decodes those.
        EXPECT_GE(c.range_policy, c.frames / 2) << r << " m";
        EXPECT_GE(c.range_policy, 2 * c.old_policy) << r << " m";
        EXPECT_LE(c.old_policy, c.frames / 4) << r << " m: the full frame used to miss it";
      }
    }
  }
}

// SPDX-License-Identifier: MIT
// TagDetector on frames drawn here with OpenCV alone (the family bitmap warped by an exact
// homography, 4x supersampled, area-downsampled): the +0.5 px convention fix, ID / size / margin
// rejections, ROI tracking and the fall back to the full frame, the world transform.
#include "airdock/perception/tag_detector.hpp"

#include <cstdio>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "airdock/perception/tag_family.hpp"

namespace ap = airdock::perception;

namespace {

constexpr double kSize = 0.30;

ap::CameraCalibration camera() {
  return ap::pinhole(640, 480, 2.0 * std::atan(320.0 / 600.0));
}

// Frontal tag (R_C_T = I) centred at (x, y, z) in the camera frame; returns the image and the
// true corners in OpenCV's convention.
cv::Mat draw(int id, double x, double y, double z, std::array<Eigen::Vector2d, 4>& truth) {
  const ap::CameraCalibration c = camera();
  const auto bm = ap::tag_bitmap("tag36h11", id);
  const int n = bm->total_width + 2;  // one extra white cell around the family's ring
  cv::Mat tex(n, n, CV_8UC1, cv::Scalar(215));
  for (int r = 0; r < bm->total_width; ++r) {
    for (int q = 0; q < bm->total_width; ++q) {
      tex.at<std::uint8_t>(r + 1, q + 1) =
          bm->pixels[static_cast<std::size_t>(r * bm->total_width + q)] > 127 ? 215 : 25;
    }
  }
  const double cell = kSize / bm->width_at_border;
  const int ss = 4;
  // Texture cell (i, j) covers tag-frame [(i - n/2) cell, (i + 1 - n/2) cell]; image pixel
  // centre u covers [u - 0.5, u + 0.5]. Map the cell corners into the supersampled image.
  std::vector<cv::Point2f> src, dst;
  for (auto [i, j] : {std::pair{0, 0}, {n, 0}, {n, n}, {0, n}}) {
    const double a = (i - 0.5 * n) * cell;
    const double b = (j - 0.5 * n) * cell;
    const double u = c.fx_px * (x + a) / z + c.cx_px;
    const double v = c.fy_px * (y + b) / z + c.cy_px;
    // Texture pixel i has its centre at i, so its left edge is at i - 0.5; image position u is
    // supersampled position (u + 0.5) * ss - 0.5.
    src.emplace_back(static_cast<float>(i - 0.5), static_cast<float>(j - 0.5));
    dst.emplace_back(static_cast<float>((u + 0.5) * ss - 0.5),
                     static_cast<float>((v + 0.5) * ss - 0.5));
  }
  const cv::Mat H = cv::getPerspectiveTransform(src, dst);
  cv::Mat big(c.height_px * ss, c.width_px * ss, CV_8UC1, cv::Scalar(160));
  cv::warpPerspective(tex, big, H, big.size(), cv::INTER_NEAREST, cv::BORDER_TRANSPARENT);
  cv::Mat img;
  cv::resize(big, img, cv::Size(c.width_px, c.height_px), 0, 0, cv::INTER_AREA);
  cv::GaussianBlur(img, img, cv::Size(0, 0), 0.7);
  const auto obj = ap::tag_object_points(kSize);
  for (std::size_t k = 0; k < 4; ++k) {
    truth[k] = ap::project(c, Eigen::Vector3d(x, y, z) + obj[k]);
  }
  return img;
}

ap::ImageView view(const cv::Mat& m) {
  return {m.data, m.cols, m.rows, static_cast<int>(m.step[0])};
}

}  // namespace

TEST(TagDetector, CornersInOpenCvConventionAndPose) {
  std::array<Eigen::Vector2d, 4> truth;
  const cv::Mat img = draw(0, 0.11, -0.07, 2.5, truth);
  auto det = ap::TagDetector::create({}, camera());
  ASSERT_TRUE(det.has_value());
  const auto res = (*det)->detect(view(img), 0, {});
  ASSERT_TRUE(res.has_value());
  ASSERT_EQ(res->detections.size(), 1U);
  const ap::TagDetection& d = res->detections[0];
  double worst = 0.0;
  Eigen::Vector2d bias = Eigen::Vector2d::Zero();
  for (std::size_t k = 0; k < 4; ++k) {
    worst = std::max(worst, (d.corners_px[k] - truth[k]).norm());
    bias += 0.25 * (d.corners_px[k] - truth[k]);
  }
  std::printf("corner error max %.3f px, mean (%.3f, %.3f) px\n", worst, bias.x(), bias.y());
  // This drawing is only 4x supersampled with nearest-neighbour texture lookups (edges quantised
  // to 1/8 px); the sub-0.1 px accuracy is shown on the ray-cast golden frames. What matters here:
  // the +0.5 px apriltag offset is gone (it would show as a (0.5, 0.5) bias).
  EXPECT_LT(worst, 0.25);
  EXPECT_LT(bias.norm(), 0.2);
  EXPECT_LT((d.pose.chosen.t_C_T - Eigen::Vector3d(0.11, -0.07, 2.5)).norm(), 0.005);
  // Identity vehicle pose and extrinsics: world = camera frame.
  EXPECT_LT((d.p_W_tag - d.pose.chosen.t_C_T).norm(), 1e-12);
  EXPECT_LT((d.p_W_bar - (d.p_W_tag + d.R_W_T * Eigen::Vector3d(0.0, 0.2, 0.0))).norm(), 1e-12);
  EXPECT_GT(d.cov_W.trace(), 0.0);
}

TEST(TagDetector, WorldTransformUsesExtrinsicsAndVehiclePose) {
  std::array<Eigen::Vector2d, 4> truth;
  const cv::Mat img = draw(0, 0.0, 0.0, 3.0, truth);
  ap::CameraCalibration c = camera();
  c.R_F_C = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  c.t_F_C = Eigen::Vector3d(0.1, 0.02, -0.05);
  auto det = ap::TagDetector::create({}, c);
  ASSERT_TRUE(det.has_value());
  ap::RigidPose veh;
  veh.R = Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  veh.p = Eigen::Vector3d(3.0, -2.0, -10.0);
  const auto res = (*det)->detect(view(img), 0, veh);
  ASSERT_TRUE(res.has_value());
  ASSERT_EQ(res->detections.size(), 1U);
  const ap::TagDetection& d = res->detections[0];
  const Eigen::Vector3d expect = veh.p + veh.R * (c.t_F_C + c.R_F_C * d.pose.chosen.t_C_T);
  EXPECT_LT((d.p_W_tag - expect).norm(), 1e-12);
}

TEST(TagDetector, RejectsOtherIdsTinyTagsAndLowMargins) {
  std::array<Eigen::Vector2d, 4> truth;
  auto det = ap::TagDetector::create({}, camera());
  ASSERT_TRUE(det.has_value());
  const cv::Mat other = draw(3, 0.0, 0.0, 2.5, truth);
  auto res = (*det)->detect(view(other), 0, {});
  ASSERT_TRUE(res.has_value());
  EXPECT_TRUE(res->detections.empty());
  EXPECT_EQ(res->rejected_id, 1);

  ap::DetectorConfig cfg;
  cfg.min_side_px = 100.0;  // the 72 px tag is "tiny" for this configuration
  auto small = ap::TagDetector::create(cfg, camera());
  const cv::Mat img = draw(0, 0.0, 0.0, 2.5, truth);
  res = (*small)->detect(view(img), 0, {});
  EXPECT_TRUE(res->detections.empty());
  EXPECT_EQ(res->rejected_small, 1);

  cfg = {};
  cfg.min_decision_margin = 1000.0;
  auto strict = ap::TagDetector::create(cfg, camera());
  res = (*strict)->detect(view(img), 0, {});
  EXPECT_TRUE(res->detections.empty());
  EXPECT_EQ(res->rejected_margin, 1);
}

TEST(TagDetector, TracksInRoiAndFallsBackToFullFrame) {
  std::array<Eigen::Vector2d, 4> truth;
  auto det = ap::TagDetector::create({}, camera());
  ASSERT_TRUE(det.has_value());
  auto r0 = (*det)->detect(view(draw(0, 0.0, 0.0, 2.5, truth)), 0, {});
  EXPECT_EQ(r0->mode, ap::SearchMode::kFullFrame);
  EXPECT_TRUE((*det)->tracking());
  auto r1 = (*det)->detect(view(draw(0, 0.03, 0.01, 2.5, truth)), 33'333, {});
  EXPECT_EQ(r1->mode, ap::SearchMode::kRoi);
  ASSERT_EQ(r1->detections.size(), 1U);
  EXPECT_LT(r1->roi_w * r1->roi_h, 640 * 480 / 8);
  EXPECT_LT((r1->detections[0].corners_px[0] - truth[0]).norm(), 0.25);
  // The tag jumps across the image: the ROI misses, the full frame finds it in the same call.
  auto r2 = (*det)->detect(view(draw(0, -0.9, 0.5, 2.5, truth)), 66'666, {});
  EXPECT_EQ(r2->mode, ap::SearchMode::kRoiThenFullFrame);
  EXPECT_EQ(r2->detections.size(), 1U);
  // Gone: the full frame is searched too, and the track is dropped.
  const cv::Mat empty(480, 640, CV_8UC1, cv::Scalar(160));
  auto r3 = (*det)->detect(view(empty), 99'999, {});
  EXPECT_TRUE(r3->detections.empty());
  EXPECT_FALSE((*det)->tracking());
  auto r4 = (*det)->detect(view(empty), 133'333, {});
  EXPECT_EQ(r4->mode, ap::SearchMode::kFullFrame);
  // Timeout: a track older than track_timeout_us is not used.
  (void)(*det)->detect(view(draw(0, 0.0, 0.0, 2.5, truth)), 200'000, {});
  auto r5 = (*det)->detect(view(draw(0, 0.0, 0.0, 2.5, truth)), 2'000'000, {});
  EXPECT_EQ(r5->mode, ap::SearchMode::kFullFrame);
}

// Range policy (issue 15): a far tag (13 px) is missed by the full-frame search at decimation 2;
// with a prediction 0.1 m off, the ROI around it is upsampled and the tag found, its corners
// mapped back to the frame's pixels (a wrong scale or half-pixel offset would show here).
TEST(TagDetector, FarTagFoundAtThePredictionByUpsampling) {
  std::array<Eigen::Vector2d, 4> truth;
  const cv::Mat img = draw(0, 0.8, -0.5, 14.0, truth);
  auto det = ap::TagDetector::create({}, camera());
  ASSERT_TRUE(det.has_value());
  auto blind = (*det)->detect(view(img), 0, {});
  ASSERT_TRUE(blind.has_value());
  EXPECT_EQ(blind->mode, ap::SearchMode::kFullFrame);
  EXPECT_TRUE(blind->detections.empty());
  (*det)->set_prediction(0, Eigen::Vector3d(0.9, -0.45, 14.1), 0.1);
  auto res = (*det)->detect(view(img), 10'000, {});
  ASSERT_TRUE(res.has_value());
  EXPECT_TRUE(res->predicted);
  EXPECT_GE(res->upsample, 2);
  EXPECT_EQ(res->mode, ap::SearchMode::kRoi);
  ASSERT_EQ(res->detections.size(), 1U);
  double worst = 0.0;
  for (std::size_t k = 0; k < 4; ++k) {
    worst = std::max(worst, (res->detections[0].corners_px[k] - truth[k]).norm());
  }
  std::printf("far tag (13 px): corner error max %.3f px, upsampled x%d\n", worst, res->upsample);
  EXPECT_LT(worst, 0.35);
  EXPECT_LT((res->detections[0].pose.chosen.t_C_T - Eigen::Vector3d(0.8, -0.5, 14.0)).norm(), 0.3);
}

TEST(TagDetector, StaleOrInvalidPredictionIsNotSearched) {
  std::array<Eigen::Vector2d, 4> truth;
  const cv::Mat img = draw(0, 0.8, -0.5, 14.0, truth);
  auto det = ap::TagDetector::create({}, camera());
  ASSERT_TRUE(det.has_value());
  (*det)->set_prediction(0, Eigen::Vector3d(0.8, -0.5, 14.0), 0.1);
  auto old = (*det)->detect(view(img), 600'000, {});  // older than prediction_timeout_us
  EXPECT_FALSE(old->predicted);
  EXPECT_EQ(old->mode, ap::SearchMode::kFullFrame);
  (*det)->set_prediction(0, Eigen::Vector3d(0.8, -0.5, 14.0), 0.0);  // sigma 0: cleared
  auto none = (*det)->detect(view(img), 10'000, {});
  EXPECT_FALSE(none->predicted);
  (*det)->set_prediction(0, Eigen::Vector3d(std::nan(""), 0.0, 14.0), 0.1);
  none = (*det)->detect(view(img), 10'000, {});
  EXPECT_FALSE(none->predicted);
  ap::DetectorConfig bad;
  bad.max_upsample = 9;
  EXPECT_FALSE(ap::TagDetector::create(bad, camera()).has_value());
}

TEST(TagFamily, Bitmaps) {
  const auto b = ap::tag_bitmap("tag36h11", 0);
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->total_width, 10);
  EXPECT_EQ(b->width_at_border, 8);
  EXPECT_EQ(b->pixels.size(), 100U);
  EXPECT_EQ(b->pixels[0], 255);  // white ring
  EXPECT_EQ(b->pixels[11], 0);   // black border
  EXPECT_EQ(ap::tag_bitmap("nope", 0).error(), ap::TagFamilyError::kUnknownFamily);
  EXPECT_EQ(ap::tag_bitmap("tag36h11", 587).error(), ap::TagFamilyError::kBadId);
  EXPECT_TRUE(ap::known_family("tag25h9"));
}

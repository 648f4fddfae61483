// SPDX-License-Identifier: MIT
// The synthetic camera on its own: configuration errors, determinism, geometry of the rendered
// tag (pixel values at known points, corner projection against OpenCV), motion blur, and the
// documented default mount keeping the tag in view until the last half metre.
#include "airdock/camera/synthetic_camera.hpp"

#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace ac = airdock::camera;
namespace ap = airdock::perception;

namespace {

ac::ImageEffects clean() {
  ac::ImageEffects fx;
  fx.blur_sigma_px = 0.0;
  fx.noise_sigma = 0.0;
  return fx;
}

// Camera at the world origin looking north (z_C = x_W), x_C east, y_C down.
ap::RigidPose camera_looking_north() {
  ap::RigidPose c;
  c.R.col(0) = Eigen::Vector3d::UnitY();
  c.R.col(1) = Eigen::Vector3d::UnitZ();
  c.R.col(2) = Eigen::Vector3d::UnitX();
  return c;
}

}  // namespace

TEST(SyntheticCamera, RejectsBadConfiguration) {
  ac::PlatformGeometry g;
  EXPECT_EQ(ac::SyntheticCamera::create(ap::CameraCalibration{}, g, clean()).error(),
            ac::CameraError::kBadCalibration);
  g.family = "tag99h99";
  EXPECT_EQ(ac::SyntheticCamera::create(ac::default_calibration(), g, clean()).error(),
            ac::CameraError::kUnknownFamily);
  g = {};
  g.tag_id = 100000;
  EXPECT_EQ(ac::SyntheticCamera::create(ac::default_calibration(), g, clean()).error(),
            ac::CameraError::kBadTagId);
  g = {};
  g.tag_size_m = -1;
  EXPECT_EQ(ac::SyntheticCamera::create(ac::default_calibration(), g, clean()).error(),
            ac::CameraError::kBadGeometry);
  ac::ImageEffects fx = clean();
  fx.supersample = 0;
  EXPECT_EQ(ac::SyntheticCamera::create(ac::default_calibration(), {}, fx).error(),
            ac::CameraError::kBadEffects);
}

TEST(SyntheticCamera, FrontalTagPixelsAndCorners) {
  ap::CameraCalibration c = ap::pinhole(640, 480, 60.0 * M_PI / 180.0);
  ac::PlatformGeometry g;
  g.draw_bar = false;
  g.draw_a_frame = false;
  auto cam = ac::SyntheticCamera::create(c, g, clean());
  ASSERT_TRUE(cam.has_value());
  const ap::RigidPose tag = ac::upright_tag_pose({2.0, 0.0, 0.0}, -Eigen::Vector3d::UnitX());
  const cv::Mat img = cam->render(camera_looking_north(), tag, 0);
  ASSERT_EQ(img.rows, 480);
  ASSERT_EQ(img.cols, 640);
  // The tag's black border (cell 1 of the 10-cell bitmap, inside the extra white cell) and the
  // white ring: sample them through the projection.
  const double cell = g.tag_size_m / 8.0;
  auto px_of = [&](double a, double b) {  // tag-frame (x, y) -> pixel
    const Eigen::Vector3d p_W = tag.p + tag.R * Eigen::Vector3d(a, b, 0.0);
    return ap::project(c, camera_looking_north().R.transpose() * p_W);
  };
  const Eigen::Vector2d black = px_of(-3.5 * cell, 0.0);   // inside the left black border column
  const Eigen::Vector2d white = px_of(-4.5 * cell, 0.0);   // the family's white ring
  const Eigen::Vector2d margin = px_of(-5.5 * cell, 0.0);  // our extra margin
  EXPECT_EQ(img.at<std::uint8_t>(cvRound(black.y()), cvRound(black.x())), 25);
  EXPECT_EQ(img.at<std::uint8_t>(cvRound(white.y()), cvRound(white.x())), 215);
  EXPECT_EQ(img.at<std::uint8_t>(cvRound(margin.y()), cvRound(margin.x())), 215);
  // Exact area coverage: a pixel straddling the black/white border edge at half coverage is mid
  // grey. Place the edge on a pixel boundary + 0.5 by construction: find the column where the
  // edge projects and check the value is the coverage-weighted mean.
  const Eigen::Vector2d edge = px_of(-4.0 * cell, 0.0);
  const int u = cvRound(edge.x());
  const double white_left = std::clamp(edge.x() - (u - 0.5), 0.0, 1.0);
  const double expect2 = 215.0 * white_left + 25.0 * (1.0 - white_left);
  EXPECT_NEAR(img.at<std::uint8_t>(cvRound(edge.y()), u), expect2, 190.0 / 32.0 + 1.0);
}

TEST(SyntheticCamera, GeometricModeMatchesOpenCvProjection) {
  ap::CameraCalibration c = ac::default_calibration();
  auto cam = ac::SyntheticCamera::create(c, {}, clean());
  ASSERT_TRUE(cam.has_value());
  ap::RigidPose cw = camera_looking_north();
  cw.R = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()).toRotationMatrix() * cw.R;
  const ap::RigidPose tag = ac::upright_tag_pose({3.0, 0.4, -0.2}, {-1.0, 0.2, 0.0});
  const ac::GeometricObservation o = cam->project_corners(cw, tag, 1000, 0.0);
  EXPECT_TRUE(o.in_view);
  const Eigen::Matrix3d R_C_T = cw.R.transpose() * tag.R;
  const Eigen::Vector3d t_C = cw.R.transpose() * (tag.p - cw.p);
  cv::Mat rv;
  cv::Mat Rm(3, 3, CV_64F);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) Rm.at<double>(i, j) = R_C_T(i, j);
  cv::Rodrigues(Rm, rv);
  std::vector<cv::Point3d> obj;
  for (const auto& p : ap::tag_object_points(0.30)) obj.emplace_back(p.x(), p.y(), p.z());
  std::vector<cv::Point2d> px;
  const cv::Matx33d K(c.fx_px, 0, c.cx_px, 0, c.fy_px, c.cy_px, 0, 0, 1);
  cv::projectPoints(obj, rv, cv::Vec3d(t_C.x(), t_C.y(), t_C.z()), K,
                    std::vector<double>(c.dist.begin(), c.dist.end()), px);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(o.corners_true_px[i].x(), px[i].x, 1e-6);
    EXPECT_NEAR(o.corners_true_px[i].y(), px[i].y, 1e-6);
  }
  // Noise: deterministic per (seed, t), different across t.
  const auto n1 = cam->project_corners(cw, tag, 5, 0.5);
  const auto n2 = cam->project_corners(cw, tag, 5, 0.5);
  const auto n3 = cam->project_corners(cw, tag, 6, 0.5);
  EXPECT_EQ(n1.corners_px[0], n2.corners_px[0]);
  EXPECT_NE(n1.corners_px[0], n3.corners_px[0]);
  // Seen from behind: not in view.
  const ap::RigidPose back = ac::upright_tag_pose({3.0, 0.0, 0.0}, {1.0, 0.0, 0.0});
  EXPECT_FALSE(cam->project_corners(cw, back, 0, 0.0).in_view);
}

TEST(SyntheticCamera, DeterministicNoiseAndExposure) {
  auto cam = ac::SyntheticCamera::create(ac::default_calibration(), {}, ac::ImageEffects{});
  ASSERT_TRUE(cam.has_value());
  const ap::RigidPose tag = ac::upright_tag_pose({4.0, 0.0, -0.5}, -Eigen::Vector3d::UnitX());
  const cv::Mat a = cam->render(camera_looking_north(), tag, 1000);
  const cv::Mat b = cam->render(camera_looking_north(), tag, 1000);
  const cv::Mat c = cam->render(camera_looking_north(), tag, 2000);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0.0);
  ac::SyntheticCamera bright = *cam;
  bright.effects().gain = 1.2;
  EXPECT_GT(cv::mean(bright.render(camera_looking_north(), tag, 1000))[0], cv::mean(a)[0] + 10.0);
  // Background only: no platform pixels (tag black is darker than the sky gradient).
  double mn = 0.0;
  cv::minMaxLoc(cam->render_background(0), &mn);
  EXPECT_GT(mn, 120.0);
}

// The camera reuses its frame buffers (and render_into the caller's frame): a frame must not
// depend on what was rendered before it, nor on which copy of the camera renders it.
TEST(SyntheticCamera, ReusedBuffersGiveTheSameFrames) {
  ac::ImageEffects fx;  // blur and noise on
  fx.motion_blur_subframes = 4;
  auto cam = ac::SyntheticCamera::create(ac::default_calibration(), {}, fx);
  ASSERT_TRUE(cam.has_value());
  const ap::RigidPose near = ac::upright_tag_pose({1.5, 0.0, -0.3}, -Eigen::Vector3d::UnitX());
  const ap::RigidPose far = ac::upright_tag_pose({6.0, 0.5, -0.8}, -Eigen::Vector3d::UnitX());
  ac::Twist moving;
  moving.v_W_mps = Eigen::Vector3d(0.5, 0.2, 0.0);
  const ac::Twist still;
  const ac::SyntheticCamera fresh = *cam;
  const cv::Mat ref_far = fresh.render(camera_looking_north(), far, 3000);
  const cv::Mat ref_blur =
      ac::SyntheticCamera(*cam).render(camera_looking_north(), moving, near, still, 4000);
  cv::Mat frame;
  cam->render_into(frame, camera_looking_north(), near, 1000);  // a large region first
  const uchar* data = frame.data;
  cam->render_into(frame, camera_looking_north(), far, 3000);  // then a small one
  EXPECT_EQ(frame.data, data);                                 // the same memory
  EXPECT_EQ(cv::norm(frame, ref_far, cv::NORM_INF), 0.0);
  cam->render_into(frame, camera_looking_north(), moving, near, still, 4000);
  EXPECT_EQ(cv::norm(frame, ref_blur, cv::NORM_INF), 0.0);
  // A frame kept from render() is not overwritten by later renders.
  const cv::Mat kept = cam->render(camera_looking_north(), far, 3000);
  cam->render_into(frame, camera_looking_north(), near, 1000);
  EXPECT_EQ(cv::norm(kept, ref_far, cv::NORM_INF), 0.0);
  // A wrong-sized output is replaced.
  cv::Mat small(10, 10, CV_8UC3);
  cam->render_into(small, camera_looking_north(), far, 3000);
  EXPECT_EQ(cv::norm(small, ref_far, cv::NORM_INF), 0.0);
}

TEST(SyntheticCamera, MotionBlurSmearsAlongTheMotion) {
  ac::ImageEffects fx = clean();
  fx.motion_blur_subframes = 8;
  fx.exposure_s = 0.01;
  auto cam = ac::SyntheticCamera::create(ap::pinhole(640, 480, 1.0), {}, fx);
  ASSERT_TRUE(cam.has_value());
  const ap::RigidPose tag = ac::upright_tag_pose({2.0, 0.0, 0.0}, -Eigen::Vector3d::UnitX());
  ac::Twist still;
  ac::Twist spin;
  spin.w_W_radps = Eigen::Vector3d(0.0, 0.0, 3.0);  // yaw 3 rad/s: ~17 px smear at f = 577
  const cv::Mat sharp = cam->render(camera_looking_north(), still, tag, still, 0);
  const cv::Mat blurred = cam->render(camera_looking_north(), spin, tag, still, 0);
  cv::Mat gx_s, gx_b;
  cv::Sobel(sharp, gx_s, CV_32F, 1, 0);
  cv::Sobel(blurred, gx_b, CV_32F, 1, 0);
  EXPECT_LT(cv::norm(gx_b, cv::NORM_INF), 0.5 * cv::norm(gx_s, cv::NORM_INF));
}

TEST(SyntheticCamera, DefaultMountKeepsTagInViewUntilLastHalfMetre) {
  // Level approach from the south at the bar's height: the gate (0.15 m above the body origin,
  // an assumption of this check) flies straight at the bar. The tag hangs 0.2 m above the bar.
  const ap::CameraCalibration c = ac::default_calibration();
  auto cam = ac::SyntheticCamera::create(c, {}, clean());
  ASSERT_TRUE(cam.has_value());
  const Eigen::Vector3d bar(10.0, 0.0, -5.0);
  const ap::RigidPose tag =
      ac::upright_tag_pose(bar + Eigen::Vector3d(0, 0, -0.2), -Eigen::Vector3d::UnitX());
  const Eigen::Vector3d r_gate(0.0, 0.0, -0.15);
  double closest_in_view = 1e9;
  for (double d = 8.0; d >= 0.2; d -= 0.05) {
    ap::RigidPose veh;
    veh.p = bar - r_gate - Eigen::Vector3d(d, 0.0, 0.0);
    const auto o = cam->project_corners(ap::camera_pose_in_world(veh, c), tag, 0, 0.0);
    if (d >= 0.5) {
      EXPECT_TRUE(o.in_view) << "gate-to-bar distance " << d << " m";
    }
    if (o.in_view) closest_in_view = std::min(closest_in_view, d);
  }
  std::printf("default mount: tag fully in view down to a gate-to-bar distance of %.2f m\n",
              closest_in_view);
}

TEST(SyntheticCamera, SameCalibrationFileDrivesCameraAndDetector) {
  const std::string path = testing::TempDir() + "/airdock_default_camera.yml";
  ASSERT_TRUE(ap::save_calibration(path, ac::default_calibration()).has_value());
  const auto loaded = ap::load_calibration(path);
  ASSERT_TRUE(loaded.has_value());
  ac::ImageEffects fx = clean();
  auto a = ac::SyntheticCamera::create(ac::default_calibration(), {}, fx);
  auto b = ac::SyntheticCamera::create(*loaded, {}, fx);
  ASSERT_TRUE(a && b);
  const ap::RigidPose tag = ac::upright_tag_pose({3.0, 0.2, -0.3}, -Eigen::Vector3d::UnitX());
  const cv::Mat ia = a->render(camera_looking_north(), tag, 0);
  const cv::Mat ib = b->render(camera_looking_north(), tag, 0);
  EXPECT_EQ(cv::norm(ia, ib, cv::NORM_INF), 0.0);
  EXPECT_TRUE(ap::TagDetector::create(ac::detector_config_for({}), *loaded).has_value());
}

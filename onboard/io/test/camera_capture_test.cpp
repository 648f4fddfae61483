// SPDX-License-Identifier: MIT
// Camera adapter: the stamping rule, configuration errors, a missing device, and frames from an
// image sequence (OpenCV's image backend standing in for a V4L2 device) stamped by the clock.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "airdock/io/camera_capture.hpp"

using namespace airdock::io::camera;
using airdock::micros_t;

TEST(CameraStamp, DriverStampUsedOnlyWhenPlausible) {
  // Driver stamp 12 ms before grab() returned: used as is.
  auto s = choose_capture_time(1'000'988.0, 1'001'000'000, 30'000, 500'000);
  EXPECT_TRUE(s.driver);
  EXPECT_EQ(s.capture_us, 1'000'988'000);
  // Stamp in the future (another clock) or too old: grab time minus latency.
  s = choose_capture_time(2'000'000.0, 1'001'000'000, 30'000, 500'000);
  EXPECT_FALSE(s.driver);
  EXPECT_EQ(s.capture_us, 1'000'970'000);
  s = choose_capture_time(1'000'000.0, 1'001'000'000, 30'000, 500'000);  // 1 s old
  EXPECT_FALSE(s.driver);
  EXPECT_FALSE(choose_capture_time(0.0, 5000, 100, 500'000).driver);  // "first capture" 0
  EXPECT_FALSE(choose_capture_time(std::nullopt, 5000, 100, 500'000).driver);
  EXPECT_EQ(choose_capture_time(NAN, 5000, 100, 500'000).capture_us, 4900);
}

TEST(CameraCapture, ConfigurationAndDeviceErrors) {
  auto clock = [] { return micros_t{0}; };
  CameraConfig c;
  c.width = 0;
  EXPECT_EQ(CameraCapture::open(c, clock).error(), CameraError::BadConfig);
  c = CameraConfig{};
  c.fourcc = "MJPEG";
  EXPECT_EQ(CameraCapture::open(c, clock).error(), CameraError::BadConfig);
  c = CameraConfig{};
  c.exposure_us = -5;
  EXPECT_EQ(CameraCapture::open(c, clock).error(), CameraError::BadConfig);
  c = CameraConfig{};
  EXPECT_EQ(CameraCapture::open(c, nullptr).error(), CameraError::BadConfig);
  c = CameraConfig{};
  c.device = "/dev/airdock-no-such-video";
  EXPECT_EQ(CameraCapture::open(c, clock).error(), CameraError::OpenFailed);
}

TEST(CameraCapture, ImageSequenceFramesAreStampedAndCounted) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("airdock_io_camera_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (int i = 0; i < 3; ++i) {
    cv::Mat img(48, 64, CV_8UC3, cv::Scalar(10.0 * i, 20, 30));
    ASSERT_TRUE(cv::imwrite((dir / ("f_" + std::to_string(i) + ".png")).string(), img));
  }
  micros_t now = 5'000'000;
  CameraConfig c;
  c.device = (dir / "f_%01d.png").string();
  c.use_v4l2 = false;
  c.width = 64;
  c.height = 48;
  c.latency_us = 25'000;
  auto cam = CameraCapture::open(c, [&now] { return now += 33'333; });
  ASSERT_TRUE(cam) << to_string(cam.error());
  for (int i = 0; i < 3; ++i) {
    auto f = (*cam)->grab();
    ASSERT_TRUE(f) << i;
    EXPECT_EQ(f->seq, static_cast<std::uint64_t>(i));
    EXPECT_FALSE(f->driver_stamp);
    EXPECT_EQ(f->capture_us, 5'000'000 + 33'333 * (i + 1) - 25'000);
    EXPECT_EQ(f->image.at<cv::Vec3b>(0, 0)[0], 10 * i);
  }
  EXPECT_EQ((*cam)->grab().error(), CameraError::GrabFailed);  // end of the sequence

  c.width = 640;  // the source is 64x48: not what the calibration is for
  EXPECT_EQ(CameraCapture::open(c, [] { return micros_t{0}; }).error(),
            CameraError::FormatRejected);
  std::filesystem::remove_all(dir);
}

// SPDX-License-Identifier: MIT
#include "airdock/io/camera_capture.hpp"

#include <cmath>
#include <opencv2/videoio.hpp>

namespace airdock::io::camera {

const char* to_string(CameraError e) {
  switch (e) {
    case CameraError::BadConfig:
      return "bad camera configuration (size, rate or fourcc)";
    case CameraError::OpenFailed:
      return "cannot open the camera device";
    case CameraError::FormatRejected:
      return "camera delivers another image size than configured";
    case CameraError::RateRejected:
      return "camera runs at another frame rate than configured";
    case CameraError::ExposureRejected:
      return "camera refuses the manual exposure (no settable exposure control)";
    case CameraError::GrabFailed:
      return "no frame from the camera";
    case CameraError::RetrieveFailed:
      return "frame could not be decoded";
    case CameraError::kCount:
      break;
  }
  return "?";
}

StampChoice choose_capture_time(std::optional<double> driver_ms, micros_t grab_return_us,
                                micros_t latency_us, micros_t max_driver_age_us) {
  if (driver_ms && std::isfinite(*driver_ms) && *driver_ms > 0) {
    const auto t = static_cast<micros_t>(std::llround(*driver_ms * 1000.0));
    if (t <= grab_return_us && grab_return_us - t <= max_driver_age_us) return {t, true};
  }
  return {grab_return_us - latency_us, false};
}

CameraCapture::CameraCapture(std::unique_ptr<cv::VideoCapture> cap, const CameraConfig& cfg,
                             Clock clock)
    : cap_(std::move(cap)), cfg_(cfg), clock_(std::move(clock)) {}

CameraCapture::~CameraCapture() = default;

Expected<std::unique_ptr<CameraCapture>, CameraError> CameraCapture::open(const CameraConfig& cfg,
                                                                          Clock clock) {
  if (cfg.width <= 0 || cfg.height <= 0 || !(cfg.fps > 0) ||
      !(cfg.fourcc.empty() || cfg.fourcc.size() == 4) || !clock ||
      (cfg.exposure_us && !(*cfg.exposure_us > 0)))
    return unexpected(CameraError::BadConfig);
  auto cap = std::make_unique<cv::VideoCapture>();
  if (!cap->open(cfg.device, cfg.use_v4l2 ? cv::CAP_V4L2 : cv::CAP_ANY) || !cap->isOpened())
    return unexpected(CameraError::OpenFailed);
  if (cfg.use_v4l2) {
    // The order matters for many UVC drivers: format first, then size, then rate.
    if (!cfg.fourcc.empty())
      cap->set(cv::CAP_PROP_FOURCC,
               cv::VideoWriter::fourcc(cfg.fourcc[0], cfg.fourcc[1], cfg.fourcc[2], cfg.fourcc[3]));
    cap->set(cv::CAP_PROP_FRAME_WIDTH, cfg.width);
    cap->set(cv::CAP_PROP_FRAME_HEIGHT, cfg.height);
    cap->set(cv::CAP_PROP_FPS, cfg.fps);
    if (cfg.exposure_us) {
      if (!cap->set(cv::CAP_PROP_AUTO_EXPOSURE, 1) ||                  // V4L2_EXPOSURE_MANUAL
          !cap->set(cv::CAP_PROP_EXPOSURE, *cfg.exposure_us / 100.0))  // 100 us units
        return unexpected(CameraError::ExposureRejected);
    } else {
      cap->set(cv::CAP_PROP_AUTO_EXPOSURE, 3);  // V4L2_EXPOSURE_APERTURE_PRIORITY
    }
    cap->set(cv::CAP_PROP_BUFFERSIZE, 1);  // newest frame, not a stale queue
  }
  std::unique_ptr<CameraCapture> c(new CameraCapture(std::move(cap), cfg, std::move(clock)));
  c->width_ = static_cast<int>(c->cap_->get(cv::CAP_PROP_FRAME_WIDTH));
  c->height_ = static_cast<int>(c->cap_->get(cv::CAP_PROP_FRAME_HEIGHT));
  c->fps_ = c->cap_->get(cv::CAP_PROP_FPS);
  if (c->width_ != cfg.width || c->height_ != cfg.height)
    return unexpected(CameraError::FormatRejected);
  if (cfg.use_v4l2 && c->fps_ > 0 && std::abs(c->fps_ - cfg.fps) > 0.01 * cfg.fps)
    return unexpected(CameraError::RateRejected);
  return c;
}

Expected<CapturedFrame, CameraError> CameraCapture::grab() {
  if (!cap_->grab()) return unexpected(CameraError::GrabFailed);
  const micros_t grab_return_us = clock_();
  std::optional<double> driver_ms;
  if (cfg_.use_v4l2) driver_ms = cap_->get(cv::CAP_PROP_POS_MSEC);
  CapturedFrame f;
  if (!cap_->retrieve(f.image) || f.image.empty()) return unexpected(CameraError::RetrieveFailed);
  const StampChoice s =
      choose_capture_time(driver_ms, grab_return_us, cfg_.latency_us, cfg_.max_driver_age_us);
  f.capture_us = s.capture_us;
  f.driver_stamp = s.driver;
  f.seq = seq_++;
  return f;
}

}  // namespace airdock::io::camera

// SPDX-License-Identifier: MIT
// Camera capture through OpenCV's V4L2 backend (device, size, rate, pixel format, exposure), each
// frame stamped with its capture time on the companion's monotonic clock.
// Capture time: OpenCV's V4L2 backend reports the driver's buffer timestamp as CAP_PROP_POS_MSEC
// (struct v4l2_buffer.timestamp, CLOCK_MONOTONIC for drivers that set
// V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC, e.g. uvcvideo: the first USB packet of the frame). It is used
// when plausible (not after grab() returned, not older than max_driver_age_us); otherwise the
// time grab() returned minus the configured latency_us (exposure + readout + transfer, measured
// per camera) — choose_capture_time() is that rule, pure and tested.
// A driver stamp after grab() returned is refused: a real camera cannot deliver a frame before
// its stamp, and the vivid test driver in its default "End of Frame" mode stamps the end of a
// frame period it delivers at the start of (tested in the camera VM, vm.CameraV4l2.*).
// Exposure: V4L2 "exposure_absolute" is in 100 us units; manual exposure sets
// CAP_PROP_AUTO_EXPOSURE = 1 (V4L2_EXPOSURE_MANUAL), auto sets 3 (aperture priority). A manual
// exposure the device refuses (no such control, e.g. vivid) is ExposureRejected; auto exposure on
// a device without the control is what that device does anyway, so it is not an error.
// The size read back must equal the configured one (the intrinsics are for that size); a
// camera that silently picks another size is rejected with FormatRejected. The rate read back
// (VIDIOC_G_PARM) must be within 1 % of the configured one, else RateRejected (the driver picks
// the nearest interval it offers); a driver that reports no rate (0) is accepted.
// Ownership: CameraCapture owns the cv::VideoCapture; frames own their pixels (cv::Mat refcount).
// grab() blocks until the next frame (at most the driver's timeout). One thread.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "airdock/expected.hpp"
#include "airdock/time.hpp"

namespace cv {
class VideoCapture;
}

namespace airdock::io::camera {

struct CameraConfig {
  std::string device = "/dev/video0";  // or any OpenCV source with backend Any (tests, replay)
  int width = 1280;
  int height = 720;
  double fps = 30.0;
  std::string fourcc = "MJPG";        // 4 chars; "" leaves the driver's default
  std::optional<double> exposure_us;  // nullopt: auto exposure
  micros_t latency_us = 0;            // used when the driver's stamp is not usable
  micros_t max_driver_age_us = 500'000;
  bool use_v4l2 = true;  // false: let OpenCV pick the backend (image sequences in tests)
};

enum class CameraError : std::uint8_t {
  BadConfig,         // size/rate not positive, fourcc not 4 characters
  OpenFailed,        // device missing or busy
  FormatRejected,    // the device delivers another size than configured
  RateRejected,      // the device runs at another frame rate than configured
  ExposureRejected,  // manual exposure configured, the device has no (settable) exposure control
  GrabFailed,        // no frame (device unplugged, timeout, end of a file source)
  RetrieveFailed,    // frame could not be decoded
  kCount
};
const char* to_string(CameraError e);

struct CapturedFrame {
  cv::Mat image;  // BGR 8-bit as OpenCV delivers it
  micros_t capture_us = 0;
  std::uint64_t seq = 0;
  bool driver_stamp = false;  // true: from the V4L2 buffer timestamp
};

using Clock = std::function<micros_t()>;

// The stamping rule (see the header comment). driver_ms: CAP_PROP_POS_MSEC or nullopt.
struct StampChoice {
  micros_t capture_us;
  bool driver;
};
StampChoice choose_capture_time(std::optional<double> driver_ms, micros_t grab_return_us,
                                micros_t latency_us, micros_t max_driver_age_us);

class CameraCapture {
 public:
  static Expected<std::unique_ptr<CameraCapture>, CameraError> open(const CameraConfig& cfg,
                                                                    Clock clock);
  ~CameraCapture();
  CameraCapture(const CameraCapture&) = delete;
  CameraCapture& operator=(const CameraCapture&) = delete;
  Expected<CapturedFrame, CameraError> grab();
  int width() const { return width_; }
  int height() const { return height_; }
  double fps() const { return fps_; }  // as read back from the driver (0 if unknown)

 private:
  CameraCapture(std::unique_ptr<cv::VideoCapture> cap, const CameraConfig& cfg, Clock clock);
  std::unique_ptr<cv::VideoCapture> cap_;
  CameraConfig cfg_;
  Clock clock_;
  int width_ = 0, height_ = 0;
  double fps_ = 0;
  std::uint64_t seq_ = 0;
};

}  // namespace airdock::io::camera

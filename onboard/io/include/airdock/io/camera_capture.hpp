// SPDX-License-Identifier: MIT
// Camera capture on V4L2 itself (linux/videodev2.h, mmap streaming I/O; no OpenCV): device, size,
// rate, pixel format, exposure; each frame an 8-bit grey image stamped with its capture time on
// the companion's monotonic clock.
// Pixel formats: the configured fourcc (MJPG, YUYV or GREY) is asked for with VIDIOC_S_FMT; the
// driver may answer with another one (a preference, as V4L2 has it). MJPG is decoded with
// libjpeg-turbo straight to grey, YUYV keeps its luma bytes, GREY is copied (io/gray_image.hpp).
// A driver that answers with any other format is FormatRejected.
// Capture time: the driver's buffer timestamp (struct v4l2_buffer.timestamp) when the driver says
// it is CLOCK_MONOTONIC (V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC, e.g. uvcvideo: the first USB packet
// of the frame). It is used when plausible (not after grab() returned, not older than
// max_driver_age_us); otherwise the time grab() returned minus the configured latency_us
// (exposure + readout + transfer, measured per camera) — choose_capture_time() is that rule,
// pure and tested.
// A driver stamp after grab() returned is refused: a real camera cannot deliver a frame before
// its stamp, and the vivid test driver in its default "End of Frame" mode stamps the end of a
// frame period it delivers at the start of (tested in the camera VM, vm.CameraV4l2.*).
// Exposure: V4L2_CID_EXPOSURE_ABSOLUTE is in 100 us units; manual exposure sets
// V4L2_CID_EXPOSURE_AUTO = V4L2_EXPOSURE_MANUAL, auto sets V4L2_EXPOSURE_APERTURE_PRIORITY. A
// manual exposure the device refuses (no such control, e.g. vivid) is ExposureRejected; auto
// exposure on a device without the control is what that device does anyway, so not an error.
// The size read back must equal the configured one (the intrinsics are for that size); a
// camera that silently picks another size is rejected with FormatRejected. The rate read back
// (VIDIOC_G_PARM) must be within 1 % of the configured one, else RateRejected (the driver picks
// the nearest interval it offers); a driver that reports no rate (0) is accepted.
// Buffers: kBuffers mmap buffers stay queued so the driver never waits for us; grab() dequeues
// every filled one and keeps the newest (the others are requeued: a stale queue never builds up
// behind a slow detector). grab() waits at most grab_timeout_ms for a frame (poll), else
// GrabFailed; an unplugged device fails at once (POLLERR / ENODEV).
// errno: after OpenFailed, errno is the failing call's (ENOENT for a missing device, ENOTTY for a
// file that is no V4L2 device) for the caller's message.
// Ownership: CameraCapture owns the file descriptor and the mappings; frames own their pixels.
// One thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "airdock/expected.hpp"
#include "airdock/io/gray_image.hpp"
#include "airdock/time.hpp"

namespace airdock::io::camera {

struct CameraConfig {
  std::string device = "/dev/video0";
  int width = 1280;
  int height = 720;
  double fps = 30.0;
  std::string fourcc = "MJPG";        // 4 chars (MJPG, YUYV, GREY); "" leaves the driver's
  std::optional<double> exposure_us;  // nullopt: auto exposure
  micros_t latency_us = 0;            // used when the driver's stamp is not usable
  micros_t max_driver_age_us = 500'000;
  int grab_timeout_ms = 1000;  // longest wait for one frame
};

enum class CameraError : std::uint8_t {
  BadConfig,         // size/rate not positive, fourcc not 4 characters
  OpenFailed,        // device missing or busy
  FormatRejected,    // another size than configured, or a pixel format we cannot convert
  RateRejected,      // the device runs at another frame rate than configured
  ExposureRejected,  // manual exposure configured, the device has no (settable) exposure control
  GrabFailed,        // no frame (device unplugged, timeout, driver error)
  RetrieveFailed,    // frame could not be decoded
  kCount
};
const char* to_string(CameraError e);

struct CapturedFrame {
  image::GrayImage image;  // 8-bit grey, the configured size
  micros_t capture_us = 0;
  std::uint64_t seq = 0;
  bool driver_stamp = false;  // true: from the V4L2 buffer timestamp
};

using Clock = std::function<micros_t()>;

// The stamping rule (see the header comment). driver_us: the buffer's monotonic timestamp, or
// nullopt when the driver's stamps are on another clock.
struct StampChoice {
  micros_t capture_us;
  bool driver;
};
StampChoice choose_capture_time(std::optional<micros_t> driver_us, micros_t grab_return_us,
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
  std::string fourcc() const;          // the pixel format the driver delivers

  static constexpr int kBuffers = 3;

 private:
  CameraCapture(int fd, const CameraConfig& cfg, Clock clock);
  struct Mapping {
    void* start = nullptr;
    std::size_t length = 0;
  };
  Expected<CapturedFrame, CameraError> convert(const Mapping& m, std::size_t bytes);
  int fd_ = -1;
  CameraConfig cfg_;
  Clock clock_;
  Mapping maps_[kBuffers];
  int n_maps_ = 0;
  bool streaming_ = false;
  std::uint32_t pixfmt_ = 0;
  std::size_t bytesperline_ = 0;
  image::JpegDecoder jpeg_;
  int width_ = 0, height_ = 0;
  double fps_ = 0;
  std::uint64_t seq_ = 0;
};

}  // namespace airdock::io::camera

// SPDX-License-Identifier: MIT
#include "airdock/io/camera_capture.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>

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

StampChoice choose_capture_time(std::optional<micros_t> driver_us, micros_t grab_return_us,
                                micros_t latency_us, micros_t max_driver_age_us) {
  if (driver_us && *driver_us > 0) {
    const micros_t t = *driver_us;
    if (t <= grab_return_us && grab_return_us - t <= max_driver_age_us) return {t, true};
  }
  return {grab_return_us - latency_us, false};
}

namespace {

int xioctl(int fd, unsigned long req, void* arg) {
  int r;
  do r = ::ioctl(fd, req, arg);
  while (r < 0 && errno == EINTR);
  return r;
}

std::uint32_t fourcc_code(const std::string& s) {
  return v4l2_fourcc(s[0], s[1], s[2], s[3]);
}

bool convertible(std::uint32_t f) {
  return f == V4L2_PIX_FMT_MJPEG || f == V4L2_PIX_FMT_JPEG || f == V4L2_PIX_FMT_YUYV ||
         f == V4L2_PIX_FMT_GREY;
}

// Sets a control (VIDIOC_S_CTRL); false when the device has no such control or refuses it.
bool set_control(int fd, std::uint32_t id, std::int32_t value) {
  v4l2_control c{};
  c.id = id;
  c.value = value;
  return xioctl(fd, VIDIOC_S_CTRL, &c) == 0;
}

}  // namespace

CameraCapture::CameraCapture(int fd, const CameraConfig& cfg, Clock clock)
    : fd_(fd), cfg_(cfg), clock_(std::move(clock)) {}

CameraCapture::~CameraCapture() {
  if (streaming_) {
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    xioctl(fd_, VIDIOC_STREAMOFF, &type);
  }
  for (int i = 0; i < n_maps_; ++i) ::munmap(maps_[i].start, maps_[i].length);
  if (fd_ >= 0) ::close(fd_);
}

std::string CameraCapture::fourcc() const {
  std::string s(4, ' ');
  for (int i = 0; i < 4; ++i)
    s[static_cast<std::size_t>(i)] = static_cast<char>((pixfmt_ >> (8 * i)) & 0xff);
  return s;
}

Expected<std::unique_ptr<CameraCapture>, CameraError> CameraCapture::open(const CameraConfig& cfg,
                                                                          Clock clock) {
  if (cfg.width <= 0 || cfg.height <= 0 || !(cfg.fps > 0) ||
      !(cfg.fourcc.empty() || cfg.fourcc.size() == 4) || !clock ||
      (cfg.exposure_us && !(*cfg.exposure_us > 0)) || cfg.grab_timeout_ms <= 0)
    return unexpected(CameraError::BadConfig);
  const int fd = ::open(cfg.device.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return unexpected(CameraError::OpenFailed);
  // From here the capture owns fd (its destructor closes it and undoes what was set up; close()
  // and munmap() leave errno as the failed call set it).
  std::unique_ptr<CameraCapture> c(new CameraCapture(fd, cfg, std::move(clock)));
  v4l2_capability cap{};
  if (xioctl(fd, VIDIOC_QUERYCAP, &cap) < 0) {
    return unexpected(CameraError::OpenFailed);
  }
  const std::uint32_t caps =
      (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
  if (!(caps & V4L2_CAP_VIDEO_CAPTURE) || !(caps & V4L2_CAP_STREAMING)) {
    errno = ENODEV;
    return unexpected(CameraError::OpenFailed);
  }
  // The order matters for many UVC drivers: format and size first, then rate, then controls.
  v4l2_format fmt{};
  fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(fd, VIDIOC_G_FMT, &fmt) < 0) return unexpected(CameraError::FormatRejected);
  fmt.fmt.pix.width = static_cast<std::uint32_t>(cfg.width);
  fmt.fmt.pix.height = static_cast<std::uint32_t>(cfg.height);
  if (!cfg.fourcc.empty()) fmt.fmt.pix.pixelformat = fourcc_code(cfg.fourcc);
  fmt.fmt.pix.field = V4L2_FIELD_NONE;
  if (xioctl(fd, VIDIOC_S_FMT, &fmt) < 0) return unexpected(CameraError::FormatRejected);
  c->width_ = static_cast<int>(fmt.fmt.pix.width);
  c->height_ = static_cast<int>(fmt.fmt.pix.height);
  c->pixfmt_ = fmt.fmt.pix.pixelformat;
  c->bytesperline_ = fmt.fmt.pix.bytesperline;
  if (c->width_ != cfg.width || c->height_ != cfg.height || !convertible(c->pixfmt_))
    return unexpected(CameraError::FormatRejected);

  v4l2_streamparm parm{};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  parm.parm.capture.timeperframe.numerator = 1000;
  parm.parm.capture.timeperframe.denominator =
      static_cast<std::uint32_t>(std::llround(cfg.fps * 1000.0));
  xioctl(fd, VIDIOC_S_PARM, &parm);  // refused by drivers with a fixed rate: G_PARM tells
  parm = {};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(fd, VIDIOC_G_PARM, &parm) == 0 && parm.parm.capture.timeperframe.numerator > 0)
    c->fps_ = static_cast<double>(parm.parm.capture.timeperframe.denominator) /
              parm.parm.capture.timeperframe.numerator;
  if (c->fps_ > 0 && std::abs(c->fps_ - cfg.fps) > 0.01 * cfg.fps)
    return unexpected(CameraError::RateRejected);

  if (cfg.exposure_us) {
    if (!set_control(fd, V4L2_CID_EXPOSURE_AUTO, V4L2_EXPOSURE_MANUAL) ||
        !set_control(fd, V4L2_CID_EXPOSURE_ABSOLUTE,
                     static_cast<std::int32_t>(std::lround(*cfg.exposure_us / 100.0))))
      return unexpected(CameraError::ExposureRejected);
  } else {
    set_control(fd, V4L2_CID_EXPOSURE_AUTO, V4L2_EXPOSURE_APERTURE_PRIORITY);
  }

  // mmap streaming: request, map and queue every buffer, then start (V4L2 API, "Streaming I/O
  // (Memory Mapping)").
  v4l2_requestbuffers req{};
  req.count = kBuffers;
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  if (xioctl(fd, VIDIOC_REQBUFS, &req) < 0 || req.count < 2) {
    return unexpected(CameraError::OpenFailed);  // busy (another process streams) or no memory
  }
  for (std::uint32_t i = 0; i < std::min<std::uint32_t>(req.count, kBuffers); ++i) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = i;
    if (xioctl(fd, VIDIOC_QUERYBUF, &b) < 0) return unexpected(CameraError::OpenFailed);
    void* p = ::mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd, b.m.offset);
    if (p == MAP_FAILED) return unexpected(CameraError::OpenFailed);
    c->maps_[c->n_maps_++] = {p, b.length};
    if (xioctl(fd, VIDIOC_QBUF, &b) < 0) return unexpected(CameraError::OpenFailed);
  }
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(fd, VIDIOC_STREAMON, &type) < 0) {
    return unexpected(CameraError::OpenFailed);
  }
  c->streaming_ = true;
  return c;
}

Expected<CapturedFrame, CameraError> CameraCapture::convert(const Mapping& m, std::size_t bytes) {
  const std::span<const std::uint8_t> data(static_cast<const std::uint8_t*>(m.start),
                                           std::min(bytes, m.length));
  Expected<image::GrayImage, image::ImageError> g = unexpected(image::ImageError::BadSize);
  switch (pixfmt_) {
    case V4L2_PIX_FMT_YUYV:
      g = image::yuyv_to_gray(data, width_, height_, bytesperline_);
      break;
    case V4L2_PIX_FMT_GREY:
      g = image::grey_copy(data, width_, height_, bytesperline_);
      break;
    default:  // MJPEG, JPEG
      g = jpeg_.decode(data, width_, height_);
      break;
  }
  if (!g) return unexpected(CameraError::RetrieveFailed);
  CapturedFrame f;
  f.image = std::move(*g);
  return f;
}

Expected<CapturedFrame, CameraError> CameraCapture::grab() {
  pollfd p{fd_, POLLIN, 0};
  int r;
  do r = ::poll(&p, 1, cfg_.grab_timeout_ms);
  while (r < 0 && errno == EINTR);
  if (r <= 0 || (p.revents & (POLLERR | POLLHUP | POLLNVAL)) || !(p.revents & POLLIN))
    return unexpected(CameraError::GrabFailed);
  // Every filled buffer, keeping the newest: the older ones go straight back to the driver.
  v4l2_buffer newest{};
  bool have = false;
  for (;;) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    if (xioctl(fd_, VIDIOC_DQBUF, &b) < 0) {
      if (errno == EAGAIN && have) break;
      if (have) xioctl(fd_, VIDIOC_QBUF, &newest);
      return unexpected(CameraError::GrabFailed);  // ENODEV after an unplug, EIO
    }
    if (have) xioctl(fd_, VIDIOC_QBUF, &newest);
    newest = b;
    have = true;
  }
  const micros_t grab_return_us = clock_();
  std::optional<micros_t> driver_us;
  if ((newest.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC)
    driver_us = static_cast<micros_t>(newest.timestamp.tv_sec) * 1'000'000 +
                static_cast<micros_t>(newest.timestamp.tv_usec);
  auto f =
      (newest.index < static_cast<std::uint32_t>(n_maps_) && !(newest.flags & V4L2_BUF_FLAG_ERROR))
          ? convert(maps_[newest.index], newest.bytesused)
          : Expected<CapturedFrame, CameraError>(unexpected(CameraError::RetrieveFailed));
  xioctl(fd_, VIDIOC_QBUF, &newest);  // the pixels are copied: the buffer goes back at once
  if (!f) return f;
  const StampChoice s =
      choose_capture_time(driver_us, grab_return_us, cfg_.latency_us, cfg_.max_driver_age_us);
  f->capture_us = s.capture_us;
  f->driver_stamp = s.driver;
  f->seq = seq_++;
  return f;
}

}  // namespace airdock::io::camera

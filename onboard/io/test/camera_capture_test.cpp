// SPDX-License-Identifier: MIT
// Camera adapter: the stamping rule, configuration errors, a missing device and files that are
// no V4L2 device (here), and the real V4L2 driver in the camera VM (CameraV4l2.*, vivid).
#include <gtest/gtest.h>

#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/ioctl.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "airdock/io/camera_capture.hpp"

using namespace airdock::io::camera;
using airdock::micros_t;

TEST(CameraStamp, DriverStampUsedOnlyWhenPlausible) {
  // Driver stamp 12 ms before grab() returned: used as is.
  auto s = choose_capture_time(1'000'988'000, 1'001'000'000, 30'000, 500'000);
  EXPECT_TRUE(s.driver);
  EXPECT_EQ(s.capture_us, 1'000'988'000);
  // Stamp in the future (another clock) or too old: grab time minus latency.
  s = choose_capture_time(2'000'000'000, 1'001'000'000, 30'000, 500'000);
  EXPECT_FALSE(s.driver);
  EXPECT_EQ(s.capture_us, 1'000'970'000);
  s = choose_capture_time(1'000'000'000, 1'001'000'000, 30'000, 500'000);  // 1 s old
  EXPECT_FALSE(s.driver);
  EXPECT_FALSE(choose_capture_time(0, 5000, 100, 500'000).driver);  // "first capture" 0
  EXPECT_EQ(choose_capture_time(std::nullopt, 5000, 100, 500'000).capture_us, 4900);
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

// Files that exist but are no V4L2 capture device: OpenFailed, with errno saying why (the message
// dock_onboard prints).
TEST(CameraCapture, NoV4l2DeviceIsOpenFailedWithItsErrno) {
  CameraConfig c;
  c.device = "/dev/null";
  errno = 0;
  auto r = CameraCapture::open(c, [] { return micros_t{0}; });
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), CameraError::OpenFailed);
  // The kernel answers ENOTTY; qemu-user (the arm64 / armhf test runs) does not forward V4L2
  // ioctls and answers ENOSYS itself.
  EXPECT_TRUE(errno == ENOTTY || errno == ENOSYS) << std::strerror(errno);
  const auto file = std::filesystem::temp_directory_path() /
                    ("airdock_io_camera_test_" + std::to_string(::getpid()));
  {
    std::FILE* f = std::fopen(file.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fclose(f);
  }
  c.device = file.string();
  r = CameraCapture::open(c, [] { return micros_t{0}; });
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), CameraError::OpenFailed);
  std::filesystem::remove(file);
  c.device = "/dev/airdock-no-such-video";
  r = CameraCapture::open(c, [] { return micros_t{0}; });
  EXPECT_EQ(errno, ENOENT);
  c = CameraConfig{};
  c.grab_timeout_ms = 0;
  EXPECT_EQ(CameraCapture::open(c, [] { return micros_t{0}; }).error(), CameraError::BadConfig);
}

// ---- Against a real V4L2 driver -------------------------------------------------------------
// Run only where AIRDOCK_TEST_V4L2_DEVICE names a capture device: the camera VM
// (hil_tests/vm/vm_camera.sh) sets it to the vivid test driver's /dev/video0. Elsewhere (the build
// host has no /dev/video) these are skipped; ctest -L vm runs them as vm.CameraV4l2.*.
namespace {

const char* v4l2_device() {
  const char* d = std::getenv("AIRDOCK_TEST_V4L2_DEVICE");
  return d && *d ? d : nullptr;
}

micros_t monotonic_us() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<micros_t>(ts.tv_sec) * 1'000'000 + ts.tv_nsec / 1000;
}

int xioctl(int fd, unsigned long req, void* arg) {
  int r;
  do r = ::ioctl(fd, req, arg);
  while (r < 0 && errno == EINTR);
  return r;
}

// The discrete frame rates the device offers for this pixel format and size
// (VIDIOC_ENUM_FRAMEINTERVALS), in Hz.
std::vector<double> offered_rates(const char* dev, std::uint32_t fourcc, int w, int h) {
  std::vector<double> out;
  const int fd = ::open(dev, O_RDWR);
  if (fd < 0) return out;
  v4l2_frmivalenum e{};
  e.pixel_format = fourcc;
  e.width = static_cast<std::uint32_t>(w);
  e.height = static_cast<std::uint32_t>(h);
  for (e.index = 0; xioctl(fd, VIDIOC_ENUM_FRAMEINTERVALS, &e) == 0; ++e.index)
    if (e.type == V4L2_FRMIVAL_TYPE_DISCRETE && e.discrete.numerator > 0)
      out.push_back(static_cast<double>(e.discrete.denominator) / e.discrete.numerator);
  ::close(fd);
  return out;
}

// Whether the device has the control (VIDIOC_QUERYCTRL, not disabled).
bool has_control(const char* dev, std::uint32_t id) {
  const int fd = ::open(dev, O_RDWR);
  if (fd < 0) return false;
  v4l2_queryctrl q{};
  q.id = id;
  const bool ok = xioctl(fd, VIDIOC_QUERYCTRL, &q) == 0 && !(q.flags & V4L2_CTRL_FLAG_DISABLED);
  ::close(fd);
  return ok;
}

// Sets a menu control by its name and its item's name (VIDIOC_QUERYCTRL / VIDIOC_QUERYMENU /
// VIDIOC_S_CTRL): vivid's own controls have driver-private ids, their names are its interface.
// Returns false when the device has no such control or item.
bool set_menu_control(const char* dev, const std::string& name, const std::string& item) {
  const int fd = ::open(dev, O_RDWR);
  if (fd < 0) return false;
  bool done = false;
  v4l2_queryctrl q{};
  q.id = V4L2_CTRL_FLAG_NEXT_CTRL;
  while (!done && xioctl(fd, VIDIOC_QUERYCTRL, &q) == 0) {
    if (q.type == V4L2_CTRL_TYPE_MENU && name == reinterpret_cast<const char*>(q.name)) {
      for (int k = q.minimum; k <= q.maximum && !done; ++k) {
        v4l2_querymenu m{};
        m.id = q.id;
        m.index = static_cast<std::uint32_t>(k);
        if (xioctl(fd, VIDIOC_QUERYMENU, &m) == 0 &&
            item == reinterpret_cast<const char*>(m.name)) {
          v4l2_control c{};
          c.id = q.id;
          c.value = k;
          done = xioctl(fd, VIDIOC_S_CTRL, &c) == 0;
        }
      }
      break;
    }
    q.id |= V4L2_CTRL_FLAG_NEXT_CTRL;
  }
  ::close(fd);
  return done;
}

// Presses a button control by its name (VIDIOC_QUERYCTRL by name, VIDIOC_S_CTRL 1).
bool press_button(const char* dev, const std::string& name) {
  const int fd = ::open(dev, O_RDWR);
  if (fd < 0) return false;
  bool done = false;
  v4l2_queryctrl q{};
  q.id = V4L2_CTRL_FLAG_NEXT_CTRL;
  while (xioctl(fd, VIDIOC_QUERYCTRL, &q) == 0) {
    if (q.type == V4L2_CTRL_TYPE_BUTTON && name == reinterpret_cast<const char*>(q.name)) {
      v4l2_control c{};
      c.id = q.id;
      c.value = 1;
      done = xioctl(fd, VIDIOC_S_CTRL, &c) == 0;
      break;
    }
    q.id |= V4L2_CTRL_FLAG_NEXT_CTRL;
  }
  ::close(fd);
  return done;
}

// The highest rate the device offers for YUYV 640x480 up to 30 Hz (the flight camera's rate).
double pick_rate(const char* dev) {
  const auto rates = offered_rates(dev, V4L2_PIX_FMT_YUYV, 640, 480);
  double fps = 0;
  std::string list;
  for (double r : rates) {
    char b[32];
    std::snprintf(b, sizeof b, " %.3f", r);
    list += b;
    if (r <= 30.0 + 1e-9 && r > fps) fps = r;
  }
  if (fps == 0 && !rates.empty()) fps = *std::min_element(rates.begin(), rates.end());
  std::printf("[ INFO     ] %s offers YUYV 640x480 at%s Hz; using %.3f Hz\n", dev, list.c_str(),
              fps);
  return fps;
}

CameraConfig vga(const char* dev, double fps) {
  CameraConfig c;
  c.device = dev;
  c.width = 640;
  c.height = 480;
  c.fps = fps;
  c.fourcc = "YUYV";
  return c;
}

struct Grabbed {
  std::vector<micros_t> stamp_us, return_us;
  int driver = 0;
};

// Grabs n frames; checks each frame's size and sequence number; records its stamp and the
// time grab() returned (the capture's clock, read once per frame right after the driver's DQBUF).
Grabbed grab_frames(CameraCapture& cam, int n, const micros_t& last_clock) {
  Grabbed g;
  for (int i = 0; i < n; ++i) {
    auto f = cam.grab();
    EXPECT_TRUE(f) << "frame " << i << ": " << to_string(f.error());
    if (!f) break;
    EXPECT_EQ(f->seq, static_cast<std::uint64_t>(i));
    EXPECT_EQ(f->image.width, 640);
    EXPECT_EQ(f->image.height, 480);
    EXPECT_EQ(f->image.pixels.size(), 640u * 480u);
    g.driver += f->driver_stamp ? 1 : 0;
    g.stamp_us.push_back(f->capture_us);
    g.return_us.push_back(last_clock);
  }
  return g;
}

// The stamps against a frame schedule: each frame's slot m_i = round((t_i - t_0) / period), then a
// least-squares line t = a + p * m. ok: stamps strictly increasing. Two frames rounding into one
// slot (one late by more than half a period: a loaded VM) are separated and counted in `crowded`.
// skipped: slots without a frame. jitter: the residuals about the line.
struct Schedule {
  bool ok = false;
  double period_us = 0, jitter_sd_us = 0, jitter_max_us = 0;
  int skipped = 0, crowded = 0;
};
Schedule fit_schedule(const std::vector<micros_t>& t, double nominal_period_us) {
  Schedule s;
  const std::size_t n = t.size();
  if (n < 3) return s;
  std::vector<double> m(n);
  for (std::size_t i = 0; i < n; ++i) {
    m[i] = std::round(static_cast<double>(t[i] - t[0]) / nominal_period_us);
    if (i == 0) continue;
    if (t[i] <= t[i - 1]) return s;
    if (m[i] <= m[i - 1]) {
      // Two frames in one slot: the earlier one is a late frame of the slot before when it sits
      // early in this slot and that slot is free; otherwise the later one goes to the next slot.
      ++s.crowded;
      const double r_prev = static_cast<double>(t[i - 1] - t[0]) / nominal_period_us - m[i - 1];
      if (r_prev < 0 && (i < 2 || m[i - 1] - 1 > m[i - 2]))
        m[i - 1] -= 1;
      else
        m[i] = m[i - 1] + 1;
    }
  }
  double mm = 0, mt = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mm += m[i];
    mt += static_cast<double>(t[i] - t[0]);
  }
  mm /= static_cast<double>(n);
  mt /= static_cast<double>(n);
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxy += (m[i] - mm) * (static_cast<double>(t[i] - t[0]) - mt);
    sxx += (m[i] - mm) * (m[i] - mm);
  }
  s.period_us = sxy / sxx;
  double sq = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = static_cast<double>(t[i] - t[0]) - (mt + s.period_us * (m[i] - mm));
    sq += r * r;
    s.jitter_max_us = std::max(s.jitter_max_us, std::abs(r));
  }
  s.jitter_sd_us = std::sqrt(sq / static_cast<double>(n));
  s.skipped = static_cast<int>(m[n - 1]) - static_cast<int>(n - 1);
  s.ok = true;
  return s;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

// The schedule fit the V4L2 test judges the stamps with: it finds the rate, a skipped slot and
// the jitter, and refuses stamps that go back or two frames in one slot.
TEST(CameraStamp, ScheduleFitOfFrameStamps) {
  std::vector<micros_t> t;
  for (int i = 0; i < 20; ++i) t.push_back(1'000'000 + i * 40'000 + (i % 2 ? 3'000 : -3'000));
  Schedule s = fit_schedule(t, 40'000);
  ASSERT_TRUE(s.ok);
  EXPECT_NEAR(s.period_us, 40'000, 100);
  EXPECT_EQ(s.skipped, 0);
  EXPECT_NEAR(s.jitter_sd_us, 3'000, 100);
  t.erase(t.begin() + 5);  // a dropped frame
  s = fit_schedule(t, 40'000);
  EXPECT_EQ(s.skipped, 1);
  std::vector<micros_t> fast;  // 30 Hz judged against 25 Hz: the period shows it
  for (int i = 0; i < 20; ++i) fast.push_back(i * 33'333);
  s = fit_schedule(fast, 40'000);
  EXPECT_FALSE(s.ok && std::abs(s.period_us - 40'000) < 400);
  std::vector<micros_t> late = fast;  // frame 5 late by 0.6 period: shares slot 6 with frame 6
  for (std::size_t i = 0; i < late.size(); ++i) late[i] = static_cast<micros_t>(i) * 40'000;
  late[5] += 24'000;
  s = fit_schedule(late, 40'000);
  ASSERT_TRUE(s.ok);
  EXPECT_EQ(s.crowded, 1);
  EXPECT_EQ(s.skipped, 0);
  EXPECT_NEAR(s.period_us, 40'000, 400);
  t[3] = t[2];  // a stamp that does not advance
  EXPECT_FALSE(fit_schedule(t, 40'000).ok);
}

// The driver's buffer stamps (vivid in "Start of Exposure" mode, as uvcvideo stamps a frame's
// first packet: vivid then stamps ktime_get_ns() when its kthread fills the frame, on a jiffy-
// timed schedule): every frame 640x480 grey, every stamp from the driver, on CLOCK_MONOTONIC at or
// before the moment grab() returned, strictly increasing, and on a schedule at the requested rate
// (fit_schedule: bounds and ratios on the stamps, nothing on how long the test took).
TEST(CameraV4l2, DriverStampsOnTheMonotonicClockAtTheOfferedRate) {
  const char* dev = v4l2_device();
  if (!dev) GTEST_SKIP() << "no AIRDOCK_TEST_V4L2_DEVICE (runs in the camera VM: ctest -L vm)";
  const bool vivid = set_menu_control(dev, "Timestamp Source", "Start of Exposure");
  std::printf("[ INFO     ] vivid Timestamp Source = Start of Exposure: %s\n",
              vivid ? "set" : "no such control (not vivid)");
  const double fps = pick_rate(dev);
  ASSERT_GT(fps, 0) << dev << " offers no YUYV 640x480 frame interval";
  micros_t last_clock = 0;
  auto cam = CameraCapture::open(vga(dev, fps), [&] { return last_clock = monotonic_us(); });
  ASSERT_TRUE(cam) << to_string(cam.error());
  EXPECT_EQ((*cam)->width(), 640);
  EXPECT_EQ((*cam)->height(), 480);
  EXPECT_NEAR((*cam)->fps(), fps, fps * 1e-3);
  EXPECT_EQ((*cam)->fourcc(), "YUYV");

  // Two frames of warm-up: the stream's first frame is not on the schedule (vivid starts it at
  // STREAMON; 60 ms before the next at 25 Hz here).
  constexpr int kWarm = 2, kFrames = 50;
  const Grabbed all = grab_frames(**cam, kWarm + kFrames, last_clock);
  ASSERT_EQ(all.stamp_us.size(), static_cast<std::size_t>(kWarm + kFrames));
  EXPECT_EQ(all.driver, kWarm + kFrames) << "frames stamped by the driver";
  const std::vector<micros_t> stamp(all.stamp_us.begin() + kWarm, all.stamp_us.end());
  std::vector<double> age_ms;
  for (int i = kWarm; i < kWarm + kFrames; ++i) {
    const micros_t age = all.return_us[i] - all.stamp_us[i];
    EXPECT_GE(age, 0) << "frame " << i << " stamped after grab() returned";
    age_ms.push_back(static_cast<double>(age) / 1e3);
  }
  const double period_us = 1e6 / fps;
  const Schedule s = fit_schedule(stamp, period_us);
  ASSERT_TRUE(s.ok) << "stamps not strictly increasing";
  // The stream runs at the requested rate: the fitted period within 1 % of it, most frames in
  // consecutive slots (a skipped slot is a frame vivid dropped because no buffer was queued), and
  // our reader keeps up: the median stamp-to-grab-return age under one period.
  EXPECT_NEAR(s.period_us, period_us, 0.01 * period_us);
  EXPECT_LE(s.skipped, kFrames / 4);
  EXPECT_LE(s.crowded, kFrames / 10);
  EXPECT_LT(median(age_ms), period_us / 1e3);
  std::string iv;
  for (int i = 1; i < kFrames; ++i) {
    char b[16];
    std::snprintf(b, sizeof b, " %.2f", static_cast<double>(stamp[i] - stamp[i - 1]) / 1e3);
    iv += b;
  }
  std::printf("[ INFO     ] stamp intervals, ms:%s\n", iv.c_str());
  std::printf(
      "[ FIGURE   ] v4l2 %s 640x480 YUYV @ %.3f Hz: %d frames (+%d warm-up), all driver stamps, "
      "%d slots skipped, %d crowded; fitted period %.3f ms, stamp jitter about the schedule sd "
      "%.3f ms, "
      "max %.3f ms; stamp-to-grab-return median %.2f ms, max %.2f ms\n",
      dev, fps, kFrames, kWarm, s.skipped, s.crowded, s.period_us / 1e3, s.jitter_sd_us / 1e3,
      s.jitter_max_us / 1e3, median(age_ms), *std::max_element(age_ms.begin(), age_ms.end()));
}

// vivid's default "End of Frame" stamps: the buffer is delivered at the start of its frame period
// but stamped 0.9 period later, i.e. after grab() returned. CameraCapture refuses such a stamp and
// uses the time grab() returned minus latency_us instead (choose_capture_time).
TEST(CameraV4l2, StampAfterDeliveryFallsBackToGrabTimeMinusLatency) {
  const char* dev = v4l2_device();
  if (!dev) GTEST_SKIP() << "no AIRDOCK_TEST_V4L2_DEVICE (runs in the camera VM: ctest -L vm)";
  if (!set_menu_control(dev, "Timestamp Source", "End of Frame"))
    GTEST_SKIP() << dev << " is not vivid (no Timestamp Source control)";
  const double fps = pick_rate(dev);
  ASSERT_GT(fps, 0);
  micros_t last_clock = 0;
  CameraConfig c = vga(dev, fps);
  c.latency_us = 7'000;
  auto cam = CameraCapture::open(c, [&] { return last_clock = monotonic_us(); });
  ASSERT_TRUE(cam) << to_string(cam.error());
  constexpr int kFrames = 10;
  const Grabbed g = grab_frames(**cam, kFrames, last_clock);
  ASSERT_EQ(g.stamp_us.size(), static_cast<std::size_t>(kFrames));
  // A frame read more than 0.9 period late has its EOF stamp in the past again and keeps it (a
  // loaded machine); one read on time (the median, see the test above) has it refused.
  int refused = 0;
  for (int i = 0; i < kFrames; ++i) {
    if (g.stamp_us[i] == g.return_us[i] - 7'000)
      ++refused;
    else
      EXPECT_LE(g.stamp_us[i], g.return_us[i]) << "frame " << i << ": a stamp after delivery kept";
  }
  std::printf("[ INFO     ] End of Frame stamps refused for %d of %d frames\n", refused, kFrames);
  EXPECT_GE(refused, kFrames / 2);
  set_menu_control(dev, "Timestamp Source", "Start of Exposure");
}

// Manual exposure: accepted when the device has the V4L2 exposure controls, else the specific
// ExposureRejected (vivid's webcam input has none); auto exposure opens either way.
TEST(CameraV4l2, ManualExposureAcceptedOrRejectedByTheDevice) {
  const char* dev = v4l2_device();
  if (!dev) GTEST_SKIP() << "no AIRDOCK_TEST_V4L2_DEVICE (runs in the camera VM: ctest -L vm)";
  const double fps = pick_rate(dev);
  ASSERT_GT(fps, 0);
  const bool has =
      has_control(dev, V4L2_CID_EXPOSURE_AUTO) && has_control(dev, V4L2_CID_EXPOSURE_ABSOLUTE);
  std::printf("[ INFO     ] %s exposure controls: %s\n", dev, has ? "yes" : "no");
  CameraConfig c = vga(dev, fps);
  c.exposure_us = 10'000;
  {
    auto cam = CameraCapture::open(c, monotonic_us);
    if (has) {
      ASSERT_TRUE(cam) << to_string(cam.error());
      EXPECT_TRUE((*cam)->grab());
    } else {
      ASSERT_FALSE(cam);
      EXPECT_EQ(cam.error(), CameraError::ExposureRejected);
    }
  }
  c.exposure_us.reset();
  auto cam = CameraCapture::open(c, monotonic_us);
  ASSERT_TRUE(cam) << to_string(cam.error());
  EXPECT_TRUE((*cam)->grab());
}

// A path that is no device, a file that is no V4L2 device, a size and a rate the device does not
// offer: each its own error. (Each capture is closed before the next opens: a V4L2 device streams
// to one file handle; a second open while one streams is OpenFailed too, EBUSY.)
TEST(CameraV4l2, BadDeviceUnsupportedSizeAndRateGiveTheirErrors) {
  const char* dev = v4l2_device();
  if (!dev) GTEST_SKIP() << "no AIRDOCK_TEST_V4L2_DEVICE (runs in the camera VM: ctest -L vm)";
  const double fps = pick_rate(dev);
  ASSERT_GT(fps, 0);
  const auto open = [](const CameraConfig& c) {
    auto r = CameraCapture::open(c, monotonic_us);
    return r ? std::optional<CameraError>{} : std::optional<CameraError>{r.error()};
  };
  CameraConfig c = vga("/dev/video63", fps);
  EXPECT_EQ(open(c), CameraError::OpenFailed);
  c.device = "/dev/null";
  EXPECT_EQ(open(c), CameraError::OpenFailed);
  c = vga(dev, fps);
  c.width = 123;  // vivid's webcam offers discrete sizes; S_FMT picks the nearest
  c.height = 77;
  EXPECT_EQ(open(c), CameraError::FormatRejected);
  c = vga(dev, fps);
  const auto rates = offered_rates(dev, V4L2_PIX_FMT_YUYV, 640, 480);
  c.fps = *std::max_element(rates.begin(), rates.end()) * 1.5;  // faster than any offered
  EXPECT_EQ(open(c), CameraError::RateRejected);
  // A fourcc the device lacks (vivid has no MJPG): S_FMT answers with the driver's own format
  // (YUYV here), which converts to grey; the size still holds, so it opens (the configured fourcc
  // is a preference).
  c = vga(dev, fps);
  c.fourcc = "MJPG";
  auto cam = CameraCapture::open(c, monotonic_us);
  ASSERT_TRUE(cam) << to_string(cam.error());
  std::printf("[ INFO     ] MJPG asked, the device delivers %s\n", (*cam)->fourcc().c_str());
  auto f = (*cam)->grab();
  ASSERT_TRUE(f) << to_string(f.error());
  EXPECT_EQ(f->image.width, 640);
}

// A camera unplugged while streaming (vivid's "Disconnect" button: the driver unregisters its
// nodes as a USB disconnect would), during a grab() that waits for a frame: that grab and every
// one after fail with GrabFailed promptly (2 ms, then 0 ms here) rather than blocking; a program
// that grabs in a loop must back off itself (dock_onboard's camera thread does). The VM runs this
// on a second vivid instance (AIRDOCK_TEST_V4L2_UNPLUG_DEVICE=/dev/video1): the unplugged node is
// gone for good.
TEST(CameraV4l2, UnpluggedWhileStreamingGivesGrabFailed) {
  const char* d = std::getenv("AIRDOCK_TEST_V4L2_UNPLUG_DEVICE");
  if (!d || !*d) GTEST_SKIP() << "no AIRDOCK_TEST_V4L2_UNPLUG_DEVICE (runs in the camera VM)";
  const double fps = pick_rate(d);
  ASSERT_GT(fps, 0);
  auto cam = CameraCapture::open(vga(d, fps), monotonic_us);
  ASSERT_TRUE(cam) << to_string(cam.error());
  ASSERT_TRUE((*cam)->grab());
  // The unplug comes while a grab() waits for the next frame (the usual case in a capture loop).
  bool pressed = false;
  std::thread presser([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    pressed = press_button(d, "Disconnect");
  });
  std::vector<std::string> what;
  int failed = 0;
  for (int i = 0; i < 6; ++i) {
    const micros_t t = monotonic_us();
    auto f = (*cam)->grab();
    char b[64];
    std::snprintf(b, sizeof b, " %s %.1f ms", f ? "frame" : to_string(f.error()),
                  static_cast<double>(monotonic_us() - t) / 1e3);
    what.push_back(b);
    if (!f) {
      EXPECT_EQ(f.error(), CameraError::GrabFailed);
      ++failed;
    }
    if (i == 0) presser.join();
  }
  ASSERT_TRUE(pressed) << d << " has no Disconnect control (not vivid)";
  std::string list;
  for (const auto& w : what) list += w + ";";
  std::printf("[ INFO     ] grabs around the unplug (pressed 10 ms into the first):%s\n",
              list.c_str());
  EXPECT_GE(failed, 4);  // a frame or two may already have been filled before the unplug
}

// SPDX-License-Identifier: MIT
// dock_onboard: the program on the companion computer.
//   dock_onboard <config.yaml> [--duration-s S] [--check-config] [--record-detections F.csv]
//   dock_onboard --config-reference | --help | --version
// Loads and validates the config, prints a preflight report, opens the devices, waits for the
// autopilot's heartbeat, then runs the real-time loop at loop.rate_hz with absolute deadlines
// (clock_nanosleep TIMER_ABSTIME on CLOCK_MONOTONIC), counting overruns. Every raw input is logged
// with its receive time (<log.dir>/onboard-<t>.adlog) and every tick's outputs go to the matching
// .csv; dock_replay reproduces that .csv from the .adlog.
// Operator commands arrive as text datagrams on devices.command ("start", "abort").
// loop.clock: sim runs the same loop on a simulator's clock (SIL lock-step, loop_clock.hpp): the
// deadlines are counted in simulated time, inputs are read as the simulator announces them and
// stamped with its time, so a SIL run is deterministic; the mission logic is the same code.
// Exit status: 0 normal end (duration or SIGINT/SIGTERM), 2 bad config, 3 device cannot be opened,
// 4 no autopilot / autopilot lost, 5 log cannot be written.
#include <pthread.h>
#include <sched.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>

#include "airdock/app/bench_csv.hpp"
#include "airdock/app/config.hpp"
#include "airdock/app/flight_mcap.hpp"
#include "airdock/app/frame_tags.hpp"
#include "airdock/app/loop_clock.hpp"
#include "airdock/app/onboard_core.hpp"
#include "airdock/app/raw_log.hpp"
#include "airdock/io/transport.hpp"
#include "airdock/program.hpp"
#include "gatelink/transport.hpp"
#ifdef AIRDOCK_APP_V4L2

#include "airdock/io/camera_capture.hpp"
#endif

using namespace airdock;

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) {
  g_stop = 1;
}

// The loop's clock: CLOCK_MONOTONIC, or the simulator's time in lock-step (loop.clock: sim).
micros_t g_sim_now_us = -1;
micros_t now_us() {
  return g_sim_now_us >= 0 ? g_sim_now_us : app::monotonic_us();
}

// Wall time the detector takes per frame (CLOCK_MONOTONIC, also in lock-step: the cost a live
// camera thread would carry). Written by the one thread that runs FrameTags, read after it ends.
struct DetectTiming {
  std::uint64_t frames = 0;
  micros_t sum_us = 0, max_us = 0;
  template <typename F>
  auto run(const app::FrameTags& tags, F&& f) {
    const std::uint64_t before = tags.counters().frames;
    const micros_t t0 = app::monotonic_us();
    auto r = f();
    if (tags.counters().frames != before) {
      const micros_t dt = app::monotonic_us() - t0;
      ++frames;
      sum_us += dt;
      max_us = std::max(max_us, dt);
    }
    return r;
  }
};
DetectTiming g_detect_timing;

// Camera-to-setpoint latency of the live camera thread (CLOCK_MONOTONIC): from a frame's capture
// stamp (V4L2: the driver's buffer time; a frame stream: the stamp in its datagrams) and from the
// moment the frame was complete here, to the first setpoint written after its tag was fed to the
// core, measured when that tick's setpoint was written (a frame whose tick sent no
// SET_ATTITUDE_TARGET, e.g. in preflight, is not counted). Live camera thread only: in lock-step
// the clocks are simulated and nothing is measured.
class CameraLatency {
 public:
  void frame_fed(micros_t t_capture_us, micros_t t_rx_us) {
    pending_.emplace_back(t_capture_us, t_rx_us);
  }
  // After each tick: a frame fed before a tick that sent no setpoint (preflight, no stream yet)
  // has no latency to measure and is dropped, so the samples stay bounded by the ticks.
  void tick_done(bool setpoint_sent, micros_t t_us) {
    if (setpoint_sent) {
      for (const auto& [cap, rx] : pending_) {
        from_capture_.push_back(t_us - cap);
        from_rx_.push_back(t_us - rx);
      }
    }
    pending_.clear();
  }
  void report() {
    if (from_capture_.empty()) return;
    std::printf(
        "camera-to-setpoint latency: %zu frames; capture stamp -> setpoint p50 %.2f ms, p99 %.2f "
        "ms, max %.2f ms; frame complete -> setpoint p50 %.2f ms, p99 %.2f ms, max %.2f ms\n",
        from_capture_.size(), ms(from_capture_, 0.50), ms(from_capture_, 0.99),
        ms(from_capture_, 1.0), ms(from_rx_, 0.50), ms(from_rx_, 0.99), ms(from_rx_, 1.0));
  }

 private:
  // Nearest-rank percentile.
  static double ms(std::vector<micros_t>& v, double q) {
    std::sort(v.begin(), v.end());
    const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
    return 1e-3 * static_cast<double>(v[std::min(v.size() - 1, rank == 0 ? 0 : rank - 1)]);
  }
  std::vector<std::pair<micros_t, micros_t>> pending_;
  std::vector<micros_t> from_capture_, from_rx_;
};

struct Input {
  app::RecordKind kind;
  std::unique_ptr<io::ByteTransport> t;
  std::string name;
};

// The camera on its own thread (live: grab() and the detector block for tens of ms): V4L2 frames,
// or a frame stream's datagrams (camera.source frames:udp:... in real time), through FrameTags
// (the AprilTag detector); the loop drains the corners found as CameraTag records. Each
// observation queued raises wake_fd(), which the loop polls with its deadline (loop.tick_on_frame):
// the detector stays off the control loop's thread, and its result does not wait for the next
// tick. In lock-step no thread runs: the loop feeds the announced datagrams to FrameTags itself
// (deterministic).
class CameraThread {
 public:
  ~CameraThread() { stop(); }
  void stop() {
    stop_ = true;
    if (th_.joinable()) th_.join();
  }
  bool start_v4l2(const app::OnboardConfig& c, app::FrameTags& tags, std::string& err) {
#ifdef AIRDOCK_APP_V4L2
    io::camera::CameraConfig cc;
    cc.device = c.camera_device;
    cc.width = c.camera_width;
    cc.height = c.camera_height;
    cc.fps = c.camera_fps;
    auto cap = io::camera::CameraCapture::open(cc, now_us);
    if (!cap) {
      // errno says why only an open failed; otherwise say what was asked of the device.
      char why[96];
      if (cap.error() == io::camera::CameraError::OpenFailed)
        std::snprintf(why, sizeof why, " (%s)", std::strerror(errno));
      else
        std::snprintf(why, sizeof why, " (configured %dx%d @ %g Hz)", cc.width, cc.height, cc.fps);
      err = std::string(io::camera::to_string(cap.error())) + why;
      return false;
    }
    th_ = std::thread([this, cap = std::move(*cap), &tags]() mutable {
      realtime_ = set_thread_fifo(kCameraPriority);
      while (!stop_) {
        auto f = cap->grab();
        if (!f) {
          // An unplugged camera fails every grab at once (vm.CameraV4l2.UnpluggedWhile...):
          // back off rather than spin a core the control loop needs. One damaged frame (a
          // JPEG that does not decode) is only counted: the next one comes a period later.
          if (f.error() == io::camera::CameraError::RetrieveFailed) {
            ++bad_frames_;
            continue;
          }
          ++grab_failures_;
          std::this_thread::sleep_for(std::chrono::milliseconds(100));
          continue;
        }
        const micros_t t_rx = app::monotonic_us();
        const io::image::GrayImage& g = f->image;
        push(g_detect_timing.run(tags,
                                 [&] {
                                   return tags.on_frame(
                                       {g.pixels.data(), g.width, g.height, g.width},
                                       f->capture_us);
                                 }),
             t_rx);
      }
    });
    return true;
#else
    (void)c;
    (void)tags;
    err =
        "this build has no V4L2 camera capture (libturbojpeg was not found when it was built; "
        "use camera.source frames:udp:... or corners:udp:...)";
    return false;
#endif
  }
  void start_stream(io::ByteTransport& link, app::FrameTags& tags) {
    th_ = std::thread([this, &link, &tags]() {
      realtime_ = set_thread_fifo(kCameraPriority);
      std::vector<std::uint8_t> dg(io::frames::kMaxDatagram + 1);
      while (!stop_) {
        auto n = link.read(dg, 100);
        if (!n || *n == 0) continue;
        const micros_t t_rx = app::monotonic_us();
        push(g_detect_timing.run(tags, [&] { return tags.on_datagram({dg.data(), *n}); }), t_rx);
      }
    });
  }
  // Whether the thread got SCHED_FIFO (root or CAP_SYS_NICE, as the unit grants).
  bool realtime() const {
    return realtime_;
  }
  bool running() const {
    return th_.joinable();
  }
  // Readable from an observation's push until lower_wake() (-1: no eventfd, never readable).
  int wake_fd() const {
    return wake_.fd();
  }
  bool wake_ok() const {
    return wake_.ok();
  }
  // Before a drain: an observation pushed after this raises the signal again.
  void lower_wake() {
    (void)wake_.lower();
  }
  std::uint64_t grab_failures() const {
    return grab_failures_;
  }
  std::uint64_t bad_frames() const {
    return bad_frames_;
  }
  // Frames to log (log.camera_frames_every), with their receive times.
  void push_frame(micros_t t_us, std::vector<std::uint8_t> record) {
    std::lock_guard<std::mutex> l(m_);
    frames_.emplace_back(t_us, std::move(record));
  }
  // What the camera thread produced since the last drain: the frames to log and the observations,
  // each with the monotonic time its frame was complete here (the detector's start). Both under
  // one lock, so an observation drained here always has its frame in this batch or an earlier one
  // (two separate drains let a frame and its tag straddle them: the tag's record then preceded
  // its frame's in the log and dock_replay --redetect counted a difference).
  struct Drained {
    std::vector<std::pair<micros_t, std::vector<std::uint8_t>>> frames;
    std::vector<std::pair<app::TagObservation, micros_t>> tags;
  };
  Drained drain() {
    std::lock_guard<std::mutex> l(m_);
    Drained d;
    d.frames.swap(frames_);
    d.tags.swap(q_);
    return d;
  }

 private:
  void push(std::optional<app::TagObservation> o, micros_t t_rx) {
    if (!o) return;
    {
      std::lock_guard<std::mutex> l(m_);
      q_.emplace_back(*o, t_rx);
    }
    wake_.raise();
  }
  // Just below the loop's SCHED_FIFO 50: a frame is detected as soon as it is complete, and the
  // loop still preempts the detector (the camera-to-setpoint latency, docs/results.md).
  static constexpr int kCameraPriority = 49;
  static bool set_thread_fifo(int priority) {
    sched_param sp{};
    sp.sched_priority = priority;
    return pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
  }
  std::atomic<bool> stop_{false};
  std::atomic<bool> realtime_{false};
  std::atomic<std::uint64_t> grab_failures_{0};
  std::atomic<std::uint64_t> bad_frames_{0};
  std::thread th_;
  std::mutex m_;
  std::vector<std::pair<app::TagObservation, micros_t>> q_;
  std::vector<std::pair<micros_t, std::vector<std::uint8_t>>> frames_;
  app::WakeSignal wake_;
};

// The companion's side of the lock-step protocol (loop_clock.hpp). wait_until() acknowledges
// the last tick with the outputs written since, then takes the simulator's ticks, reading exactly
// the inputs each announces (stamped with the tick's time), until the simulated time
// reaches the deadline; the inputs are returned in the order read. A simulator silent for kSilentMs
// is an error (the caller exits 4).
class SimLink {
 public:
  static constexpr int kSilentMs = 10'000, kPollMs = 100;
  struct Input {
    app::SimChannel ch;
    micros_t t_us;
    std::vector<std::uint8_t> data;
  };
  SimLink(io::ByteTransport& clock, std::array<io::ByteTransport*, app::kSimChannels> in,
          gatelink::Transport* gate)
      : clock_(clock), in_(in), gate_(gate) {}
  void note_autopilot_write() { ++ack_.to_autopilot; }
  void note_gate_send() { ++ack_.to_gate; }
  // The companion leaves: the simulator stops waiting for it.
  void bye() { (void)send_ack(g_sim_now_us, std::numeric_limits<micros_t>::max()); }
  bool wait_until(micros_t deadline_us, std::vector<Input>& ingest, std::string& err) {
    for (;;) {
      if (g_sim_now_us >= deadline_us) return true;
      std::optional<app::SimTick> tick;
      // Before the first tick the ack is the hello, repeated until a simulator answers.
      const bool hello = g_sim_now_us == app::kSimHello;
      // The ack is sent once (a stray datagram on the clock port must not repeat it); the hello
      // every 100 ms until a simulator answers. SIGINT/SIGTERM end the wait (the loop then ends).
      bool acked = false;
      for (int waited_ms = 0; !tick;) {
        if (!acked || hello) {
          if (!send_ack(g_sim_now_us, deadline_us) && !hello) {
            err = "cannot write to the simulator's clock socket";
            return false;
          }
          acked = true;
        }
        auto n = clock_.read(buf_, kPollMs);
        if (n && *n > 0) {
          tick = app::decode_sim_tick({buf_.data(), *n});
          continue;
        }
        if (g_stop) return true;
        waited_ms += kPollMs;
        if (waited_ms >= kSilentMs) {
          err = "the simulator's clock is silent";
          return false;
        }
      }
      g_sim_now_us = tick->t_us;
      for (std::size_t ch = 0; ch < app::kSimChannels; ++ch) {
        for (std::uint32_t k = 0; k < tick->sent[ch]; ++k) {
          if (!read_one(static_cast<app::SimChannel>(ch), ingest)) {
            err = "an input the simulator announced did not arrive (channel " + std::to_string(ch) +
                  ")";
            return false;
          }
        }
      }
    }
  }

 private:
  bool send_ack(micros_t t, micros_t wake) {
    ack_.t_us = t;
    ack_.wake_us = wake;
    const bool ok = clock_.write(app::encode(ack_)).has_value();
    ack_.to_autopilot = ack_.to_gate = 0;
    return ok;
  }
  bool read_one(app::SimChannel ch, std::vector<Input>& ingest) {
    if (ch == app::SimChannel::Gate) {
      if (!gate_) return false;
      for (;;) {
        auto item = gate_->receive(static_cast<std::int64_t>(kSilentMs) * 1000);
        if (!item) return false;
        if (item->kind != gatelink::RxItem::Kind::Frame) continue;
        std::vector<std::uint8_t> b;
        app::encode_can_frames({&item->frame, 1}, b);
        ingest.push_back({ch, g_sim_now_us, std::move(b)});
        return true;
      }
    }
    io::ByteTransport* t = in_[static_cast<std::size_t>(ch)];
    if (!t) return false;
    auto n = t->read(buf_, kSilentMs);
    if (!n || *n == 0) return false;
    ingest.push_back(
        {ch, g_sim_now_us,
         std::vector<std::uint8_t>(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(*n))});
    return true;
  }
  io::ByteTransport& clock_;
  std::array<io::ByteTransport*, app::kSimChannels> in_;
  gatelink::Transport* gate_;
  app::SimAck ack_;
  // The largest input: a camera frame stream's datagram (io/frame_stream.hpp).
  std::vector<std::uint8_t> buf_ = std::vector<std::uint8_t>(io::frames::kMaxDatagram + 1);
};

// <dir>/onboard-<UTC start, s>-<pid>[-<n>]: the wall-clock start and the process id make every
// run's name its own (in lock-step the loop's clock starts at the same simulated time every run);
// -<n> only if that name was somehow taken: a log is never overwritten.
std::string unique_log_base(const std::string& dir) {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &utc);
  const std::string stem = dir + "/onboard-" + stamp + "-" + std::to_string(getpid());
  std::string base = stem;
  for (int n = 2;
       std::filesystem::exists(base + ".adlog") || std::filesystem::exists(base + ".csv") ||
       std::filesystem::exists(base + ".bench");
       ++n)
    base = stem + "-" + std::to_string(n);
  return base;
}

constexpr const char* kUsage =
    "usage: dock_onboard <config.yaml> [--duration-s S] [--check-config]\n"
    "                    [--record-detections DETECTIONS.csv]\n"
    "       dock_onboard --config-reference    the config keys (docs/config.md), markdown\n"
    "       dock_onboard --help | --version\n"
    "  --check-config        validate the config and its calibration, open nothing, exit 0/2\n"
    "  --duration-s S        end the run after S seconds (default: until SIGINT/SIGTERM)\n"
    "  --record-detections F also write every tag detection with the vehicle's pose to F\n"
    "                        (the log dock_calibrate extrinsics reads)\n"
    "exit status: 0 ok, 2 usage or config error, 3 device, 4 autopilot lost, 5 log\n";

}  // namespace

int main(int argc, char** argv) {
  // Line-buffered even into a file: the operator (and the tests) see each report line at once.
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  if (auto rc = program::help_or_version(argc, argv, "dock_onboard", kUsage)) return *rc;
  std::string config_path, detections_path;
  double duration_s = 0;
  bool check_only = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--config-reference") {
      std::fputs(app::config_reference_markdown().c_str(), stdout);
      return 0;
    } else if (a == "--duration-s" || a == "--record-detections") {
      if (i + 1 >= argc)
        return program::usage_error("dock_onboard", (a + " needs a value").c_str(), kUsage);
      const std::string v = argv[++i];
      if (a == "--record-detections") {
        detections_path = v;
        continue;
      }
      char* end = nullptr;
      duration_s = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end != '\0' || !(duration_s > 0))
        return program::usage_error(
            "dock_onboard", ("--duration-s: '" + v + "' is not a positive number").c_str(), kUsage);
    } else if (a == "--check-config") {
      check_only = true;
    } else if (a.rfind("-", 0) == 0 || !config_path.empty()) {
      return program::usage_error("dock_onboard", ("unexpected argument '" + a + "'").c_str(),
                                  kUsage);
    } else {
      config_path = a;
    }
  }
  if (config_path.empty())
    return program::usage_error("dock_onboard", "no config file given", kUsage);
  if (!detections_path.empty() && check_only)
    return program::usage_error("dock_onboard",
                                "--record-detections flies; --check-config does not", kUsage);

  auto cfg = app::load_config(config_path);
  if (!cfg) {
    std::fprintf(stderr, "dock_onboard: config error: %s\n", cfg.error().message.c_str());
    return 2;
  }
  std::printf("dock_onboard preflight\n%s\n", app::summary(*cfg).c_str());
  if (!detections_path.empty() && !cfg->camera_enabled) {
    std::fprintf(stderr, "dock_onboard: --record-detections needs camera.enabled: true\n");
    return 2;
  }
  if (check_only) {
    std::printf("config ok\n");
    return 0;
  }
  std::ifstream cf(config_path);
  std::stringstream config_text;
  config_text << cf.rdbuf();

  // Devices.
  std::vector<Input> inputs;
  std::unique_ptr<io::ByteTransport> autopilot;
  auto open_dev = [](const std::string& what,
                     const std::string& spec) -> std::unique_ptr<io::ByteTransport> {
    auto t = io::open_transport(spec);
    if (!t) {
      const int e = errno;
      std::fprintf(stderr, "dock_onboard: %s device %s: %s (%s)\n", what.c_str(), spec.c_str(),
                   io::to_string(t.error()), e ? std::strerror(e) : "-");
      return nullptr;
    }
    std::printf("  %-12s %s ok\n", what.c_str(), (*t)->describe().c_str());
    return std::move(*t);
  };
  struct Dev {
    app::RecordKind kind;
    std::string name, spec;
  };
  const Dev devs[] = {{app::RecordKind::AutopilotRx, "autopilot", cfg->dev_autopilot},
                      {app::RecordKind::GnssRx, "gnss", cfg->dev_gnss},
                      {app::RecordKind::LeaderGnssRx, "leader_gnss", cfg->dev_leader_gnss},
                      {app::RecordKind::CommandRx, "command", cfg->dev_command}};
  io::ByteTransport* ap_link = nullptr;
  for (const Dev& d : devs) {
    if (d.spec.empty()) continue;
    auto t = open_dev(d.name, d.spec);
    if (!t) return 3;
    if (d.kind == app::RecordKind::AutopilotRx) ap_link = t.get();
    inputs.push_back({d.kind, std::move(t), d.name});
  }
  // Gate: gatelink's transport (SocketCAN or UDP).
  std::unique_ptr<gatelink::Transport> gate;
  if (!cfg->dev_gate.empty()) {
    gatelink::TransportError ge{};
    gate = gatelink::open_transport(cfg->dev_gate, gatelink::Side::Onboard, &ge);
    if (!gate) {
      std::fprintf(stderr, "dock_onboard: gate device %s: %s\n", cfg->dev_gate.c_str(),
                   gatelink::to_string(ge));
      return 3;
    }
    std::printf("  %-12s %s ok\n", "gate", gate->name().c_str());
  } else {
    std::printf("  %-12s none configured: the mission cannot pass preflight\n", "gate");
  }
  // Frames to the raw log (set once the log is open; the sink runs after that).
  std::function<void(micros_t, std::vector<std::uint8_t>)> log_frame;
  micros_t frame_rx_us = 0;
  // Camera: calibration text (logged, so replay uses the same numbers), then the source: V4L2 or
  // a frame stream through the detector (FrameTags), or tag corners from a simulator.
  std::string calib_text;
  std::unique_ptr<io::ByteTransport> camera_link;  // frames: or corners: datagrams
  std::unique_ptr<app::FrameTags> frame_tags;      // v4l2 and frames:
  bool corner_source = false;
  CameraThread camera;
  if (cfg->camera_enabled) {
    std::ifstream kf(cfg->camera_calibration);
    std::stringstream ks;
    ks << kf.rdbuf();
    calib_text = ks.str();
    if (!kf || calib_text.empty()) {
      std::fprintf(stderr, "dock_onboard: camera calibration %s cannot be read\n",
                   cfg->camera_calibration.c_str());
      return 3;
    }
    const std::string& src = cfg->camera_source;
    corner_source = src.rfind("corners:", 0) == 0;
    if (!corner_source) {
      auto calib = perception::parse_calibration(calib_text);
      if (!calib) {
        std::fprintf(stderr, "dock_onboard: camera calibration %s: %s\n",
                     cfg->camera_calibration.c_str(), perception::to_string(calib.error()));
        return 2;
      }
      auto ft = app::FrameTags::create(*calib);
      if (!ft) {
        std::fprintf(stderr, "dock_onboard: the tag detector rejected its configuration: %s\n",
                     perception::to_string(ft.error()));
        return 2;
      }
      frame_tags = std::move(*ft);
    }
    if (frame_tags && cfg->log_camera_frames_every > 0) {
      // Every Nth frame into the raw log: in lock-step written in the tick that received it
      // (stamped with that tick), live handed from the camera thread to the loop.
      frame_tags->set_frame_sink(
          [&, n = std::uint64_t{0}](const perception::ImageView& img, micros_t t_capture) mutable {
            if (n++ % static_cast<std::uint64_t>(cfg->log_camera_frames_every) != 0) return;
            if (cfg->sim_clock)
              log_frame(frame_rx_us, app::encode_frame_record(img, t_capture));
            else
              camera.push_frame(now_us(), app::encode_frame_record(img, t_capture));
          });
    }
    if (src == "v4l2") {
      std::string err;
      if (!camera.start_v4l2(*cfg, *frame_tags, err)) {
        std::fprintf(stderr, "dock_onboard: camera %s: %s\n", cfg->camera_device.c_str(),
                     err.c_str());
        return 3;
      }
      std::printf("  %-12s %s %dx%d @ %.0f Hz ok\n", "camera", cfg->camera_device.c_str(),
                  cfg->camera_width, cfg->camera_height, cfg->camera_fps);
    } else {
      const std::string spec = src.substr(src.find(':') + 1);
      camera_link = open_dev(corner_source ? "camera tags" : "camera", spec);
      if (!camera_link) return 3;
      if (!corner_source) {
        // The kernel must hold a whole frame's datagrams until they are read (lock-step: the
        // simulator sends them all before the tick that announces them): two frames' worth.
        const std::size_t need = 2 * static_cast<std::size_t>(frame_tags->width()) *
                                 static_cast<std::size_t>(frame_tags->height());
        auto* udp = dynamic_cast<io::UdpSocket*>(camera_link.get());
        const std::size_t got = udp ? udp->set_receive_buffer(need) : 0;
        if (got < need) {
          std::fprintf(stderr,
                       "dock_onboard: camera %s: the socket's receive buffer is %zu bytes, a "
                       "%dx%d frame stream needs %zu: raise net.core.rmem_max (sysctl -w "
                       "net.core.rmem_max=%zu) or grant CAP_NET_ADMIN\n",
                       spec.c_str(), got, frame_tags->width(), frame_tags->height(), need, need);
          return 3;
        }
        std::printf("  %-12s frame stream %dx%d, receive buffer %zu kB\n", "", frame_tags->width(),
                    frame_tags->height(), got / 1024);
        if (!cfg->sim_clock) camera.start_stream(*camera_link, *frame_tags);
      }
    }
  } else {
    std::printf("  %-12s off: the mission cannot pass preflight (tag seen)\n", "camera");
  }

  // Lock-step: the simulator's clock and the inputs it announces (loop.clock: sim).
  std::unique_ptr<io::ByteTransport> clock_link;
  std::optional<SimLink> sim;
  std::vector<SimLink::Input> sim_inputs;
  if (cfg->sim_clock) {
    clock_link = open_dev("clock", cfg->dev_clock);
    if (!clock_link) return 3;
    std::array<io::ByteTransport*, app::kSimChannels> in{};
    for (Input& i : inputs) {
      const app::SimChannel ch = i.kind == app::RecordKind::AutopilotRx ? app::SimChannel::Autopilot
                                 : i.kind == app::RecordKind::GnssRx    ? app::SimChannel::Gnss
                                 : i.kind == app::RecordKind::LeaderGnssRx
                                     ? app::SimChannel::LeaderGnss
                                     : app::SimChannel::Command;
      in[static_cast<std::size_t>(ch)] = i.t.get();
    }
    in[static_cast<std::size_t>(app::SimChannel::Camera)] = camera_link.get();
    sim.emplace(*clock_link, in, gate.get());
    std::string err;
    if (!sim->wait_until(0, sim_inputs, err)) {
      std::fprintf(stderr, "dock_onboard: simulator clock %s: %s\n", cfg->dev_clock.c_str(),
                   err.c_str());
      return 4;
    }
    std::printf("  %-12s lock-step with the simulator at t = %.3f s\n", "clock",
                to_seconds(g_sim_now_us - app::kSimEpochUs));
  }

  // Log.
  std::error_code ec;
  std::filesystem::create_directories(cfg->log_dir, ec);
  const micros_t t0 = now_us();
  const std::string base = unique_log_base(cfg->log_dir);
  auto log = app::LogWriter::open(base + ".adlog");
  std::FILE* csv = std::fopen((base + ".csv").c_str(), "w");
  if (!log || !csv) {
    std::fprintf(stderr, "dock_onboard: cannot write the log %s.{adlog,csv}: %s\n", base.c_str(),
                 std::strerror(errno));
    return 5;
  }
  const std::string text = config_text.str();
  // Beside the raw log: the flight as MCAP and the CSV's plotting variant (docs/logs.md).
  auto mcap = app::FlightMcap::open(base + ".mcap", text);
  auto plot = app::FlightPlotCsv::open(base + ".plot");
  if (!mcap || !plot) {
    std::fprintf(stderr, "dock_onboard: cannot write %s.mcap or %s.plot/: %s\n", base.c_str(),
                 base.c_str(), std::strerror(errno));
    return 5;
  }
  log_frame = [&log, &mcap](micros_t t_us, std::vector<std::uint8_t> rec) {
    (void)log->write(app::RecordKind::CameraFrame, t_us, rec);
    mcap->on_record({app::RecordKind::CameraFrame, t_us, std::move(rec)});
  };
  (void)log->write(app::RecordKind::Config, t0,
                   {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
  // UTC at t0: the signing clock and the flight's link to UTC (WallClock record).
  timespec wall{};
  clock_gettime(CLOCK_REALTIME, &wall);
  const app::Record wall_clock{
      app::RecordKind::WallClock, t0,
      app::encode_wall_clock(static_cast<std::int64_t>(wall.tv_sec) * 1'000'000 +
                             wall.tv_nsec / 1000)};
  (void)log->write(wall_clock.kind, wall_clock.t_us, wall_clock.data);
  std::fputs(app::csv_header().c_str(), csv);
  // The bench's layout and columns, so hil_tests/bench/plot.py <base>.bench reads this flight.
  const std::string bench_dir = base + ".bench";
  std::filesystem::create_directories(bench_dir + "/trials", ec);
  std::FILE* bcsv = std::fopen((bench_dir + "/trials/flight.csv").c_str(), "w");
  if (!bcsv) {
    std::fprintf(stderr, "dock_onboard: cannot write %s/trials/flight.csv: %s\n", bench_dir.c_str(),
                 std::strerror(errno));
    return 5;
  }
  std::fputs(app::bench_csv_header().c_str(), bcsv);
  std::printf("  log          %s.adlog (+ .csv, .mcap, .plot/, bench columns in %s)\n",
              base.c_str(), bench_dir.c_str());

  sched_param sp{};
  sp.sched_priority = 50;
  std::printf("  realtime     %s%s\n",
              sim                                           ? "no (the simulator's clock)"
              : sched_setscheduler(0, SCHED_FIFO, &sp) == 0 ? "SCHED_FIFO 50"
                                                            : "not permitted (normal scheduling)",
              !sim && camera.realtime() ? ", camera thread SCHED_FIFO 49" : "");

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  app::OnboardCore core(*cfg);
  if (!core.ok()) {
    std::fprintf(stderr, "dock_onboard: the flight core rejected the configuration\n");
    return 2;
  }
  // --record-detections: the extrinsics log (never overwriting one: "wx").
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> detections(nullptr, &std::fclose);
  std::uint64_t detections_written = 0;
  if (!detections_path.empty()) {
    detections.reset(std::fopen(detections_path.c_str(), "wx"));
    if (!detections) {
      std::fprintf(stderr, "dock_onboard: --record-detections %s: %s\n", detections_path.c_str(),
                   std::strerror(errno));
      return 5;
    }
    std::fputs(
        "# airdock detection log (dock_onboard --record-detections), for dock_calibrate "
        "extrinsics:\n# t_us, tag_id, p_W_F n e d (m), q_W_F w x y z, D^C x y z (m), R_C_T "
        "rotation vector (rad)\n",
        detections.get());
    core.set_detection_sink([&](const std::string& line) {
      std::fprintf(detections.get(), "%s\n", line.c_str());
      ++detections_written;
    });
    std::printf("  detections   %s (the extrinsics log)\n", detections_path.c_str());
  }
  core.on_record(wall_clock);
  mcap->on_record(wall_clock);
  if (!calib_text.empty()) {
    app::Record kr{app::RecordKind::Calibration, t0,
                   std::vector<std::uint8_t>(calib_text.begin(), calib_text.end())};
    (void)log->write(kr.kind, kr.t_us, kr.data);
    core.on_record(kr);
    if (!core.camera_ready()) {
      std::fprintf(stderr, "dock_onboard: camera calibration %s: %s\n",
                   cfg->camera_calibration.c_str(), core.calibration_error().c_str());
      return 2;
    }
  }
  const micros_t period_us = static_cast<micros_t>(1e6 / cfg->loop_rate_hz);
  const micros_t end_us = duration_s > 0 ? t0 + static_cast<micros_t>(duration_s * 1e6) : INT64_MAX;
  micros_t deadline = t0;
  std::uint64_t ticks = 0, overruns = 0, frame_ticks = 0;
  // Real time with loop.tick_on_frame: the loop waits for its deadline or for a tag observation
  // (the camera thread's wake signal, or a corner datagram), whichever comes first, and an
  // observation runs a tick at once instead of waiting up to a period for the next one (the
  // camera-to-setpoint latency, docs/results.md). At most one such tick between two deadline
  // ticks, so a flooding camera cannot take the loop over; the deadline ticks keep loop.rate_hz's
  // schedule (a frame tick does not move it). Lock-step: the simulator's ticks only.
  std::vector<int> frame_fds;
  if (!sim && cfg->tick_on_frame) {
    if (camera.running() && camera.wake_ok()) frame_fds.push_back(camera.wake_fd());
    if (camera.running() && !camera.wake_ok())
      std::fprintf(stderr,
                   "dock_onboard: warning: no eventfd for the camera (%s): its observations wait "
                   "for the next tick\n",
                   std::strerror(errno));
    if (corner_source && camera_link) frame_fds.push_back(camera_link->fd());
  }
  bool at_deadline = true;  // whether the tick about to run is the deadline's (or a frame's)
  bool heard = false;
  int rc = 0;
  std::array<std::uint8_t, 4096> buf{};
  micros_t next_bench_us = t0;
  std::uint64_t grab_failures_seen = 0;
  CameraLatency latency;
  micros_t next_grab_warning_us = 0;
  bool docked = false;
  core::MissionPhase last_phase = core::MissionPhase::kPreflight;
  // Preflight report: each check printed when it changes, and once when the mission leaves
  // preflight (the stack's own preflight decides; this only tells the operator why it waits).
  std::string last_checks;
  bool left_preflight = false;
  auto report_preflight = [&](micros_t t, const app::TickResult& res) {
    if (left_preflight) return;
    const bool tag_seen = core.tag_counters() && core.tag_counters()->fused > 0 &&
                          core.tag_last_fused_us() > t - 1'000'000;
    char line[256];
    std::snprintf(line, sizeof line,
                  "preflight: rtk_fixed %s, leader_fix %s, tag_seen %s, gate_self_test %s, "
                  "gate_config_hash %s",
                  core.own_fix_rtk_fixed() ? "ok" : "NO", core.leader_fix_seen() ? "ok" : "NO",
                  tag_seen ? "ok" : "NO", core.gate().self_test_ok() ? "ok" : "NO",
                  core.gate().hash_ok() ? "ok" : "NO");
    if (line != last_checks) {
      last_checks = line;
      std::printf("[%.3f] %s\n", to_seconds(t - t0), line);
    }
    if (res.out.phase != core::MissionPhase::kPreflight) {
      left_preflight = true;
      std::printf("[%.3f] preflight passed -> %s\n", to_seconds(t - t0),
                  core::to_string(res.out.phase));
    }
  };
  // Lock-step inputs: logged and fed in the order read, each with its tick's time.
  auto feed_sim_inputs = [&]() {
    for (SimLink::Input& in : sim_inputs) {
      static constexpr app::RecordKind kKind[app::kSimChannels] = {
          app::RecordKind::AutopilotRx, app::RecordKind::GnssRx, app::RecordKind::LeaderGnssRx,
          app::RecordKind::CameraTag,   app::RecordKind::GateRx, app::RecordKind::CommandRx};
      if (in.ch == app::SimChannel::Camera && frame_tags) {
        // A frame stream's datagram: the detector runs here, in the tick; the corners it finds
        // are the logged input (replay repeats the stack, not the detector).
        frame_rx_us = in.t_us;
        if (auto o = g_detect_timing.run(*frame_tags,
                                         [&] { return frame_tags->on_datagram(in.data); })) {
          app::Record r{app::RecordKind::CameraTag, in.t_us, app::encode_tag(*o)};
          (void)log->write(r.kind, r.t_us, r.data);
          core.on_record(r);
        }
        continue;
      }
      app::Record r{kKind[static_cast<std::size_t>(in.ch)], in.t_us, std::move(in.data)};
      (void)log->write(r.kind, r.t_us, r.data);
      core.on_record(r);
    }
    sim_inputs.clear();
  };
  while (!g_stop) {
    feed_sim_inputs();
    for (Input& in : inputs) {
      if (sim) break;                 // lock-step: only what the simulator announced (fed above)
      for (int k = 0; k < 64; ++k) {  // bounded: a flooding device cannot stall the loop
        auto n = in.t->read(buf, 0);
        if (!n || *n == 0) break;
        app::Record r{
            in.kind, now_us(),
            std::vector<std::uint8_t>(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(*n))};
        (void)log->write(r.kind, r.t_us, r.data);
        core.on_record(r);
      }
    }
    if (gate && !sim) {
      for (int k = 0; k < 64; ++k) {
        auto item = gate->receive(0);
        if (!item) break;  // Timeout: nothing more now (other errors: the link counts silence)
        if (item->kind != gatelink::RxItem::Kind::Frame) continue;
        app::Record r{app::RecordKind::GateRx, now_us(), {}};
        app::encode_can_frames({&item->frame, 1}, r.data);
        (void)log->write(r.kind, r.t_us, r.data);
        core.on_record(r);
      }
    }
    auto feed_tag = [&](std::vector<std::uint8_t> bytes) {
      app::Record r{app::RecordKind::CameraTag, now_us(), std::move(bytes)};
      (void)log->write(r.kind, r.t_us, r.data);
      core.on_record(r);
    };
    if (corner_source && !sim) {
      for (int k = 0; k < 64; ++k) {
        auto n = camera_link->read(buf, 0);
        if (!n || *n == 0) break;
        feed_tag(
            std::vector<std::uint8_t>(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(*n)));
      }
    }
    // A camera that stops delivering (unplugged, driver error): told at once, then every 5 s
    // while it lasts; the stack's tag timeout handles the mission side.
    if (const std::uint64_t gf = camera.grab_failures(); gf > grab_failures_seen) {
      if (now_us() >= next_grab_warning_us) {
        std::printf("[%.3f] camera: %llu grabs failed so far (device %s)\n",
                    to_seconds(now_us() - t0), static_cast<unsigned long long>(gf),
                    cfg->camera_device.c_str());
        next_grab_warning_us = now_us() + 5'000'000;
      }
      grab_failures_seen = gf;
    }
    camera.lower_wake();  // an observation pushed from here on raises it again
    auto drained = camera.drain();
    for (auto& [t_rx, rec] : drained.frames) {
      (void)log->write(app::RecordKind::CameraFrame, t_rx, rec);
      mcap->on_record({app::RecordKind::CameraFrame, t_rx, std::move(rec)});
    }
    for (const auto& [o, t_rx] : drained.tags) {
      feed_tag(app::encode_tag(o));
      latency.frame_fed(o.t_capture_us, t_rx);
    }
    const micros_t t = now_us();
    (void)log->write(app::RecordKind::Tick, t, {});
    app::TickResult res = core.tick(t);
    ++ticks;
    bool setpoint_out = false;
    if (!res.to_autopilot.empty() && ap_link && ap_link->write(res.to_autopilot)) {
      if (sim) sim->note_autopilot_write();
      setpoint_out = res.sent_setpoint;
    }
    latency.tick_done(setpoint_out, app::monotonic_us());
    if (gate)
      for (const auto& f : res.to_gate)
        if (gate->send(f) && sim) sim->note_gate_send();
    const std::string line = app::csv_line(t, res);
    std::fputs(line.c_str(), csv);
    mcap->on_tick(t, res, core);
    plot->on_tick(line, t, res);
    if (t >= next_bench_us) {
      next_bench_us += 20'000;  // the bench's 50 Hz log rate
      std::fputs(app::bench_csv_row(to_seconds(t - t0), res).c_str(), bcsv);
    }
    docked = docked || res.out.phase == core::MissionPhase::kDocked;
    last_phase = res.out.phase;
    report_preflight(t, res);
    for (const auto& m : res.operator_messages)
      std::printf("[%.3f] %s\n", to_seconds(t - t0), m.c_str());
    if (core.counters().heartbeats > 0 && !heard) {
      heard = true;
      std::printf("[%.3f] autopilot heartbeat received\n", to_seconds(t - t0));
    }
    if (!heard && t - t0 > cfg->autopilot_wait_us) {
      std::fprintf(stderr, "dock_onboard: no heartbeat from the autopilot on %s within %.1f s\n",
                   cfg->dev_autopilot.c_str(), to_seconds(cfg->autopilot_wait_us));
      rc = 4;
      break;
    }
    if (res.events.link_lost) {
      std::fprintf(stderr, "dock_onboard: lost the autopilot (no heartbeat for %.1f s)\n",
                   to_seconds(cfg->heartbeat_timeout_us));
      rc = 4;
      break;
    }
    if (t >= end_us) break;
    if (ticks % 50 == 0) log->flush();
    if (at_deadline) deadline += period_us;
    const micros_t after = now_us();
    if (after > deadline) {  // overrun: count it and re-align instead of bursting to catch up
      ++overruns;
      deadline = after;
    }
    if (sim) {
      std::string err;
      if (!sim->wait_until(deadline, sim_inputs, err)) {
        std::fprintf(stderr, "dock_onboard: simulator clock: %s\n", err.c_str());
        rc = 4;
        break;
      }
    } else {
      // After a frame's tick only the deadline wakes the loop, until the deadline's tick.
      const app::Wake w = app::wait_until_us_or_readable(
          deadline, at_deadline ? std::span<const int>(frame_fds) : std::span<const int>(),
          &g_stop);
      if (w == app::Wake::kError) {
        std::fprintf(stderr,
                     "dock_onboard: warning: waiting for the camera failed (%s): ticks on the "
                     "deadline only from now on\n",
                     std::strerror(errno));
        frame_fds.clear();
        app::sleep_until_us(deadline, &g_stop);
      }
      at_deadline = w != app::Wake::kReadable;
      if (!at_deadline) ++frame_ticks;
    }
  }
  if (sim) sim->bye();
  // What the camera thread finished after the last tick's drain: logged and fed (no tick follows
  // them), so every frame through the detector is in the log and in the counts below.
  camera.stop();
  auto last = camera.drain();
  for (auto& [t_rx, rec] : last.frames) {
    (void)log->write(app::RecordKind::CameraFrame, t_rx, rec);
    mcap->on_record({app::RecordKind::CameraFrame, t_rx, std::move(rec)});
  }
  for (const auto& [o, t_rx] : last.tags) {
    app::Record r{app::RecordKind::CameraTag, now_us(), app::encode_tag(o)};
    (void)log->write(r.kind, r.t_us, r.data);
    core.on_record(r);
  }
  log->flush();
  if (auto mc = mcap->close(core); !mc)
    std::fprintf(stderr, "dock_onboard: %s.mcap: %s\n", base.c_str(),
                 io::mcap::to_string(mc.error()));
  std::fclose(csv);
  std::fclose(bcsv);
  if (std::FILE* sf = std::fopen((bench_dir + "/summary.csv").c_str(), "w")) {
    std::fputs(app::bench_summary_header().c_str(), sf);
    std::fputs(app::bench_summary_row("flight", docked).c_str(), sf);
    std::fclose(sf);
  }
  if (frame_tags) {
    const auto& n = frame_tags->counters();
    const auto& st = frame_tags->stream_stats();
    std::uint64_t bad = 0;
    for (auto e : st.errors) bad += e;
    std::printf(
        "camera frames: %llu through the detector, %llu with the tag, %llu without, %llu wrong "
        "size, %llu "
        "detector errors; stream %llu datagrams, %llu frames dropped incomplete, %llu bad "
        "datagrams\n",
        static_cast<unsigned long long>(n.frames), static_cast<unsigned long long>(n.tags),
        static_cast<unsigned long long>(n.no_tag), static_cast<unsigned long long>(n.wrong_size),
        static_cast<unsigned long long>(n.detect_failed),
        static_cast<unsigned long long>(st.datagrams),
        static_cast<unsigned long long>(st.frames_dropped), static_cast<unsigned long long>(bad));
    const auto& dt = g_detect_timing;
    if (dt.frames > 0)
      std::printf("camera detector: %.2f ms per frame mean, %.2f ms max (wall, %llu frames)\n",
                  1e-3 * static_cast<double>(dt.sum_us) / static_cast<double>(dt.frames),
                  1e-3 * static_cast<double>(dt.max_us),
                  static_cast<unsigned long long>(dt.frames));
  }
  latency.report();
  if (camera.grab_failures() > 0)
    std::printf("camera grab failures: %llu (the device stopped delivering frames)\n",
                static_cast<unsigned long long>(camera.grab_failures()));
  if (camera.bad_frames() > 0)
    std::printf("camera frames not decoded: %llu (damaged MJPG data)\n",
                static_cast<unsigned long long>(camera.bad_frames()));
  if (const auto* tc = core.tag_counters())
    std::printf("camera: %llu tag observations, %llu fused, %llu rejected\n",
                static_cast<unsigned long long>(tc->observations),
                static_cast<unsigned long long>(tc->fused),
                static_cast<unsigned long long>(tc->rejected));
  if (detections)
    std::printf("detections: %llu written to %s\n",
                static_cast<unsigned long long>(detections_written), detections_path.c_str());
  std::printf("final phase %s%s\n", core::to_string(last_phase), docked ? " (docked)" : "");
  const auto& s = core.mavlink_stats();
  std::printf(
      "end: %llu ticks (%llu on a tag observation), %llu overruns, mavlink %llu frames, %llu "
      "lost, %llu bad crc, %llu unknown; log %s.adlog\n",
      static_cast<unsigned long long>(ticks), static_cast<unsigned long long>(frame_ticks),
      static_cast<unsigned long long>(overruns), static_cast<unsigned long long>(s.frames_ok),
      static_cast<unsigned long long>(s.lost_frames),
      static_cast<unsigned long long>(s.error_count(io::mavlink::FrameError::BadChecksum)),
      static_cast<unsigned long long>(s.error_count(io::mavlink::FrameError::UnknownMessage)),
      base.c_str());
  const app::SecurityCounters sec = core.security();
  std::printf(
      "ground station: %llu commands to us; refused: %llu foreign id, signing %s (%llu accepted, "
      "%llu unsigned, %llu bad signature, %llu replayed, %llu stale)\n",
      static_cast<unsigned long long>(core.counters().mavlink_commands),
      static_cast<unsigned long long>(sec.foreign_id), sec.signing ? "on" : "off",
      static_cast<unsigned long long>(sec.accepted),
      static_cast<unsigned long long>(sec.unsigned_frames),
      static_cast<unsigned long long>(sec.bad_signature),
      static_cast<unsigned long long>(sec.replayed), static_cast<unsigned long long>(sec.stale));
  return rc;
}

// SPDX-License-Identifier: MIT
// dock_onboard: the program on the companion computer.
//   dock_onboard <config.yaml> [--duration-s S] [--check-config]
// Loads and validates the config, prints a preflight report, opens the devices, waits for the
// autopilot's heartbeat, then runs the real-time loop at loop.rate_hz with absolute deadlines
// (clock_nanosleep TIMER_ABSTIME on CLOCK_MONOTONIC), counting overruns. Every raw input is logged
// with its receive time (<log.dir>/onboard-<t>.adlog) and every tick's outputs go to the matching
// .csv; dock_replay reproduces that .csv from the .adlog.
// Operator commands arrive as text datagrams on devices.command ("start", "abort").
// Exit status: 0 normal end (duration or SIGINT/SIGTERM), 2 bad config, 3 device cannot be opened,
// 4 no autopilot / autopilot lost, 5 log cannot be written.
#include <sched.h>
#include <time.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "airdock/app/config.hpp"
#include "airdock/app/onboard_core.hpp"
#include "airdock/app/raw_log.hpp"
#include "airdock/io/transport.hpp"

using namespace airdock;

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) {
  g_stop = 1;
}

micros_t now_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<micros_t>(ts.tv_sec) * 1'000'000 + ts.tv_nsec / 1000;
}

void sleep_until(micros_t t_us) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_us / 1'000'000);
  ts.tv_nsec = static_cast<long>((t_us % 1'000'000) * 1000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR && !g_stop) {
  }
}

struct Input {
  app::RecordKind kind;
  std::unique_ptr<io::ByteTransport> t;
  std::string name;
};

int usage() {
  std::fprintf(stderr, "usage: dock_onboard <config.yaml> [--duration-s S] [--check-config]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  const std::string config_path = argv[1];
  double duration_s = 0;
  bool check_only = false;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--duration-s" && i + 1 < argc) {
      duration_s = std::atof(argv[++i]);
    } else if (a == "--check-config") {
      check_only = true;
    } else {
      return usage();
    }
  }

  auto cfg = app::load_config(config_path);
  if (!cfg) {
    std::fprintf(stderr, "dock_onboard: config error: %s\n", cfg.error().message.c_str());
    return 2;
  }
  std::printf("dock_onboard preflight\n%s\n", app::summary(*cfg).c_str());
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
  if (cfg->camera_enabled)
    std::printf(
        "  camera       configured (%s) but the tag path is not wired into dock_onboard yet\n",
        cfg->camera_device.c_str());

  // Log.
  std::error_code ec;
  std::filesystem::create_directories(cfg->log_dir, ec);
  const micros_t t0 = now_us();
  const std::string base = cfg->log_dir + "/onboard-" + std::to_string(t0);
  auto log = app::LogWriter::open(base + ".adlog");
  std::FILE* csv = std::fopen((base + ".csv").c_str(), "w");
  if (!log || !csv) {
    std::fprintf(stderr, "dock_onboard: cannot write the log %s.{adlog,csv}: %s\n", base.c_str(),
                 std::strerror(errno));
    return 5;
  }
  const std::string text = config_text.str();
  (void)log->write(app::RecordKind::Config, t0,
                   {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
  std::fputs(app::csv_header().c_str(), csv);
  std::printf("  log          %s.adlog\n", base.c_str());

  sched_param sp{};
  sp.sched_priority = 50;
  std::printf("  realtime     %s\n", sched_setscheduler(0, SCHED_FIFO, &sp) == 0
                                         ? "SCHED_FIFO 50"
                                         : "not permitted (normal scheduling)");

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  app::OnboardCore core(*cfg);
  if (!core.ok()) {
    std::fprintf(stderr, "dock_onboard: the flight core rejected the configuration\n");
    return 2;
  }
  const micros_t period_us = static_cast<micros_t>(1e6 / cfg->loop_rate_hz);
  const micros_t end_us = duration_s > 0 ? t0 + static_cast<micros_t>(duration_s * 1e6) : INT64_MAX;
  micros_t deadline = t0;
  std::uint64_t ticks = 0, overruns = 0;
  bool heard = false;
  int rc = 0;
  std::array<std::uint8_t, 4096> buf{};
  while (!g_stop) {
    for (Input& in : inputs) {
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
    const micros_t t = now_us();
    (void)log->write(app::RecordKind::Tick, t, {});
    app::TickResult res = core.tick(t);
    ++ticks;
    if (!res.to_autopilot.empty() && ap_link) (void)ap_link->write(res.to_autopilot);
    std::fputs(app::csv_line(t, res).c_str(), csv);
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
    deadline += period_us;
    const micros_t after = now_us();
    if (after > deadline) {  // overrun: count it and re-align instead of bursting to catch up
      ++overruns;
      deadline = after;
    }
    sleep_until(deadline);
  }
  log->flush();
  std::fclose(csv);
  const auto& s = core.mavlink_stats();
  std::printf(
      "end: %llu ticks, %llu overruns, mavlink %llu frames, %llu lost, %llu bad crc, "
      "%llu unknown; log %s.adlog\n",
      static_cast<unsigned long long>(ticks), static_cast<unsigned long long>(overruns),
      static_cast<unsigned long long>(s.frames_ok), static_cast<unsigned long long>(s.lost_frames),
      static_cast<unsigned long long>(s.error_count(io::mavlink::FrameError::BadChecksum)),
      static_cast<unsigned long long>(s.error_count(io::mavlink::FrameError::UnknownMessage)),
      base.c_str());
  return rc;
}

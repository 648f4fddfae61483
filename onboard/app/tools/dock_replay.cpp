// SPDX-License-Identifier: MIT
// dock_replay: runs a dock_onboard log back through the same OnboardCore.
//   dock_replay <run.adlog> [--out replay.csv] [--expect run.csv] [--redetect] [--mcap out.mcap]
//               [--plot DIR]
// --mcap: the flight as MCAP (app/flight_mcap.hpp; the same file dock_onboard writes live).
// --plot: DIR/signals.csv (seconds, numeric columns) and DIR/events.csv.
// Signing (ground_station.key_file in the logged config): the key file is read again from its
// logged path; without it, signed commands are refused in the replay (a warning says so).
// The configuration comes from the log's first record. With --expect, the replayed per-tick
// outputs must equal the recorded ones byte for byte (exit 1 and the first differing line if not).
// --redetect (a log with CameraFrame records, log.camera_frames_every): runs the AprilTag detector
// (app::FrameTags, the logged calibration) again on every logged frame and compares what it finds
// with the run's CameraTag record of the same capture time: corners bit-identical when every frame
// was logged (the detector's tracking then sees the same sequence), within 0.5 px otherwise; a
// tag found by one and not the other is a difference (exit 1).
// Exit status: 0 ok, 1 outputs (or re-detections) differ, 2 usage, 5 unreadable log.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>

#include "airdock/app/config.hpp"
#include "airdock/app/flight_mcap.hpp"
#include "airdock/app/frame_tags.hpp"
#include "airdock/app/onboard_core.hpp"
#include "airdock/app/raw_log.hpp"
#include "airdock/program.hpp"

using namespace airdock;

namespace {
constexpr const char* kUsage =
    "usage: dock_replay <run.adlog> [--out replay.csv] [--expect run.csv] [--redetect]\n"
    "                   [--mcap out.mcap] [--plot DIR]\n"
    "       dock_replay --help | --version\n"
    "  --out F      write the replayed per-tick outputs to F\n"
    "  --expect F   the replayed outputs must equal F (the run's .csv) byte for byte\n"
    "  --redetect   re-run the tag detector on the logged camera frames and compare\n"
    "  --mcap F     write the flight as MCAP (docs/logs.md), identical to dock_onboard's\n"
    "  --plot DIR   write the plotting CSVs (time in s, numeric columns; events apart)\n"
    "exit status: 0 ok, 1 outputs or re-detections differ, 2 usage, 5 unreadable log\n";
}  // namespace

int main(int argc, char** argv) {
  if (auto rc = program::help_or_version(argc, argv, "dock_replay", kUsage)) return *rc;
  std::string log_path, out_path, expect_path, mcap_path, plot_prefix;
  bool redetect = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--redetect") {
      redetect = true;
    } else if (a == "--out" || a == "--expect" || a == "--mcap" || a == "--plot") {
      if (i + 1 >= argc)
        return program::usage_error("dock_replay", (a + " needs a file").c_str(), kUsage);
      std::string& dst = a == "--out"      ? out_path
                         : a == "--expect" ? expect_path
                         : a == "--mcap"   ? mcap_path
                                           : plot_prefix;
      dst = argv[++i];
    } else if (a.rfind("-", 0) == 0 || !log_path.empty()) {
      return program::usage_error("dock_replay", ("unexpected argument '" + a + "'").c_str(),
                                  kUsage);
    } else {
      log_path = a;
    }
  }
  if (log_path.empty()) return program::usage_error("dock_replay", "no log given", kUsage);
  auto log = app::LogReader::open(log_path);
  if (!log) {
    std::fprintf(stderr, "dock_replay: %s: %s\n", log_path.c_str(), app::to_string(log.error()));
    return 5;
  }
  auto first = log->next();
  if (!first || !first->has_value() || first->value().kind != app::RecordKind::Config) {
    std::fprintf(stderr, "dock_replay: %s: the first record is not the configuration\n",
                 log_path.c_str());
    return 5;
  }
  const auto& ct = first->value().data;
  auto cfg = app::parse_config(std::string(ct.begin(), ct.end()));
  if (!cfg) {
    std::fprintf(stderr, "dock_replay: logged config: %s\n", cfg.error().message.c_str());
    return 5;
  }
  if (std::string err = app::load_signing_key(*cfg); !err.empty())
    std::fprintf(stderr,
                 "dock_replay: ground_station.key_file %s: %s (signed commands will be refused in "
                 "the replay)\n",
                 cfg->signing_key_file.c_str(), err.c_str());
  app::OnboardCore core(*cfg);
  std::string out = app::csv_header();
  std::optional<app::FlightMcap> mcap;
  if (!mcap_path.empty()) {
    auto m = app::FlightMcap::open(mcap_path, std::string(ct.begin(), ct.end()));
    if (!m) {
      std::fprintf(stderr, "dock_replay: %s: %s\n", mcap_path.c_str(),
                   io::mcap::to_string(m.error()));
      return 5;
    }
    mcap.emplace(std::move(*m));
  }
  std::optional<app::FlightPlotCsv> plot;
  if (!plot_prefix.empty()) {
    auto p = app::FlightPlotCsv::open(plot_prefix);
    if (!p) {
      std::fprintf(stderr, "dock_replay: cannot write %s/signals.csv, events.csv\n",
                   plot_prefix.c_str());
      return 5;
    }
    plot.emplace(std::move(*p));
  }
  std::size_t records = 0, ticks = 0;
  // --redetect: the detector's answer for each logged frame, by capture time, until the run's
  // CameraTag record of that frame comes (it follows the frame's record).
  std::unique_ptr<app::FrameTags> detector;
  std::map<micros_t, std::optional<app::TagObservation>> redetected;
  std::size_t frames = 0, same = 0, differ = 0;
  const bool exact = cfg->log_camera_frames_every == 1;
  double worst_px = 0.0;
  while (auto r = log->next()) {
    if (!r->has_value()) {
      // A record cut off by a power loss ends the replay; everything before it is valid.
      std::fprintf(stderr, "dock_replay: %s after %zu records (stopping there)\n",
                   app::to_string(r->error()), records);
      break;
    }
    ++records;
    const app::Record& rec = r->value();
    if (redetect && rec.kind == app::RecordKind::Calibration && !detector) {
      auto calib = perception::parse_calibration(std::string(rec.data.begin(), rec.data.end()));
      if (calib)
        if (auto d = app::FrameTags::create(*calib)) detector = std::move(*d);
    }
    if (redetect && rec.kind == app::RecordKind::CameraFrame) {
      const auto f = app::decode_frame_record(rec.data);
      if (!f || !detector) {
        std::fprintf(stderr, "dock_replay: %s frame record %zu\n",
                     f ? "no usable calibration before" : "malformed", records);
        return 5;
      }
      ++frames;
      redetected[f->t_capture_us] = detector->on_frame(f->image, f->t_capture_us);
    }
    if (redetect && rec.kind == app::RecordKind::CameraTag) {
      const auto o = app::decode_tag(rec.data);
      const auto it = o ? redetected.find(o->t_capture_us) : redetected.end();
      if (it != redetected.end()) {
        bool ok = it->second.has_value();
        for (std::size_t k = 0; ok && k < 4; ++k) {
          const double d = (it->second->corners_px[k] - o->corners_px[k]).norm();
          worst_px = std::max(worst_px, d);
          ok = exact ? it->second->corners_px[k] == o->corners_px[k] : d <= 0.5;
        }
        ++(ok ? same : differ);
        redetected.erase(it);
      }
    }
    // A logged frame whose tag the run did not report, but the detector finds now (its record
    // would have come within the frame's latency: 5 s is far beyond).
    while (!redetected.empty() && redetected.begin()->first < rec.t_us - 5'000'000) {
      if (redetected.begin()->second) ++differ;
      redetected.erase(redetected.begin());
    }
    if (rec.kind == app::RecordKind::Tick) {
      const app::TickResult res = core.tick(rec.t_us);
      const std::string line = app::csv_line(rec.t_us, res);
      out += line;
      if (mcap) mcap->on_tick(rec.t_us, res, core);
      if (plot) plot->on_tick(line, rec.t_us, res);
      ++ticks;
    } else {
      core.on_record(rec);
      if (mcap) mcap->on_record(rec);
    }
  }
  if (!out_path.empty()) {
    std::ofstream(out_path) << out;
  }
  if (mcap) {
    if (auto c = mcap->close(core); !c) {
      std::fprintf(stderr, "dock_replay: %s: %s\n", mcap_path.c_str(),
                   io::mcap::to_string(c.error()));
      return 5;
    }
    std::printf("mcap %s: %llu messages in %u chunks\n", mcap_path.c_str(),
                static_cast<unsigned long long>(mcap->writer().message_count()),
                mcap->writer().chunk_count());
  }
  std::printf("replayed %zu records, %zu ticks\n", records, ticks);
  if (redetect) {
    for (const auto& [t, o] : redetected) differ += o ? 1 : 0;
    std::printf(
        "redetected %zu logged frames: %zu tags as the run found them (%s), %zu differ; "
        "largest corner difference %.3g px\n",
        frames, same, exact ? "bit-identical" : "within 0.5 px", differ, worst_px);
    if (!detector) {
      std::fprintf(stderr, "dock_replay: --redetect: the log has no usable camera calibration\n");
      return 5;
    }
    if (differ > 0) return 1;
  }
  if (!expect_path.empty()) {
    std::ifstream in(expect_path);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string want = ss.str();
    // The live run may have been cut mid-line by a kill: compare the complete lines it has.
    const std::string want_full = want.substr(0, want.rfind('\n') + 1);
    if (out.compare(0, want_full.size(), want_full) != 0 || want_full.empty()) {
      std::size_t line = 1, i = 0;
      while (i < out.size() && i < want_full.size() && out[i] == want_full[i])
        line += out[i++] == '\n';
      std::fprintf(stderr, "dock_replay: outputs differ from %s at line %zu\n", expect_path.c_str(),
                   line);
      return 1;
    }
    std::printf("outputs identical to %s (%zu bytes)\n", expect_path.c_str(), want_full.size());
  }
  return 0;
}

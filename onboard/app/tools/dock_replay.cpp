// SPDX-License-Identifier: MIT
// dock_replay: runs a dock_onboard log back through the same OnboardCore.
//   dock_replay <run.adlog> [--out replay.csv] [--expect run.csv]
// The configuration comes from the log's first record. With --expect, the replayed per-tick
// outputs must equal the recorded ones byte for byte (exit 1 and the first differing line if not).
// Exit status: 0 ok, 1 outputs differ, 2 usage, 5 unreadable log.
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "airdock/app/config.hpp"
#include "airdock/app/onboard_core.hpp"
#include "airdock/app/raw_log.hpp"

using namespace airdock;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: dock_replay <run.adlog> [--out replay.csv] [--expect run.csv]\n");
    return 2;
  }
  std::string out_path, expect_path;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--out")
      out_path = argv[i + 1];
    else if (a == "--expect")
      expect_path = argv[i + 1];
    else {
      std::fprintf(stderr, "dock_replay: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  auto log = app::LogReader::open(argv[1]);
  if (!log) {
    std::fprintf(stderr, "dock_replay: %s: %s\n", argv[1], app::to_string(log.error()));
    return 5;
  }
  auto first = log->next();
  if (!first || !first->has_value() || first->value().kind != app::RecordKind::Config) {
    std::fprintf(stderr, "dock_replay: %s: the first record is not the configuration\n", argv[1]);
    return 5;
  }
  const auto& ct = first->value().data;
  auto cfg = app::parse_config(std::string(ct.begin(), ct.end()));
  if (!cfg) {
    std::fprintf(stderr, "dock_replay: logged config: %s\n", cfg.error().message.c_str());
    return 5;
  }
  app::OnboardCore core(*cfg);
  std::string out = app::csv_header();
  std::size_t records = 0, ticks = 0;
  while (auto r = log->next()) {
    if (!r->has_value()) {
      // A record cut off by a power loss ends the replay; everything before it is valid.
      std::fprintf(stderr, "dock_replay: %s after %zu records (stopping there)\n",
                   app::to_string(r->error()), records);
      break;
    }
    ++records;
    const app::Record& rec = r->value();
    if (rec.kind == app::RecordKind::Tick) {
      out += app::csv_line(rec.t_us, core.tick(rec.t_us));
      ++ticks;
    } else {
      core.on_record(rec);
    }
  }
  if (!out_path.empty()) {
    std::ofstream(out_path) << out;
  }
  std::printf("replayed %zu records, %zu ticks\n", records, ticks);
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

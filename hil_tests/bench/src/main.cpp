// SPDX-License-Identifier: MIT
// dock_bench: the bench's runner (docs/bench.md).
//   dock_bench run SCENARIO.yaml [--camera rendered|geometric] [--estimator ours|paper]
//              [--sensors nominal|realistic] [--config-error none|realistic] --out DIR
//   dock_bench campaign SET [--trials N] [--seed S] [--jobs J] [--camera ...] [--estimator ...]
//              [--sensors ...] [--config-error ...] [--yaw-policy on|off] [--vision on|off]
//              [--no-logs] [--no-plots] [--mcap] --out DIR
//              (--mcap: trials/<name>.mcap too)
//   dock_bench merge SHARD_DIR... [--no-plots] --out DIR      (docs/scale.md)
//   dock_bench progress SHARD_DIR...
//   dock_bench serve SCENARIO.yaml [--duration-s S] [--base-port P] [--realtime] [--start-at-s T]
//              [--camera rendered|geometric] [--start-via-mavlink] [--gate can:IFACE]
//              [--origin LAT LON H] [--write-config FILE [--config-only]]   (also: --serve)
//              [--companion-restarts N [--restart-gap-s S]]
// SET: a campaign of scenarios/ by name (paper, montecarlo, envelope, field, faults, ...), or a
// file. serve: the SIL server (serve.hpp, docs/sil.md): the scenario's simulated vehicle behind
// MAVLink/UBX/tag/CAN sockets for dock_onboard; its exit status is serve()'s.
// The last line printed is the verdict: "docked N/M ..., unsafe U, first attempt F/M, ...". Exit
// status 0 when the run completed (whatever the verdict), 1 when a --min-docked / --max-unsafe
// floor was missed (a FLOOR line follows the verdict) or a shard could not write its records, 2
// on bad input (scenario errors are printed with file, key and line) and on any command-line
// usage error (not CLI11's own exit codes); 0 for --help; 3 when merge finds shards missing,
// failed or unfinished (listed on stderr).
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <thread>

#include "airdock/bench/campaign.hpp"
#include "airdock/bench/report.hpp"
#include "airdock/bench/shard.hpp"
#include "airdock/program_cli11.hpp"
#ifdef AIRDOCK_BENCH_SERVE
#include "airdock/bench/serve.hpp"
#endif

#ifndef AIRDOCK_BENCH_SCENARIOS
#define AIRDOCK_BENCH_SCENARIOS "hil_tests/bench/scenarios"
#endif
#ifndef AIRDOCK_BENCH_PLOT
#define AIRDOCK_BENCH_PLOT "hil_tests/bench/plot.py"
#endif

namespace {

using namespace airdock::bench;

// A campaign's floors (ctest): fewer docked, or more unsafe, than these fail the run (exit 1).
struct Floors {
  int min_docked = -1;  // < 0: none
  int max_unsafe = -1;  // < 0: none
};

// The verdict classes, then the verdict line (the last line, docked N/M first).
void print_verdict(const CampaignStats& st) {
  std::printf("%s\n", verdict_summary(st).c_str());
  std::printf(
      "docked %d/%d (%.1f %%, 95 %% CI %.1f-%.1f %%), unsafe %d, first attempt %d/%d, prediction "
      "error median %.3f m, tracking p80 %.3f m / %.3f m/s\n",
      st.docked, st.n, 100.0 * st.rate, 100.0 * st.lo95, 100.0 * st.hi95, st.unsafe,
      st.first_attempt, st.n, st.pred_err_median_m, st.track_p80_m, st.track_v_p80_mps);
}

// After the verdict: a FLOOR line per missed floor; 1 when one was missed.
int check_floors(const CampaignStats& st, const Floors& floors) {
  int rc = 0;
  if (floors.min_docked >= 0 && st.docked < floors.min_docked) {
    std::printf("FLOOR: docked %d < %d\n", st.docked, floors.min_docked);
    rc = 1;
  }
  if (floors.max_unsafe >= 0 && st.unsafe > floors.max_unsafe) {
    std::printf("FLOOR: unsafe %d > %d\n", st.unsafe, floors.max_unsafe);
    rc = 1;
  }
  return rc;
}

// The outputs of a whole campaign from its trials' results, in trial order: one code path for an
// unsharded run and for a merge of shards, so both write the same bytes (timing.txt aside).
int emit(const Campaign& c, const RunOptions& ro, const std::vector<TrialResult>& rs,
         const std::string& out, bool plots, const std::string& timing, const Floors& floors = {}) {
  const CampaignStats st = campaign_stats(rs);
  std::string err = write_outputs(c, ro, rs, st, out);
  if (err.empty()) err = write_timing(out, timing);
  std::cout << format_report(c, ro, rs, st) << "\n";
  if (!err.empty()) {
    std::cerr << "dock_bench: " << err << "\n";
    return 2;
  }
  bool plotted = false;
  if (plots && std::filesystem::exists("/usr/bin/python3") &&
      std::filesystem::exists(AIRDOCK_BENCH_PLOT)) {
    const std::string cmd = std::string("/usr/bin/python3 ") + AIRDOCK_BENCH_PLOT + " '" + out +
                            "' > '" + out + "/plot.log' 2>&1";
    plotted = std::system(cmd.c_str()) == 0;
    if (!plotted) std::cout << "plots failed: see " << out << "/plot.log\n";
  }
  std::cout << "outputs: " << out << "/report.md, " << out << "/summary.csv, " << out
            << "/samples.csv" << (ro.write_logs ? ", " + out + "/trials/*.csv" : "")
            << (plotted ? ", " + out + "/fig*.png" : "") << "\n";
  std::cout << timing;
  print_verdict(st);
  return check_floors(st, floors);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int execute(const Campaign& c, const RunOptions& ro, const std::string& out, bool plots,
            const Floors& floors) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<TrialResult> rs = run_campaign(c, ro);
  const double wall = seconds_since(t0);
  const CampaignStats st = campaign_stats(rs);
  char b[256];
  std::snprintf(b, sizeof b,
                "simulated %.0f s in %.1f s wall (%.1fx real time; %.1fx per CPU core)\n", st.sim_s,
                wall, wall > 0 ? st.sim_s / wall : 0.0, st.cpu_s > 0 ? st.sim_s / st.cpu_s : 0.0);
  return emit(c, ro, rs, out, plots, b, floors);
}

// dock_bench campaign ... --shard K/N: the shard's records into out (docs/scale.md).
int execute_shard(const Campaign& c, const CampaignSource& src, const RunOptions& ro,
                  const ShardSpec& spec, const std::string& out) {
  const auto t0 = std::chrono::steady_clock::now();
  auto rs = run_shard(c, src, ro, spec, out);
  if (!rs) {
    std::cerr << "dock_bench: shard " << spec.k << "/" << spec.n << ": " << rs.error() << "\n";
    return 1;
  }
  const CampaignStats st = campaign_stats(*rs);
  std::printf(
      "shard %d/%d of %s: %d of %zu trials in %s/records (%.1f s wall, %.1fx real time "
      "per CPU core)\n",
      spec.k, spec.n, c.name.c_str(), st.n, c.trials.size(), out.c_str(), seconds_since(t0),
      st.cpu_s > 0 ? st.sim_s / st.cpu_s : 0.0);
  print_verdict(st);
  return 0;
}

// dock_bench merge DIR... --out OUT: the whole campaign's outputs from complete shards.
int execute_merge(const std::vector<std::string>& dirs, const std::string& out, bool plots) {
  const auto t0 = std::chrono::steady_clock::now();
  auto set = scan_shards(dirs);
  if (!set) {
    std::cerr << "dock_bench merge: " << set.error() << "\n";
    return 2;
  }
  if (!set->complete()) {
    std::cerr << "dock_bench merge: " << (set->campaign.empty() ? "?" : set->campaign)
              << ": shards not done (re-run them with "
              << "the same options and --shard K/" << set->n << ", then merge again):\n"
              << set->incomplete_list();
    return 3;
  }
  CampaignOptions co;
  if (set->source.trials > 0) co.trials = set->source.trials;
  co.seed = set->source.seed;
  auto c = load_campaign(set->source.set, set->source.scenarios_dir, co);
  if (!c) {
    std::cerr << "dock_bench merge: cannot load the shards' campaign again: " << c.error().message
              << "\n";
    return 2;
  }
  RunOptions ro;
  ro.trial.camera = set->camera == "rendered" ? CameraMode::kRendered : CameraMode::kGeometric;
  ro.trial.estimator = set->estimator == "paper" ? Estimator::kPaper : Estimator::kOurs;
  ro.write_logs = set->logs;
  if (campaign_fingerprint(*c, ro) != set->fingerprint) {
    std::cerr << "dock_bench merge: " << set->source.set << " no longer gives the trials the "
              << "shards ran (fingerprint " << campaign_fingerprint(*c, ro) << ", shards "
              << set->fingerprint << "): the campaign or scenario files changed\n";
    return 2;
  }
  auto rs = merge_records(*set);
  if (!rs) {
    std::cerr << "dock_bench merge: " << rs.error() << "\n";
    return 2;
  }
  const CampaignStats st = campaign_stats(*rs);
  const double read_s = seconds_since(t0);
  char b[320];
  std::snprintf(b, sizeof b,
                "merged %d shards: simulated %.0f s in %.1f s of trial CPU time (%.1fx real time "
                "per CPU core); reading the %d records took %.2f s\n",
                set->n, st.sim_s, st.cpu_s, st.cpu_s > 0 ? st.sim_s / st.cpu_s : 0.0, st.n, read_s);
  return emit(*c, ro, *rs, out, plots, b);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dock_bench: simulated docking missions with the onboard flight code in the loop"};
  airdock::program::add_version(app, "dock_bench");
  app.require_subcommand(1);
  std::string out = "out/bench";
  std::string camera = "geometric", estimator = "ours";
  std::string scenarios = AIRDOCK_BENCH_SCENARIOS;
  bool no_logs = false, no_plots = false, mcap = false;
  // --sensors / --config-error: forced on every trial; "" keeps each scenario's own key.
  std::string sensors, config_error;
  // --windows auto: the automatic observation window and horizon on every trial ("": each
  // scenario's own mission.observation_s / horizon_s).
  std::string windows;
  std::string yaw_policy = "on", vision = "on";  // ablations (issue 15)
  auto add_common = [&](CLI::App* sc) {
    sc->add_option("--yaw-policy", yaw_policy,
                   "on | off: the heading that keeps the tag in view (off: the plans' headings)")
        ->check(CLI::IsMember({"on", "off"}))
        ->capture_default_str();
    sc->add_option("--vision", vision,
                   "on | off: tag observations fused into the leader estimate (off: GNSS only)")
        ->check(CLI::IsMember({"on", "off"}))
        ->capture_default_str();
    sc->add_option("--out", out, "output directory")->capture_default_str();
    sc->add_option("--camera", camera, "rendered (real images + AprilTag detector) | geometric")
        ->check(CLI::IsMember({"rendered", "geometric"}))
        ->capture_default_str();
    sc->add_option("--estimator", estimator, "leader estimator: ours | paper")
        ->check(CLI::IsMember({"ours", "paper"}))
        ->capture_default_str();
    sc->add_flag("--no-logs", no_logs, "do not write the per-trial signal CSVs");
    sc->add_flag("--no-plots", no_plots, "do not run the plot script");
    sc->add_flag("--mcap", mcap, "also write each trial's signals as MCAP (trials/<name>.mcap)");
    sc->add_option("--scenarios", scenarios, "scenario directory")->capture_default_str();
    sc->add_option("--sensors", sensors,
                   "nominal | realistic sensor errors on every trial (default: each scenario's)")
        ->check(CLI::IsMember({"nominal", "realistic"}));
    sc->add_option("--config-error", config_error,
                   "none | realistic measurement errors of the flight code's configuration "
                   "(default: each scenario's)")
        ->check(CLI::IsMember({"none", "realistic"}));
    sc->add_option("--windows", windows,
                   "auto: the automatic observation window and horizon on every trial "
                   "(default: each scenario's)")
        ->check(CLI::IsMember({"auto"}));
  };
  std::string scenario_file;
  auto* run = app.add_subcommand("run", "run one scenario file");
  run->add_option("SCENARIO", scenario_file, "scenario YAML file")->required();
  add_common(run);
  std::string set;
  int trials = 0, jobs = 0;
  std::uint64_t seed = 0;
  auto* camp = app.add_subcommand("campaign", "run a campaign set");
  camp->add_option("SET", set,
                   "paper | montecarlo | envelope | field | faults | faults_kinds | stress | tests "
                   "| line | waves | float_leader | float_own (scenarios/SET.yaml) | FILE")
      ->required();
  // Digits only: "-3" is not a count, and CLI11 would wrap "-1" into a 64-bit seed.
  auto digits = [](bool zero_ok) {
    return CLI::Validator(
        [zero_ok](std::string& v) -> std::string {
          const bool all_digits =
              !v.empty() && v.find_first_not_of("0123456789") == std::string::npos;
          if (!all_digits || (!zero_ok && v.find_first_not_of('0') == std::string::npos)) {
            return "'" + v + "' is not " + (zero_ok ? "a non-negative" : "a positive") + " integer";
          }
          return {};
        },
        zero_ok ? "UINT" : "N>=1");
  };
  camp->add_option("--trials", trials, "number of trials (default: the set's)")
      ->check(digits(false));
  camp->add_option("--seed", seed, "re-seed every trial from S (0: the files' own seeds)")
      ->check(digits(true));
  camp->add_option("--jobs", jobs, "worker threads (default: the number of cores)");
  std::string shard;
  camp->add_option("--shard", shard,
                   "K/N: run only shard K of N (trials i with i % N == K-1) into --out as "
                   "records for `dock_bench merge` (docs/scale.md)");
  Floors floors;
  camp->add_option("--min-docked", floors.min_docked,
                   "exit 1 when fewer trials than this dock (a floor for ctest)");
  camp->add_option("--max-unsafe", floors.max_unsafe,
                   "exit 1 when more trials than this are unsafe (a floor for ctest)");
  add_common(camp);
  std::vector<std::string> shard_dirs;
  auto* merge = app.add_subcommand("merge", "merge shard directories into the campaign's outputs");
  merge->add_option("DIR", shard_dirs, "shard directories, or directories of them")->required();
  merge->add_option("--out", out, "output directory")->capture_default_str();
  merge->add_flag("--no-plots", no_plots, "do not run the plot script");
  auto* progress =
      app.add_subcommand("progress", "show the shards' progress (done, running, failed)");
  progress->add_option("DIR", shard_dirs, "shard directories, or directories of them")->required();
#ifdef AIRDOCK_BENCH_SERVE
  ServeOptions so;
  std::vector<double> origin;
  auto* srv = app.add_subcommand("serve", "serve a scenario's simulated vehicle to dock_onboard");
  srv->add_option("SCENARIO", so.scenario, "scenario YAML file")->required();
  srv->add_option("--duration-s", so.duration_s, "simulated seconds")->capture_default_str();
  srv->add_option("--base-port", so.base_port, "first of the ten loopback ports")
      ->capture_default_str();
  srv->add_flag("--realtime", so.realtime, "real time on CLOCK_MONOTONIC instead of lock-step");
  std::string serve_camera = "rendered";
  srv->add_option("--camera", serve_camera,
                  "rendered (camera images over UDP: dock_onboard runs the detector) | geometric "
                  "(tag corners over UDP)")
      ->check(CLI::IsMember({"rendered", "geometric"}))
      ->capture_default_str();
  srv->add_option("--start-at-s", so.start_at_s,
                  "send the operator's start at this simulated time (default: 1 s before the "
                  "scenario's handover_s, so OFFBOARD engages at it; < 0: never)");
  srv->add_flag("--start-via-mavlink", so.start_via_mavlink,
                "send the start as the ground station's MAV_CMD_MISSION_START on the MAVLink link");
  srv->add_option("--gate", so.gate_device,
                  "the gate firmware's transport: can:IFACE (SocketCAN, shared with dock_onboard) "
                  "instead of UDP CAN on the serve ports");
  srv->add_option("--origin", origin, "NED origin: LAT_DEG LON_DEG H_M")->expected(3);
  srv->add_option("--write-config", so.write_config,
                  "write dock_onboard's config for this scenario and these ports");
  srv->add_flag("--config-only", so.config_only, "write the config and exit");
  srv->add_option("--truth-log", so.truth_log, "write the world's truth (CSV, 100 Hz)");
  srv->add_option("--companion-restarts", so.companion_restarts,
                  "a companion that ends (or goes silent) may be replaced by a new one this many "
                  "times: the world flies on without it for --restart-gap-s, then waits for the "
                  "new one's hello")
      ->check(CLI::Range(0, 10));
  srv->add_option("--restart-gap-s", so.restart_gap_s,
                  "simulated seconds without a companion before the restarted one connects")
      ->check(CLI::Range(0.0, 60.0))
      ->capture_default_str();
  // The spelling: dock_bench --serve SCENARIO ...
  std::vector<char*> args(argv, argv + argc);
  if (argc > 1 && std::string(argv[1]) == "--serve") args[1] = const_cast<char*>("serve");
  AIRDOCK_CLI_PARSE(app, argc, args.data());
  if (srv->parsed()) {
    so.camera = serve_camera == "rendered" ? CameraMode::kRendered : CameraMode::kGeometric;
    if (origin.size() == 3) {
      so.origin_lat_deg = origin[0];
      so.origin_lon_deg = origin[1];
      so.origin_h_m = origin[2];
    }
    return serve(so);
  }
#else
  AIRDOCK_CLI_PARSE(app, argc, argv);
#endif

  if (merge->parsed()) return execute_merge(shard_dirs, out, !no_plots);
  if (progress->parsed()) {
    auto st = scan_shards(shard_dirs);
    if (!st) {
      std::cerr << "dock_bench progress: " << st.error() << "\n";
      return 2;
    }
    std::cout << format_progress(*st);
    return 0;
  }
  std::optional<ShardSpec> spec;
  if (!shard.empty()) {
    auto sp = parse_shard(shard);
    if (!sp) {
      std::cerr << "dock_bench: " << sp.error() << "\n";
      return 2;
    }
    spec = *sp;
  }
  RunOptions ro;
  ro.trial.camera = camera == "rendered" ? CameraMode::kRendered : CameraMode::kGeometric;
  ro.trial.estimator = estimator == "paper" ? Estimator::kPaper : Estimator::kOurs;
  ro.trial.yaw_policy = yaw_policy == "on";
  ro.trial.fuse_vision = vision == "on";
  ro.write_logs = !no_logs;
  ro.write_mcap = mcap;
  ro.jobs = jobs > 0 ? jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  CampaignOptions co;
  if (trials > 0) co.trials = trials;
  co.seed = seed;
  const std::string what = run->parsed() ? scenario_file : set;
  auto c = load_campaign(what, scenarios, co);
  if (!c) {
    std::cerr << "dock_bench: " << c.error().message << "\n";
    if (spec) mark_shard_failed(out, *spec, c.error().message);
    return 2;
  }
  for (Scenario& t : c->trials) {
    if (!sensors.empty()) {
      t.sensors = sensors == "realistic" ? SensorProfile::kRealistic : SensorProfile::kNominal;
    }
    if (windows == "auto") {
      t.mission.observation_s = 0.0;
      t.mission.horizon_s = 0.0;
    }
    if (!config_error.empty()) {
      t.config_error =
          config_error == "realistic" ? ConfigErrorMode::kRealistic : ConfigErrorMode::kNone;
    }
  }
  if (spec) {
    // What merge needs to load the same campaign again, wherever it runs.
    CampaignSource src;
    src.set = std::filesystem::exists(set) ? std::filesystem::absolute(set).string() : set;
    src.scenarios_dir = std::filesystem::absolute(scenarios).string();
    src.trials = trials;
    src.seed = seed;
    return execute_shard(*c, src, ro, *spec, out);
  }
  return execute(*c, ro, out, !no_plots, floors);
}

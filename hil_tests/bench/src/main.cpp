// SPDX-License-Identifier: MIT
// dock_bench: the bench's runner (docs/bench.md).
//   dock_bench run SCENARIO.yaml [--camera rendered|geometric] [--estimator ours|paper] --out DIR
//   dock_bench campaign SET [--trials N] [--seed S] [--jobs J] [--camera ...] [--estimator ...]
//              [--no-logs] [--no-plots] [--mcap] --out DIR   (--mcap: trials/<name>.mcap too)
//   dock_bench serve SCENARIO.yaml [--duration-s S] [--base-port P] [--realtime] [--start-at-s T]
//              [--camera rendered|geometric] [--start-via-mavlink] [--gate can:IFACE]
//              [--origin LAT LON H] [--write-config FILE [--config-only]]   (also: --serve)
// SET: paper | montecarlo | envelope | stress | tests, or a campaign / scenario file.
// serve: the SIL server (serve.hpp, docs/sil.md): the scenario's simulated vehicle behind
// MAVLink/UBX/tag/CAN sockets for dock_onboard; its exit status is serve()'s.
// The last line printed is the verdict: "docked N/M ...". Exit status 0 when the run completed
// (whatever the verdict), 2 on bad input (scenario errors are printed with file, key and line).
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <thread>

#include "airdock/bench/campaign.hpp"
#include "airdock/bench/report.hpp"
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

int execute(const Campaign& c, const RunOptions& ro, const std::string& out, bool plots) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<TrialResult> rs = run_campaign(c, ro);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const CampaignStats st = campaign_stats(rs);
  const std::string err = write_outputs(c, ro, rs, st, out, wall);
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
  std::printf("simulated %.0f s in %.1f s wall (%.1fx real time; %.1fx per CPU core)\n", st.sim_s,
              wall, wall > 0 ? st.sim_s / wall : 0.0, st.cpu_s > 0 ? st.sim_s / st.cpu_s : 0.0);
  std::printf(
      "docked %d/%d (%.1f %%, 95 %% CI %.1f-%.1f %%), prediction error median %.3f m, "
      "tracking p80 %.3f m / %.3f m/s\n",
      st.docked, st.n, 100.0 * st.rate, 100.0 * st.lo95, 100.0 * st.hi95, st.pred_err_median_m,
      st.track_p80_m, st.track_v_p80_mps);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dock_bench: simulated docking missions with the onboard flight code in the loop"};
  app.require_subcommand(1);
  std::string out = "out/bench";
  std::string camera = "geometric", estimator = "ours";
  std::string scenarios = AIRDOCK_BENCH_SCENARIOS;
  bool no_logs = false, no_plots = false, mcap = false;
  auto add_common = [&](CLI::App* sc) {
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
  };
  std::string scenario_file;
  auto* run = app.add_subcommand("run", "run one scenario file");
  run->add_option("SCENARIO", scenario_file, "scenario YAML file")->required();
  add_common(run);
  std::string set;
  int trials = 0, jobs = 0;
  std::uint64_t seed = 0;
  auto* camp = app.add_subcommand("campaign", "run a campaign set");
  camp->add_option("SET", set, "paper | montecarlo | envelope | stress | tests | FILE")->required();
  camp->add_option("--trials", trials, "number of trials (default: the set's)");
  camp->add_option("--seed", seed, "re-seed every trial from S (0: the files' own seeds)");
  camp->add_option("--jobs", jobs, "worker threads (default: the number of cores)");
  add_common(camp);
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
  // The spelling: dock_bench --serve SCENARIO ...
  std::vector<char*> args(argv, argv + argc);
  if (argc > 1 && std::string(argv[1]) == "--serve") args[1] = const_cast<char*>("serve");
  CLI11_PARSE(app, argc, args.data());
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
  CLI11_PARSE(app, argc, argv);
#endif

  RunOptions ro;
  ro.trial.camera = camera == "rendered" ? CameraMode::kRendered : CameraMode::kGeometric;
  ro.trial.estimator = estimator == "paper" ? Estimator::kPaper : Estimator::kOurs;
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
    return 2;
  }
  return execute(*c, ro, out, !no_plots);
}

// SPDX-License-Identifier: MIT
// airdock::bench flight configuration: everything the flight code is configured with in a
// trial, built from what a user measures (FlightConfig), and its measurement errors
// (`config_error: realistic`, `dock_bench --config-error realistic`; docs/bench.md §Configuration
// errors has the table).
//   flight_config(s, opt, world_calib): the nominal configuration: the platform's and the
//     follower's measured figures (today: the world's values, as if measured exactly), the
//     camera calibration file (= the world camera's), and the flight code's noise models at
//     nominal datasheet values (never the scenario's hidden sensor parameters).
//   draw_config_error(c, rng): every configured value drawn from its measurement-error
//     distribution (kConfigErrors below), seeded per trial by the caller.
// Pure: no I/O; deterministic per Rng.
#pragma once

#include "airdock/bench/scenario.hpp"
#include "airdock/bench/trial.hpp"
#include "airdock/core/docking_stack.hpp"
#include "airdock/perception/calibration.hpp"
#include "airdock/world/rng.hpp"

namespace airdock::bench {

struct FlightConfig {
  core::DockingStackConfig stack;
  perception::CameraCalibration calib;  // the onboard calibration file (intrinsics + mount)
  // The flight code's noise models (what dock_onboard's config would say): nominal values.
  double tag_corner_sigma_px = 0.3;  // detector corner noise (bench geometric default 0.3 px)
  double gnss_vel_sigma_mps = 0.03;  // own receiver velocity sigma (1.5 x the F9P default 2 cm/s)
  // Time: the configured minimum GNSS latency minus the true one (dock_onboard subtracts
  // gnss_latency_min_s from the mapped GPS time): shifts every fix's time of validity.
  double gnss_stamp_error_s = 0.0;
  // Gauge: the load cell's true sensitivity over the gate's calibration (1: exact).
  double gauge_sensitivity_ratio = 1.0;
};

FlightConfig flight_config(const Scenario& s, const TrialOptions& opt,
                           const perception::CameraCalibration& world_calib);

// One row of the documented distribution (docs/bench.md): uniform +-half_width or normal sigma,
// relative (fraction of the value) or absolute (in the value's unit).
struct ConfigErrorSpec {
  const char* what;
  bool uniform;   // true: U(-a, a); false: N(0, a)
  bool relative;  // true: value * (1 + e); false: value + e
  double a;
  const char* unit;
  const char* source;
};
extern const ConfigErrorSpec kConfigErrors[];
extern const int kConfigErrorCount;

void draw_config_error(FlightConfig& c, world::Rng rng);

}  // namespace airdock::bench

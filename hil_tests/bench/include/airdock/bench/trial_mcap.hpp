// SPDX-License-Identifier: MIT
// A bench trial's signal log as MCAP for Foxglove / Lichtblick (`dock_bench run|campaign --mcap`:
// <out>/trials/<name>.mcap) and as the plotting CSV pair (<out>/plot/<name>.signals.csv: t_s and
// numeric columns, phase as phase_code; <out>/plot/<name>.events.csv: the phase changes; a folder
// of their own so that trials/*.csv still lists one file a trial). Built from the trial's
// per-trial CSV (TrialResult::log_csv, 50 Hz, the columns of trial.cpp), every column into
// exactly one channel, so every CSV value is in the MCAP:
//   /world      airdock.BenchWorld  truth: follower p/v, bar p/v, wind, gauge, contact
//   /estimator  airdock.BenchEstimator  est_*, bar_est_*
//   /planner    airdock.BenchPlanner    ref_*, aim_*
//   /mission    airdock.BenchMission    phase, thrust_norm, roll/pitch/yaw, dist_m
//   /gate       airdock.BenchGate       gate_*, across/along/vertical_m
//   /tf         foxglove.FrameTransform world_enu -> world_ned, world_ned -> follower (truth)
//   /follower/pose, /follower/estimate, /leader/bar, /leader/estimate, /plan/aim,
//   /plan/reference   foxglove.PoseInFrame (world_ned)
//   /scene      foxglove.SceneUpdate    bar (truth), gate, the reference flown in the last 5 s (the
//                                       planned future path is not in the CSV: the onboard
//                                       MCAP of a SIL run has it)
// log_time = the trial's simulated time in ns. An unknown column goes to /world (the CSV only
// gains columns). Errors: a CSV without t_s, or the file not writable, return a message.
#pragma once

#include <string>

#include "airdock/bench/trial.hpp"

namespace airdock::bench {

// Writes <path>; "" or an error message.
std::string write_trial_mcap(const TrialResult& r, const std::string& path);
// Writes <prefix>.signals.csv and <prefix>.events.csv; "" or an error message.
std::string write_trial_plot_csv(const TrialResult& r, const std::string& prefix);
// The MCAP bytes (for tests).
std::string trial_mcap_bytes(const std::string& log_csv, std::string& error);

}  // namespace airdock::bench

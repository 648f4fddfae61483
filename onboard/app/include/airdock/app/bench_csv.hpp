// SPDX-License-Identifier: MIT
// The bench's per-trial CSV columns (hil_tests/bench/src/trial.cpp, run_trial's log), written by
// dock_onboard so that hil_tests/bench/plot.py reads a flight's log directory as it reads a
// campaign's: <dir>/summary.csv (name, docked, err_across_m, err_along_m, err_vertical_m) and
// <dir>/trials/<name>.csv. Onboard there is no ground truth, so the bench's truth columns carry
// the onboard estimates (px.. = the follower EKF, bar_* = the leader estimate now, gate_* = the
// estimated capture point, dist_m = |gate - bar estimate|), and the world-only columns (contact
// geometry, strain gauge, wind) are "nan". Rows at the bench's 50 Hz log rate (log_period_us).
// Pure formatting: no I/O.
#pragma once

#include <string>

#include "airdock/app/onboard_core.hpp"

namespace airdock::app {

std::string bench_csv_header();
// t_s: seconds since the start of the run; captured: the gate reported CLOSED.
std::string bench_csv_row(double t_s, const TickResult& r);
std::string bench_summary_header();
std::string bench_summary_row(const std::string& name, bool docked);

}  // namespace airdock::app

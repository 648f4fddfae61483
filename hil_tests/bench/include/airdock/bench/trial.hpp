// SPDX-License-Identifier: MIT
// airdock::bench::run_trial: one whole docking mission in the simulated world, closed loop:
//   world (1 kHz) -> sensors (RTK GNSS x2, IMU, camera frames, strain gauge)
//   -> onboard core (airdock::core::DockingStack, the flight code) at 100 Hz
//   -> autopilot model (attitude loop) -> world;
//   camera: rendered images through the real AprilTag detector (airdock_perception), or the
//   geometric mode (projected corners with pixel noise through the same IPPE pose code);
//   gate: the gate firmware's logic on its host HAL (airdock_gate_host) fed by the world's
//   strain gauge, talking real gatecan frames over an in-process CanPort to the onboard gate
//   link (airdock_gatelink), whose view feeds the stack.
// Measures the paper's Table 1 columns and more (TrialResult), optionally logs every signal.
// Deterministic: the result and the log depend only on the scenario (its seed) and the options.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "airdock/bench/judge.hpp"
#include "airdock/bench/scenario.hpp"

namespace airdock::bench {

enum class CameraMode : std::uint8_t { kGeometric = 0, kRendered };
enum class Estimator : std::uint8_t { kOurs = 0, kPaper };
const char* to_string(CameraMode m);
const char* to_string(Estimator e);

struct TrialOptions {
  CameraMode camera = CameraMode::kGeometric;
  Estimator estimator = Estimator::kOurs;
  // Ablations (issue 15): the yaw policy keeping the tag in view (off: the plans' own headings)
  // and the fusion of tag observations into the leader estimate (off: GNSS only; the tags still
  // count as sightings).
  bool yaw_policy = true;
  bool fuse_vision = true;
  bool log = false;                 // keep the signal log (TrialResult::log_csv)
  micros_t log_period_us = 20'000;  // 50 Hz
};

// The flight code's own account of the trial (kept as it was; the judge's Verdict is the one that
// counts: `docked` here also needs the judge's docked).
enum class Outcome : std::uint8_t {
  kDocked = 0,   // captured, latch confirmed, load on the bar, disarmed, still hanging
  kMissedHover,  // missed, go-around, hovering clear of the platform (retries exhausted)
  kAbort,        // the mission aborted (cause in abort_cause), safe hover
  kCrash,        // prop strike or ground contact
  kTimeout,      // none of the above before duration_s
};
const char* to_string(Outcome o);

struct TrialResult {
  std::string name;
  std::uint64_t seed = 0;
  Outcome outcome = Outcome::kTimeout;
  std::string cause;  // failure cause ("" when docked)
  // Why the approach did not commit (the mission's last refusal: commit gate or planner,
  // core::PlanRefusal; "none" once it committed and nothing refused after).
  std::string refusal = "none";
  // The commit gate's uncertainty at the first approach's start: the total across the bar
  // (leader + own) and the own part, m (-1: never committed).
  double commit_sigma_across_m = -1.0, commit_own_sigma_m = -1.0;
  std::string final_phase;
  int attempts = 0;
  bool docked = false;    // the judge's verdict is docked
  bool captured = false;  // the world's capture (gate closed around the bar)
  // The judge (judge.hpp): verdict class, first unsafe cause and when, and what it saw.
  Verdict verdict = Verdict::kUnresolved;
  UnsafeCause unsafe_cause = UnsafeCause::kNone;
  double unsafe_t_s = -1.0;
  std::string verdict_detail;
  bool first_attempt = false;
  double touchdown_max_mps = 0.0, ground_s = 0.0, hang_s = 0.0;
  bool released = false, leg_strike = false, arm_strike = false, gate_closed_empty = false;
  double fault_start_s = -1.0;  // the first fault of the timeline began (-1: none did)
  // Paper Table 1.
  double leader_speed_mps = 0.0;            // measured mean bar speed over the approach
  double observation_s = 0.0;               // observe phase duration (first attempt)
  double mission_s = 0.0;                   // horizon h actually flown (first attempt)
  double predicted_error_m = -1.0;          // |aim(T_f) - bar(T_f)|, the final plan's prediction
  double predicted_error_initial_m = -1.0;  // same for the plan at approach start
  double final_error_m = -1.0;  // |gate point - bar| at contact (or at T_f without contact)
  double follower_mean_speed_mps = 0.0;  // over the approach
  double follower_max_speed_mps = 0.0;
  // At contact (or at T_f): the bar relative to the capture point, gate axes.
  double err_across_m = 0.0, err_along_m = 0.0, err_vertical_m = 0.0;
  bool contact = false;
  double gate_latency_s = -1.0;           // world: onset of the floor contact -> capture
  double gate_reported_latency_s = -1.0;  // the gate's CLOSED event (contact -> closed)
  // Tracking error percentiles over the approach (truth vs the reference).
  double track_p50_m = 0.0, track_p80_m = 0.0, track_p95_m = 0.0;
  double track_v_p50_mps = 0.0, track_v_p80_mps = 0.0, track_v_p95_mps = 0.0;
  double hover_clearance_m = -1.0;  // missed/abort: distance to the bar at the end
  double sim_s = 0.0;
  double wall_s = 0.0;
  double cpu_s = 0.0;  // CPU time of the trial's thread (speed per core, immune to a busy machine)
  std::uint32_t tags_detected = 0, frames = 0;
  std::uint32_t can_lost = 0, can_corrupted = 0, can_rejected = 0;
  // Measurements offered to the stack and how many it rejected (its own verdicts).
  std::uint32_t own_fixes = 0, own_fix_rejects = 0, leader_fixes = 0, leader_fix_rejects = 0,
                tag_rejects = 0;
  // The tag in the camera's view (world truth: all four corners inside the image, its face
  // towards the camera) at the camera's capture times, per phase: observe, approach before the
  // terminal rise, terminal rise (StackOutput::terminal_rise); every attempt. The counts of
  // capture times, of those in view, and of the tag observations the stack fused (FusionStatus
  // fused) in each phase; tags_fused counts all of them.
  struct PhaseView {
    std::uint32_t captures = 0, in_view = 0, fused = 0;
    double fraction() const { return captures > 0 ? double(in_view) / double(captures) : -1.0; }
  };
  PhaseView view_observe{}, view_approach{}, view_terminal{};
  std::uint32_t tags_fused = 0;
  // Samples of the approach for the campaign histograms.
  std::vector<float> track_err_m, track_verr_mps;
  // Prediction error over time during the approach: (t - tf, |aim - bar(tf)|) filled at the end.
  std::vector<std::pair<float, float>> pred_err_t;
  std::string log_csv;  // header + rows, when TrialOptions::log
};

TrialResult run_trial(const Scenario& s, const TrialOptions& opt);

// One CSV row of the campaign summary (and its header).
std::string summary_header();
std::string summary_row(const TrialResult& r);
// One CSV field as summary_row writes it (RFC 4180: quoted when it holds , " or a line break).
std::string csv_field(const std::string& v);

}  // namespace airdock::bench

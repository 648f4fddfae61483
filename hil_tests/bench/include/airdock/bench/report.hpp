// SPDX-License-Identifier: MIT
// airdock::bench campaign runs and reports: runs the trials of a campaign on J worker threads
// (each trial is independent and deterministic, results are kept in trial order, so the outputs
// do not depend on J), shows a progress bar, and writes:
//   <out>/summary.csv        one row per trial (Table 1 columns + per-axis errors + latencies)
//   <out>/trials/<name>.csv  every signal of every trial at 50 Hz (when logging)
//   <out>/plot/<name>.signals.csv, .events.csv  the same for plotting tools (trial_mcap.hpp)
//   <out>/trials/<name>.mcap the same signals as MCAP (--mcap)
//   <out>/samples.csv        tracking-error samples and prediction error over time (for plots)
//   <out>/report.md          the table, the campaign statistics, the paper's figures beside ours
//   <out>/faults_by_phase.csv, .md  with fault timelines: verdicts by fault x trigger phase
//   <out>/timing.txt         simulated time, wall time, speed per CPU core (not in report.md: the
//                            other files depend only on the trials, so runs can be compared)
// Campaign statistics: success rate with a Wilson 95 % interval, failures by cause, medians and
// percentiles of the prediction error at T_f and the tracking errors.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "airdock/bench/campaign.hpp"
#include "airdock/bench/trial.hpp"

namespace airdock::bench {

struct RunOptions {
  TrialOptions trial;
  int jobs = 1;
  bool progress = true;
  bool write_logs = true;
  // Called from the worker thread as each trial ends, with its index in the campaign's list
  // (shards record it at once: docs/scale.md). May run on several threads at a time.
  std::function<void(int, const TrialResult&)> on_trial;
  bool write_mcap = false;  // --mcap: <out>/trials/<name>.mcap (trial_mcap.hpp)
};

struct CampaignStats {
  int n = 0, docked = 0;
  // The judge's verdicts (judge.hpp): docked on the first attempt, the other classes, unsafe by
  // cause (most frequent first).
  int first_attempt = 0, safe_refusal = 0, safe_abort = 0, unsafe = 0, unresolved = 0;
  std::vector<std::pair<std::string, int>> unsafe_causes;
  double rate = 0.0, lo95 = 0.0, hi95 = 0.0;
  std::vector<std::pair<std::string, int>> failures;  // cause -> count, most frequent first
  double pred_err_median_m = 0.0, pred_err_p90_m = 0.0, pred_err_max_m = 0.0;
  double final_err_median_m = 0.0;
  double track_p80_m = 0.0, track_v_p80_mps = 0.0;  // pooled over all approach samples
  double track_p50_m = 0.0, track_v_p50_mps = 0.0;
  double track_p95_m = 0.0, track_v_p95_mps = 0.0;
  double gate_latency_median_s = 0.0;
  // The tag in view (TrialResult::view_*): pooled over the trials' capture times per phase (-1:
  // no such phase), over observe + approach together, and the trials with >= 80 % of their
  // observe + approach captures in view (of n_view trials that observed or approached); the
  // fused tag observations, all and per phase; |across-bar error| at contact, median.
  double view_observe = -1.0, view_approach = -1.0, view_terminal = -1.0, view_obs_appr = -1.0;
  int view80_trials = 0, n_view = 0;
  long tags_fused = 0, tags_fused_observe = 0, tags_fused_approach = 0, tags_fused_terminal = 0;
  double across_abs_median_m = 0.0;
  double sim_s = 0.0, wall_s = 0.0;  // total simulated time and summed trial wall time
  double cpu_s = 0.0;                // summed trial thread CPU time
};

// A campaign with fault timelines (the `faults` campaign, docs/bench.md §Fault campaigns): its
// trials grouped by fault (kind, and the receiver of a GNSS fault) and trigger (the phase it
// starts from plus after_s, or at_s), with the judge's verdicts and the unsafe causes. Trials
// whose fault never began (its phase was not reached) are counted apart and in no verdict.
struct FaultPhaseRow {
  std::string fault, trigger;
  int n = 0, not_triggered = 0, docked = 0, safe_refusal = 0, safe_abort = 0, unsafe = 0,
      unresolved = 0;
  std::vector<std::pair<std::string, int>> unsafe_causes;  // most frequent first
};
// Rows in the order of the fault kinds and of the mission phases (empty: no trial has faults).
std::vector<FaultPhaseRow> fault_phase_table(const Campaign& c, const std::vector<TrialResult>& rs);
// <out>/faults_by_phase.csv (one row per fault x trigger) and the Markdown tables (fault x trigger
// as docked / safe refusal / safe abort / unsafe, unsafe by cause x trigger, by condition).
std::string fault_phase_csv(const std::vector<FaultPhaseRow>& rows);
std::string fault_phase_markdown(const Campaign& c, const std::vector<TrialResult>& rs,
                                 const std::vector<FaultPhaseRow>& rows);

// Wilson score interval for k successes out of n at 95 %.
void wilson95(int k, int n, double& lo, double& hi);

std::vector<TrialResult> run_campaign(const Campaign& c, const RunOptions& o);
CampaignStats campaign_stats(const std::vector<TrialResult>& rs);

// Writes the files above into out_dir (created). Returns "" or an error message. They depend on
// the trials' results only (no times), so a merged sharded run writes the same bytes.
std::string write_outputs(const Campaign& c, const RunOptions& o,
                          const std::vector<TrialResult>& rs, const CampaignStats& st,
                          const std::string& out_dir);
// <out>/timing.txt: how long it took (simulated s, wall s, speed per core); differs per run.
std::string write_timing(const std::string& out_dir, const std::string& text);
// "verdicts: docked N (first attempt F), safe refusal .., safe abort .., unsafe U, unresolved ..;
// unsafe by cause: ..." (one line).
std::string verdict_summary(const CampaignStats& st);
// The human-readable table + statistics (also the body of report.md).
std::string format_report(const Campaign& c, const RunOptions& o,
                          const std::vector<TrialResult>& rs, const CampaignStats& st);

}  // namespace airdock::bench

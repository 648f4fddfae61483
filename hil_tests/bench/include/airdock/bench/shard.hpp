// SPDX-License-Identifier: MIT
// airdock::bench shards: a campaign split over processes, nodes or a cluster (docs/scale.md).
//   Shard K of N (K = 1..N) owns the trials whose index i (0-based, campaign order) has
//   i % N == K - 1. Every trial's scenario and seed come from load_campaign() for its index
//   alone, and run_trial() depends only on them and the trial options, so a trial's result does
//   not depend on N, on K, on --jobs, nor on which machine ran it.
//   A shard directory holds
//     shard.txt               the manifest: which campaign (its load arguments and a
//                             fingerprint of its trials and options), K/N, host, pid, state
//                             (running | done | failed) and the failure's message
//     records/<i>.rec         one record per finished trial: every field of its TrialResult,
//                             floating point in hexadecimal (exact), written to a temporary
//                             file and renamed, so a killed shard leaves only whole records
//   merge() reads shard directories (or directories of them), checks that they are one campaign
//   and that shards 1..N are all done and hold every trial, and returns the trials in campaign
//   order: the caller builds the outputs from them by the same code as an unsharded run, so the
//   merged report, summary, samples, trial logs and plots are byte-identical to it. Otherwise it
//   names the missing, failed and unfinished shards; re-running those completes the set.
//   Re-running a shard into its own directory keeps the records it already has (same
//   fingerprint) and runs only the rest.
// Errors: every function returns a message naming the file; nothing throws.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "airdock/bench/campaign.hpp"
#include "airdock/bench/report.hpp"
#include "airdock/expected.hpp"

namespace airdock::bench {

struct ShardSpec {
  int k = 1;  // 1..n
  int n = 1;
  [[nodiscard]] bool owns(std::size_t trial_index) const {
    return static_cast<int>(trial_index % static_cast<std::size_t>(n)) == k - 1;
  }
};
// "K/N" with 1 <= K <= N.
Expected<ShardSpec, std::string> parse_shard(const std::string& text);

// How the campaign was loaded: enough for merge() to load the same campaign again.
struct CampaignSource {
  std::string set;            // as given to load_campaign (a name, or an absolute path)
  std::string scenarios_dir;  // absolute
  int trials = 0;             // --trials (0: the set's own)
  std::uint64_t seed = 0;     // --seed
};

// A hash of the trials (names, seeds, sources) and of the options that change results.
std::string campaign_fingerprint(const Campaign& c, const RunOptions& o);

// One trial's record (every field of TrialResult) and back; decode(encode(r)) == r exactly.
std::string encode_record(const TrialResult& r);
Expected<TrialResult, std::string> decode_record(const std::string& text);

// Runs the trials of `c` that `spec` owns into dir (see above); keeps existing records of the
// same campaign. Returns the shard's results in trial order, or an error (also recorded in the
// manifest as state failed).
Expected<std::vector<TrialResult>, std::string> run_shard(const Campaign& c,
                                                          const CampaignSource& src,
                                                          const RunOptions& o,
                                                          const ShardSpec& spec,
                                                          const std::string& dir);
// Records a shard that could not start (bad input) as failed, when dir is given.
void mark_shard_failed(const std::string& dir, const ShardSpec& spec, const std::string& why);

enum class ShardState : std::uint8_t { kMissing = 0, kRunning, kDone, kFailed };
const char* to_string(ShardState s);

struct ShardStatus {
  int k = 0, n = 0;
  std::string dir;
  ShardState state = ShardState::kMissing;
  std::string detail;  // failure message, host and pid of a running shard
  int owned = 0;       // trials this shard owns
  int recorded = 0;    // records present
  int docked = 0;
};

struct ShardSet {
  std::string campaign, fingerprint;
  CampaignSource source;
  std::string camera, estimator;
  bool logs = false;
  int n = 0, total = 0;
  std::vector<ShardStatus> shards;  // k = 1..n, missing ones included
  [[nodiscard]] bool complete() const;
  [[nodiscard]] std::string incomplete_list() const;  // "2/8 (missing) 5/8 (failed: ...)"
};

// Scans dirs (each a shard directory, or a directory whose sub-directories are shards).
// Errors: nothing found, shards of different campaigns, or two directories for one shard.
Expected<ShardSet, std::string> scan_shards(const std::vector<std::string>& dirs);
// The table of `dock_bench progress`: one line per shard and a total.
std::string format_progress(const ShardSet& s);
// All records of a complete set, in trial order.
Expected<std::vector<TrialResult>, std::string> merge_records(const ShardSet& s);

}  // namespace airdock::bench

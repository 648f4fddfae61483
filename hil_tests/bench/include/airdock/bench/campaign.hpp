// SPDX-License-Identifier: MIT
// airdock::bench campaigns: a set of trials from a campaign file (docs/bench.md §Campaigns).
// Three kinds, by the keys of the file:
//   trials: [files]           an explicit list of scenario files (the paper's 25, the stress set)
//   base + count + vary       Monte Carlo: each trial samples the `vary` keys (dotted scenario
//                             paths) from {uniform: [lo, hi]} or {choice: [..]} around the base
//   base + grid (+ repeat)    an envelope: the cartesian product of the `grid` value lists
// `base` is a scenario file (relative to the campaign file) or an inline scenario map.
// --trials N: the first N trials; a list or grid shorter than N is cycled with fresh seeds.
// --seed S (S != 0) re-seeds every trial from (S, index); 0 keeps the files' own seeds.
// Deterministic: the same file, N and S give the same trials. No exceptions escape.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "airdock/bench/scenario.hpp"

namespace airdock::bench {

struct Campaign {
  std::string name;
  std::string description;
  std::string file;
  std::vector<Scenario> trials;
};

struct CampaignOptions {
  std::optional<int> trials;  // --trials
  std::uint64_t seed = 0;     // --seed (0: the scenarios' own seeds)
};

// `set`: a campaign name looked up as <scenarios_dir>/<set>.yaml, or a path to a campaign file,
// or a path to a single scenario file (a campaign of one trial).
Expected<Campaign, ScenarioError> load_campaign(const std::string& set,
                                                const std::string& scenarios_dir,
                                                const CampaignOptions& opt);

// The seed of trial `index` under --seed S.
std::uint64_t trial_seed(std::uint64_t campaign_seed, std::uint64_t scenario_seed, int index,
                         int cycle);

}  // namespace airdock::bench

// SPDX-License-Identifier: MIT
#include "airdock/bench/campaign.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <set>

#include "airdock/world/rng.hpp"

namespace airdock::bench {
namespace fs = std::filesystem;

std::uint64_t trial_seed(std::uint64_t campaign_seed, std::uint64_t scenario_seed, int index,
                         int cycle) {
  if (campaign_seed == 0 && cycle == 0) return scenario_seed;
  world::Rng r(campaign_seed * 0x9E3779B97F4A7C15ULL + scenario_seed);
  return r
      .stream(static_cast<std::uint64_t>(index) * 1315423911ULL + static_cast<std::uint64_t>(cycle))
      .next_u64();
}

namespace {

std::string line_of(const YAML::Node& n) {
  return n && n.Mark().line >= 0 ? " (line " + std::to_string(n.Mark().line + 1) + ")" : "";
}

// The keys a campaign file may have (docs/bench.md §Campaigns); anything else is a typo.
Expected<bool, ScenarioError> check_campaign_keys(const YAML::Node& root, const std::string& f) {
  static const std::set<std::string> kKeys{"campaign", "description", "trials",    "base",
                                           "count",    "seed",        "vary",      "grid",
                                           "repeat",   "conditions",  "fault_grid"};
  std::string errs;
  for (const auto& e : duplicate_keys(root, f)) errs += (errs.empty() ? "" : "\n") + e;
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>("?");
    if (!kKeys.count(k)) {
      errs += (errs.empty() ? "" : "\n") + f + ": " + k +
              ": unknown campaign key (campaign, description, trials, base, count, seed, vary, "
              "grid, repeat, conditions, fault_grid)" +
              line_of(kv.first);
    }
  }
  if (!errs.empty()) return unexpected(ScenarioError{errs});
  return true;
}

Expected<YAML::Node, ScenarioError> resolve_base(const YAML::Node& base, const fs::path& dir,
                                                 const std::string& file) {
  if (!base) return unexpected(ScenarioError{file + ": base: missing"});
  if (base.IsScalar()) return load_yaml((dir / base.Scalar()).string());
  if (base.IsMap()) return YAML::Clone(base);
  return unexpected(ScenarioError{file + ": base: expected a file name or a scenario map"});
}

Expected<YAML::Node, ScenarioError> sample(const YAML::Node& spec, world::Rng& rng,
                                           const std::string& where) {
  if (spec.IsMap() && spec["uniform"]) {
    const YAML::Node u = spec["uniform"];
    double lo = 0, hi = 0;
    if (!u.IsSequence() || u.size() != 2 || !YAML::convert<double>::decode(u[0], lo) ||
        !YAML::convert<double>::decode(u[1], hi) || hi < lo) {
      return unexpected(
          ScenarioError{where + ": uniform: expected [lo, hi] with lo <= hi" + line_of(u)});
    }
    return YAML::Node(rng.uniform(lo, hi));
  }
  if (spec.IsMap() && spec["choice"]) {
    const YAML::Node c = spec["choice"];
    if (!c.IsSequence() || c.size() == 0) {
      return unexpected(ScenarioError{where + ": choice: expected a non-empty list" + line_of(c)});
    }
    const auto i = static_cast<std::size_t>(rng.uniform() * static_cast<double>(c.size()));
    return YAML::Clone(c[std::min(i, c.size() - 1)]);
  }
  return unexpected(
      ScenarioError{where + ": expected {uniform: [lo, hi]} or {choice: [...]}" + line_of(spec)});
}

// An overlay merged into a scenario map: maps merge key by key, anything else replaces.
void merge_into(YAML::Node dst, const YAML::Node& src) {
  for (const auto& kv : src) {
    const std::string k = kv.first.as<std::string>();
    YAML::Node d = dst[k];
    if (kv.second.IsMap() && d.IsDefined() && d.IsMap()) {
      merge_into(d, kv.second);
    } else {
      dst[k] = YAML::Clone(kv.second);
    }
  }
}

std::string number_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// The non-empty list `key` of a fault_grid (fault_grid.<key>).
Expected<YAML::Node, ScenarioError> fault_grid_list(const YAML::Node& fg, const char* key,
                                                    const std::string& f) {
  const YAML::Node l = fg[key];
  if (!l || !l.IsSequence() || l.size() == 0) {
    return unexpected(ScenarioError{f + ": fault_grid." + key + ": expected a non-empty list" +
                                    line_of(l ? l : fg)});
  }
  return l;
}

// Each entry of fault_grid.<key> is a map whose keys are all in `allowed` (the other axes own
// the rest: a fault says what breaks, a trigger when, duration_s how long).
Expected<bool, ScenarioError> check_entries(const YAML::Node& l, const char* key,
                                            const std::set<std::string>& allowed,
                                            const std::string& what, const std::string& f) {
  for (std::size_t i = 0; i < l.size(); ++i) {
    const YAML::Node e = l[i];
    const std::string where = f + ": fault_grid." + key + "[" + std::to_string(i) + "]";
    if (!e.IsMap()) return unexpected(ScenarioError{where + ": expected a map" + line_of(e)});
    for (const auto& kv : e) {
      const std::string k = kv.first.as<std::string>("?");
      if (!allowed.count(k)) {
        return unexpected(
            ScenarioError{where + ": " + k + ": not a key of a " + what + line_of(kv.first)});
      }
    }
  }
  return true;
}

// A short name of a fault entry / trigger for trial names (gnss_outage_leader, approach+0.5).
std::string fault_label(const YAML::Node& f) {
  std::string s = f["kind"] ? f["kind"].as<std::string>("?") : "?";
  if (f["receiver"]) {
    s += '_';
    s += f["receiver"].as<std::string>("?");
  }
  return s;
}
std::string trigger_label(const YAML::Node& t) {
  if (t["phase"]) {
    return t["phase"].as<std::string>("?") + "+" +
           number_text(t["after_s"] ? t["after_s"].as<double>(0.0) : 0.0);
  }
  return "at" + number_text(t["at_s"] ? t["at_s"].as<double>(0.0) : 0.0);
}

// The order the cells are run in: cell (i * stride) mod n, the stride coprime with n near the
// golden section of n, so that the first trials of any --trials N spread over every axis (the
// ctest slice) instead of filling the first condition's first fault.
std::size_t spread_stride(std::size_t n) {
  if (n < 3) return 1;
  auto s = static_cast<std::size_t>(std::floor(0.6180339887 * static_cast<double>(n)));
  while (std::gcd(s, n) != 1) ++s;
  return s;
}
}  // namespace

Expected<Campaign, ScenarioError> load_campaign(const std::string& set,
                                                const std::string& scenarios_dir,
                                                const CampaignOptions& opt) {
  fs::path file = set;
  if (!fs::exists(file)) file = fs::path(scenarios_dir) / (set + ".yaml");
  if (!fs::exists(file)) {
    return unexpected(ScenarioError{"campaign '" + set + "': no such file, nor " + file.string()});
  }
  auto root_e = load_yaml(file.string());
  if (!root_e) return unexpected(root_e.error());
  const YAML::Node root = *root_e;
  const std::string fname = file.string();
  const fs::path dir = file.parent_path();
  Campaign c;
  c.file = fname;
  if (!root.IsMap()) return unexpected(ScenarioError{fname + ": not a YAML map"});

  try {
    // A plain scenario file is a campaign of one.
    if (!root["campaign"]) {
      auto s = parse_scenario(root, fname);
      if (!s) return unexpected(s.error());
      c.name = s->name;
      const int n = opt.trials.value_or(1);
      for (int i = 0; i < n; ++i) {
        Scenario t = *s;
        t.seed = trial_seed(opt.seed, s->seed, i, i);
        if (n > 1) t.name = s->name + "-" + std::to_string(i);
        c.trials.push_back(std::move(t));
      }
      return c;
    }
    if (auto ok = check_campaign_keys(root, fname); !ok) return unexpected(ok.error());
    c.name = root["campaign"].as<std::string>();
    if (root["conditions"] && !root["fault_grid"]) {
      return unexpected(ScenarioError{fname + ": conditions: only with fault_grid" +
                                      line_of(root["conditions"])});
    }
    if (root["fault_grid"] && (root["grid"] || root["trials"] || root["count"])) {
      return unexpected(ScenarioError{fname + ": fault_grid: not with grid, trials or count" +
                                      line_of(root["fault_grid"])});
    }
    if (root["description"]) c.description = root["description"].as<std::string>();

    std::vector<YAML::Node> nodes;  // one per distinct trial before cycling
    std::vector<std::string> sources;
    if (root["trials"]) {
      const YAML::Node list = root["trials"];
      if (!list.IsSequence()) return unexpected(ScenarioError{fname + ": trials: expected a list"});
      for (const auto& item : list) {
        const std::string p = (dir / item.as<std::string>()).string();
        auto n = load_yaml(p);
        if (!n) return unexpected(n.error());
        nodes.push_back(*n);
        sources.push_back(p);
      }
    } else if (root["fault_grid"]) {
      // Conditions x faults x triggers x durations (docs/bench.md §Fault campaigns).
      auto base = resolve_base(root["base"], dir, fname);
      if (!base) return unexpected(base.error());
      const YAML::Node fg = root["fault_grid"];
      if (!fg.IsMap()) {
        return unexpected(ScenarioError{fname + ": fault_grid: expected a map" + line_of(fg)});
      }
      for (const auto& kv : fg) {
        const std::string k = kv.first.as<std::string>("?");
        if (k != "faults" && k != "triggers" && k != "duration_s") {
          return unexpected(ScenarioError{fname + ": fault_grid." + k +
                                          ": unknown key (faults, triggers, duration_s)" +
                                          line_of(kv.first)});
        }
      }
      auto faults = fault_grid_list(fg, "faults", fname);
      if (!faults) return unexpected(faults.error());
      auto triggers = fault_grid_list(fg, "triggers", fname);
      if (!triggers) return unexpected(triggers.error());
      auto durations = fault_grid_list(fg, "duration_s", fname);
      if (!durations) return unexpected(durations.error());
      if (auto ok = check_entries(
              *faults, "faults", {"kind", "receiver", "delay_ms", "factor", "offset_m"},
              "fault (its start and duration come from triggers and duration_s)", fname);
          !ok) {
        return unexpected(ok.error());
      }
      if (auto ok = check_entries(*triggers, "triggers", {"phase", "after_s", "at_s"},
                                  "trigger (phase + after_s, or at_s)", fname);
          !ok) {
        return unexpected(ok.error());
      }
      std::vector<std::pair<std::string, YAML::Node>> conds;
      if (const YAML::Node cn = root["conditions"]) {
        if (!cn.IsMap() || cn.size() == 0) {
          return unexpected(ScenarioError{
              fname + ": conditions: expected a map of name: scenario overlay" + line_of(cn)});
        }
        for (const auto& kv : cn) {
          if (!kv.second.IsMap()) {
            return unexpected(ScenarioError{fname + ": conditions." +
                                            kv.first.as<std::string>("?") +
                                            ": expected a scenario map" + line_of(kv.second)});
          }
          conds.emplace_back(kv.first.as<std::string>(), kv.second);
        }
      } else {
        conds.emplace_back("base", YAML::Node(YAML::NodeType::Map));
      }
      const std::size_t nf = faults->size(), nt = triggers->size(), nd = durations->size();
      const std::size_t total = conds.size() * nf * nt * nd;
      const std::size_t stride = spread_stride(total);
      const std::uint64_t gseed = root["seed"] ? root["seed"].as<std::uint64_t>() : 1;
      for (std::size_t i = 0; i < total; ++i) {
        const std::size_t k = (i * stride) % total;  // the cell; duration fastest, condition last
        const std::size_t di = k % nd, ti = (k / nd) % nt, fi = (k / (nd * nt)) % nf,
                          ci = k / (nd * nt * nf);
        YAML::Node n = YAML::Clone(*base);
        merge_into(n, conds[ci].second);
        if (root["vary"]) {
          world::Rng ri = world::Rng(gseed + opt.seed).stream(k);
          for (const auto& kv : root["vary"]) {
            const std::string key = kv.first.as<std::string>();
            auto v = sample(kv.second, ri, fname + ": vary." + key);
            if (!v) return unexpected(v.error());
            set_dotted(n, key, *v);
          }
        }
        YAML::Node fault = YAML::Clone((*faults)[fi]);
        merge_into(fault, (*triggers)[ti]);
        fault["duration_s"] = YAML::Clone((*durations)[di]);
        YAML::Node list(YAML::NodeType::Sequence);
        list.push_back(fault);
        n["faults"] = list;
        n["seed"] = static_cast<std::uint64_t>(1000 + k);
        n["description"] = conds[ci].first;  // the report's by-condition table groups on it
        n["name"] = c.name + "-" + std::to_string(i) + "-" + conds[ci].first + "-" +
                    fault_label((*faults)[fi]) + "-" + trigger_label((*triggers)[ti]) + "-" +
                    number_text((*durations)[di].as<double>(-1.0)) + "s";
        nodes.push_back(n);
        sources.push_back(fname + " (fault cell " + std::to_string(k) + ": condition " +
                          conds[ci].first + ", faults[" + std::to_string(fi) + "], triggers[" +
                          std::to_string(ti) + "], duration_s[" + std::to_string(di) + "])");
      }
    } else if (root["grid"]) {
      auto base = resolve_base(root["base"], dir, fname);
      if (!base) return unexpected(base.error());
      std::vector<std::pair<std::string, YAML::Node>> axes;
      for (const auto& kv : root["grid"]) {
        if (!kv.second.IsSequence() || kv.second.size() == 0) {
          return unexpected(ScenarioError{fname + ": grid." + kv.first.as<std::string>() +
                                          ": expected a non-empty list"});
        }
        axes.emplace_back(kv.first.as<std::string>(), kv.second);
      }
      std::size_t total = 1;
      for (const auto& a : axes) total *= a.second.size();
      const int repeat = root["repeat"] ? root["repeat"].as<int>() : 1;
      // A grid may also `vary` keys per cell (drawn from the campaign seed and the cell's index,
      // e.g. the envelope's wind direction), so every cell gets its own draw.
      const std::uint64_t gseed = root["seed"] ? root["seed"].as<std::uint64_t>() : 1;
      for (int rep = 0; rep < repeat; ++rep) {
        for (std::size_t k = 0; k < total; ++k) {
          YAML::Node n = YAML::Clone(*base);
          std::size_t rem = k;
          for (auto it = axes.rbegin(); it != axes.rend(); ++it) {
            const std::size_t m = it->second.size();
            const YAML::Node v = it->second[rem % m];
            rem /= m;
            set_dotted(n, it->first, v);
          }
          if (root["vary"]) {
            world::Rng ri = world::Rng(gseed + opt.seed).stream(rep * total + k);
            for (const auto& kv : root["vary"]) {
              const std::string key = kv.first.as<std::string>();
              auto v = sample(kv.second, ri, fname + ": vary." + key);
              if (!v) return unexpected(v.error());
              set_dotted(n, key, *v);
            }
          }
          n["seed"] = static_cast<std::uint64_t>(1000 + rep * total + k);
          n["name"] = c.name + "-" + std::to_string(rep * total + k);
          nodes.push_back(n);
          sources.push_back(fname + " (grid cell " + std::to_string(k) + ")");
        }
      }
    } else if (root["vary"]) {
      auto base = resolve_base(root["base"], dir, fname);
      if (!base) return unexpected(base.error());
      const int count = opt.trials.value_or(root["count"] ? root["count"].as<int>() : 100);
      const std::uint64_t cseed = root["seed"] ? root["seed"].as<std::uint64_t>() : 1;
      world::Rng rng(cseed + opt.seed);
      for (int i = 0; i < count; ++i) {
        world::Rng ri = rng.stream(static_cast<std::uint64_t>(i));
        YAML::Node n = YAML::Clone(*base);
        for (const auto& kv : root["vary"]) {
          const std::string key = kv.first.as<std::string>();
          auto v = sample(kv.second, ri, fname + ": vary." + key);
          if (!v) return unexpected(v.error());
          set_dotted(n, key, *v);
        }
        n["seed"] = ri.next_u64() >> 11;
        n["name"] = c.name + "-" + std::to_string(i);
        nodes.push_back(n);
        sources.push_back(fname + " (sample " + std::to_string(i) + ")");
      }
    } else {
      return unexpected(ScenarioError{fname + ": a campaign needs `trials`, `grid` or `vary`"});
    }
    if (nodes.empty()) return unexpected(ScenarioError{fname + ": the campaign has no trials"});

    const int n = opt.trials.value_or(static_cast<int>(nodes.size()));
    for (int i = 0; i < n; ++i) {
      const std::size_t k = static_cast<std::size_t>(i) % nodes.size();
      const int cycle = i / static_cast<int>(nodes.size());
      auto s = parse_scenario(nodes[k], sources[k]);
      if (!s) return unexpected(s.error());
      s->seed = trial_seed(opt.seed, s->seed, i, cycle);
      if (cycle > 0) s->name += "-r" + std::to_string(cycle);
      c.trials.push_back(std::move(*s));
    }
  } catch (const YAML::Exception& e) {
    return unexpected(ScenarioError{fname + ": " + e.what()});
  }
  return c;
}

}  // namespace airdock::bench

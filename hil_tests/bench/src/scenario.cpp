// SPDX-License-Identifier: MIT
#include "airdock/bench/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <vector>

namespace airdock::bench {

const char* to_string(Expect e) {
  switch (e) {
    case Expect::kAny:
      return "any";
    case Expect::kDocked:
      return "docked";
    case Expect::kMissedHover:
      return "missed_hover";
    case Expect::kAbort:
      return "abort";
  }
  return "?";
}

const char* to_string(GateFault f) {
  switch (f) {
    case GateFault::kNone:
      return "none";
    case GateFault::kLoadCellDisconnected:
      return "load_cell_disconnected";
    case GateFault::kLoadCellStuck:
      return "load_cell_stuck";
    case GateFault::kGateSilent:
      return "gate_silent";
  }
  return "?";
}

const char* to_string(SensorProfile p) {
  return p == SensorProfile::kRealistic ? "realistic" : "nominal";
}
const char* to_string(ConfigErrorMode m) {
  return m == ConfigErrorMode::kRealistic ? "realistic" : "none";
}

namespace {

void find_duplicates(const YAML::Node& n, const std::string& path, const std::string& source,
                     std::vector<std::string>& out) {
  if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) {
      find_duplicates(n[i], path + "[" + std::to_string(i) + "]", source, out);
    }
    return;
  }
  if (!n.IsMap()) return;
  std::set<std::string> seen;
  for (const auto& kv : n) {
    const std::string k = kv.first.as<std::string>("?");
    const std::string key = path.empty() ? k : path + "." + k;
    if (!seen.insert(k).second) {
      std::ostringstream os;
      os << source << ": " << key << ": duplicate key";
      if (kv.first.Mark().line >= 0) os << " (line " << kv.first.Mark().line + 1 << ")";
      out.push_back(os.str());
      continue;
    }
    find_duplicates(kv.second, key, source, out);
  }
}

constexpr double kDeg = std::numbers::pi / 180.0;

// Walks one YAML map, remembering which keys were consumed, so that unknown keys are errors.
class Reader {
 public:
  Reader(const YAML::Node& n, std::string path, const std::string& source,
         std::vector<std::string>& errors)
      : n_(n), path_(std::move(path)), source_(source), errors_(errors) {
    if (n_ && !n_.IsMap()) fail("", "expected a map");
  }
  ~Reader() {
    if (!n_ || !n_.IsMap()) return;
    for (const auto& kv : n_) {
      const std::string k = kv.first.as<std::string>("?");
      if (!used_.count(k)) fail(k, "unknown key", kv.first.Mark());
    }
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  void num(const char* key, double& out, double lo, double hi) {
    YAML::Node v = get(key);
    if (!v) return;
    double d = 0.0;
    if (!v.IsScalar() || !YAML::convert<double>::decode(v, d) || !std::isfinite(d)) {
      fail(key, "expected a number", v.Mark());
      return;
    }
    if (d < lo || d > hi) {
      std::ostringstream os;
      os << "value " << d << " outside [" << lo << ", " << hi << "]";
      fail(key, os.str(), v.Mark());
      return;
    }
    out = d;
  }
  void deg(const char* key, double& out_rad, double lo_deg, double hi_deg) {
    double d = out_rad / kDeg;
    num(key, d, lo_deg, hi_deg);
    out_rad = d * kDeg;
  }
  // A number or the word "auto" (stored as 0).
  void num_or_auto(const char* key, double& out, double lo, double hi) {
    YAML::Node v = get(key);
    if (!v) return;
    if (v.IsScalar() && v.Scalar() == "auto") {
      out = 0.0;
      return;
    }
    used_.erase(key);
    num(key, out, lo, hi);
  }
  void integer(const char* key, int& out, int lo, int hi) {
    double d = out;
    num(key, d, lo, hi);
    if (d != std::floor(d)) fail(key, "expected an integer");
    out = static_cast<int>(d);
  }
  void u64(const char* key, std::uint64_t& out) {
    YAML::Node v = get(key);
    if (!v) return;
    std::uint64_t x = 0;
    if (!v.IsScalar() || !YAML::convert<std::uint64_t>::decode(v, x)) {
      fail(key, "expected a non-negative integer", v.Mark());
      return;
    }
    out = x;
  }
  void boolean(const char* key, bool& out) {
    YAML::Node v = get(key);
    if (!v) return;
    bool b = false;
    if (!v.IsScalar() || !YAML::convert<bool>::decode(v, b)) {
      fail(key, "expected true or false", v.Mark());
      return;
    }
    out = b;
  }
  void str(const char* key, std::string& out) {
    YAML::Node v = get(key);
    if (!v) return;
    if (!v.IsScalar()) {
      fail(key, "expected a string", v.Mark());
      return;
    }
    out = v.Scalar();
  }
  void vec3(const char* key, Eigen::Vector3d& out, double lim) {
    YAML::Node v = get(key);
    if (!v) return;
    if (!v.IsSequence() || v.size() != 3) {
      fail(key, "expected a list of 3 numbers", v.Mark());
      return;
    }
    for (std::size_t i = 0; i < 3; ++i) {
      double d = 0.0;
      if (!YAML::convert<double>::decode(v[i], d) || !std::isfinite(d) || std::abs(d) > lim) {
        fail(key, "expected 3 finite numbers within +-" + std::to_string(lim), v.Mark());
        return;
      }
      out[static_cast<Eigen::Index>(i)] = d;
    }
  }
  template <typename E>
  void choice(const char* key, E& out, const std::map<std::string, E>& names) {
    YAML::Node v = get(key);
    if (!v) return;
    const std::string s = v.IsScalar() ? v.Scalar() : "";
    auto it = names.find(s);
    if (it == names.end()) {
      std::string all;
      for (const auto& [k, e] : names) all += (all.empty() ? "" : " | ") + k;
      fail(key, "expected one of " + all, v.Mark());
      return;
    }
    out = it->second;
  }
  YAML::Node sub(const char* key) { return get(key); }
  // A range pair read into lo and hi: hi below lo is an error at hi's line (or lo's).
  void range_pair(const char* lo_key, const char* hi_key, double lo, double hi) {
    if (hi >= lo) return;
    YAML::Node v = n_ && n_.IsMap() ? n_[hi_key] : YAML::Node();
    if (!v) v = n_ && n_.IsMap() ? n_[lo_key] : YAML::Node();
    std::ostringstream os;
    os << hi << " smaller than " << path(lo_key) << " (" << lo << ")";
    fail(hi_key, os.str(), v ? v.Mark() : YAML::Mark::null_mark());
  }
  [[nodiscard]] YAML::Mark mark() const { return n_ ? n_.Mark() : YAML::Mark::null_mark(); }
  std::string path(const char* key) const { return path_.empty() ? key : path_ + "." + key; }
  void fail(const std::string& key, const std::string& what,
            const YAML::Mark& m = YAML::Mark::null_mark()) {
    std::ostringstream os;
    os << source_ << ": " << (key.empty() ? path_ : path(key.c_str())) << ": " << what;
    if (m.line >= 0) os << " (line " << m.line + 1 << ")";
    errors_.push_back(os.str());
  }

 private:
  YAML::Node get(const char* key) {
    used_.insert(key);
    if (!n_ || !n_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    YAML::Node v = n_[key];
    if (v && v.IsNull()) return YAML::Node(YAML::NodeType::Undefined);
    return v;
  }
  YAML::Node n_;
  std::string path_;
  const std::string& source_;
  std::vector<std::string>& errors_;
  std::set<std::string> used_;
};

void read_gnss(Reader& r, world::GnssParams& g) {
  r.num("rate_hz", g.rate_hz, 0.5, 50.0);
  r.num("sigma_h_m", g.sigma_h_m, 0.0, 5.0);
  r.num("sigma_v_m", g.sigma_v_m, 0.0, 5.0);
  r.num("latency_min_s", g.latency_min_s, 0.0, 2.0);
  r.num("latency_max_s", g.latency_max_s, 0.0, 2.0);
  r.num("dropout_rate_hz", g.dropout_rate_hz, 0.0, 10.0);
  r.num("dropout_min_s", g.dropout_min_s, 0.0, 60.0);
  r.num("dropout_max_s", g.dropout_max_s, 0.0, 60.0);
  r.num("outlier_prob", g.outlier_prob, 0.0, 1.0);
  r.num("outlier_min_m", g.outlier_min_m, 0.0, 20.0);
  r.num("outlier_max_m", g.outlier_max_m, 0.0, 20.0);
  r.range_pair("latency_min_s", "latency_max_s", g.latency_min_s, g.latency_max_s);
  r.range_pair("dropout_min_s", "dropout_max_s", g.dropout_min_s, g.dropout_max_s);
  r.range_pair("outlier_min_m", "outlier_max_m", g.outlier_min_m, g.outlier_max_m);
}

// `faults:` a list of maps (faults.hpp, docs/bench.md §Faults).
void read_faults(const YAML::Node& list, const std::string& source, std::vector<std::string>& errs,
                 std::vector<Fault>& out) {
  if (!list) return;
  if (!list.IsSequence()) {
    std::ostringstream os;
    os << source << ": faults: expected a list of faults";
    if (list.Mark().line >= 0) os << " (line " << list.Mark().line + 1 << ")";
    errs.push_back(os.str());
    return;
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    Reader r(list[i], "faults[" + std::to_string(i) + "]", source, errs);
    Fault f;
    std::string kind, phase, receiver;
    r.str("kind", kind);
    r.str("phase", phase);
    r.str("receiver", receiver);
    r.num("at_s", f.at_s, 0.0, 600.0);
    r.num("after_s", f.after_s, 0.0, 600.0);
    r.num("duration_s", f.duration_s, 0.0, 600.0);
    r.num("delay_ms", f.delay_ms, 0.0, 5000.0);
    r.num("factor", f.slow_factor, 1.0, 1000.0);
    r.num("offset_m", f.offset_m, 0.0, 20.0);
    const YAML::Node n = list[i];
    const auto kind_e = fault_kind_from(kind);
    if (!kind_e) {
      r.fail("kind",
             (kind.empty() ? std::string("missing: one of ") : "expected one of ") +
                 fault_kind_names(),
             n.IsMap() && n["kind"] ? n["kind"].Mark() : r.mark());
      continue;
    }
    f.kind = *kind_e;
    if (!phase.empty()) {
      f.phase = mission_phase_from(phase);
      if (!f.phase) {
        r.fail("phase", "unknown mission phase '" + phase + "' (observe, approach, captured, ...)",
               n["phase"].Mark());
      }
      if (n["at_s"]) r.fail("at_s", "give at_s or phase, not both", n["at_s"].Mark());
    } else if (n["after_s"]) {
      r.fail("after_s", "only with phase (at_s is the start time)", n["after_s"].Mark());
    }
    const bool gnss = f.kind == FaultKind::kGnssOutage || f.kind == FaultKind::kRtkFloat ||
                      f.kind == FaultKind::kFalseFix;
    if (!receiver.empty()) {
      if (!gnss) {
        r.fail("receiver", "only for gnss_outage, rtk_float and false_fix", n["receiver"].Mark());
      } else if (receiver == "leader") {
        f.receiver = Receiver::kLeader;
      } else if (receiver == "follower") {
        f.receiver = Receiver::kFollower;
      } else if (receiver != "both") {
        r.fail("receiver", "expected one of leader | follower | both", n["receiver"].Mark());
      }
    }
    out.push_back(f);
  }
}

// The follower's centre of mass at t = 0 with the bar at rest (line, sag, hang length); the
// world's ground is z = 0 (NED, down positive).
double start_com_z(const Scenario& s) {
  const auto& z = s.world.zipline;
  const double x = std::clamp(z.s0_m / z.span_m, 0.0, 1.0);
  const double bar_z = -z.line_height_m + 4.0 * z.sag_m * x * (1.0 - x) + z.hang_length_m;
  return bar_z + s.start.below_m - s.world.gate.r_gate_b.z();
}

void parse_into(const YAML::Node& root, Scenario& s, std::vector<std::string>& errs) {
  Reader r(root, "", s.source, errs);
  r.str("name", s.name);
  r.choice("sensors", s.sensors,
           std::map<std::string, SensorProfile>{{"nominal", SensorProfile::kNominal},
                                                {"realistic", SensorProfile::kRealistic}});
  r.choice("config_error", s.config_error,
           std::map<std::string, ConfigErrorMode>{{"none", ConfigErrorMode::kNone},
                                                  {"realistic", ConfigErrorMode::kRealistic}});
  read_faults(r.sub("faults"), s.source, errs, s.faults);
  r.str("description", s.description);
  r.u64("seed", s.seed);
  r.num("duration_s", s.duration_s, 1.0, 600.0);
  r.num("settle_s", s.settle_s, 0.0, 60.0);
  r.choice("expect", s.expect,
           std::map<std::string, Expect>{{"any", Expect::kAny},
                                         {"docked", Expect::kDocked},
                                         {"missed_hover", Expect::kMissedHover},
                                         {"abort", Expect::kAbort}});
  {
    Reader l(r.sub("leader"), "leader", s.source, errs);
    auto& z = s.world.zipline;
    l.num("speed_mps", z.speed_mps, 0.0, 5.0);
    l.num("span_m", z.span_m, 5.0, 500.0);
    l.num("speed2_mps", z.speed2_mps, 0.0, 5.0);
    l.num("speed2_time_s", z.speed2_time_s, -1.0, 600.0);
    l.num("start_s_m", z.s0_m, 0.0, 500.0);
    l.num("start_time_s", z.start_time_s, 0.0, 600.0);
    l.num("accel_mps2", z.accel_mps2, 0.01, 5.0);
    l.deg("line_heading_deg", z.line_heading_rad, -360.0, 360.0);
    l.num("line_height_m", z.line_height_m, 1.0, 30.0);
    l.num("sag_m", z.sag_m, 0.0, 3.0);
    l.num("bob_amp_m", z.bob_amp_m, 0.0, 0.5);
    l.num("bob_freq_hz", z.bob_freq_hz, 0.01, 5.0);
    l.num("speed_ripple_frac", z.speed_ripple_frac, 0.0, 0.5);
    l.num("hang_length_m", z.hang_length_m, 0.1, 3.0);
    l.num("platform_mass_kg", z.platform_mass_kg, 0.1, 20.0);
    l.deg("bar_yaw_rel_line_deg", z.bar_yaw_rel_line_rad, -180.0, 180.0);
    // Opt-in line features (docs/bench.md §World; off by default).
    l.num("wave_amp_m", z.wave_amp_m, 0.0, 0.5);
    l.num("wave_freq_hz", z.wave_freq_hz, 0.05, 10.0);
    l.num("wave_lateral_frac", z.wave_lateral_frac, 0.0, 2.0);
    l.deg("yaw_amp_deg", z.yaw_amp_rad, 0.0, 45.0);
    l.num("yaw_period_s", z.yaw_period_s, 0.2, 60.0);
    l.num("line_stiffness_npm", z.line_stiffness_npm, 5.0, 5000.0);
  }
  {
    Reader f(r.sub("follower"), "follower", s.source, errs);
    {
      Reader st(f.sub("start"), "follower.start", s.source, errs);
      st.num("along_m", s.start.along_m, -17.0, 17.0);
      st.num("across_m", s.start.across_m, 0.5, 30.0);
      st.num("below_m", s.start.below_m, -1.0, 3.5);
    }
    f.num("mass_kg", s.world.follower.mass_kg, 0.2, 20.0);
    f.num("thrust_to_weight", s.world.follower.thrust_to_weight, 1.1, 6.0);
    f.num("thrust_scale", s.world.follower.thrust_scale, 0.5, 1.5);
    f.vec3("antenna_b", s.follower_antenna_b, 1.0);
  }
  {
    Reader w(r.sub("wind"), "wind", s.source, errs);
    w.num("mean_mps", s.world.wind.mean_speed_mps, 0.0, 20.0);
    w.deg("from_deg", s.world.wind.from_heading_rad, -360.0, 360.0);
    w.num("gust_rate_hz", s.world.wind.gust_rate_hz, 0.0, 10.0);
    w.num("gust_peak_mps", s.world.wind.gust_peak_mps, 0.0, 20.0);
    w.num("gust_duration_s", s.world.wind.gust_duration_s, 0.1, 20.0);
    w.num("gust_at_s", s.world.wind.scheduled_gust_s, -1.0, 600.0);
    w.deg("gust_from_deg", s.world.wind.gust_from_rad, -360.0, 360.0);
    w.num("turbulence_frac", s.world.wind.sigma_horizontal_frac, 0.0, 1.0);
    s.world.wind.sigma_vertical_frac = 0.5 * s.world.wind.sigma_horizontal_frac;
  }
  {
    Reader m(r.sub("mission"), "mission", s.source, errs);
    m.num_or_auto("observation_s", s.mission.observation_s, 0.5, 60.0);
    m.num_or_auto("horizon_s", s.mission.horizon_s, 0.5, 30.0);
    m.num("v_eps_up_mps", s.mission.v_eps_up_mps, -1.0, 1.0);
    m.num("v_eps_across_mps", s.mission.v_eps_across_mps, -1.0, 1.0);
    m.integer("max_attempts", s.mission.max_attempts, 1, 10);
    m.num("handover_s", s.mission.handover_s, 0.0, 60.0);
  }
  {
    Reader g(r.sub("gnss"), "gnss", s.source, errs);
    read_gnss(g, s.leader_gnss);
    // The follower's receiver is wired to the companion (UBX over a UART): its output does not
    // drop out with the telemetry radio that carries the leader's fixes. Its other errors are
    // the same. A scenario can still give it dropouts with gnss.follower_dropout_rate_hz.
    const double own_dropout = s.follower_gnss.dropout_rate_hz;
    s.follower_gnss = s.leader_gnss;
    s.follower_gnss.dropout_rate_hz = own_dropout;
    g.num("follower_dropout_rate_hz", s.follower_gnss.dropout_rate_hz, 0.0, 10.0);
  }
  {
    Reader c(r.sub("camera"), "camera", s.source, errs);
    c.boolean("enabled", s.noise.camera_enabled);
    c.num("sigma_px", s.noise.camera_sigma_px, 0.0, 20.0);
    c.num("rate_hz", s.camera.rate_hz, 1.0, 120.0);
    c.num("latency_s", s.camera.latency_s, 0.0, 1.0);
  }
  {
    Reader c(r.sub("can"), "can", s.source, errs);
    c.num("loss_prob", s.can.loss_prob, 0.0, 1.0);
    c.num("corrupt_prob", s.can.corrupt_prob, 0.0, 1.0);
    c.num("delay_ms", s.can.delay_ms, 0.0, 1000.0);
    c.num("jitter_ms", s.can.jitter_ms, 0.0, 1000.0);
  }
  {
    Reader f(r.sub("fault"), "fault", s.source, errs);
    f.choice("gate", s.fault.gate,
             std::map<std::string, GateFault>{
                 {"none", GateFault::kNone},
                 {"load_cell_disconnected", GateFault::kLoadCellDisconnected},
                 {"load_cell_stuck", GateFault::kLoadCellStuck},
                 {"gate_silent", GateFault::kGateSilent}});
    f.num("time_s", s.fault.time_s, 0.0, 600.0);
  }
  if (s.world.zipline.s0_m > s.world.zipline.span_m) {
    r.fail("leader.start_s_m", "beyond the far pulley (leader.span_m)");
  }
  if (s.name.empty()) r.fail("name", "missing (every scenario needs a name)");
  if (errs.empty() && start_com_z(s) > 0.0) {
    const YAML::Node f = root["follower"];
    const YAML::Node st = f && f.IsMap() ? f["start"] : YAML::Node();
    const YAML::Node b = st && st.IsMap() ? st["below_m"] : YAML::Node();
    std::ostringstream os;
    os << "the follower would start " << start_com_z(s) << " m under the ground (bar at rest "
       << s.start.below_m - start_com_z(s) - s.world.gate.r_gate_b.z()
       << " m up; lower below_m or raise leader.line_height_m)";
    r.fail("follower.start.below_m", os.str(), b ? b.Mark() : YAML::Mark::null_mark());
  }
}

}  // namespace

Expected<Scenario, ScenarioError> parse_scenario(const YAML::Node& node,
                                                 const std::string& source) {
  Scenario s;
  s.source = source;
  std::vector<std::string> errs;
  if (!node || !node.IsMap()) {
    return unexpected(ScenarioError{source + ": not a YAML map (a scenario is a map of keys)"});
  }
  try {
    find_duplicates(node, "", source, errs);
    parse_into(node, s, errs);
  } catch (const YAML::Exception& e) {
    errs.push_back(source + ": " + e.what());
  }
  if (!errs.empty()) {
    std::string all;
    for (const auto& e : errs) all += (all.empty() ? "" : "\n") + e;
    return unexpected(ScenarioError{all});
  }
  return s;
}

Expected<Scenario, ScenarioError> parse_scenario_text(const std::string& text,
                                                      const std::string& source) {
  try {
    return parse_scenario(YAML::Load(text), source);
  } catch (const YAML::Exception& e) {
    return unexpected(ScenarioError{source + ": YAML syntax error: " + e.what()});
  }
}

Expected<YAML::Node, ScenarioError> load_yaml(const std::string& path) {
  std::ifstream in(path);
  if (!in) return unexpected(ScenarioError{path + ": cannot open file"});
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return YAML::Load(ss.str());
  } catch (const YAML::Exception& e) {
    return unexpected(ScenarioError{path + ": YAML syntax error: " + e.what()});
  }
}

Expected<Scenario, ScenarioError> load_scenario(const std::string& path) {
  auto n = load_yaml(path);
  if (!n) return unexpected(n.error());
  return parse_scenario(*n, path);
}

std::vector<std::string> duplicate_keys(const YAML::Node& node, const std::string& source) {
  std::vector<std::string> out;
  find_duplicates(node, "", source, out);
  return out;
}

void set_dotted(YAML::Node& node, const std::string& dotted, const YAML::Node& value) {
  const auto dot = dotted.find('.');
  if (dot == std::string::npos) {
    node[dotted] = value;
    return;
  }
  YAML::Node child = node[dotted.substr(0, dot)];
  if (!child || !child.IsMap()) {
    node[dotted.substr(0, dot)] = YAML::Node(YAML::NodeType::Map);
    child = node[dotted.substr(0, dot)];
  }
  set_dotted(child, dotted.substr(dot + 1), value);
}

std::string to_yaml(const Scenario& s) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << s.name;
  if (!s.description.empty()) e << YAML::Key << "description" << YAML::Value << s.description;
  e << YAML::Key << "seed" << YAML::Value << s.seed;
  e << YAML::Key << "duration_s" << YAML::Value << s.duration_s;
  e << YAML::Key << "expect" << YAML::Value << to_string(s.expect);
  const auto& z = s.world.zipline;
  e << YAML::Key << "leader" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "speed_mps" << YAML::Value << z.speed_mps;
  e << YAML::Key << "start_s_m" << YAML::Value << z.s0_m;
  e << YAML::Key << "line_heading_deg" << YAML::Value << z.line_heading_rad / kDeg;
  if (z.speed2_time_s >= 0.0) {
    e << YAML::Key << "speed2_mps" << YAML::Value << z.speed2_mps;
    e << YAML::Key << "speed2_time_s" << YAML::Value << z.speed2_time_s;
  }
  e << YAML::EndMap;
  e << YAML::Key << "follower" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "start" << YAML::Value << YAML::Flow << YAML::BeginMap;
  e << YAML::Key << "along_m" << YAML::Value << s.start.along_m;
  e << YAML::Key << "across_m" << YAML::Value << s.start.across_m;
  e << YAML::Key << "below_m" << YAML::Value << s.start.below_m << YAML::EndMap;
  e << YAML::Key << "thrust_scale" << YAML::Value << s.world.follower.thrust_scale;
  e << YAML::EndMap;
  e << YAML::Key << "wind" << YAML::Value << YAML::Flow << YAML::BeginMap;
  e << YAML::Key << "mean_mps" << YAML::Value << s.world.wind.mean_speed_mps;
  e << YAML::Key << "from_deg" << YAML::Value << s.world.wind.from_heading_rad / kDeg;
  e << YAML::Key << "gust_rate_hz" << YAML::Value << s.world.wind.gust_rate_hz;
  e << YAML::Key << "gust_peak_mps" << YAML::Value << s.world.wind.gust_peak_mps << YAML::EndMap;
  e << YAML::Key << "mission" << YAML::Value << YAML::Flow << YAML::BeginMap;
  e << YAML::Key << "observation_s" << YAML::Value;
  if (s.mission.observation_s > 0.0)
    e << s.mission.observation_s;
  else
    e << "auto";
  e << YAML::Key << "horizon_s" << YAML::Value;
  if (s.mission.horizon_s > 0.0)
    e << s.mission.horizon_s;
  else
    e << "auto";
  e << YAML::Key << "v_eps_up_mps" << YAML::Value << s.mission.v_eps_up_mps;
  e << YAML::Key << "max_attempts" << YAML::Value << s.mission.max_attempts << YAML::EndMap;
  e << YAML::Key << "fault" << YAML::Value << YAML::Flow << YAML::BeginMap;
  e << YAML::Key << "gate" << YAML::Value << to_string(s.fault.gate);
  e << YAML::Key << "time_s" << YAML::Value << s.fault.time_s << YAML::EndMap;
  if (s.sensors != SensorProfile::kNominal) {
    e << YAML::Key << "sensors" << YAML::Value << to_string(s.sensors);
  }
  if (s.config_error != ConfigErrorMode::kNone) {
    e << YAML::Key << "config_error" << YAML::Value << to_string(s.config_error);
  }
  if (!s.faults.empty()) {
    e << YAML::Key << "faults" << YAML::Value << YAML::BeginSeq;
    for (const auto& f : s.faults) {
      e << YAML::Flow << YAML::BeginMap << YAML::Key << "kind" << YAML::Value << to_string(f.kind);
      if (f.phase) {
        e << YAML::Key << "phase" << YAML::Value << core::to_string(*f.phase);
        e << YAML::Key << "after_s" << YAML::Value << f.after_s;
      } else {
        e << YAML::Key << "at_s" << YAML::Value << f.at_s;
      }
      if (f.duration_s >= 0.0) e << YAML::Key << "duration_s" << YAML::Value << f.duration_s;
      if (f.receiver != Receiver::kBoth) {
        e << YAML::Key << "receiver" << YAML::Value << to_string(f.receiver);
      }
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace airdock::bench

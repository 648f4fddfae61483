// SPDX-License-Identifier: MIT
#include "airdock/bench/trial_mcap.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "airdock/core/mission.hpp"
#include "airdock/io/foxglove_json.hpp"
#include "airdock/io/mcap_writer.hpp"
#include "airdock/io/plot_csv.hpp"

namespace airdock::bench {

namespace fx = io::foxglove;
using io::plot::split_csv_line;

namespace {
enum Channel : int { kWorld = 0, kEstimator, kPlanner, kMission, kGate, kChannels };
constexpr const char* kTopic[kChannels] = {"/world", "/estimator", "/planner", "/mission", "/gate"};
constexpr const char* kTitle[kChannels] = {"airdock.BenchWorld", "airdock.BenchEstimator",
                                           "airdock.BenchPlanner", "airdock.BenchMission",
                                           "airdock.BenchGate"};

int channel_of(const std::string& c) {
  auto starts = [&](const char* p) { return c.rfind(p, 0) == 0; };
  if (starts("est_") || starts("bar_est_")) return kEstimator;
  if (starts("ref_") || starts("aim_")) return kPlanner;
  if (c == "phase" || c == "thrust_norm" || c == "roll_rad" || c == "pitch_rad" || c == "yaw_rad" ||
      c == "dist_m")
    return kMission;
  if (starts("gate_") || c == "across_m" || c == "along_m" || c == "vertical_m") return kGate;
  return kWorld;
}

double num(std::string_view s) {
  return std::strtod(std::string(s).c_str(), nullptr);  // "nan" -> NaN, written as null
}

fx::Quat from_euler(double roll, double pitch, double yaw) {  // ZYX
  const double cr = std::cos(roll / 2), sr = std::sin(roll / 2), cp = std::cos(pitch / 2),
               sp = std::sin(pitch / 2), cy = std::cos(yaw / 2), sy = std::sin(yaw / 2);
  return {cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
          cr * cp * sy - sr * sp * cy};
}

io::mcap::McapWriter build(const std::string& log_csv, std::string& error) {
  auto w = io::mcap::McapWriter::in_memory({});
  std::istringstream in(log_csv);
  std::string header;
  if (!std::getline(in, header)) {
    error = "the trial has no signal log (run with logs)";
    return w;
  }
  std::vector<std::string> names;
  for (auto n : split_csv_line(header)) names.emplace_back(n);
  int t_col = -1;
  std::map<std::string, int> col;
  for (std::size_t i = 0; i < names.size(); ++i) {
    col[names[i]] = static_cast<int>(i);
    if (names[i] == "t_s") t_col = static_cast<int>(i);
  }
  if (t_col < 0) {
    error = "the trial log has no t_s column";
    return w;
  }
  std::vector<std::string_view> nums[kChannels], strs[kChannels];
  for (const auto& n : names) {
    if (n == "t_s") continue;
    (n == "phase" ? strs : nums)[channel_of(n)].push_back(n);
  }
  std::uint16_t ch[kChannels];
  for (int c = 0; c < kChannels; ++c)
    ch[c] = w.add_channel(
        w.add_schema(kTitle[c], "jsonschema", fx::object_schema(kTitle[c], nums[c], strs[c])),
        kTopic[c], "json");
  auto schema = [&](const fx::SchemaText& s) {
    return w.add_schema(s.name, "jsonschema", s.json_schema);
  };
  const auto s_tf = schema(fx::kFrameTransform), s_pose = schema(fx::kPoseInFrame),
             s_scene = schema(fx::kSceneUpdate);
  const auto tf = w.add_channel(s_tf, "/tf", "json");
  const io::mcap::StringMap ned{{"frame", "world_ned (the bench world's NED)"}};
  const auto pose = w.add_channel(s_pose, "/follower/pose", "json", ned);
  const auto est = w.add_channel(s_pose, "/follower/estimate", "json", ned);
  const auto bar = w.add_channel(s_pose, "/leader/bar", "json", ned);
  const auto bar_est = w.add_channel(s_pose, "/leader/estimate", "json", ned);
  const auto aim = w.add_channel(s_pose, "/plan/aim", "json", ned);
  const auto ref = w.add_channel(s_pose, "/plan/reference", "json", ned);
  const auto scene = w.add_channel(s_scene, "/scene", "json", ned);

  std::vector<fx::Vec3> trail;
  std::uint64_t row_n = 0;
  std::string line;
  bool first = true;
  double next_scene_s = 0;
  while (std::getline(in, line)) {
    const auto cells = split_csv_line(line);
    if (cells.size() != names.size()) continue;  // a cut line
    const double t_s = num(cells[static_cast<std::size_t>(t_col)]);
    const auto t_ns = static_cast<std::uint64_t>(std::llround(t_s * 1e6)) * 1000U;
    fx::JsonObject obj[kChannels];
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (static_cast<int>(i) == t_col) continue;
      const int c = channel_of(names[i]);
      if (names[i] == "phase")
        obj[c].str(names[i], cells[i]);
      else
        obj[c].num(names[i], num(cells[i]));
    }
    for (int c = 0; c < kChannels; ++c) (void)w.write_message(ch[c], t_ns, obj[c].done());
    auto v = [&](const char* x, const char* y, const char* z) -> fx::Vec3 {
      auto get = [&](const char* n) {
        const auto it = col.find(n);
        return it == col.end() ? std::nan("") : num(cells[static_cast<std::size_t>(it->second)]);
      };
      return {get(x), get(y), get(z)};
    };
    const fx::Vec3 e = v("roll_rad", "pitch_rad", "yaw_rad");
    const fx::Quat q = from_euler(e[0], e[1], e[2]);
    const fx::Quat level{std::cos(e[2] / 2), 0, 0, std::sin(e[2] / 2)};
    if (first) {
      (void)w.write_message(
          tf, t_ns, fx::frame_transform(t_ns, "world_enu", "world_ned", {0, 0, 0}, fx::kEnuToNed));
      first = false;
    }
    const fx::Vec3 p = v("px", "py", "pz");
    (void)w.write_message(tf, t_ns, fx::frame_transform(t_ns, "world_ned", "follower", p, q));
    (void)w.write_message(pose, t_ns, fx::pose_in_frame(t_ns, "world_ned", p, q));
    (void)w.write_message(
        est, t_ns, fx::pose_in_frame(t_ns, "world_ned", v("est_px", "est_py", "est_pz"), level));
    (void)w.write_message(
        bar, t_ns,
        fx::pose_in_frame(t_ns, "world_ned", v("bar_x", "bar_y", "bar_z"), fx::kIdentity));
    (void)w.write_message(
        bar_est, t_ns,
        fx::pose_in_frame(t_ns, "world_ned", v("bar_est_x", "bar_est_y", "bar_est_z"),
                          fx::kIdentity));
    (void)w.write_message(
        aim, t_ns,
        fx::pose_in_frame(t_ns, "world_ned", v("aim_x", "aim_y", "aim_z"), fx::kIdentity));
    const fx::Vec3 r = v("ref_px", "ref_py", "ref_pz");
    (void)w.write_message(ref, t_ns, fx::pose_in_frame(t_ns, "world_ned", r, level));
    // The last 5 s of the reference at 10 Hz (a whole trial's trail in every scene would make the
    // file grow with the square of the trial's length).
    if (std::isfinite(r[0]) && ++row_n % 5 == 0) {
      trail.push_back(r);
      if (trail.size() > 50) trail.erase(trail.begin());
    }
    if (t_s >= next_scene_s) {
      next_scene_s = t_s + 0.1;
      std::vector<fx::Entity> es(3);
      es[0].id = "bar";
      // The bar's axis: horizontal, across the follower's heading is unknown here: along east.
      es[0].cylinders.push_back(
          fx::cylinder(v("bar_x", "bar_y", "bar_z"),
                       {std::cos(std::numbers::pi / 4), std::sin(std::numbers::pi / 4), 0, 0},
                       {0.03, 0.03, 1.0}, {0.9, 0.6, 0.1, 1.0}));
      es[1].id = "gate";
      es[1].cubes.push_back(fx::cube(v("gate_x", "gate_y", "gate_z"), level, {0.25, 0.1, 0.05},
                                     {0.2, 0.4, 0.9, 0.9}));
      es[2].id = "reference_flown";
      if (trail.size() >= 2)
        es[2].lines.push_back(fx::line_strip(trail, 0.02, {0.1, 0.9, 0.3, 1.0}));
      (void)w.write_message(scene, t_ns, fx::scene_update(t_ns, es));
    }
  }
  if (auto c = w.close(); !c) error = io::mcap::to_string(c.error());
  return w;
}
}  // namespace

std::string trial_mcap_bytes(const std::string& log_csv, std::string& error) {
  const auto w = build(log_csv, error);
  return std::string(w.bytes().begin(), w.bytes().end());
}

std::string write_trial_mcap(const TrialResult& r, const std::string& path) {
  std::string err;
  const std::string b = trial_mcap_bytes(r.log_csv, err);
  if (!err.empty()) return r.name + ": " + err;
  std::ofstream f(path, std::ios::binary);
  f << b;
  return f ? "" : "cannot write " + path;
}

std::string write_trial_plot_csv(const TrialResult& r, const std::string& prefix) {
  io::plot::PlotCsvSpec spec;
  spec.time_column = "t_s";
  for (int i = 0; i < static_cast<int>(core::MissionPhase::kCount); ++i)
    spec.codes["phase"].emplace_back(core::to_string(static_cast<core::MissionPhase>(i)));
  std::istringstream in(r.log_csv);
  std::string header, line;
  if (!std::getline(in, header)) return "";
  io::plot::PlotCsv p(spec, header);
  if (!p.ok()) return r.name + ": the trial log has no t_s column";
  std::string num = p.numeric_header(), ev = io::plot::PlotCsv::events_header();
  while (std::getline(in, line)) p.row(line, num, ev);
  std::ofstream(prefix + ".signals.csv") << num;
  std::ofstream f(prefix + ".events.csv");
  f << ev;
  return f ? "" : "cannot write " + prefix + ".events.csv";
}

}  // namespace airdock::bench

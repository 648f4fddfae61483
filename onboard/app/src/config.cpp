// SPDX-License-Identifier: MIT
#include "airdock/app/config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

namespace airdock::app {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Thrown inside this file only; parse_config() converts it to a ConfigError.
struct Fail {
  ConfigError e;
};
[[noreturn]] void fail(ConfigErrc c, const std::string& msg) {
  throw Fail{{c, msg}};
}

class Section {
 public:
  // node_ is copy-constructed, never assigned: yaml-cpp's Node::operator= writes through to the
  // referenced node and throws for a missing one.
  Section(const YAML::Node& root, std::string name, bool required)
      : name_(std::move(name)), node_(root[name_]) {
    if (!node_.IsDefined() || node_.IsNull()) {
      if (required) fail(ConfigErrc::Missing, name_ + ": section missing");
      present_ = false;
      return;
    }
    if (!node_.IsMap()) fail(ConfigErrc::BadType, name_ + ": must be a mapping of keys");
  }
  bool present() const { return present_; }

  double num(const std::string& key, std::optional<double> def, double lo, double hi) {
    const auto ov = get(key, def.has_value());
    if (!ov) return *def;
    const YAML::Node& v = *ov;
    double d = 0;
    if (!v.IsScalar() || !YAML::convert<double>::decode(v, d) || !std::isfinite(d))
      fail(ConfigErrc::BadType, where(key) + ": expected a number, got '" + text(v) + "'");
    if (d < lo || d > hi) {
      std::ostringstream s;
      s << where(key) << ": " << d << " is outside [" << lo << ", " << hi << "]";
      fail(ConfigErrc::OutOfRange, s.str());
    }
    return d;
  }
  // [x, y, z], each in [lo, hi].
  core::Vec3 vec3(const std::string& key, const core::Vec3& def, double lo, double hi) {
    const auto ov = get(key, true);
    if (!ov) return def;
    const YAML::Node& v = *ov;
    if (!v.IsSequence() || v.size() != 3)
      fail(ConfigErrc::BadType, where(key) + ": expected [x, y, z]");
    core::Vec3 out = def;
    for (std::size_t i = 0; i < 3 && v.IsSequence() && v.size() == 3; ++i) {
      double d = 0;
      if (!v[i].IsScalar() || !YAML::convert<double>::decode(v[i], d) || !std::isfinite(d)) {
        fail(ConfigErrc::BadType, where(key) + ": expected numbers in [x, y, z]");
        return def;
      }
      if (d < lo || d > hi) {
        std::ostringstream st;
        st << where(key) << ": " << d << " is outside [" << lo << ", " << hi << "]";
        fail(ConfigErrc::OutOfRange, st.str());
      }
      out[static_cast<Eigen::Index>(i)] = d;
    }
    return out;
  }
  long integer(const std::string& key, std::optional<long> def, long lo, long hi) {
    const auto ov = get(key, def.has_value());
    if (!ov) return *def;
    const YAML::Node& v = *ov;
    long i = 0;
    if (!v.IsScalar() || !YAML::convert<long>::decode(v, i))
      fail(ConfigErrc::BadType, where(key) + ": expected an integer, got '" + text(v) + "'");
    if (i < lo || i > hi)
      fail(ConfigErrc::OutOfRange, where(key) + ": " + std::to_string(i) + " is outside [" +
                                       std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return i;
  }
  std::string str(const std::string& key, std::optional<std::string> def) {
    const auto ov = get(key, def.has_value());
    if (!ov) return *def;
    const YAML::Node& v = *ov;
    if (!v.IsScalar()) fail(ConfigErrc::BadType, where(key) + ": expected a string");
    return v.Scalar();
  }
  bool flag(const std::string& key, bool def) {
    const auto ov = get(key, true);
    if (!ov) return def;
    const YAML::Node& v = *ov;
    bool b = false;
    if (!v.IsScalar() || !YAML::convert<bool>::decode(v, b))
      fail(ConfigErrc::BadType, where(key) + ": expected true or false, got '" + text(v) + "'");
    return b;
  }
  std::string choice(const std::string& key, std::optional<std::string> def,
                     const std::vector<std::string>& allowed) {
    const std::string s = str(key, def);
    for (const auto& a : allowed)
      if (s == a) return s;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : " | ") + a;
    fail(ConfigErrc::OutOfRange, where(key) + ": '" + s + "' is not one of " + list);
  }
  // Every key must have been read: anything else is a typo or an unsupported option.
  void finish() const {
    if (!present_) return;
    for (const auto& kv : node_) {
      const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : "?";
      if (!used_.count(k)) fail(ConfigErrc::UnknownKey, name_ + "." + k + ": unknown key");
    }
  }

 private:
  // nullopt: the key is absent (or null) and optional.
  std::optional<YAML::Node> get(const std::string& key, bool optional) {
    used_.insert(key);
    if (!present_) {
      if (!optional) fail(ConfigErrc::Missing, where(key) + ": missing");
      return std::nullopt;
    }
    // Const access: yaml-cpp's non-const operator[] inserts the key into the map.
    const YAML::Node& cnode = node_;
    YAML::Node v = cnode[key];
    if (!v.IsDefined() || v.IsNull()) {
      if (!optional) fail(ConfigErrc::Missing, where(key) + ": missing");
      return std::nullopt;
    }
    return v;
  }
  static std::string text(const YAML::Node& v) {
    return v.IsScalar() ? v.Scalar() : "<not a scalar>";
  }
  std::string where(const std::string& key) const { return name_ + "." + key; }
  std::string name_;
  YAML::Node node_;
  bool present_ = true;
  std::set<std::string> used_;
};

micros_t secs(double s) {
  return static_cast<micros_t>(std::llround(s * 1e6));
}

OnboardConfig parse(const YAML::Node& root) {
  OnboardConfig c;
  if (!root.IsMap()) fail(ConfigErrc::BadType, "the file must be a YAML mapping of sections");
  const std::set<std::string> sections{"vehicle", "limits",  "mission", "geofence", "origin",
                                       "camera",  "devices", "loop",    "log",      "geometry",
                                       "ground_station"};
  for (const auto& kv : root) {
    const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : "?";
    if (!sections.count(k)) fail(ConfigErrc::UnknownKey, k + ": unknown section");
  }

  Section v(root, "vehicle", true);
  const std::string ap = v.choice("autopilot", std::nullopt, {"px4", "ardupilot"});
  const std::string mode = v.choice("mode", ap == "px4" ? "offboard" : "guided_nogps",
                                    {"offboard", "guided", "guided_nogps"});
  if (ap == "px4" && mode != "offboard")
    fail(ConfigErrc::OutOfRange, "vehicle.mode: PX4 takes attitude setpoints in 'offboard' only");
  if (ap == "ardupilot" && mode == "offboard")
    fail(ConfigErrc::OutOfRange, "vehicle.mode: ArduPilot uses 'guided_nogps' or 'guided'");
  c.mode = ap == "px4"        ? io::autopilot::ModeSpec::px4_offboard()
           : mode == "guided" ? io::autopilot::ModeSpec::ardupilot_guided()
                              : io::autopilot::ModeSpec::ardupilot_guided_nogps();
  c.autopilot.sysid = static_cast<std::uint8_t>(v.integer("sysid", 1, 1, 255));
  c.autopilot.compid = static_cast<std::uint8_t>(v.integer("compid", 1, 0, 255));
  c.own_compid = static_cast<std::uint8_t>(v.integer("companion_compid", 191, 1, 255));
  c.own_sysid = c.autopilot.sysid;  // a companion uses its vehicle's system id
  c.stack.attitude.hover_thrust = v.num("hover_thrust", 0.5, 0.05, 0.95);
  v.finish();

  Section l(root, "limits", false);
  c.stack.attitude.tilt_max_rad = l.num("tilt_max_deg", 34.0, 5.0, 60.0) * kDeg;
  c.stack.attitude.thrust_min = l.num("thrust_min", 0.08, 0.0, 0.5);
  c.stack.attitude.thrust_max = l.num("thrust_max", 0.95, 0.3, 1.0);
  if (c.stack.attitude.thrust_min >= c.stack.attitude.thrust_max)
    fail(ConfigErrc::OutOfRange, "limits.thrust_min must be below limits.thrust_max");
  if (c.stack.attitude.hover_thrust <= c.stack.attitude.thrust_min ||
      c.stack.attitude.hover_thrust >= c.stack.attitude.thrust_max)
    fail(ConfigErrc::OutOfRange, "vehicle.hover_thrust must lie between the thrust limits");
  l.finish();

  Section m(root, "mission", false);
  c.stack.mission.max_attempts = static_cast<int>(m.integer("max_attempts", 3, 1, 10));
  c.stack.mission.observe_min_us = secs(m.num("observe_min_s", 2.0, 0.0, 60.0));
  c.stack.mission.observe_max_us = secs(m.num("observe_max_s", 30.0, 1.0, 600.0));
  if (c.stack.mission.observe_max_us <= c.stack.mission.observe_min_us)
    fail(ConfigErrc::OutOfRange, "mission.observe_max_s must exceed mission.observe_min_s");
  c.stack.planner.T_min_s = m.num("horizon_min_s", 2.0, 0.5, 30.0);
  c.stack.planner.T_max_s = m.num("horizon_max_s", 12.0, 1.0, 60.0);
  if (c.stack.planner.T_max_s <= c.stack.planner.T_min_s)
    fail(ConfigErrc::OutOfRange, "mission.horizon_max_s must exceed mission.horizon_min_s");
  // The paper's fixed windows (optional): a fixed horizon replaces the horizon search, a fixed
  // observation time replaces the prediction-covariance test (as the bench's scenarios do).
  const double fixed_h = m.num("horizon_s", 0.0, 0.0, 60.0);
  if (fixed_h > 0.0) {
    c.stack.planner.T_min_s = fixed_h;
    c.stack.planner.T_max_s = fixed_h;
    c.stack.planner.n_candidates = 1;
  }
  const double fixed_obs = m.num("observation_s", 0.0, 0.0, 600.0);
  if (fixed_obs > 0.0) {
    c.stack.mission.observe_min_us = secs(fixed_obs);
    if (c.stack.mission.observe_max_us <= c.stack.mission.observe_min_us)
      c.stack.mission.observe_max_us = c.stack.mission.observe_min_us + secs(1.0);
    c.stack.planner.sigma_across_max_m = 1e3;
    c.stack.planner.sigma_along_max_m = 1e3;
    c.stack.planner.sigma_vert_max_m = 1e3;
  }
  c.stack.bar_yaw_rad = m.num("bar_yaw_deg", 0.0, -360.0, 360.0) * kDeg;
  c.stack.mission.latch_switch_fitted = m.flag("latch_switch_fitted", true);
  c.gate_servo_feedback_fitted = m.flag("servo_feedback_fitted", true);
  c.stack.use_paper_leader = m.choice("leader_estimator", "filter", {"filter", "paper"}) == "paper";
  m.finish();

  // Measured on the vehicle and the platform (frames: body FRD, platform P as the core's).
  Section ge(root, "geometry", false);
  c.stack.ekf.r_antenna_B_m = ge.vec3("gnss_antenna_b_m", c.stack.ekf.r_antenna_B_m, -2.0, 2.0);
  c.stack.planner.gate.r_gate_B_m = ge.vec3("gate_b_m", c.stack.planner.gate.r_gate_B_m, -2.0, 2.0);
  c.stack.planner.gate.gate_yaw_offset_rad =
      ge.num("gate_yaw_offset_deg", c.stack.planner.gate.gate_yaw_offset_rad / kDeg, -180.0,
             180.0) *
      kDeg;
  c.stack.leader.r_antenna_P_m =
      ge.vec3("leader_antenna_p_m", c.stack.leader.r_antenna_P_m, -10.0, 10.0);
  c.stack.leader.r_marker_P_m =
      ge.vec3("leader_marker_p_m", c.stack.leader.r_marker_P_m, -10.0, 10.0);
  // The platform's pendulum length (pivot to bar): the leader filter's swing / wind-deflection
  // state (LeaderFilterConfig::swing_length_m); 0 = a rigid platform.
  c.stack.leader.swing_length_m =
      ge.num("leader_swing_length_m", c.stack.leader.swing_length_m, 0.0, 20.0);
  // The wind prior (core/wind_prior.hpp): the platform's mass and Cd A (0 = off), the air
  // density, the follower's own drag per unit mass (rotor drag 1/s, body drag rho CdA/(2m) 1/m).
  c.stack.wind.platform_mass_kg = ge.num("platform_mass_kg", 0.0, 0.0, 100.0);
  c.stack.wind.platform_cda_m2 = ge.num("platform_cda_m2", 0.0, 0.0, 10.0);
  c.stack.wind.air_density_kgpm3 = ge.num("air_density_kgpm3", 1.225, 0.5, 1.5);
  c.stack.wind.follower_rotor_drag_per_s =
      ge.num("follower_rotor_drag_per_s", c.stack.wind.follower_rotor_drag_per_s, 0.0, 5.0);
  c.stack.wind.follower_body_drag_per_m =
      ge.num("follower_body_drag_per_m", c.stack.wind.follower_body_drag_per_m, 0.0, 1.0);
  c.stack.wind.enabled = c.stack.wind.platform_mass_kg > 0.0 && c.stack.wind.platform_cda_m2 > 0.0;
  c.stack.planner.v_eps_mps = ge.vec3("contact_velocity_mps", c.stack.planner.v_eps_mps, -3.0, 3.0);
  ge.finish();

  Section o(root, "origin", true);
  c.origin.lat_rad = o.num("lat_deg", std::nullopt, -90.0, 90.0) * kDeg;
  c.origin.lon_rad = o.num("lon_deg", std::nullopt, -180.0, 180.0) * kDeg;
  c.origin.h_m = o.num("height_m", std::nullopt, -500.0, 9000.0);
  o.finish();

  Section g(root, "geofence", false);
  c.geofence.north_min_m = g.num("north_min_m", -100.0, -10000.0, 0.0);
  c.geofence.north_max_m = g.num("north_max_m", 100.0, 0.0, 10000.0);
  c.geofence.east_min_m = g.num("east_min_m", -100.0, -10000.0, 0.0);
  c.geofence.east_max_m = g.num("east_max_m", 100.0, 0.0, 10000.0);
  c.geofence.up_max_m = g.num("up_max_m", 30.0, 1.0, 500.0);
  c.stack.planner.ground_d_m = -g.num("ground_up_m", 0.0, -100.0, 100.0);  // ground height
  g.finish();
  using core::HalfPlane;
  using core::Vec3;
  // Feasible where n . (x - p) >= 0 (feasibility.hpp): five walls of the box.
  c.stack.planner.geofence = {
      HalfPlane{Vec3(c.geofence.north_min_m, 0, 0), Vec3(1, 0, 0)},
      HalfPlane{Vec3(c.geofence.north_max_m, 0, 0), Vec3(-1, 0, 0)},
      HalfPlane{Vec3(0, c.geofence.east_min_m, 0), Vec3(0, 1, 0)},
      HalfPlane{Vec3(0, c.geofence.east_max_m, 0), Vec3(0, -1, 0)},
      HalfPlane{Vec3(0, 0, -c.geofence.up_max_m), Vec3(0, 0, 1)},
  };

  Section cam(root, "camera", false);
  c.camera_enabled = cam.flag("enabled", false);
  c.camera_device = cam.str("device", "/dev/video0");
  c.camera_width = static_cast<int>(cam.integer("width", 1280, 16, 8192));
  c.camera_height = static_cast<int>(cam.integer("height", 720, 16, 8192));
  c.camera_fps = cam.num("fps", 30.0, 1.0, 500.0);
  c.camera_source = cam.str("source", "v4l2");
  if (c.camera_source != "v4l2" && c.camera_source.rfind("frames:udp:", 0) != 0 &&
      c.camera_source.rfind("corners:udp:", 0) != 0)
    fail(ConfigErrc::BadType,
         "camera.source: '" + c.camera_source +
             "' is not v4l2, frames:udp:<host>:<port> (camera images, the detector runs here) or "
             "corners:udp:<host>:<port> (tag corner datagrams)");
  c.camera_corner_sigma_px = cam.num("corner_sigma_px", 0.5, 0.01, 20.0);
  c.camera_calibration =
      cam.str("calibration", c.camera_enabled ? std::nullopt : std::optional<std::string>(""));
  cam.finish();

  Section d(root, "devices", true);
  c.dev_autopilot = d.str("autopilot", std::nullopt);
  c.dev_gnss = d.str("gnss", "");
  c.dev_leader_gnss = d.str("leader_gnss", "");
  c.dev_command = d.str("command", "udp:127.0.0.1:14701");
  c.dev_gate = d.str("gate", "");
  c.dev_clock = d.str("clock", "");
  c.gnss_latency_min_us = secs(d.num("gnss_latency_min_s", 0.0, 0.0, 1.0));
  d.finish();
  // gatelink's transport specs (onboard/gatelink/include/gatelink/transport.hpp).
  if (!c.dev_gate.empty() && c.dev_gate != "udp" && c.dev_gate.rfind("udp:", 0) != 0 &&
      c.dev_gate.rfind("can:", 0) != 0)
    fail(ConfigErrc::BadType, "devices.gate: '" + c.dev_gate +
                                  "' is not can:<iface>, udp, udp:<base> or udp:<local>:<peer>");
  for (const auto& [key, spec] :
       {std::pair{"devices.autopilot", c.dev_autopilot}, std::pair{"devices.gnss", c.dev_gnss},
        std::pair{"devices.leader_gnss", c.dev_leader_gnss},
        std::pair{"devices.command", c.dev_command}, std::pair{"devices.clock", c.dev_clock}}) {
    if (!spec.empty() && spec.rfind("serial:", 0) != 0 && spec.rfind("udp:", 0) != 0)
      fail(ConfigErrc::BadType,
           std::string(key) + ": '" + spec +
               "' is not serial:<dev>:<baud> or udp:<host>:<port>[:<host>:<port>]");
  }

  Section lp(root, "loop", false);
  c.loop_rate_hz = lp.num("rate_hz", 50.0, 10.0, 500.0);
  c.heartbeat_timeout_us = secs(lp.num("heartbeat_timeout_s", 1.5, 0.2, 10.0));
  c.autopilot_wait_us = secs(lp.num("autopilot_wait_s", 10.0, 0.0, 600.0));
  c.sim_clock = lp.choice("clock", "realtime", {"realtime", "sim"}) == "sim";
  lp.finish();
  if (c.sim_clock && c.dev_clock.rfind("udp:", 0) != 0)
    fail(ConfigErrc::BadType,
         "loop.clock: sim needs devices.clock: udp:<host>:<port>[:<host>:<port>] (the simulator)");

  Section gs(root, "ground_station", false);
  c.gcs_sysid = static_cast<std::uint8_t>(gs.integer("sysid", 255, 0, 255));
  c.gcs_compid = static_cast<std::uint8_t>(gs.integer("compid", 190, 0, 255));
  c.signing_key_file = gs.str("key_file", "");
  c.signing_link_id = static_cast<std::uint8_t>(gs.integer("link_id", 0, 0, 255));
  c.signing_autopilot = gs.flag("autopilot_signed", false);
  gs.finish();
  if (c.signing_autopilot && c.signing_key_file.empty())
    fail(ConfigErrc::Missing, "ground_station.autopilot_signed: needs ground_station.key_file");

  Section lg(root, "log", false);
  c.log_dir = lg.str("dir", "logs");
  c.log_camera_frames_every = static_cast<int>(lg.integer("camera_frames_every", 0, 0, 1000));
  lg.finish();
  return c;
}

}  // namespace

Expected<OnboardConfig, ConfigError> parse_config(std::string_view text) {
  try {
    const YAML::Node root = YAML::Load(std::string(text));
    if (!root.IsDefined() || root.IsNull())
      return unexpected(ConfigError{ConfigErrc::Missing, "the configuration is empty"});
    return parse(root);
  } catch (const Fail& f) {
    return unexpected(f.e);
  } catch (const YAML::Exception& e) {
    return unexpected(ConfigError{ConfigErrc::Syntax, std::string("YAML: ") + e.what()});
  } catch (const std::exception& e) {  // e.g. std::bad_alloc on absurd anchors
    return unexpected(ConfigError{ConfigErrc::Syntax, std::string("YAML: ") + e.what()});
  }
}

Expected<OnboardConfig, ConfigError> load_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) return unexpected(ConfigError{ConfigErrc::FileMissing, path + ": cannot read the file"});
  std::stringstream ss;
  ss << in.rdbuf();
  auto c = parse_config(ss.str());
  if (!c) {
    ConfigError e = c.error();
    e.message = path + ": " + e.message;
    return unexpected(e);
  }
  const std::filesystem::path base = std::filesystem::path(path).parent_path();
  auto resolve = [&base](const std::string& p) {
    return (p.empty() || std::filesystem::path(p).is_absolute()) ? p : (base / p).string();
  };
  c->camera_calibration = resolve(c->camera_calibration);
  c->log_dir = resolve(c->log_dir);
  c->signing_key_file = resolve(c->signing_key_file);
  if (std::string err = load_signing_key(*c); !err.empty())
    return unexpected(ConfigError{ConfigErrc::FileMissing, path + ": ground_station.key_file: " +
                                                               c->signing_key_file + ": " + err});
  if (c->camera_enabled && !std::filesystem::exists(c->camera_calibration))
    return unexpected(
        ConfigError{ConfigErrc::FileMissing,
                    path + ": camera.calibration: " + c->camera_calibration + " does not exist"});
  return c;
}

std::string load_signing_key(OnboardConfig& c) {
  if (c.signing_key_file.empty() || c.signing_key) return "";
  auto k = io::mavlink::load_key_file(c.signing_key_file);
  if (!k) return io::mavlink::to_string(k.error());
  c.signing_key = *k;
  return "";
}

std::string summary(const OnboardConfig& c) {
  std::ostringstream s;
  s << "autopilot " << (c.mode.flavour == io::autopilot::Flavour::Px4 ? "PX4" : "ArduPilot")
    << " sys " << int(c.autopilot.sysid) << " comp " << int(c.autopilot.compid) << " mode "
    << c.mode.mode << " via " << c.dev_autopilot << "\n"
    << "gnss " << (c.dev_gnss.empty() ? "-" : c.dev_gnss) << ", leader gnss "
    << (c.dev_leader_gnss.empty() ? "-" : c.dev_leader_gnss) << ", command " << c.dev_command
    << ", gate " << (c.dev_gate.empty() ? "-" : c.dev_gate) << "\n"
    << "origin lat " << c.origin.lat_rad / kDeg << " lon " << c.origin.lon_rad / kDeg << " h "
    << c.origin.h_m << " m; loop " << c.loop_rate_hz << " Hz"
    << (c.sim_clock ? " on the simulator's clock (" + c.dev_clock + ")" : "") << "; log "
    << c.log_dir << "\n"
    << "limits tilt " << c.stack.attitude.tilt_max_rad / kDeg << " deg thrust ["
    << c.stack.attitude.thrust_min << ", " << c.stack.attitude.thrust_max << "] hover "
    << c.stack.attitude.hover_thrust << "; camera "
    << (!c.camera_enabled           ? std::string("off")
        : c.camera_source == "v4l2" ? c.camera_device
                                    : c.camera_source)
    << "\nground station sys " << int(c.gcs_sysid) << " comp " << int(c.gcs_compid)
    << (c.gcs_sysid == 0 || c.gcs_compid == 0 ? " (0 = any)" : "") << "; signing "
    << (c.signing_key_file.empty()
            ? std::string("off (unsigned commands accepted)")
            : "on, link id " + std::to_string(c.signing_link_id) +
                  (c.signing_autopilot ? ", autopilot frames must be signed too" : ""));
  return s.str();
}

}  // namespace airdock::app

// SPDX-License-Identifier: MIT
#include "airdock/app/config.hpp"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>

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

// ---- The keys: declared once, read by the parser, printed into docs/config.md. ----
constexpr ConfigKey number(const char* sec, const char* key, const char* unit, double def,
                           double lo, double hi, const char* meaning, const char* note = "") {
  return {sec, key, KeyType::Number, unit, false, def, {}, note, lo, hi, "", meaning};
}
constexpr ConfigKey required_number(const char* sec, const char* key, const char* unit, double lo,
                                    double hi, const char* meaning) {
  return {sec, key, KeyType::Number, unit, true, 0, {}, "", lo, hi, "", meaning};
}
constexpr ConfigKey integer(const char* sec, const char* key, const char* unit, long def, long lo,
                            long hi, const char* meaning) {
  return {sec,
          key,
          KeyType::Integer,
          unit,
          false,
          static_cast<double>(def),
          {},
          "",
          static_cast<double>(lo),
          static_cast<double>(hi),
          "",
          meaning};
}
constexpr ConfigKey flag(const char* sec, const char* key, bool def, const char* meaning) {
  return {sec, key, KeyType::Flag, "", false, def ? 1.0 : 0.0, {}, "", 0, 1, "", meaning};
}
constexpr ConfigKey text(const char* sec, const char* key, const char* def, const char* meaning,
                         bool required = false) {
  return {sec, key, KeyType::Text, "", required, 0, {}, def, 0, 0, "", meaning};
}
constexpr ConfigKey choice(const char* sec, const char* key, const char* def, const char* choices,
                           const char* meaning, bool required = false) {
  return {sec, key, KeyType::Choice, "", required, 0, {}, def, 0, 0, choices, meaning};
}
constexpr ConfigKey vec3(const char* sec, const char* key, const char* unit,
                         std::array<double, 3> def, double lo, double hi, const char* meaning) {
  return {sec, key, KeyType::Vec3, unit, false, 0, def, "", lo, hi, "", meaning};
}

constexpr ConfigSection kSections[] = {
    {"vehicle", true, "the autopilot and how it is flown"},
    {"limits", false, "attitude and thrust limits of the setpoints"},
    {"mission", false, "attempts, observation and planning windows"},
    {"geometry", false,
     "lever arms and platform figures measured on the vehicle (body FRD) and the platform (P)"},
    {"origin", true, "the local NED frame's origin (WGS-84)"},
    {"geofence", false, "a box about the origin the planner never leaves (local NED)"},
    {"camera", false, "the tag camera"},
    {"devices", true,
     "transport specs: serial:<dev>:<baud> or udp:<bind_host>:<bind_port>[:<remote_host>:"
     "<remote_port>]; empty = not used"},
    {"loop", false, "the control loop"},
    {"ground_station", false,
     "who may start and abort a docking over MAVLink, and MAVLink 2 signing (docs/io.md)"},
    {"log", false, "the raw log and per-tick CSV"},
};

// The geometry defaults are the flight core's own (DockingStackConfig); config_test checks that
// a config without a geometry section gives exactly the core's defaults.
constexpr ConfigKey kKeys[] = {
    choice("vehicle", "autopilot", "", "px4|ardupilot", "the autopilot's firmware", true),
    choice("vehicle", "mode", "offboard (px4), guided_nogps (ardupilot)",
           "offboard|guided|guided_nogps",
           "the mode attitude setpoints are flown in: PX4 offboard only; ArduPilot guided_nogps "
           "or guided"),
    integer("vehicle", "sysid", "", 1, 1, 255,
            "the autopilot's MAVLink system id (the companion uses the same)"),
    integer("vehicle", "compid", "", 1, 0, 255, "the autopilot's MAVLink component id"),
    integer("vehicle", "companion_compid", "", 191, 1, 255,
            "our MAVLink component id (191 = MAV_COMP_ID_ONBOARD_COMPUTER)"),
    number("vehicle", "hover_thrust", "", 0.5, 0.05, 0.95,
           "normalised thrust that hovers the vehicle (measured: PX4 MPC_THR_HOVER, ArduPilot "
           "MOT_THST_HOVER); between limits.thrust_min and thrust_max"),
    number("limits", "tilt_max_deg", "deg", 34.0, 5.0, 60.0, "largest tilt commanded"),
    number("limits", "yaw_rate_max_deg_s", "deg/s", 45.0, 5.0, 200.0,
           "largest yaw rate of the heading that keeps the tag in view (PX4 MPC_YAWRAUTO_MAX)"),
    number("limits", "yaw_acc_max_deg_s2", "deg/s^2", 90.0, 10.0, 720.0,
           "largest yaw acceleration of that heading"),
    number("limits", "thrust_min", "", 0.08, 0.0, 0.5, "least normalised thrust commanded"),
    number("limits", "thrust_max", "", 0.95, 0.3, 1.0,
           "largest normalised thrust commanded (above thrust_min)"),
    integer("mission", "max_attempts", "", 3, 1, 10, "approaches flown before giving up"),
    number("mission", "observe_min_s", "s", 2.0, 0.0, 60.0,
           "least observation of the platform before an approach"),
    number("mission", "observe_max_s", "s", 30.0, 1.0, 600.0,
           "longest observation before giving up (above observe_min_s)"),
    number("mission", "horizon_min_s", "s", 2.0, 0.5, 30.0, "shortest planned approach"),
    number("mission", "horizon_max_s", "s", 12.0, 1.0, 60.0,
           "longest planned approach (above horizon_min_s)"),
    number("mission", "horizon_s", "s", 0.0, 0.0, 60.0,
           "> 0: the paper's fixed approach horizon instead of the horizon search (0, the "
           "default: the shortest horizon with tracking margin; it docked more, and more "
           "safely, than the fixed windows in the bench's paper and field campaigns)"),
    number("mission", "observation_s", "s", 0.0, 0.0, 600.0,
           "> 0: the paper's fixed observation time, the least before an approach (0: "
           "observe_min_s); either way the approach commits only when the predicted "
           "uncertainty at T_f fits the gate, else it observes on until observe_max_s"),
    number("mission", "bar_yaw_deg", "deg", 0.0, -360.0, 360.0,
           "the bar's heading on the platform"),
    flag("mission", "latch_switch_fitted", true, "the gate has a latch limit switch"),
    flag("mission", "servo_feedback_fitted", true,
         "the gate's servo has a position tap (gate parameter 12)"),
    choice("mission", "leader_estimator", "filter", "filter|paper",
           "the platform estimator: ours, or the paper's"),
    vec3("geometry", "gnss_antenna_b_m", "m", {0.0, 0.0, 0.0}, -2.0, 2.0,
         "GNSS antenna from the centre of mass, body FRD"),
    vec3("geometry", "gate_b_m", "m", {0.0, 0.0, -0.15}, -2.0, 2.0,
         "the gate's capture point from the centre of mass, body FRD"),
    number("geometry", "gate_yaw_offset_deg", "deg", 0.0, -180.0, 180.0,
           "body yaw minus bar heading when aligned"),
    vec3("geometry", "leader_antenna_p_m", "m", {0.0, 0.0, 0.0}, -10.0, 10.0,
         "the platform's GNSS antenna from the bar, platform frame"),
    vec3("geometry", "leader_marker_p_m", "m", {0.0, 0.0, -0.2}, -10.0, 10.0,
         "the tag from the bar, platform frame"),
    number("geometry", "leader_swing_length_m", "m", 0.0, 0.0, 20.0,
           "pendulum length pivot to bar (0 = a rigid platform)"),
    number("geometry", "platform_mass_kg", "kg", 0.0, 0.0, 100.0,
           "platform mass for the wind prior (0 = off)"),
    number("geometry", "platform_cda_m2", "m^2", 0.0, 0.0, 10.0,
           "platform drag area Cd A for the wind prior (0 = off)"),
    number("geometry", "air_density_kgpm3", "kg/m^3", 1.225, 0.5, 1.5, "air density"),
    number("geometry", "follower_rotor_drag_per_s", "1/s", 0.35, 0.0, 5.0,
           "the vehicle's rotor drag per unit mass"),
    number("geometry", "follower_body_drag_per_m", "1/m", 0.0, 0.0, 1.0,
           "the vehicle's body drag rho Cd A / (2 m)"),
    vec3("geometry", "contact_velocity_mps", "m/s", {0.0, 0.0, -0.1}, -3.0, 3.0,
         "relative velocity at contact, NED (rise into the bar)"),
    required_number("origin", "lat_deg", "deg", -90.0, 90.0, "latitude"),
    required_number("origin", "lon_deg", "deg", -180.0, 180.0, "longitude"),
    required_number("origin", "height_m", "m", -500.0, 9000.0, "ellipsoidal height"),
    number("geofence", "north_min_m", "m", -100.0, -10000.0, 0.0, "south wall"),
    number("geofence", "north_max_m", "m", 100.0, 0.0, 10000.0, "north wall"),
    number("geofence", "east_min_m", "m", -100.0, -10000.0, 0.0, "west wall"),
    number("geofence", "east_max_m", "m", 100.0, 0.0, 10000.0, "east wall"),
    number("geofence", "up_max_m", "m", 30.0, 1.0, 500.0, "ceiling above the origin"),
    number("geofence", "ground_up_m", "m", 0.0, -100.0, 100.0, "ground height above the origin"),
    flag("camera", "enabled", false, "a tag camera is fitted"),
    text("camera", "device", "/dev/video0", "the V4L2 device (source v4l2)"),
    integer("camera", "width", "px", 1280, 16, 8192,
            "V4L2 capture width (must equal the calibration's image_width)"),
    integer("camera", "height", "px", 720, 16, 8192,
            "V4L2 capture height (must equal the calibration's image_height)"),
    number("camera", "fps", "Hz", 30.0, 1.0, 500.0, "V4L2 frame rate"),
    text("camera", "source", "v4l2",
         "v4l2 (camera.device through the detector), frames:udp:<host>:<port> (8-bit images as "
         "datagrams, detector here) or corners:udp:<host>:<port> (tag corner datagrams)"),
    number("camera", "corner_sigma_px", "px", 0.5, 0.01, 20.0,
           "corner noise the tag pose covariance assumes (the detector's, measured)"),
    text("camera", "calibration", "",
         "calibration file (dock_calibrate), relative to this file; required when enabled"),
    flag("camera", "allow_identity_extrinsics", false,
         "accept a calibration whose camera-to-body extrinsics are the identity (what "
         "dock_calibrate intrinsics writes: run dock_calibrate extrinsics)"),
    text("devices", "autopilot", "", "the autopilot's MAVLink link (PX4 SITL: udp:0.0.0.0:14540)",
         true),
    text("devices", "gnss", "", "the vehicle's RTK receiver (UBX)"),
    text("devices", "leader_gnss", "", "the platform's receiver, relayed (UBX)"),
    text("devices", "command", "udp:127.0.0.1:14701", "operator's text commands (start, abort)"),
    text("devices", "gate", "",
         "the gate: can:<iface>, udp, udp:<base> or udp:<local>:<peer> (gatelink)"),
    text("devices", "clock", "", "the simulator's lock-step clock (loop.clock sim)"),
    number("devices", "gnss_latency_min_s", "s", 0.0, 0.0, 1.0,
           "least latency of a fix from its epoch to our receive, measured once"),
    number("loop", "rate_hz", "Hz", 100.0, 10.0, 500.0,
           "control loop rate; 100 Hz is the bench's, the rate the flight code is tested at"),
    number("loop", "heartbeat_timeout_s", "s", 1.5, 0.2, 10.0,
           "autopilot lost after this long without a heartbeat (exit 4)"),
    number("loop", "autopilot_wait_s", "s", 10.0, 0.0, 600.0,
           "preflight: wait this long for the first heartbeat"),
    choice("loop", "clock", "realtime", "realtime|sim",
           "realtime: CLOCK_MONOTONIC; sim: the simulator's clock (SIL lock-step)"),
    flag("loop", "tick_on_frame", true,
         "realtime: a tag observation from the camera runs a tick at once (at most one between "
         "two rate_hz ticks), so its setpoint does not wait for the next one"),
    integer("ground_station", "sysid", "", 255, 0, 255,
            "the ground station's MAVLink system id; start/abort from any other are refused "
            "(0 = any)"),
    integer("ground_station", "compid", "", 190, 0, 255,
            "the ground station's component id (190 = MAV_COMP_ID_MISSIONPLANNER; 0 = any)"),
    text("ground_station", "key_file", "",
         "MAVLink 2 signing key: 32 bytes or 64 hex digits, mode 0600, relative to this file; "
         "empty = signing off"),
    integer("ground_station", "link_id", "", 0, 0, 255, "our signing link id"),
    flag("ground_station", "autopilot_signed", false,
         "sign the autopilot link too (the autopilot must hold the same key)"),
    text("log", "dir", "logs", "log directory, relative to this file"),
    integer("log", "camera_frames_every", "", 0, 0, 1000,
            "every Nth camera image into the raw log (0 = none; 1 = all, 9 MB/s at 640x480 30 Hz)"),
};

const ConfigKey& find_key(const std::string& section, const std::string& key) {
  for (const ConfigKey& k : kKeys)
    if (section == k.section && key == k.key) return k;
  throw std::logic_error("config key " + section + "." + key + " is not in config_keys()");
}
bool section_required(const std::string& section) {
  for (const ConfigSection& s : kSections)
    if (section == s.name) return s.required;
  throw std::logic_error("config section " + section + " is not in config_sections()");
}

std::vector<std::string> split_choices(const char* choices) {
  std::vector<std::string> out;
  std::string cur;
  for (const char* p = choices; *p; ++p) {
    if (*p == '|') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += *p;
    }
  }
  out.push_back(cur);
  return out;
}

// One section of the file, read key by key through the table.
class Section {
 public:
  // node_ is copy-constructed, never assigned: yaml-cpp's Node::operator= writes through to the
  // referenced node and throws for a missing one.
  Section(const YAML::Node& root, std::string name) : name_(std::move(name)), node_(root[name_]) {
    if (!node_.IsDefined() || node_.IsNull()) {
      if (section_required(name_)) fail(ConfigErrc::Missing, name_ + ": section missing");
      present_ = false;
      return;
    }
    if (!node_.IsMap()) fail(ConfigErrc::BadType, name_ + ": must be a mapping of keys");
  }
  bool present() const { return present_; }

  double num(const std::string& key) {
    const ConfigKey& k = spec(key, KeyType::Number);
    const auto ov = get(key, !k.required);
    if (!ov) return k.def;
    const YAML::Node& v = *ov;
    double d = 0;
    if (!v.IsScalar() || !YAML::convert<double>::decode(v, d) || !std::isfinite(d))
      fail(ConfigErrc::BadType, where(key) + ": expected a number, got '" + text(v) + "'");
    if (d < k.lo || d > k.hi) {
      std::ostringstream s;
      s << where(key) << ": " << d << " is outside [" << k.lo << ", " << k.hi << "]";
      fail(ConfigErrc::OutOfRange, s.str());
    }
    return d;
  }
  // [x, y, z], each in [lo, hi].
  core::Vec3 vec3(const std::string& key) {
    const ConfigKey& k = spec(key, KeyType::Vec3);
    const core::Vec3 def(k.def3[0], k.def3[1], k.def3[2]);
    const auto ov = get(key, true);
    if (!ov) return def;
    const YAML::Node& v = *ov;
    if (!v.IsSequence() || v.size() != 3)
      fail(ConfigErrc::BadType, where(key) + ": expected [x, y, z]");
    core::Vec3 out = def;
    for (std::size_t i = 0; i < 3; ++i) {
      double d = 0;
      if (!v[i].IsScalar() || !YAML::convert<double>::decode(v[i], d) || !std::isfinite(d))
        fail(ConfigErrc::BadType, where(key) + ": expected numbers in [x, y, z]");
      if (d < k.lo || d > k.hi) {
        std::ostringstream st;
        st << where(key) << ": " << d << " is outside [" << k.lo << ", " << k.hi << "]";
        fail(ConfigErrc::OutOfRange, st.str());
      }
      out[static_cast<Eigen::Index>(i)] = d;
    }
    return out;
  }
  long integer(const std::string& key) {
    const ConfigKey& k = spec(key, KeyType::Integer);
    const auto ov = get(key, !k.required);
    if (!ov) return static_cast<long>(k.def);
    const YAML::Node& v = *ov;
    long i = 0;
    if (!v.IsScalar() || !YAML::convert<long>::decode(v, i))
      fail(ConfigErrc::BadType, where(key) + ": expected an integer, got '" + text(v) + "'");
    const long lo = static_cast<long>(k.lo), hi = static_cast<long>(k.hi);
    if (i < lo || i > hi)
      fail(ConfigErrc::OutOfRange, where(key) + ": " + std::to_string(i) + " is outside [" +
                                       std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return i;
  }
  // required_now: the key is needed in this file though the table says optional (e.g.
  // camera.calibration when the camera is enabled).
  std::string str(const std::string& key, bool required_now = false) {
    const ConfigKey& k = spec(key, KeyType::Text);
    return str_of(k, required_now || k.required);
  }
  bool flag(const std::string& key) {
    const ConfigKey& k = spec(key, KeyType::Flag);
    const auto ov = get(key, true);
    if (!ov) return k.def != 0.0;
    const YAML::Node& v = *ov;
    bool b = false;
    if (!v.IsScalar() || !YAML::convert<bool>::decode(v, b))
      fail(ConfigErrc::BadType, where(key) + ": expected true or false, got '" + text(v) + "'");
    return b;
  }
  // def_now: the default when it depends on another key (vehicle.mode on vehicle.autopilot).
  std::string choice(const std::string& key, std::optional<std::string> def_now = std::nullopt) {
    const ConfigKey& k = spec(key, KeyType::Choice);
    const auto ov = get(key, !k.required);
    const std::string s = !ov ? def_now.value_or(k.def_text) : scalar(key, *ov);
    const std::vector<std::string> allowed = split_choices(k.choices);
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
  const ConfigKey& spec(const std::string& key, KeyType t) const {
    const ConfigKey& k = find_key(name_, key);
    if (k.type != t) throw std::logic_error("config key " + where(key) + " read as another type");
    return k;
  }
  std::string str_of(const ConfigKey& k, bool required) {
    const auto ov = get(k.key, !required);
    if (!ov) return k.def_text;
    return scalar(k.key, *ov);
  }
  std::string scalar(const std::string& key, const YAML::Node& v) const {
    if (!v.IsScalar()) fail(ConfigErrc::BadType, where(key) + ": expected a string");
    return v.Scalar();
  }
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
  for (const auto& kv : root) {
    const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : "?";
    bool known = false;
    for (const ConfigSection& sec : kSections) known = known || k == sec.name;
    if (!known) fail(ConfigErrc::UnknownKey, k + ": unknown section");
  }

  Section v(root, "vehicle");
  const std::string ap = v.choice("autopilot");
  const std::string mode = v.choice("mode", ap == "px4" ? "offboard" : "guided_nogps");
  if (ap == "px4" && mode != "offboard")
    fail(ConfigErrc::OutOfRange, "vehicle.mode: PX4 takes attitude setpoints in 'offboard' only");
  if (ap == "ardupilot" && mode == "offboard")
    fail(ConfigErrc::OutOfRange, "vehicle.mode: ArduPilot uses 'guided_nogps' or 'guided'");
  c.mode = ap == "px4"        ? io::autopilot::ModeSpec::px4_offboard()
           : mode == "guided" ? io::autopilot::ModeSpec::ardupilot_guided()
                              : io::autopilot::ModeSpec::ardupilot_guided_nogps();
  c.autopilot.sysid = static_cast<std::uint8_t>(v.integer("sysid"));
  c.autopilot.compid = static_cast<std::uint8_t>(v.integer("compid"));
  c.own_compid = static_cast<std::uint8_t>(v.integer("companion_compid"));
  c.own_sysid = c.autopilot.sysid;  // a companion uses its vehicle's system id
  c.stack.attitude.hover_thrust = v.num("hover_thrust");
  v.finish();

  Section l(root, "limits");
  c.stack.attitude.tilt_max_rad = l.num("tilt_max_deg") * kDeg;
  c.stack.yaw.max_yaw_rate_rps = l.num("yaw_rate_max_deg_s") * kDeg;
  c.stack.yaw.max_yaw_acc_rps2 = l.num("yaw_acc_max_deg_s2") * kDeg;
  c.stack.attitude.thrust_min = l.num("thrust_min");
  c.stack.attitude.thrust_max = l.num("thrust_max");
  if (c.stack.attitude.thrust_min >= c.stack.attitude.thrust_max)
    fail(ConfigErrc::OutOfRange, "limits.thrust_min must be below limits.thrust_max");
  if (c.stack.attitude.hover_thrust <= c.stack.attitude.thrust_min ||
      c.stack.attitude.hover_thrust >= c.stack.attitude.thrust_max)
    fail(ConfigErrc::OutOfRange, "vehicle.hover_thrust must lie between the thrust limits");
  l.finish();

  Section m(root, "mission");
  c.stack.mission.max_attempts = static_cast<int>(m.integer("max_attempts"));
  c.stack.mission.observe_min_us = secs(m.num("observe_min_s"));
  c.stack.mission.observe_max_us = secs(m.num("observe_max_s"));
  if (c.stack.mission.observe_max_us <= c.stack.mission.observe_min_us)
    fail(ConfigErrc::OutOfRange, "mission.observe_max_s must exceed mission.observe_min_s");
  c.stack.planner.T_min_s = m.num("horizon_min_s");
  c.stack.planner.T_max_s = m.num("horizon_max_s");
  if (c.stack.planner.T_max_s <= c.stack.planner.T_min_s)
    fail(ConfigErrc::OutOfRange, "mission.horizon_max_s must exceed mission.horizon_min_s");
  // The paper's fixed windows (optional): a fixed horizon replaces the horizon search, a fixed
  // observation time is the least observation (as the bench's scenarios do); the commit gate on
  // the predicted uncertainty at T_f applies in both modes (issue 14).
  const double fixed_h = m.num("horizon_s");
  if (fixed_h > 0.0) {
    c.stack.planner.T_min_s = fixed_h;
    c.stack.planner.T_max_s = fixed_h;
    c.stack.planner.n_candidates = 1;
  }
  const double fixed_obs = m.num("observation_s");
  if (fixed_obs > 0.0) {
    c.stack.mission.observe_min_us = secs(fixed_obs);
    if (c.stack.mission.observe_max_us <= c.stack.mission.observe_min_us)
      c.stack.mission.observe_max_us = c.stack.mission.observe_min_us + secs(1.0);
  }
  c.stack.bar_yaw_rad = m.num("bar_yaw_deg") * kDeg;
  c.stack.mission.latch_switch_fitted = m.flag("latch_switch_fitted");
  c.gate_servo_feedback_fitted = m.flag("servo_feedback_fitted");
  c.stack.use_paper_leader = m.choice("leader_estimator") == "paper";
  m.finish();

  // Measured on the vehicle and the platform (frames: body FRD, platform P as the core's).
  Section ge(root, "geometry");
  c.stack.ekf.r_antenna_B_m = ge.vec3("gnss_antenna_b_m");
  c.stack.planner.gate.r_gate_B_m = ge.vec3("gate_b_m");
  c.stack.planner.gate.gate_yaw_offset_rad = ge.num("gate_yaw_offset_deg") * kDeg;
  c.stack.leader.r_antenna_P_m = ge.vec3("leader_antenna_p_m");
  c.stack.leader.r_marker_P_m = ge.vec3("leader_marker_p_m");
  // The platform's pendulum length (pivot to bar): the leader filter's swing / wind-deflection
  // state (LeaderFilterConfig::swing_length_m); 0 = a rigid platform.
  c.stack.leader.swing_length_m = ge.num("leader_swing_length_m");
  // The wind prior (core/wind_prior.hpp): the platform's mass and Cd A (0 = off), the air
  // density, the follower's own drag per unit mass (rotor drag 1/s, body drag rho CdA/(2m) 1/m).
  c.stack.wind.platform_mass_kg = ge.num("platform_mass_kg");
  c.stack.wind.platform_cda_m2 = ge.num("platform_cda_m2");
  c.stack.wind.air_density_kgpm3 = ge.num("air_density_kgpm3");
  c.stack.wind.follower_rotor_drag_per_s = ge.num("follower_rotor_drag_per_s");
  c.stack.wind.follower_body_drag_per_m = ge.num("follower_body_drag_per_m");
  c.stack.wind.enabled = c.stack.wind.platform_mass_kg > 0.0 && c.stack.wind.platform_cda_m2 > 0.0;
  c.stack.planner.v_eps_mps = ge.vec3("contact_velocity_mps");
  ge.finish();

  Section o(root, "origin");
  c.origin.lat_rad = o.num("lat_deg") * kDeg;
  c.origin.lon_rad = o.num("lon_deg") * kDeg;
  c.origin.h_m = o.num("height_m");
  o.finish();

  Section g(root, "geofence");
  c.geofence.north_min_m = g.num("north_min_m");
  c.geofence.north_max_m = g.num("north_max_m");
  c.geofence.east_min_m = g.num("east_min_m");
  c.geofence.east_max_m = g.num("east_max_m");
  c.geofence.up_max_m = g.num("up_max_m");
  c.stack.planner.ground_d_m = -g.num("ground_up_m");  // ground height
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

  Section cam(root, "camera");
  c.camera_enabled = cam.flag("enabled");
  c.camera_device = cam.str("device");
  c.camera_width = static_cast<int>(cam.integer("width"));
  c.camera_height = static_cast<int>(cam.integer("height"));
  c.camera_fps = cam.num("fps");
  c.camera_source = cam.str("source");
  if (c.camera_source != "v4l2" && c.camera_source.rfind("frames:udp:", 0) != 0 &&
      c.camera_source.rfind("corners:udp:", 0) != 0)
    fail(ConfigErrc::BadType,
         "camera.source: '" + c.camera_source +
             "' is not v4l2, frames:udp:<host>:<port> (camera images, the detector runs here) or "
             "corners:udp:<host>:<port> (tag corner datagrams)");
  c.camera_corner_sigma_px = cam.num("corner_sigma_px");
  c.camera_calibration = cam.str("calibration", c.camera_enabled);
  c.camera_allow_identity_extrinsics = cam.flag("allow_identity_extrinsics");
  cam.finish();

  Section d(root, "devices");
  c.dev_autopilot = d.str("autopilot");
  c.dev_gnss = d.str("gnss");
  c.dev_leader_gnss = d.str("leader_gnss");
  c.dev_command = d.str("command");
  c.dev_gate = d.str("gate");
  c.dev_clock = d.str("clock");
  c.gnss_latency_min_us = secs(d.num("gnss_latency_min_s"));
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

  Section lp(root, "loop");
  c.loop_rate_hz = lp.num("rate_hz");
  c.heartbeat_timeout_us = secs(lp.num("heartbeat_timeout_s"));
  c.autopilot_wait_us = secs(lp.num("autopilot_wait_s"));
  c.sim_clock = lp.choice("clock") == "sim";
  c.tick_on_frame = lp.flag("tick_on_frame");
  lp.finish();
  if (c.sim_clock && c.dev_clock.rfind("udp:", 0) != 0)
    fail(ConfigErrc::BadType,
         "loop.clock: sim needs devices.clock: udp:<host>:<port>[:<host>:<port>] (the simulator)");

  Section gs(root, "ground_station");
  c.gcs_sysid = static_cast<std::uint8_t>(gs.integer("sysid"));
  c.gcs_compid = static_cast<std::uint8_t>(gs.integer("compid"));
  c.signing_key_file = gs.str("key_file");
  c.signing_link_id = static_cast<std::uint8_t>(gs.integer("link_id"));
  c.signing_autopilot = gs.flag("autopilot_signed");
  gs.finish();
  if (c.signing_autopilot && c.signing_key_file.empty())
    fail(ConfigErrc::Missing, "ground_station.autopilot_signed: needs ground_station.key_file");

  Section lg(root, "log");
  c.log_dir = lg.str("dir");
  c.log_camera_frames_every = static_cast<int>(lg.integer("camera_frames_every"));
  lg.finish();
  return c;
}

// Table-cell text: '<' would start an HTML tag in rendered markdown.
std::string cell(const std::string& t) {
  std::string out;
  for (const char ch : t) out += ch == '<' ? std::string("&lt;") : std::string(1, ch);
  return out;
}

std::string format_number(double d) {
  std::ostringstream s;
  s << d;
  return s.str();
}

}  // namespace

std::span<const ConfigKey> config_keys() {
  return kKeys;
}
std::span<const ConfigSection> config_sections() {
  return kSections;
}

std::string config_reference_markdown() {
  std::ostringstream md;
  md << "# dock_onboard configuration reference\n\n"
        "Generated from the key table in `onboard/app/src/config.cpp` (`config_keys()`), the one\n"
        "place the parser reads its keys from: regenerate with\n"
        "`build/host/onboard/app/dock_onboard --config-reference > docs/config.md` (the test\n"
        "`app_config_reference_matches` fails when this file is out of date).\n\n"
        "One YAML file of sections; every key of a section is optional unless marked required.\n"
        "Unknown sections and keys are errors (a typo never falls back to a default). Relative\n"
        "paths are relative to the config file. `dock_onboard <config> --check-config` validates\n"
        "the file, its calibration (parses; its image size is camera.width x camera.height for\n"
        "source v4l2; extrinsics not the identity unless camera.allow_identity_extrinsics) and\n"
        "that no two devices share a serial port or local UDP endpoint, then exits 0 or 2.\n";
  for (const ConfigSection& sec : kSections) {
    md << "\n## " << sec.name << (sec.required ? " (required)" : "") << "\n\n"
       << static_cast<char>(std::toupper(static_cast<unsigned char>(sec.meaning[0])))
       << cell(sec.meaning + 1) << ".\n\n"
       << "| key | type | unit | default | range | meaning |\n"
       << "| --- | --- | --- | --- | --- | --- |\n";
    for (const ConfigKey& k : kKeys) {
      if (std::string(k.section) != sec.name) continue;
      static constexpr const char* kType[] = {"number", "integer", "bool",
                                              "string", "choice",  "[x, y, z]"};
      std::string def, range;
      switch (k.type) {
        case KeyType::Number:
        case KeyType::Integer:
          def = format_number(k.def);
          range = "[" + format_number(k.lo) + ", " + format_number(k.hi) + "]";
          break;
        case KeyType::Flag:
          def = k.def != 0.0 ? "true" : "false";
          break;
        case KeyType::Text:
          def = *k.def_text ? std::string("`") + k.def_text + "`" : "(none)";
          break;
        case KeyType::Choice: {
          def = k.def_text;
          for (const auto& ch : split_choices(k.choices))
            range += (range.empty() ? "" : ", ") + ("`" + ch + "`");
          break;
        }
        case KeyType::Vec3:
          def = "[" + format_number(k.def3[0]) + ", " + format_number(k.def3[1]) + ", " +
                format_number(k.def3[2]) + "]";
          range = "each in [" + format_number(k.lo) + ", " + format_number(k.hi) + "]";
          break;
      }
      if (k.required) def = "required";
      if (k.type == KeyType::Choice && !k.required && *k.def_text) def = std::string(k.def_text);
      md << "| `" << k.key << "` | " << kType[static_cast<int>(k.type)] << " | "
         << (*k.unit ? k.unit : "") << " | " << def << " | " << range << " | " << cell(k.meaning)
         << " |\n";
    }
  }
  return md.str();
}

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
    << (c.sim_clock                           ? " on the simulator's clock (" + c.dev_clock + ")"
        : c.camera_enabled && c.tick_on_frame ? std::string(" + a tick on each tag observation")
                                              : std::string())
    << "; log " << c.log_dir << "\n"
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

// SPDX-License-Identifier: MIT
// load_config() (airdock/app/config.hpp): the file, then what lies around it - the calibration
// file and the devices. Apart from config.cpp (the text parser, which the fuzz preset builds
// alone) because it needs perception's calibration parser (OpenCV core).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "airdock/app/config.hpp"
#include "airdock/perception/calibration.hpp"

namespace airdock::app {

namespace {

// The calibration file against the camera section: it parses, it is for the V4L2 camera's image
// size (a frame stream's size comes from its datagrams, checked against the calibration as they
// arrive), and its extrinsics are measured (not the identity dock_calibrate intrinsics writes).
// A good file also gives the flight core's yaw policy its field of view (stack.yaw).
std::optional<std::string> check_calibration(OnboardConfig& c) {
  std::ifstream in(c.camera_calibration);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string where = "camera.calibration: " + c.camera_calibration;
  if (!in && ss.str().empty()) return where + ": cannot read the file";
  const auto k = perception::parse_calibration(ss.str());
  if (!k) return where + ": " + perception::to_string(k.error());
  if (c.camera_source == "v4l2" &&
      (k->width_px != c.camera_width || k->height_px != c.camera_height))
    return where + " is for " + std::to_string(k->width_px) + "x" + std::to_string(k->height_px) +
           " images but camera.width x camera.height is " + std::to_string(c.camera_width) + "x" +
           std::to_string(c.camera_height) + ": calibrate at the size the camera captures";
  const bool identity = k->R_F_C == Eigen::Matrix3d::Identity() && k->t_F_C.isZero(0.0);
  if (identity && !c.camera_allow_identity_extrinsics)
    return where +
           ": the camera-to-body extrinsics are the identity (camera at the body origin, "
           "axes aligned: what dock_calibrate intrinsics writes); measure them with "
           "dock_calibrate extrinsics, or set camera.allow_identity_extrinsics: true";
  const perception::HorizontalFov fov = perception::horizontal_fov(*k);
  c.stack.yaw.camera_half_fov_rad = fov.half_fov_rad;
  c.stack.yaw.camera_axis_yaw_B_rad = fov.axis_yaw_B_rad;
  return std::nullopt;
}

// What a device spec occupies on this computer: "serial <canonical path>", "udp <host>:<port>"
// (the local endpoint it binds), "can <iface>"; empty when it occupies nothing nameable.
struct Endpoint {
  std::string kind, host, id;  // host only for udp ("0.0.0.0" = every address)
};
std::optional<Endpoint> endpoint_of(const std::string& spec) {
  auto split = [](const std::string& t) {
    std::vector<std::string> f;
    std::stringstream ss(t);
    std::string x;
    while (std::getline(ss, x, ':')) f.push_back(x);
    return f;
  };
  if (spec.rfind("serial:", 0) == 0) {
    const std::string rest = spec.substr(7);
    const std::string dev = rest.substr(0, rest.rfind(':'));
    std::error_code ec;
    const auto canon = std::filesystem::weakly_canonical(dev, ec);  // by-id links -> ttyUSB0
    return Endpoint{"serial", "", ec ? dev : canon.string()};
  }
  if (spec.rfind("udp:", 0) == 0) {
    const auto f = split(spec);
    if (f.size() >= 3 && f[2] != "0") return Endpoint{"udp", f[1], f[2]};
  }
  return std::nullopt;
}
// gatelink's specs (gatelink/transport.hpp): the onboard side binds 127.0.0.1:LOCAL, or BASE+1.
std::optional<Endpoint> gate_endpoint_of(const std::string& spec) {
  if (spec.rfind("can:", 0) == 0) return Endpoint{"can", "", spec.substr(4)};
  if (spec == "udp") return Endpoint{"udp", "127.0.0.1", "47101"};
  if (spec.rfind("udp:", 0) == 0) {
    const std::string rest = spec.substr(4);
    const auto colon = rest.find(':');
    if (colon != std::string::npos) return Endpoint{"udp", "127.0.0.1", rest.substr(0, colon)};
    char* end = nullptr;
    const long base = std::strtol(rest.c_str(), &end, 10);
    if (end != rest.c_str() && *end == '\0')
      return Endpoint{"udp", "127.0.0.1", std::to_string(base + 1)};
  }
  return std::nullopt;
}

std::optional<std::string> check_device_clash(const OnboardConfig& c) {
  std::vector<std::pair<std::string, Endpoint>> used;
  auto add = [&](const std::string& key,
                 const std::optional<Endpoint>& e) -> std::optional<std::string> {
    if (!e) return std::nullopt;
    for (const auto& [other, o] : used) {
      const bool same_host = o.host == e->host || o.host == "0.0.0.0" || e->host == "0.0.0.0";
      if (o.kind == e->kind && o.id == e->id && same_host)
        return key + " and " + other + " are both on " + e->kind + " " +
               (e->host.empty() ? "" : e->host + ":") + e->id + ": one device per port";
    }
    used.emplace_back(key, *e);
    return std::nullopt;
  };
  const std::pair<const char*, const std::string*> devs[] = {
      {"devices.autopilot", &c.dev_autopilot},
      {"devices.gnss", &c.dev_gnss},
      {"devices.leader_gnss", &c.dev_leader_gnss},
      {"devices.command", &c.dev_command},
      {"devices.clock", &c.dev_clock}};
  for (const auto& [key, spec] : devs)
    if (auto e = add(key, endpoint_of(*spec))) return e;
  if (auto e = add("devices.gate", gate_endpoint_of(c.dev_gate))) return e;
  if (c.camera_enabled && c.camera_source != "v4l2") {
    const std::string spec = c.camera_source.substr(c.camera_source.find(':') + 1);
    if (auto e = add("camera.source", endpoint_of(spec))) return e;
  }
  return std::nullopt;
}

}  // namespace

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
  if (c->camera_enabled) {
    if (auto e = check_calibration(*c))
      return unexpected(ConfigError{ConfigErrc::BadCalibration, path + ": " + *e});
  }
  if (auto e = check_device_clash(*c))
    return unexpected(ConfigError{ConfigErrc::DeviceClash, path + ": " + *e});
  return c;
}

std::string load_signing_key(OnboardConfig& c) {
  if (c.signing_key_file.empty() || c.signing_key) return "";
  auto k = io::mavlink::load_key_file(c.signing_key_file);
  if (!k) return io::mavlink::to_string(k.error());
  c.signing_key = *k;
  return "";
}

}  // namespace airdock::app

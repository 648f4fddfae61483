// SPDX-License-Identifier: MIT
// dock_onboard's configuration: one YAML file (vehicle, limits, mission, geofence, origin, camera
// calibration file, devices, loop rate, log directory), validated completely before anything is
// opened. Every problem is reported as "<section>.<key>: <what is wrong>" — unknown keys too, so a
// typo never silently falls back to a default. Units in key names (_deg, _s, _m, _hz).
// Every key is declared once, in config_keys() (type, unit, default, range, meaning): the parser
// reads through that table and docs/config.md is generated from it (config_reference_markdown(),
// `dock_onboard --config-reference`; a test keeps the two equal).
// Contract: parse_config() accepts any text (untrusted; fuzzed) and never throws; yaml-cpp's
// exceptions are caught inside. load_config() also resolves relative paths (camera calibration,
// log directory) against the config file's folder and checks what needs the files around it: the
// calibration exists and parses, its image size is the V4L2 camera's, its camera-to-body
// extrinsics are not the identity (unless camera.allow_identity_extrinsics), and no two devices
// share a serial port or a local UDP endpoint. (parse_config: src/config.cpp; load_config and its
// checks: src/config_load.cpp, which needs perception's calibration parser.)
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "airdock/core/docking_stack.hpp"
#include "airdock/expected.hpp"
#include "airdock/io/autopilot.hpp"
#include "airdock/io/geodetic.hpp"
#include "airdock/io/mavlink_signing.hpp"

namespace airdock::app {

enum class ConfigErrc : std::uint8_t {
  Syntax,
  UnknownKey,
  Missing,
  BadType,
  OutOfRange,
  FileMissing,
  BadCalibration,  // camera.calibration unparseable, wrong size or identity extrinsics
  DeviceClash,     // two devices on one serial port or local UDP endpoint
  kCount
};

// One configuration key, as the parser reads it and docs/config.md shows it.
enum class KeyType : std::uint8_t { Number, Integer, Flag, Text, Choice, Vec3 };
struct ConfigKey {
  const char* section;
  const char* key;
  KeyType type;
  const char* unit;  // "" = none (a ratio, a name)
  bool required;
  double def;                  // Number, Integer, Flag (0 / 1)
  std::array<double, 3> def3;  // Vec3
  const char* def_text;        // Text, Choice; for other types a note replacing the number ("")
  double lo, hi;               // Number, Integer, Vec3 (each component)
  const char* choices;         // Choice: "a|b|c"
  const char* meaning;
};
struct ConfigSection {
  const char* name;
  bool required;
  const char* meaning;
};
std::span<const ConfigKey> config_keys();
std::span<const ConfigSection> config_sections();
// docs/config.md, generated from the two tables above.
std::string config_reference_markdown();

struct ConfigError {
  ConfigErrc code = ConfigErrc::Syntax;
  std::string message;  // "<section>.<key>: ..." for people
};

struct GeofenceBox {  // local NED about the origin, metres
  double north_min_m = -100, north_max_m = 100;
  double east_min_m = -100, east_max_m = 100;
  double up_max_m = 30;  // ceiling above the origin
};

struct OnboardConfig {
  // vehicle
  io::autopilot::ModeSpec mode = io::autopilot::ModeSpec::px4_offboard();
  io::autopilot::Target autopilot{1, 1};
  std::uint8_t own_sysid = 1;
  std::uint8_t own_compid = io::autopilot::kCompIdOnboardComputer;
  // the flight core (limits, mission, geofence mapped into it)
  core::DockingStackConfig stack{};
  GeofenceBox geofence{};
  io::geo::Geodetic origin{};
  // camera
  bool camera_enabled = false;
  std::string camera_device = "/dev/video0";
  int camera_width = 1280, camera_height = 720;
  double camera_fps = 30;
  // v4l2: frames from camera_device through the AprilTag detector; frames:udp:<host>:<port>:
  // 8-bit images streamed as datagrams (io/frame_stream.hpp; the SIL simulator's rendered camera,
  // or a network camera) through the same detector; corners:udp:<host>:<port>: tag observations
  // (tag_glue.hpp, 72-byte datagrams: the SIL simulator's geometric camera).
  std::string camera_source = "v4l2";
  std::string camera_calibration;  // path (resolved)
  // Corner noise the tag pose covariance assumes (px); the detector's, measured on the camera.
  double camera_corner_sigma_px = 0.5;
  // Identity camera-to-body extrinsics (what dock_calibrate intrinsics writes) are refused unless
  // this is set: a camera is never exactly at the body origin, aligned with it.
  bool camera_allow_identity_extrinsics = false;
  // devices: transport specs (see airdock/io/transport.hpp); empty = not used
  std::string dev_autopilot = "udp:127.0.0.1:14540";
  std::string dev_gnss;
  std::string dev_leader_gnss;
  std::string dev_command = "udp:127.0.0.1:14701";
  // Least latency of a fix from its epoch to our receive (receiver + link), measured once: the
  // iTOW clock map sees only latency above it (devices.gnss_latency_min_s).
  micros_t gnss_latency_min_us = 0;
  std::string dev_gate;  // gatelink transport spec: "can:can0", "udp:47101:47100"; empty = none
  bool gate_servo_feedback_fitted = true;  // mission.servo_feedback_fitted (gate parameter 12)
  // Lock-step simulator link (loop.clock sim): its SimTick/SimAck datagrams (loop_clock.hpp).
  std::string dev_clock;
  // real-time loop (the bench's control rate: the rate the flight code is tested at)
  double loop_rate_hz = 100;
  // realtime: CLOCK_MONOTONIC, absolute deadlines by clock_nanosleep. sim: the simulator's
  // clock (SIL lock-step, loop_clock.hpp); the same loop with its deadlines counted in sim time.
  bool sim_clock = false;
  // realtime: the loop also wakes when the camera has a tag observation and runs a tick at once
  // (at most one such tick between two rate_hz ticks, which keep their schedule), so the frame's
  // setpoint does not wait for the next rate_hz tick. Not in lock-step (the simulator's ticks).
  bool tick_on_frame = true;
  micros_t heartbeat_timeout_us = 1'500'000;
  micros_t autopilot_wait_us = 10'000'000;  // preflight: wait this long for a heartbeat
  // ground_station: who may start / abort (QGroundControl's ids by default; 0 = any), MAVLink 2
  // signing (docs/io.md#signing): key file (32 bytes or 64 hex digits, mode 0600), our link id;
  // autopilot_signed: the autopilot signs too, so its unsigned frames are refused as well.
  std::uint8_t gcs_sysid = 255;
  std::uint8_t gcs_compid = 190;
  std::string signing_key_file;  // "" = signing off (path resolved)
  std::uint8_t signing_link_id = 0;
  bool signing_autopilot = false;
  // The key itself: load_config() reads signing_key_file (parse_config() leaves it empty).
  std::optional<io::mavlink::SigningKey> signing_key;
  // logs
  std::string log_dir = "logs";
  // Every Nth camera frame into the raw log as a CameraFrame record (0 = none). 1 keeps every
  // image (640 x 480 at 30 Hz: 9 MB/s), and dock_replay --redetect can re-run the detector.
  int log_camera_frames_every = 0;
};

Expected<OnboardConfig, ConfigError> parse_config(std::string_view yaml_text);
Expected<OnboardConfig, ConfigError> load_config(const std::string& path);
// Reads cfg.signing_key_file into cfg.signing_key (load_config() does; dock_replay too, from the
// logged config): "" when there is nothing to read or it was read, else the reason.
std::string load_signing_key(OnboardConfig& cfg);
// A short human-readable summary for the preflight report.
std::string summary(const OnboardConfig& c);

}  // namespace airdock::app

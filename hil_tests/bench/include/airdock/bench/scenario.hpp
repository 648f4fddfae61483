// SPDX-License-Identifier: MIT
// airdock::bench scenarios: one trial described as a YAML file (docs/bench.md §Scenarios):
// leader motion, follower start, observation window and horizon (or automatic), v_eps, noise,
// wind, faults, the seed, and what the trial is expected to end in (for the bench tests).
// Every key is optional (the frozen world defaults apply) except `name`; unknown keys, duplicate
// keys, wrong types, out-of-range values, a range pair's min above its max and a follower that
// would start under the ground are errors that name the file, the key and the line.
// Overrides: a campaign may set any key by its dotted path (e.g. "leader.speed_mps") on the YAML
// before it is parsed, so a campaign's variation is itself a valid scenario.
// Pure parsing: no I/O except load_scenario(), which reads the file. No exceptions escape.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "airdock/bench/faults.hpp"
#include "airdock/expected.hpp"
#include "airdock/world/sensors.hpp"
#include "airdock/world/world.hpp"

namespace airdock::bench {

enum class Expect : std::uint8_t { kAny = 0, kDocked, kMissedHover, kAbort };
const char* to_string(Expect e);

enum class GateFault : std::uint8_t {
  kNone = 0,
  kLoadCellDisconnected,  // the HX711 stops delivering samples at fault_time_s
  kLoadCellStuck,         // the reading freezes at fault_time_s
  kGateSilent,            // the gate stops transmitting at fault_time_s (MCU hang)
};
const char* to_string(GateFault f);

struct FollowerStart {
  // Relative to the bar at t = 0, in the line's axes: along the line (A->B), across it (towards
  // the tag's side, where the follower must be to see the tag), and below the bar.
  double along_m = -1.0;
  double across_m = 3.0;
  double below_m = 1.0;
};

struct MissionSpec {
  double observation_s = 10.0;  // <= 0: automatic (the planner's covariance test decides)
  double horizon_s = 8.5;       // <= 0: automatic (shortest feasible horizon)
  double v_eps_up_mps = 0.1;    // relative velocity at contact, up into the bar
  double v_eps_across_mps = 0.0;
  int max_attempts = 3;
  double handover_s = 3.0;  // the pilot hands over to offboard/guided at this time (the trolley
                            // is past its start ramp; the paper observed a moving platform)
};

struct NoiseSpec {
  double camera_sigma_px = 0.3;  // corner noise in geometric mode (rendered: from the image)
  bool camera_enabled = true;    // false: no tag measurements at all (GNSS only)
};

struct CanSpec {
  double loss_prob = 0.0;     // each frame, each direction
  double corrupt_prob = 0.0;  // a random bit flipped (the receiver's CRC must catch it)
  double delay_ms = 0.0;      // fixed transport delay
  double jitter_ms = 0.0;     // uniform extra delay (order is kept)
};

struct FaultSpec {
  GateFault gate = GateFault::kNone;
  double time_s = 5.0;
};

// `sensors:` nominal (the frozen defaults, perfect time stamps, a pinhole camera) or realistic
// (realism.hpp: RTK float / false-fix episodes, clock offsets, UVC stamps, rolling shutter, lens
// distortion, motion blur, a backlit sky, MJPG, gyro-driven attitude errors, the sensor
// parameters drawn around their nominal values per trial).
enum class SensorProfile : std::uint8_t { kNominal = 0, kRealistic };
// `config_error:` none (the flight code is told the world's values) or realistic
// (config_error.hpp: every configured value drawn from its measurement-error distribution).
enum class ConfigErrorMode : std::uint8_t { kNone = 0, kRealistic };
const char* to_string(SensorProfile p);
const char* to_string(ConfigErrorMode m);

// The follower's own receiver: the frozen GNSS defaults without the telemetry dropouts (it is
// wired to the companion computer; see docs/bench.md §Sensors).
inline world::GnssParams wired_receiver() {
  world::GnssParams g;
  g.dropout_rate_hz = 0.0;
  return g;
}

struct Scenario {
  std::string name;
  std::string description;
  std::string source;  // file it came from (for messages)
  std::uint64_t seed = 1;
  double duration_s = 45.0;  // hard stop of the simulation
  double settle_s = 3.0;     // after a terminal phase, keep simulating this long (hover check)
  world::WorldParams world;
  world::GnssParams leader_gnss;
  world::GnssParams follower_gnss = wired_receiver();
  world::ImuParams imu;
  world::StrainGaugeParams gauge;
  world::CameraTimingParams camera;
  Eigen::Vector3d follower_antenna_b{-0.05, 0.0, -0.10};  // on the mast behind the gate; assumed
  FollowerStart start;
  MissionSpec mission;
  NoiseSpec noise;
  CanSpec can;
  FaultSpec fault;            // the older single gate fault (kept: it means what it meant)
  std::vector<Fault> faults;  // `faults:` the timeline (faults.hpp)
  SensorProfile sensors = SensorProfile::kNominal;
  ConfigErrorMode config_error = ConfigErrorMode::kNone;
  Expect expect = Expect::kAny;
  bool stationary() const { return world.zipline.speed_mps <= 0.0; }
};

struct ScenarioError {
  std::string message;  // "<file>: <key>: <what> (line N)"
};

// Parses a scenario from a YAML node (`source` names it in error messages).
Expected<Scenario, ScenarioError> parse_scenario(const YAML::Node& node, const std::string& source);
// Parses YAML text.
Expected<Scenario, ScenarioError> parse_scenario_text(const std::string& text,
                                                      const std::string& source);
// Reads and parses a file.
Expected<Scenario, ScenarioError> load_scenario(const std::string& path);
// Loads a YAML file as a node (for campaigns), with a clear error.
Expected<YAML::Node, ScenarioError> load_yaml(const std::string& path);
// Duplicate keys anywhere in a YAML tree (yaml-cpp keeps both and reads the first): one message
// "<source>: <dotted key>: duplicate key (line N)" per repeat.
std::vector<std::string> duplicate_keys(const YAML::Node& node, const std::string& source);
// Sets node[a][b][c] = value for the dotted path "a.b.c" (creating maps as needed).
void set_dotted(YAML::Node& node, const std::string& dotted, const YAML::Node& value);
// Writes the scenario back as YAML (every key, resolved defaults included).
std::string to_yaml(const Scenario& s);

}  // namespace airdock::bench

// SPDX-License-Identifier: MIT
// Config validation: a full file maps into the flight core; each mistake gets its own clear error.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "airdock/app/config.hpp"
#include "airdock/perception/calibration.hpp"

using namespace airdock::app;

namespace {
const char* kGood = R"(
vehicle: {autopilot: ardupilot, mode: guided_nogps, sysid: 3, compid: 1, hover_thrust: 0.42}
limits: {tilt_max_deg: 30, thrust_min: 0.1, thrust_max: 0.9}
mission: {max_attempts: 2, observe_min_s: 3, observe_max_s: 20, horizon_min_s: 3, horizon_max_s: 10, bar_yaw_deg: 90}
geofence: {north_min_m: -50, north_max_m: 60, east_min_m: -40, east_max_m: 40, up_max_m: 25}
origin: {lat_deg: 40.82, lon_deg: -96.70, height_m: 350}
devices: {autopilot: "serial:/dev/ttyACM0:921600", gnss: "serial:/dev/ttyUSB0:115200", leader_gnss: "udp:0.0.0.0:14600"}
loop: {rate_hz: 100}
)";

ConfigError err(const std::string& text) {
  auto c = parse_config(text);
  EXPECT_FALSE(c.has_value()) << text;
  return c ? ConfigError{} : c.error();
}
}  // namespace

TEST(Config, FullFileMapsIntoTheStack) {
  auto c = parse_config(kGood);
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->mode.flavour, airdock::io::autopilot::Flavour::ArduPilot);
  EXPECT_EQ(c->mode.mode, 20U);
  EXPECT_EQ(c->autopilot.sysid, 3);
  EXPECT_DOUBLE_EQ(c->stack.attitude.hover_thrust, 0.42);
  EXPECT_NEAR(c->stack.attitude.tilt_max_rad, 30 * std::numbers::pi / 180, 1e-12);
  EXPECT_EQ(c->stack.mission.max_attempts, 2);
  EXPECT_EQ(c->stack.mission.observe_min_us, 3'000'000);
  EXPECT_DOUBLE_EQ(c->stack.planner.T_max_s, 10);
  EXPECT_EQ(c->stack.planner.geofence.size(), 5U);
  EXPECT_EQ(c->dev_leader_gnss, "udp:0.0.0.0:14600");
  EXPECT_DOUBLE_EQ(c->loop_rate_hz, 100);
  EXPECT_FALSE(summary(*c).empty());
}

TEST(Config, WindPriorKeysTurnItOn) {
  auto off = parse_config(kGood);
  ASSERT_TRUE(off) << off.error().message;
  EXPECT_FALSE(off->stack.wind.enabled);  // no platform figures: no prior
  const std::string text =
      std::string(kGood) +
      "geometry: {leader_swing_length_m: 0.5, platform_mass_kg: 0.8, platform_cda_m2: 0.05,\n"
      "           air_density_kgpm3: 1.1, follower_rotor_drag_per_s: 0.3,\n"
      "           follower_body_drag_per_m: 0.008}\n";
  auto on = parse_config(text);
  ASSERT_TRUE(on) << on.error().message;
  EXPECT_TRUE(on->stack.wind.enabled);
  EXPECT_DOUBLE_EQ(on->stack.wind.platform_mass_kg, 0.8);
  EXPECT_DOUBLE_EQ(on->stack.wind.platform_cda_m2, 0.05);
  EXPECT_DOUBLE_EQ(on->stack.wind.air_density_kgpm3, 1.1);
  EXPECT_DOUBLE_EQ(on->stack.wind.follower_rotor_drag_per_s, 0.3);
  EXPECT_DOUBLE_EQ(on->stack.wind.follower_body_drag_per_m, 0.008);
  EXPECT_FALSE(parse_config(std::string(kGood) + "geometry: {platform_mass_kg: -1}\n"));
}

TEST(Config, EachMistakeHasItsOwnError) {
  EXPECT_EQ(err("vehicle: [1, 2").code, ConfigErrc::Syntax);
  EXPECT_EQ(err("").code, ConfigErrc::Missing);
  EXPECT_EQ(err("- a\n- b\n").code, ConfigErrc::BadType);
  auto e =
      err("origin: {lat_deg: 1, lon_deg: 2, height_m: 3}\ndevices: {autopilot: udp:0.0.0.0:1}\n");
  EXPECT_EQ(e.code, ConfigErrc::Missing);
  EXPECT_EQ(e.message, "vehicle: section missing");
  e = err(std::string(kGood) + "extras: {a: 1}\n");
  EXPECT_EQ(e.code, ConfigErrc::UnknownKey);
  EXPECT_EQ(e.message, "extras: unknown section");
  std::string typo = kGood;
  typo.replace(typo.find("tilt_max_deg"), 12, "tilt_max");
  e = err(typo);
  EXPECT_EQ(e.code, ConfigErrc::UnknownKey);
  EXPECT_EQ(e.message, "limits.tilt_max: unknown key");
  std::string bad = kGood;
  bad.replace(bad.find("sysid: 3"), 8, "sysid: x");
  e = err(bad);
  EXPECT_EQ(e.code, ConfigErrc::BadType);
  EXPECT_EQ(e.message, "vehicle.sysid: expected an integer, got 'x'");
  bad = kGood;
  bad.replace(bad.find("rate_hz: 100"), 12, "rate_hz: 5");
  e = err(bad);
  EXPECT_EQ(e.code, ConfigErrc::OutOfRange);
  EXPECT_EQ(e.message, "loop.rate_hz: 5 is outside [10, 500]");
  bad = kGood;
  bad.replace(bad.find("mode: guided_nogps"), 18, "mode: offboard");
  EXPECT_EQ(err(bad).message, "vehicle.mode: ArduPilot uses 'guided_nogps' or 'guided'");
  bad = kGood;
  bad.replace(bad.find("thrust_min: 0.1"), 15, "thrust_min: 0.45");
  EXPECT_EQ(err(bad).message, "vehicle.hover_thrust must lie between the thrust limits");
  bad = kGood;
  bad.replace(bad.find("\"serial:/dev/ttyACM0:921600\""), 28, "\"tcp:1.2.3.4:5\"");
  EXPECT_EQ(err(bad).code, ConfigErrc::BadType);
  bad = kGood;
  bad.replace(bad.find("autopilot: ardupilot"), 20, "autopilot: inav");
  EXPECT_EQ(err(bad).message, "vehicle.autopilot: 'inav' is not one of px4 | ardupilot");
}

TEST(Config, LoadResolvesPathsAndChecksTheCalibrationFile) {
  EXPECT_EQ(load_config("/nonexistent/airdock.yaml").error().code, ConfigErrc::FileMissing);
}

TEST(Config, LockStepClockNeedsTheSimulatorsSocket) {
  const std::string base = R"(
vehicle: {autopilot: px4}
origin: {lat_deg: 40.82, lon_deg: -96.70, height_m: 350}
camera: {corner_sigma_px: 0.3}
)";
  auto rt = parse_config(base + "devices: {autopilot: \"udp:0.0.0.0:14540\"}\n");
  ASSERT_TRUE(rt) << rt.error().message;
  EXPECT_FALSE(rt->sim_clock);  // real time unless asked
  EXPECT_DOUBLE_EQ(rt->camera_corner_sigma_px, 0.3);
  auto sim = parse_config(base +
                          "devices: {autopilot: \"udp:0.0.0.0:14540\", clock: "
                          "\"udp:127.0.0.1:24818:127.0.0.1:24819\"}\nloop: {clock: sim}\n");
  ASSERT_TRUE(sim) << sim.error().message;
  EXPECT_TRUE(sim->sim_clock);
  EXPECT_EQ(sim->dev_clock, "udp:127.0.0.1:24818:127.0.0.1:24819");
  const auto no_dev =
      err(base + "devices: {autopilot: \"udp:0.0.0.0:14540\"}\nloop: {clock: sim}\n");
  EXPECT_EQ(no_dev.code, ConfigErrc::BadType);
  EXPECT_NE(no_dev.message.find("devices.clock"), std::string::npos) << no_dev.message;
  EXPECT_EQ(err(base + "devices: {autopilot: \"udp:0.0.0.0:14540\"}\nloop: {clock: wall}\n").code,
            ConfigErrc::OutOfRange);
}

TEST(Config, CameraSourceNamesWhatArrivesOnTheSocket) {
  for (const char* src : {"v4l2", "frames:udp:127.0.0.1:24804", "corners:udp:127.0.0.1:24804"}) {
    auto c = parse_config(std::string(kGood) + "camera: {source: \"" + src + "\"}\n");
    ASSERT_TRUE(c) << src << ": " << c.error().message;
    EXPECT_EQ(c->camera_source, src);
  }
  // A bare UDP spec does not say whether images or corners arrive: refused with the choices.
  const auto e = err(std::string(kGood) + "camera: {source: \"udp:127.0.0.1:24804\"}\n");
  EXPECT_EQ(e.code, ConfigErrc::BadType);
  EXPECT_NE(e.message.find("frames:udp:"), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("corners:udp:"), std::string::npos) << e.message;
}

TEST(Config, CameraFramesIntoTheLogAreOffByDefaultAndBounded) {
  auto c = parse_config(kGood);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->log_camera_frames_every, 0);
  c = parse_config(std::string(kGood) + "log: {dir: x, camera_frames_every: 3}\n");
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->log_camera_frames_every, 3);
  EXPECT_EQ(err(std::string(kGood) + "log: {camera_frames_every: -1}\n").code,
            ConfigErrc::OutOfRange);
}

// ---- The key table (config_keys()): the parser's one source, and docs/config.md's. ----

TEST(ConfigTable, MissingKeysTakeTheFlightCoresOwnDefaults) {
  auto c = parse_config(
      "vehicle: {autopilot: px4}\norigin: {lat_deg: 1, lon_deg: 2, height_m: 3}\n"
      "devices: {autopilot: \"udp:0.0.0.0:14540\"}\n");
  ASSERT_TRUE(c) << c.error().message;
  const airdock::core::DockingStackConfig core{};
  EXPECT_EQ(c->stack.ekf.r_antenna_B_m, core.ekf.r_antenna_B_m);
  EXPECT_EQ(c->stack.planner.gate.r_gate_B_m, core.planner.gate.r_gate_B_m);
  EXPECT_DOUBLE_EQ(c->stack.planner.gate.gate_yaw_offset_rad,
                   core.planner.gate.gate_yaw_offset_rad);
  EXPECT_EQ(c->stack.leader.r_antenna_P_m, core.leader.r_antenna_P_m);
  EXPECT_EQ(c->stack.leader.r_marker_P_m, core.leader.r_marker_P_m);
  EXPECT_DOUBLE_EQ(c->stack.leader.swing_length_m, core.leader.swing_length_m);
  EXPECT_DOUBLE_EQ(c->stack.wind.air_density_kgpm3, core.wind.air_density_kgpm3);
  EXPECT_DOUBLE_EQ(c->stack.wind.follower_rotor_drag_per_s, core.wind.follower_rotor_drag_per_s);
  EXPECT_DOUBLE_EQ(c->stack.wind.follower_body_drag_per_m, core.wind.follower_body_drag_per_m);
  EXPECT_EQ(c->stack.planner.v_eps_mps, core.planner.v_eps_mps);
  // The loop flies at the bench's control rate unless told otherwise (dock_bench serve writes
  // rate_hz: 100; the flight code's tests and campaigns run at 100 Hz).
  EXPECT_DOUBLE_EQ(c->loop_rate_hz, 100.0);
  EXPECT_FALSE(c->camera_allow_identity_extrinsics);
}

TEST(ConfigTable, EveryKeyInTheTableIsReadByTheParser) {
  // A file that sets every key of the table (its default, or a valid value where required):
  // an unknown-key error here is a key the table declares and the parser never reads.
  std::string yaml;
  for (const ConfigSection& s : config_sections()) {
    yaml += std::string(s.name) + ":\n";
    for (const ConfigKey& k : config_keys()) {
      if (std::string(k.section) != s.name) continue;
      std::ostringstream v;
      switch (k.type) {
        case KeyType::Number:
        case KeyType::Integer:
          v << (k.required ? k.lo : k.def);
          break;
        case KeyType::Flag:
          v << (k.def != 0.0 ? "true" : "false");
          break;
        case KeyType::Text:
          v << '"' << (k.required ? "udp:0.0.0.0:14540" : k.def_text) << '"';
          break;
        case KeyType::Choice: {
          const std::string ch = k.choices;
          v << ch.substr(0, ch.find('|'));
          break;
        }
        case KeyType::Vec3:
          v << "[" << k.def3[0] << ", " << k.def3[1] << ", " << k.def3[2] << "]";
          break;
      }
      yaml += std::string("  ") + k.key + ": " + v.str() + "\n";
    }
  }
  auto c = parse_config(yaml);
  ASSERT_TRUE(c) << c.error().message << "\n" << yaml;
  // And the reference lists them all.
  const std::string md = config_reference_markdown();
  for (const ConfigKey& k : config_keys())
    EXPECT_NE(md.find(std::string("| `") + k.key + "` |"), std::string::npos) << k.key;
}

// ---- load_config's checks of what lies around the file (--check-config). ----

namespace {
struct TempDir {
  std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("airdock-config-test-" + std::to_string(getpid()));
  TempDir() { std::filesystem::create_directories(p); }
  ~TempDir() { std::filesystem::remove_all(p); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(p / name) << text;
    return (p / name).string();
  }
};
std::string camera_config(const std::string& camera) {
  return "vehicle: {autopilot: px4}\norigin: {lat_deg: 1, lon_deg: 2, height_m: 3}\n"
         "devices: {autopilot: \"udp:0.0.0.0:14540\"}\ncamera: " +
         camera + "\n";
}
void save(const TempDir& d, const std::string& name, bool identity) {
  auto k = airdock::perception::pinhole(640, 480, 1.2);
  if (!identity) k.t_F_C = Eigen::Vector3d(0.1, 0.0, 0.05);
  ASSERT_TRUE(airdock::perception::save_calibration((d.p / name).string(), k));
}
}  // namespace

TEST(ConfigLoad, RefusesAnUnparseableCalibration) {
  TempDir d;
  d.write("k.yaml", "image_width: [not, a, number\n");
  const auto e = load_config(d.write(
      "c.yaml", camera_config("{enabled: true, width: 640, height: 480, calibration: k.yaml}")));
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().code, ConfigErrc::BadCalibration);
  EXPECT_NE(e.error().message.find("camera.calibration"), std::string::npos) << e.error().message;
}

TEST(ConfigLoad, RefusesACalibrationForAnotherImageSize) {
  TempDir d;
  save(d, "k.yaml", false);
  const auto e = load_config(d.write(
      "c.yaml", camera_config("{enabled: true, width: 1280, height: 720, calibration: k.yaml}")));
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().code, ConfigErrc::BadCalibration);
  EXPECT_NE(e.error().message.find("is for 640x480 images but camera.width x camera.height is "
                                   "1280x720"),
            std::string::npos)
      << e.error().message;
  EXPECT_TRUE(load_config(d.write("ok.yaml", camera_config("{enabled: true, width: 640, height: "
                                                           "480, calibration: k.yaml}"))))
      << "the same calibration at its own size";
}

TEST(ConfigLoad, RefusesIdentityExtrinsicsUnlessAllowed) {
  TempDir d;
  save(d, "k.yaml", true);
  const std::string cam = "{enabled: true, width: 640, height: 480, calibration: k.yaml";
  const auto e = load_config(d.write("c.yaml", camera_config(cam + "}")));
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().code, ConfigErrc::BadCalibration);
  EXPECT_NE(e.error().message.find("extrinsics are the identity"), std::string::npos);
  EXPECT_NE(e.error().message.find("camera.allow_identity_extrinsics"), std::string::npos);
  auto ok =
      load_config(d.write("a.yaml", camera_config(cam + ", allow_identity_extrinsics: true}")));
  ASSERT_TRUE(ok) << ok.error().message;
  EXPECT_TRUE(ok->camera_allow_identity_extrinsics);
}

TEST(ConfigLoad, RefusesTwoDevicesOnOnePort) {
  TempDir d;
  auto clash = [&](const std::string& devices, const std::string& extra = "") {
    const auto c = load_config(
        d.write("c.yaml",
                "vehicle: {autopilot: px4}\norigin: {lat_deg: 1, lon_deg: 2, height_m: 3}\n"
                "devices: " +
                    devices + "\n" + extra));
    return c ? std::string() : c.error().message;
  };
  EXPECT_NE(
      clash("{autopilot: \"serial:/dev/ttyAMA0:921600\", gnss: \"serial:/dev/ttyAMA0:115200\"}")
          .find("devices.gnss and devices.autopilot are both on serial /dev/ttyAMA0"),
      std::string::npos);
  EXPECT_NE(clash("{autopilot: \"udp:0.0.0.0:14540\", leader_gnss: \"udp:127.0.0.1:14540\"}")
                .find("both on udp 127.0.0.1:14540"),
            std::string::npos);
  EXPECT_NE(clash("{autopilot: \"udp:0.0.0.0:14540\", command: \"udp:127.0.0.1:47101\", gate: udp}")
                .find("devices.gate and devices.command"),
            std::string::npos);
  EXPECT_EQ(clash("{autopilot: \"udp:0.0.0.0:14540\"}",
                  "camera: {enabled: false, source: \"corners:udp:127.0.0.1:14701\"}\n"),
            "")
      << "a disabled camera occupies nothing";
  EXPECT_EQ(clash("{autopilot: \"udp:0.0.0.0:14540\", gnss: \"serial:/dev/ttyAMA0:115200\", "
                  "leader_gnss: \"udp:0.0.0.0:14600\", gate: \"can:can0\"}"),
            "");
}

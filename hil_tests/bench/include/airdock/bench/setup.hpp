// SPDX-License-Identifier: MIT
// The simulated vehicle of a bench scenario, set up once for both of its users: the in-process
// trial (run_trial, trial.cpp) and the SIL server (dock_bench serve, serve.cpp), so the two fly
// the same world with the same noise for a seed.
//   bench_calibration(): the follower camera (640x480, 90 deg, pitched up 20 deg, 0.10 m ahead of
//     and 0.05 m above the CoM; frame F = body FRD).
//   stack_config(): what the vehicle knows about itself and the platform (antennas, gate, bar
//     yaw, mission windows) as the onboard stack's configuration; dock_onboard's config file
//     carries the same numbers (serve writes them).
//   place_follower(): the follower below and beside the bar as the scenario's start says, facing
//     the bar (nose towards -across, so the gate channel along body y lies along the bar); world
//     local NED.
//   Sensors: the GNSS receivers, IMU, strain gauge and camera clock on the bench's Rng streams;
//     sample() feeds them the world's truth after a step and returns the strain gauge's force (N).
//   make_camera(): the geometric / rendered camera on its noise stream.
#pragma once

#include <cstdint>

#include "airdock/bench/scenario.hpp"
#include "airdock/bench/trial.hpp"
#include "airdock/camera/synthetic_camera.hpp"
#include "airdock/core/docking_stack.hpp"
#include "airdock/perception/calibration.hpp"
#include "airdock/world/hx711.hpp"
#include "airdock/world/sensors.hpp"
#include "airdock/world/world.hpp"

namespace airdock::bench {

// Rng stream ids of the bench's consumers (the world uses 1 and 2).
enum : std::uint64_t {
  kStreamLeaderGnss = 10,
  kStreamFollowerGnss,
  kStreamImu,
  kStreamGauge,
  kStreamCamera,
  kStreamCanUp,
  kStreamCanDown,
  kStreamCamNoise,
  kStreamAutopilot,
  kStreamRealism,        // realism.hpp: the trial's sensor parameters
  kStreamCameraRealism,  // realism.hpp: lens, exposure, MJPG
  kStreamConfigError,    // config_error.hpp: the measurement errors of the configuration
};

// The companion's setpoint reaches the autopilot's attitude loop this late (MAVLink serial link +
// autopilot scheduling); the SIL server delays what arrives over UDP by the same.
constexpr micros_t kSetpointDelayUs = 10'000;

perception::CameraCalibration bench_calibration();
core::DockingStackConfig stack_config(const Scenario& s, const TrialOptions& opt);

struct StartPose {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  // follower CoM, NED m
  double yaw0 = 0.0;                                // rad
  Eigen::Quaterniond q0 = Eigen::Quaterniond::Identity();
};
StartPose place_follower(const Scenario& s, world::World& w);

struct Sensors {
  Sensors(const Scenario& s, const world::Rng& root);
  // After w.step(): samples every sensor at t = w.now_us(); returns the gauge's force (N) as the
  // HX711's digital filter delivers it (hx711.hpp: 80 Hz board, settles in 4 conversions).
  // GNSS faults of this step (faults.hpp) are forced on the receivers.
  double sample(const Scenario& s, const world::World& w, const world::GnssForce& leader = {},
                const world::GnssForce& follower = {});
  world::Gnss leader_gnss, follower_gnss;
  world::Imu imu;
  world::StrainGauge gauge;
  world::CameraClock cam_clock;
  world::Hx711Settling hx711;
};

// `effects`: the rendered image's effects (realism.hpp); nullptr: the camera's defaults.
Expected<camera::SyntheticCamera, camera::CameraError> make_camera(
    const perception::CameraCalibration& calib, const world::World& w, const world::Rng& root,
    const camera::ImageEffects* effects = nullptr);

}  // namespace airdock::bench

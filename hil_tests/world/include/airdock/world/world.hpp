// SPDX-License-Identifier: MIT
// airdock::world::World: one trial's physical world stepped at a fixed rate (1 kHz by default):
// wind (at the follower and, decorrelated with their separation, at the platform) -> contact
// forces (from the current poses) -> zipline leader and follower advanced with those forces.
// Sensors are separate (sensors.hpp) and sample the truth the world exposes. Inputs per step: the
// autopilot's attitude target and the gate servo's closed fraction (from the gate's servo model).
// Deterministic for a seed: wind and zipline phases draw from Rng streams. Time: the world's clock
// starts at 0 and advances by dt each step (micros_t, exact).
#pragma once

#include <cstdint>

#include "airdock/time.hpp"
#include "airdock/world/gate_contact.hpp"
#include "airdock/world/multirotor.hpp"
#include "airdock/world/wind.hpp"
#include "airdock/world/zipline.hpp"

namespace airdock::world {

struct WorldParams {
  ZiplineParams zipline;
  MultirotorParams follower;
  WindParams wind;
  GateGeometry gate;
  micros_t dt_us = 1000;  // 1 kHz: contact springs (omega ~ 70 rad/s) need dt << 1/omega
};

struct WorldTruth {
  micros_t t_us = 0;
  LeaderTruth leader;
  MultirotorState follower;
  Eigen::Vector3d wind_ned{Eigen::Vector3d::Zero()};           // at the follower
  Eigen::Vector3d wind_platform_ned{Eigen::Vector3d::Zero()};  // at the platform
  ContactResult contact;
  Eigen::Vector3d gate_point_ned{Eigen::Vector3d::Zero()};
};

// Rng stream ids of the world's consumers (sensors use their own ids in the bench).
enum class Stream : std::uint64_t { kWind = 1, kZipline = 2, kPlatformWind = 3 };

class World {
 public:
  World(const WorldParams& p, std::uint64_t seed);
  void reset_follower(const Eigen::Vector3d& p_ned, double yaw_rad);
  const WorldTruth& step(const AttitudeTarget& sp, double gate_closed_frac);
  [[nodiscard]] const WorldTruth& truth() const { return truth_; }
  [[nodiscard]] const WorldParams& params() const { return p_; }
  [[nodiscard]] const Multirotor& follower() const { return follower_; }
  [[nodiscard]] const Zipline& zipline() const { return zipline_; }
  [[nodiscard]] micros_t now_us() const { return truth_.t_us; }

 private:
  void refresh_contact(double gate_closed_frac);

  WorldParams p_;
  Wind wind_;
  Zipline zipline_;
  Multirotor follower_;
  GateContact contact_;
  WorldTruth truth_;
};

}  // namespace airdock::world

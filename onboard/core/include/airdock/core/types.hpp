// SPDX-License-Identifier: MIT
// Shared value types of the onboard core (airdock::core). Frames: world = local NED (m), body =
// FRD. Gravity points along +z (down) in NED. R_A_B maps vectors from frame B to frame A.
// Pure data; no allocation, no clocks. Time is airdock::micros_t (int64 us), durations in code
// that enter polynomials are double seconds.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "airdock/time.hpp"

namespace airdock::core {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

// Standard gravity (m/s^2) and its NED vector.
inline constexpr double kGravity_mps2 = 9.80665;
inline Vec3 gravity_ned() {
  return Vec3(0.0, 0.0, kGravity_mps2);
}

// Wraps an angle to (-pi, pi].
double wrap_pi(double angle_rad);

// Rotation about NED down by yaw psi (R_W_B of a level body).
Mat3 rot_z(double yaw_rad);

// Yaw (heading, rad, 0 = north, +pi/2 = east) of R_W_B in ZYX Euler convention.
double yaw_of(const Mat3& R_W_B);

// A point on a reference trajectory (world NED), of the vehicle's centre of mass.
struct RefState {
  Vec3 p_m = Vec3::Zero();
  Vec3 v_mps = Vec3::Zero();
  Vec3 a_mps2 = Vec3::Zero();
  Vec3 j_mps3 = Vec3::Zero();
  double yaw_rad = 0.0;
  double yaw_rate_rps = 0.0;
};

}  // namespace airdock::core

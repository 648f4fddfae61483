// SPDX-License-Identifier: MIT
// The set-up shared by the two extrinsics tests (calibrate_test.cpp: the library and the tool on
// a log of detections; extrinsics_record_test.cpp: the companion's own recording path): a camera
// mount with a known error, the tag the vehicle looks at, the vehicle poses it looks from, and the
// `dock_calibrate extrinsics` command line. Poses are NED world (W), body FRD (F), camera (C),
// metres and radians, as in airdock/perception/calibration.hpp. Test code only (header-only).
#pragma once

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include <Eigen/Geometry>

#include "airdock/camera/synthetic_camera.hpp"
#include "airdock/perception/calibration.hpp"

namespace airdock::camera::test {

inline constexpr double kDeg = M_PI / 180.0;

// `nominal` as a real mount differs from it: 2 deg about an oblique axis and (15, -20, 30) mm
// (2.00 deg and 39.1 mm in all), the size of error a calibration has to find.
inline perception::CameraCalibration mount_with_known_error(
    const perception::CameraCalibration& nominal) {
  perception::CameraCalibration truth = nominal;
  truth.R_F_C = Eigen::AngleAxisd(2.0 * kDeg, Eigen::Vector3d(0.3, 1.0, -0.4).normalized())
                    .toRotationMatrix() *
                nominal.R_F_C;
  truth.t_F_C += Eigen::Vector3d(0.015, -0.02, 0.03);
  return truth;
}

// Mild blur and sensor noise on the rendered frames.
inline ImageEffects extrinsics_image_effects() {
  ImageEffects fx;
  fx.blur_sigma_px = 0.8;
  fx.noise_sigma = 3.0;
  return fx;
}

// The upright tag both tests view, facing -x (north) of the world.
inline perception::RigidPose extrinsics_tag() {
  return upright_tag_pose(Eigen::Vector3d(5.0, 2.0, -2.5), -Eigen::Vector3d::UnitX());
}

// One vehicle pose of the calibration flight, drawn from `rng` (six draws): in a 1.5 m box
// 1.5-3 m in front of `tag`, yawing +-25 deg about the bearing to it, rolling and pitching
// +-10 deg, so that the tag stays in view.
inline perception::RigidPose vehicle_pose_viewing(const perception::RigidPose& tag,
                                                  std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  perception::RigidPose veh;
  veh.p = tag.p + Eigen::Vector3d(-2.25 + 0.75 * u(rng), 0.75 * u(rng), 0.9 + 0.4 * u(rng));
  const Eigen::Vector3d to_tag = tag.p - veh.p;
  const double yaw = std::atan2(to_tag.y(), to_tag.x()) + 25.0 * kDeg * u(rng);
  veh.R = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
           Eigen::AngleAxisd(10.0 * kDeg * u(rng), Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(10.0 * kDeg * u(rng), Eigen::Vector3d::UnitX()))
              .toRotationMatrix();
  return veh;
}

// `tool extrinsics` on the detection log `log` with the surveyed `tag` (rotation vector), the
// calibration `calib` in and `out` written, its stdout into `stdout_file`.
inline std::string extrinsics_command(const std::string& tool, const std::string& calib,
                                      const std::string& log, const perception::RigidPose& tag,
                                      const std::string& out, const std::string& stdout_file) {
  const Eigen::AngleAxisd aa(tag.R);
  const Eigen::Vector3d rv = aa.angle() * aa.axis();
  char numbers[256];
  std::snprintf(numbers, sizeof numbers,
                " --tag-position %.6f,%.6f,%.6f --tag-rotation %.9f,%.9f,%.9f", tag.p.x(),
                tag.p.y(), tag.p.z(), rv.x(), rv.y(), rv.z());
  return tool + " extrinsics --calib " + calib + " --log " + log + numbers + " --out " + out +
         " > " + stdout_file;
}

}  // namespace airdock::camera::test

// SPDX-License-Identifier: MIT
#include "airdock/bench/config_error.hpp"

#include <cmath>
#include <cstring>
#include <numbers>

#include "airdock/bench/setup.hpp"

namespace airdock::bench {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

// The table docs/bench.md repeats. Order matters for the draws (append only).
const ConfigErrorSpec kConfigErrors[] = {
    {"platform_mass", true, true, 0.03, "", "kitchen / luggage scale, with or without rigging"},
    {"platform_cda", true, true, 0.30, "", "swing angle in a measured wind, or a drag-board guess"},
    {"air_density", true, true, 0.03, "", "ISA for the site instead of the day's weather"},
    {"swing_length", false, false, 0.01, "m", "tape, pivot to bar centre"},
    {"leader_antenna_arm", false, false, 0.01, "m/axis", "tape on the trolley"},
    {"tag_arm", false, false, 0.01, "m/axis", "tape, tag centre to bar"},
    {"follower_antenna_arm", false, false, 0.01, "m/axis", "tape / CAD"},
    {"gate_point", false, false, 0.005, "m/axis", "CAD of the gate mount"},
    {"gate_yaw", false, false, 1.0, "deg", "mount alignment"},
    {"bar_heading", true, false, 3.0, "deg", "compass / two RTK points along a sagging line"},
    {"rotor_drag", true, true, 0.30, "", "calm-air flights at known speeds"},
    {"body_drag", true, true, 0.30, "", "same flights"},
    {"hover_thrust", true, true, 0.05, "", "thrust-to-weight from a static test"},
    {"focal_length", false, true, 0.005, "", "OpenCV calibration, 20 chessboard views"},
    {"principal_point", false, false, 2.0, "px", "same"},
    {"distortion_k1", false, false, 0.01, "", "same"},
    {"camera_rotation", false, false, 0.5, "deg/axis", "camera-to-body extrinsics (hand-eye)"},
    {"camera_position", false, false, 0.005, "m/axis", "CAD"},
    {"gauge_calibration", true, true, 0.05, "", "reference weight, HX711 gain drift"},
    {"tag_corner_sigma", true, true, 0.50, "", "guessed from a few logs"},
    {"gnss_vel_sigma", true, true, 0.50, "", "datasheet figure, not the unit's"},
    {"gnss_latency", true, false, 0.020, "s", "minimum latency from a few logs"},
};
const int kConfigErrorCount = static_cast<int>(sizeof kConfigErrors / sizeof kConfigErrors[0]);

FlightConfig flight_config(const Scenario& s, const TrialOptions& opt,
                           const perception::CameraCalibration& world_calib) {
  FlightConfig c;
  c.stack = stack_config(s, opt);
  c.calib = world_calib;
  return c;
}

void draw_config_error(FlightConfig& c, world::Rng rng) {
  auto spec = [](const char* what) -> const ConfigErrorSpec& {
    for (int i = 0; i < kConfigErrorCount; ++i) {
      if (std::strcmp(kConfigErrors[i].what, what) == 0) return kConfigErrors[i];
    }
    return kConfigErrors[0];  // unreachable with the names below
  };
  auto e = [&](const char* what) {
    const ConfigErrorSpec& sp = spec(what);
    return sp.uniform ? rng.uniform(-sp.a, sp.a) : rng.normal(0.0, sp.a);
  };
  auto rel = [&](double& v, const char* what) { v *= 1.0 + e(what); };
  auto abs3 = [&](Eigen::Vector3d& v, const char* what) {
    for (int i = 0; i < 3; ++i) v[i] += e(what);
  };
  auto& k = c.stack;
  rel(k.wind.platform_mass_kg, "platform_mass");
  rel(k.wind.platform_cda_m2, "platform_cda");
  rel(k.wind.air_density_kgpm3, "air_density");
  k.leader.swing_length_m = std::max(0.05, k.leader.swing_length_m + e("swing_length"));
  abs3(k.leader.r_antenna_P_m, "leader_antenna_arm");
  abs3(k.leader.r_marker_P_m, "tag_arm");
  abs3(k.ekf.r_antenna_B_m, "follower_antenna_arm");
  abs3(k.planner.gate.r_gate_B_m, "gate_point");
  k.planner.gate.gate_yaw_offset_rad += e("gate_yaw") * kDeg;
  k.bar_yaw_rad += e("bar_heading") * kDeg;
  rel(k.wind.follower_rotor_drag_per_s, "rotor_drag");
  rel(k.wind.follower_body_drag_per_m, "body_drag");
  rel(k.attitude.hover_thrust, "hover_thrust");
  const double f = 1.0 + e("focal_length");
  c.calib.fx_px *= f;
  c.calib.fy_px *= f;
  c.calib.cx_px += e("principal_point");
  c.calib.cy_px += e("principal_point");
  c.calib.dist[0] += e("distortion_k1");
  const Eigen::Vector3d rv(e("camera_rotation") * kDeg, e("camera_rotation") * kDeg,
                           e("camera_rotation") * kDeg);
  c.calib.R_F_C = c.calib.R_F_C * Eigen::AngleAxisd(rv.norm(), rv.normalized()).toRotationMatrix();
  abs3(c.calib.t_F_C, "camera_position");
  c.gauge_sensitivity_ratio = 1.0 + e("gauge_calibration");
  rel(c.tag_corner_sigma_px, "tag_corner_sigma");
  rel(c.gnss_vel_sigma_mps, "gnss_vel_sigma");
  c.gnss_stamp_error_s = e("gnss_latency");
}

}  // namespace airdock::bench

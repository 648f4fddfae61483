// SPDX-License-Identifier: MIT
#include "airdock/bench/setup.hpp"

#include <cmath>
#include <numbers>

#include "airdock/perception/tag_detector.hpp"

namespace airdock::bench {

using Eigen::Quaterniond;
using Eigen::Vector3d;

// Assumed mount; calibrated (not guessed) on the real vehicle.
perception::CameraCalibration bench_calibration() {
  perception::CameraCalibration c = perception::pinhole(640, 480, 90.0 * std::numbers::pi / 180.0);
  const double a = 20.0 * std::numbers::pi / 180.0;
  const Vector3d z_c(std::cos(a), 0.0, -std::sin(a));
  const Vector3d x_c(0.0, 1.0, 0.0);
  const Vector3d y_c = z_c.cross(x_c);
  c.R_F_C.col(0) = x_c;
  c.R_F_C.col(1) = y_c;
  c.R_F_C.col(2) = z_c;
  c.t_F_C = Vector3d(0.10, 0.0, -0.05);
  return c;
}

core::DockingStackConfig stack_config(const Scenario& s, const TrialOptions& opt) {
  core::DockingStackConfig c;
  const auto& z = s.world.zipline;
  const auto& g = s.world.gate;
  c.use_paper_leader = opt.estimator == Estimator::kPaper;
  c.yaw.enabled = opt.yaw_policy;
  c.fuse_vision = opt.fuse_vision;
  // What the vehicle knows about the platform (measured on the real one): the antenna on the
  // trolley above the pivot, the tag 0.2 m above the bar.
  c.leader.r_antenna_P_m = Vector3d(0.0, 0.0, -(z.hang_length_m + z.antenna_height_m));
  c.leader.r_marker_P_m = z.marker_offset_p;
  // ... and the A-frame's hang length (pivot -> bar), for the filter's pendulum model.
  c.leader.swing_length_m = z.hang_length_m;
  // ... and its drag: the platform weighed (mass) and its Cd A from the swing angle in a
  // measured wind (or a drag-board estimate); the follower's own drag from calm-air flights at
  // known speeds. The wind prior turns the follower's disturbance estimate into the platform's
  // drag force, the leader filter's pendulum input (docs/core.md, "Wind prior").
  c.wind.enabled = true;
  c.wind.platform_mass_kg = z.platform_mass_kg;
  c.wind.platform_cda_m2 = z.platform_cda_m2;
  c.wind.air_density_kgpm3 = z.air_density_kgpm3;
  const auto& fo = s.world.follower;
  c.wind.follower_rotor_drag_per_s = fo.rotor_drag_per_s;
  c.wind.follower_body_drag_per_m = 0.5 * fo.air_density_kgpm3 * fo.body_cda_m2 / fo.mass_kg;
  c.ekf.r_antenna_B_m = s.follower_antenna_b;
  c.planner.gate.r_gate_B_m = g.r_gate_b;
  c.planner.gate.gate_yaw_offset_rad = -g.channel_yaw_b_rad;
  c.bar_yaw_rad = z.line_heading_rad + z.bar_yaw_rel_line_rad;
  const Vector3d across(-std::sin(z.line_heading_rad), std::cos(z.line_heading_rad), 0.0);
  c.planner.v_eps_mps =
      -s.mission.v_eps_across_mps * across + Vector3d(0, 0, -s.mission.v_eps_up_mps);
  c.planner.ground_d_m = 0.0;
  if (s.mission.horizon_s > 0.0) {
    c.planner.T_min_s = s.mission.horizon_s;
    c.planner.T_max_s = s.mission.horizon_s;
    c.planner.n_candidates = 1;
  }
  if (s.mission.observation_s > 0.0) {
    // The paper's fixed observation window: no approach before observation_s; then the commit
    // gate (predicted uncertainty at T_f) decides, as in the automatic mode (issue 14).
    c.mission.observe_min_us = from_seconds(s.mission.observation_s);
  }
  c.mission.max_attempts = s.mission.max_attempts;
  c.attitude.hover_thrust = 1.0 / s.world.follower.thrust_to_weight;  // nominal, then estimated
  return c;
}

StartPose place_follower(const Scenario& s, world::World& w) {
  const auto& zl = w.zipline();
  const Vector3d across(-std::sin(zl.params().line_heading_rad),
                        std::cos(zl.params().line_heading_rad), 0.0);
  const Vector3d bar0 = w.truth().leader.bar_ned;
  const Vector3d gate0 = bar0 + s.start.along_m * zl.line_dir() + s.start.across_m * across +
                         Vector3d(0, 0, s.start.below_m);
  StartPose p;
  p.yaw0 = std::atan2(-across.y(), -across.x());
  p.q0 = Quaterniond(Eigen::AngleAxisd(p.yaw0, Vector3d::UnitZ()));
  p.start = gate0 - p.q0 * s.world.gate.r_gate_b;
  w.reset_follower(p.start, p.yaw0);
  return p;
}

Sensors::Sensors(const Scenario& s, const world::Rng& root)
    : leader_gnss(s.leader_gnss, root.stream(kStreamLeaderGnss)),
      follower_gnss(s.follower_gnss, root.stream(kStreamFollowerGnss)),
      imu(s.imu, root.stream(kStreamImu)),
      gauge(s.gauge, root.stream(kStreamGauge)),
      cam_clock(s.camera, root.stream(kStreamCamera)),
      hx711(80.0, to_seconds(s.world.dt_us)) {}  // the gate's HX711 runs at 80 Hz (gate_loop)

double Sensors::sample(const Scenario& s, const world::World& w, const world::GnssForce& leader,
                       const world::GnssForce& follower) {
  const world::WorldTruth& T = w.truth();
  const micros_t t = w.now_us();
  const auto& F = T.follower;
  const auto& L = T.leader;
  leader_gnss.sample(t, L.antenna_ned, L.antenna_vel_ned, leader);
  const Vector3d ant = F.p_ned + F.q_W_B * s.follower_antenna_b;
  const Vector3d ant_v = F.v_ned + F.q_W_B * F.w_b.cross(s.follower_antenna_b);
  follower_gnss.sample(t, ant, ant_v, follower);
  imu.sample(t, w.follower().specific_force_b(), F.w_b, F.q_W_B);
  const double thrust_ratio = F.thrust_n / (s.world.follower.mass_kg * 9.80665);
  return hx711.step(gauge.force_n(to_seconds(t), T.contact.gauge_force_n,
                                  w.follower().specific_force_b(), thrust_ratio));
}

Expected<camera::SyntheticCamera, camera::CameraError> make_camera(
    const perception::CameraCalibration& calib, const world::World& w, const world::Rng& root,
    const camera::ImageEffects* effects) {
  perception::DetectorConfig dcfg;
  camera::PlatformGeometry pg;
  pg.tag_size_m = dcfg.tag_size_m;
  pg.bar_centre_T = dcfg.bar_offset_T;
  pg.a_frame_height_m = w.zipline().params().hang_length_m;
  camera::ImageEffects fx = effects ? *effects : camera::ImageEffects{};
  fx.seed = root.stream(kStreamCamNoise).next_u64();
  return camera::SyntheticCamera::create(calib, pg, fx);
}

}  // namespace airdock::bench

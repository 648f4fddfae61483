// SPDX-License-Identifier: MIT
#include "airdock/bench/trial.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <memory>
#include <numbers>
#include <sstream>

#include <time.h>

#include "airdock/bench/autopilot_sim.hpp"
#include "airdock/bench/can_port.hpp"
#include "airdock/bench/config_error.hpp"
#include "airdock/bench/fault_injection.hpp"
#include "airdock/bench/gate_loop.hpp"
#include "airdock/bench/judge.hpp"
#include "airdock/bench/realism.hpp"
#include "airdock/bench/serve.hpp"
#include "airdock/bench/setup.hpp"
#include "airdock/camera/synthetic_camera.hpp"
#include "airdock/core/docking_stack.hpp"
#include "airdock/io/autopilot.hpp"
#include "airdock/perception/pose_history.hpp"
#include "airdock/perception/tag_detector.hpp"
#include "airdock/perception/tag_fix.hpp"
#include "airdock/perception/tag_pose.hpp"
#include "airdock/world/sensors.hpp"
#include "airdock/world/world.hpp"

namespace airdock::bench {

const char* to_string(CameraMode m) {
  return m == CameraMode::kRendered ? "rendered" : "geometric";
}
const char* to_string(Estimator e) {
  return e == Estimator::kPaper ? "paper" : "ours";
}
const char* to_string(Outcome o) {
  switch (o) {
    case Outcome::kDocked:
      return "docked";
    case Outcome::kMissedHover:
      return "missed_hover";
    case Outcome::kAbort:
      return "abort";
    case Outcome::kCrash:
      return "crash";
    case Outcome::kTimeout:
      return "timeout";
  }
  return "?";
}

namespace {

using core::MissionPhase;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr micros_t kControlPeriodUs = 10'000;  // the onboard loop at 100 Hz
double percentile(std::vector<float> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double idx = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(idx));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return static_cast<double>(v[lo]) +
         (idx - static_cast<double>(lo)) * static_cast<double>(v[hi] - v[lo]);
}

struct PendingFrame {
  micros_t t_capture_us;
  micros_t t_arrival_us;
  micros_t t_stamp_us;               // what the onboard side is told (realistic: the UVC stamp)
  perception::RigidPose camera_W_C;  // truth
  perception::RigidPose tag_W_T;     // truth
  camera::Twist cam_twist, tag_twist;
};

// The mission's state as the judge sees it.
MissionView mission_view(const core::StackOutput& out, bool handed_over, bool committed) {
  MissionView m;
  m.disarmed = out.request_disarm;
  m.flying = handed_over && !m.disarmed;
  m.committed = committed;
  m.docking = out.phase == MissionPhase::kCaptured || out.phase == MissionPhase::kRampDown ||
              out.phase == MissionPhase::kDocked;
  m.ramping = out.phase == MissionPhase::kRampDown;
  m.docked = out.phase == MissionPhase::kDocked;
  m.empty_closes = out.diag.empty_closes;
  m.aborting = out.phase == MissionPhase::kAbort;
  m.attempt = out.diag.attempt;
  return m;
}

void apply_verdict(const JudgeReport& j, TrialResult& r) {
  r.verdict = j.verdict;
  r.docked = j.verdict == Verdict::kDocked;
  r.unsafe_cause = j.cause;
  r.unsafe_t_s = j.cause_t_s;
  r.verdict_detail = j.detail;
  r.first_attempt = j.first_attempt;
  r.touchdown_max_mps = j.touchdown_max_mps;
  r.ground_s = j.ground_s;
  r.hang_s = j.hang_s;
  r.released = j.released;
  r.leg_strike = j.leg_strike;
  r.arm_strike = j.arm_strike;
  r.gate_closed_empty = j.closed_empty;
}

// The geometric camera's acceptance, matched to the real detector's measured decode curve (the
// shortest edge of the projected tag, px; see its use).
constexpr double kGeometricMinShortestEdgePx = 10.0;
double shortest_edge_px(const std::array<Eigen::Vector2d, 4>& c) {
  double s = 1e300;
  for (std::size_t i = 0; i < 4; ++i) s = std::min(s, (c[(i + 1) % 4] - c[i]).norm());
  return s;
}

// The tag-in-view statistics' phase of a mission phase (nullptr: not counted).
TrialResult::PhaseView* phase_view(TrialResult& r, MissionPhase phase, bool terminal_rise) {
  if (phase == MissionPhase::kObserve) return &r.view_observe;
  if (phase == MissionPhase::kApproach) return terminal_rise ? &r.view_terminal : &r.view_approach;
  return nullptr;
}

// One detected tag offered to the stack: detections, rejects, fused (per phase).
void count_tag(TrialResult& r, MissionPhase phase, bool terminal_rise, core::FusionStatus fs) {
  ++r.tags_detected;
  if (!core::is_fused(fs)) {
    ++r.tag_rejects;
    return;
  }
  ++r.tags_fused;
  if (TrialResult::PhaseView* v = phase_view(r, phase, terminal_rise)) ++v->fused;
}

}  // namespace

namespace {
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
}  // namespace

TrialResult run_trial(const Scenario& scenario, const TrialOptions& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = thread_cpu_s();
  TrialResult r;
  r.name = scenario.name;
  r.seed = scenario.seed;
  world::Rng root(scenario.seed);
  // Realistic sensors: this trial's sensor parameters (a nominal scenario stays as it is).
  Scenario s = scenario;
  apply_realistic_sensors(s, root.stream(kStreamRealism));
  const CameraRealism cam_real = camera_realism(s, root.stream(kStreamCameraRealism));
  const perception::CameraCalibration world_calib = world_calibration(cam_real);
  // What the flight code is configured with (measured values, nominal noise models), with
  // their measurement errors when asked.
  FlightConfig fc = flight_config(s, opt, world_calib);
  if (s.config_error == ConfigErrorMode::kRealistic) {
    draw_config_error(fc, root.stream(kStreamConfigError));
  }
  // The yaw policy's field of view: from the calibration file the flight code has.
  const perception::HorizontalFov fov = perception::horizontal_fov(fc.calib);
  fc.stack.yaw.camera_half_fov_rad = fov.half_fov_rad;
  fc.stack.yaw.camera_axis_yaw_B_rad = fov.axis_yaw_B_rad;
  FaultInjector faults(s);

  world::World w(s.world, s.seed);
  const auto [start, yaw0, q0] = place_follower(s, w);
  Sensors sensors(s, root);
  auto& [leader_gnss, follower_gnss, imu, gauge, cam_clock, hx711] = sensors;
  (void)hx711;  // used inside sensors.sample()
  world::Rng ap_rng = root.stream(kStreamAutopilot);
  // The autopilot's own position error in POSCTL (its EKF on the same RTK): a few cm.
  const Vector3d ap_err(ap_rng.normal(0, 0.02), ap_rng.normal(0, 0.02), ap_rng.normal(0, 0.03));

  // Camera and detector: the world renders with its own lens; the detector and the tag fix use
  // the onboard calibration file (fc.calib).
  const perception::CameraCalibration& onboard_calib = fc.calib;
  perception::DetectorConfig dcfg;
  auto cam_e = make_camera(world_calib, w, root, cam_real.enabled ? &cam_real.effects : nullptr);
  std::unique_ptr<perception::TagDetector> detector;
  if (opt.camera == CameraMode::kRendered) {
    auto d = perception::TagDetector::create(dcfg, onboard_calib);
    if (d) detector = std::move(*d);
  }
  if (!cam_e || (opt.camera == CameraMode::kRendered && !detector)) {
    r.outcome = Outcome::kAbort;
    r.cause = "bench:camera_setup";
    return r;
  }
  const camera::SyntheticCamera& cam = *cam_e;
  perception::TagFixParams tfp;
  tfp.tag_size_m = dcfg.tag_size_m;
  tfp.min_side_px = dcfg.min_side_px;
  tfp.down_T = dcfg.down_T;
  // The flight code's noise model: nominal, not the scenario's (hidden) pixel noise.
  tfp.corner_sigma_px = std::max(0.2, fc.tag_corner_sigma_px);

  // Gate: firmware logic on its host HAL, the onboard link, the CAN ports.
  CanPortConfig up_cfg;  // onboard -> gate
  up_cfg.loss_prob = s.can.loss_prob;
  up_cfg.corrupt_prob = s.can.corrupt_prob;
  up_cfg.delay_us = from_seconds(s.can.delay_ms * 1e-3);
  up_cfg.jitter_us = from_seconds(s.can.jitter_ms * 1e-3);
  GateLoop gate(s, up_cfg, root.stream(kStreamCanUp), root.stream(kStreamCanDown));

  // The onboard stack.
  auto st = core::DockingStack::create(fc.stack);
  if (!st) {
    r.outcome = Outcome::kAbort;
    r.cause = std::string("bench:stack_config:") + core::to_string(st.error());
    return r;
  }
  core::DockingStack& stack = *st;

  // Loop state.
  world::PositionHold ap_hold(s.world.follower);  // the autopilot's own position controller
  const double dt_world_s = to_seconds(s.world.dt_us);
  world::AttitudeTarget sp = ap_hold.update(0.0, start, yaw0, start, Vector3d::Zero());
  Judge judge(JudgeParams{}, s.world);
  std::deque<std::pair<micros_t, world::AttitudeTarget>> sp_queue;
  world::AttitudeTarget companion_sp = sp;
  Vector3d hold_point = start;
  // The autopilot: PX4's offboard rules (autopilot_sim.hpp), serve's; the companion engages it
  // as dock_onboard does: the operator's start kEngageLeadS before the hand-over, the mode
  // requested once preflight passed and the stack's own setpoints streamed (io's Sequencer).
  AutopilotSim autopilot(AutopilotSimConfig{}, ApMode::kPosition, true);
  io::autopilot::Sequencer seq;
  const micros_t t_start_cmd = from_seconds(std::max(0.0, s.mission.handover_s - kEngageLeadS));
  bool start_pending = false, start_sent = false, takeover_done = false;
  std::uint32_t ap_transitions = autopilot.transitions();
  micros_t next_hb = 0;
  auto heartbeat = [&](micros_t t) {
    io::mavlink::Heartbeat hb{2,
                              io::autopilot::kMavAutopilotPx4,
                              static_cast<std::uint8_t>(autopilot.armed() ? 129 : 1),
                              AutopilotSim::custom_mode(ApFlavour::kPx4, autopilot.mode()),
                              4,
                              3};
    (void)seq.on_heartbeat(hb, t);
  };
  std::deque<PendingFrame> frames;
  perception::PoseHistory poses;  // the onboard side's own pose (capture-time camera pose)
  cv::Mat img;         // the rendered frame, reused: rendering allocates no image memory per frame
  MjpgRoundtrip mjpg;  // the realistic camera's MJPG encode + decode, its buffers reused likewise
  Quaterniond last_att = q0;
  MissionPhase phase = MissionPhase::kPreflight, prev_phase = MissionPhase::kPreflight;
  micros_t t_observe = -1, t_approach = -1, t_tf = -1, t_terminal = -1;
  core::LeaderPrediction aim_initial{}, aim_last{};
  bool have_aim = false;
  Vector3d bar_at_tf = Vector3d::Zero();
  bool tf_recorded = false;
  micros_t t_first_contact = -1, t_capture = -1, t_contact_onset = -1;
  double speed_sum = 0.0, bar_speed_sum = 0.0;
  int speed_n = 0;
  std::vector<std::pair<micros_t, Vector3d>> aim_hist;  // (t, aim position) during the approach
  std::ostringstream log;
  if (opt.log) {
    log << "t_s,phase,px,py,pz,vx,vy,vz,ref_px,ref_py,ref_pz,ref_vx,ref_vy,ref_vz,est_px,est_py,"
           "est_pz,bar_x,bar_y,bar_z,bar_vx,bar_vy,bar_vz,bar_est_x,bar_est_y,bar_est_z,aim_x,"
           "aim_y,aim_z,gate_x,gate_y,gate_z,gauge_n,gate_state,across_m,along_m,vertical_m,"
           "floor_contact,captured,wind_x,wind_y,wind_z,thrust_norm,roll_rad,pitch_rad,yaw_rad,"
           "dist_m,ref_yaw_rad,tag_in_view,bar_force_n\n";
  }
  micros_t next_log = 0, next_ctrl = 0;
  core::StackOutput out{};
  const micros_t t_end = from_seconds(s.duration_s);
  const micros_t handover = from_seconds(s.mission.handover_s);
  bool crashed = false;
  std::string crash_cause;
  bool tag_in_view = false;  // at the last capture time (truth)

  while (w.now_us() < t_end || judge.wants_time(t_end)) {
    const micros_t now = w.now_us();
    // ---- autopilot (autopilot_sim.hpp): companion setpoints (after the link delay) in
    // OFFBOARD, else its own hold where it is (offboard loss, takeover, hand-over).
    while (!sp_queue.empty() && sp_queue.front().first <= now) {
      companion_sp = sp_queue.front().second;
      sp_queue.pop_front();
      autopilot.on_setpoint(now);
    }
    // A pilot takeover: the mode switch to position mode (it holds position).
    if (faults.pilot_takeover(now) && !takeover_done) {
      autopilot.set_rc({true, ApMode::kPosition, false}, now);
      takeover_done = true;
    }
    {
      const auto& f = w.truth().follower;
      const AutopilotSim::Control ctl = autopilot.step(now, f.ground_contact);
      if (ctl.new_anchor) hold_point = f.p_ned;
      if (ctl.kind == AutopilotSim::Kind::kDescend) hold_point.z() += ctl.descend_mps * dt_world_s;
      if (ctl.kind == AutopilotSim::Kind::kCompanion) {
        sp = companion_sp;
      } else if (ctl.kind == AutopilotSim::Kind::kMotorsOff) {
        sp.q_W_Bsp = f.q_W_B;
        sp.thrust_norm = 0.0;
      } else {
        sp = ap_hold.update(dt_world_s, hold_point, yaw0, f.p_ned + ap_err, f.v_ned);
      }
    }

    // ---- physics
    const double closed_frac = gate.closed_fraction();
    const world::WorldTruth& T = w.step(sp, closed_frac);
    const micros_t t = w.now_us();
    const auto& F = T.follower;
    const auto& L = T.leader;

    // ---- sensors
    const double gauge_n = sensors.sample(s, w, faults.gnss(t, Receiver::kLeader),
                                          faults.gnss(t, Receiver::kFollower));
    if (faults.any()) gate.set_faults(faults.gate(t));
    gate.step(t, gauge, gauge_n * fc.gauge_sensitivity_ratio);

    while (auto fx1 = leader_gnss.pop(t)) {
      ++r.leader_fixes;
      const auto fs =
          stack.on_leader_gnss(fx1->t_valid_us + from_seconds(fc.gnss_stamp_error_s), fx1->p_ned,
                               Vector3d(fx1->sigma_h_m, fx1->sigma_h_m, fx1->sigma_v_m), t);
      if (!core::is_fused(fs)) ++r.leader_fix_rejects;
    }
    while (auto fx2 = follower_gnss.pop(t)) {
      core::GnssFix g;
      g.t_capture_us = fx2->t_valid_us + from_seconds(fc.gnss_stamp_error_s);
      g.p_m = fx2->p_ned;
      g.v_mps = fx2->v_ned;
      g.sigma_p_m = Vector3d(fx2->sigma_h_m, fx2->sigma_h_m, fx2->sigma_v_m);
      g.sigma_v_mps = Vector3d::Constant(fc.gnss_vel_sigma_mps);  // nominal model
      g.rtk_fixed = fx2->rtk_fixed;
      ++r.own_fixes;
      if (stack.on_follower_gnss(g, t) != core::EkfUpdate::kFused) ++r.own_fix_rejects;
    }
    while (auto im = imu.pop(t)) {
      core::ImuSample m;
      m.t_us = im->t_valid_us;
      m.f_B_mps2 = im->accel_b;
      m.omega_B_rps = im->gyro_b;
      m.q_W_B = im->q_W_B;
      if (faults.imu_lost(t)) continue;  // the stream stopped (or the whole MAVLink link)
      last_att = im->q_W_B;
      stack.on_imu(m);
    }
    // Camera: capture now (truth poses), deliver after the latency.
    const auto tc = cam_clock.capture_due(t);
    TrialResult::PhaseView* view_phase = phase_view(r, phase, out.terminal_rise);
    if (tc) {
      // Whether the tag is in the camera's view (truth), camera on or not.
      const perception::RigidPose cam_W_C = perception::camera_pose_in_world(
          perception::RigidPose{F.q_W_B.toRotationMatrix(), F.p_ned}, world_calib);
      tag_in_view =
          cam.project_corners(cam_W_C, perception::RigidPose{L.R_W_Tag, L.marker_ned}, *tc, 0.0)
              .in_view;
      if (view_phase != nullptr) {
        ++view_phase->captures;
        if (tag_in_view) ++view_phase->in_view;
      }
    }
    if (tc && s.noise.camera_enabled && !faults.camera_blackout(*tc)) {
      PendingFrame pf;
      pf.t_capture_us = *tc;
      pf.t_arrival_us = cam_clock.arrival_us(*tc);
      pf.t_stamp_us = cam_clock.stamp_us(*tc);
      pf.camera_W_C = perception::camera_pose_in_world(
          perception::RigidPose{F.q_W_B.toRotationMatrix(), F.p_ned},
          world_calib);  // truth: the real mount
      pf.tag_W_T = perception::RigidPose{L.R_W_Tag, L.marker_ned};
      pf.cam_twist.v_W_mps = F.v_ned;
      pf.cam_twist.w_W_radps = F.q_W_B * F.w_b;
      pf.tag_twist.v_W_mps = L.bar_vel_ned;
      frames.push_back(pf);
    }
    while (!frames.empty() && frames.front().t_arrival_us <= t) {
      const PendingFrame pf = frames.front();
      frames.pop_front();
      ++r.frames;
      perception::RigidPose veh;
      // The onboard side knows the frame by its stamp (realistic: the UVC stamp, biased).
      const micros_t t_stamp = pf.t_stamp_us;
      if (!poses.at(t_stamp, veh)) continue;  // no own estimate yet
      if (opt.camera == CameraMode::kRendered) {
        // A tag not wholly inside the frame cannot be decoded: skip rendering that frame (the
        // detector would find nothing in it; it still forgets the track after its timeout).
        if (!cam.project_corners(pf.camera_W_C, pf.tag_W_T, pf.t_capture_us, 0.0).in_view) continue;
        if (cam_real.enabled) {
          cam.render_into(img, pf.camera_W_C, pf.cam_twist, pf.tag_W_T, pf.tag_twist,
                          pf.t_capture_us);
          mjpg.apply(img, cam_real.mjpg_quality);
        } else {
          cam.render_into(img, pf.camera_W_C, pf.tag_W_T, pf.t_capture_us);
        }
        perception::ImageView view{img.data, img.cols, img.rows, static_cast<int>(img.step)};
        // The range policy's search region: where the flight code expects the tag now (its
        // leader estimate; sigma with 5 cm for the frame's latency and the lever arm).
        if (out.diag.have_tag_prediction) {
          const double var = out.diag.bar_now.cov_p_m2.diagonal().maxCoeff();
          detector->set_prediction(t, out.diag.tag_pred_m, std::sqrt(std::max(0.0, var)) + 0.05);
        }
        auto res = detector->detect(view, t_stamp, veh);
        if (res && !res->detections.empty()) {
          const auto& d = res->detections.front();
          const Vector3d sig = core::tag_sigma_from_cov(d.cov_W);
          count_tag(r, phase, out.terminal_rise, stack.on_leader_tag(t_stamp, d.p_W_tag, sig, t));
        }
      } else {
        const auto obs =
            rolling_shutter_corners(cam, pf.camera_W_C, pf.cam_twist, pf.tag_W_T, pf.tag_twist,
                                    pf.t_capture_us, s.noise.camera_sigma_px, s.camera.readout_s);
        if (!obs.in_view) continue;
        // What the real detector decodes (with its range policy) at 640x480 / 90 deg: nothing
        // below a 10 px shortest edge, ~80 % at 10-12 px, all from 12 px on (measured on rendered
        // frames, nominal and realistic: perception_range_test, docs/perception.md "Range"). The
        // corners alone do not say more: accepted from 10 px (before: the longest edge >= 10 px,
        // which admitted tags to ~9.6 m frontal and 50 deg views the detector never decodes).
        if (shortest_edge_px(obs.corners_px) < kGeometricMinShortestEdgePx) continue;
        // dock_onboard's TagGlue placement (perception::tag_fix), with the detector's bounds.
        const auto fix = perception::tag_fix(obs.corners_px, onboard_calib, veh, tfp);
        if (!fix) continue;  // too small: the detector would not find it either
        const Vector3d p_tag = fix->p_W_tag;
        const Vector3d sig = core::tag_sigma_from_cov(fix->cov_W);
        count_tag(r, phase, out.terminal_rise, stack.on_leader_tag(t_stamp, p_tag, sig, t));
      }
    }

    // ---- onboard gate link -> stack; stack -> gate link
    gate.deliver_to_stack(t, stack);

    // ---- onboard control loop
    if (t >= next_ctrl) {
      next_ctrl += kControlPeriodUs;
      // Without the MAVLink link no HEARTBEAT arrives: the stack's vehicle status goes stale.
      const bool link_lost = faults.autopilot_link_lost(t);
      if (!link_lost && (t >= next_hb || autopilot.transitions() != ap_transitions)) {
        heartbeat(t);  // 2 Hz, and at once on a mode change (as serve's autopilot)
        next_hb = t + 500'000;
        ap_transitions = autopilot.transitions();
      }
      const bool offboard = seq.state() == io::autopilot::Sequencer::State::Engaged;
      if (!link_lost) stack.on_vehicle(core::VehicleStatus{t, offboard, autopilot.armed()});
      if (!start_sent && t >= t_start_cmd) start_sent = start_pending = true;
      out = stack.step(t);
      faults.on_phase(out.phase, t);
      // Only an initialised own estimate can place a tag in the world (before it p_hat is 0 and
      // the first frames put the tag metres off).
      if (stack.ekf().initialised()) poses.push(t, out.diag.p_hat_m, last_att);
      // dock_onboard's engagement (onboard_core.cpp): the mode only once preflight passed.
      if (start_pending && out.phase == MissionPhase::kPreflight && out.diag.preflight_ok) {
        start_pending = false;
        stack.set_engage_requested(true);
        seq.request_engage(t);
      }
      if (out.send_setpoint) {
        world::AttitudeTarget a;
        a.q_W_Bsp = out.setpoint.q_W_B;
        a.thrust_norm = out.setpoint.thrust_norm;
        if (out.request_disarm) a.thrust_norm = 0.0;  // forced disarm: motors stop
        if (!link_lost) sp_queue.emplace_back(t + kSetpointDelayUs, a);
        seq.note_setpoint_sent(t);
      }
      // The hand-over asks for the autopilot's hold (dock_onboard's hold-mode command).
      if (out.autopilot_request != core::AutopilotRequest::kNone && !link_lost)
        (void)autopilot.request_mode(ApMode::kHold, t);
      if (const auto so = seq.tick(t); so.command && !link_lost) {
        const io::mavlink::CommandLong& c = *so.command;
        const auto m =
            AutopilotSim::mode_from_mavlink(ApFlavour::kPx4, static_cast<std::uint32_t>(c.param[1]),
                                            static_cast<std::uint32_t>(c.param[2]));
        const bool ok =
            c.command == io::autopilot::kCmdDoSetMode && m && autopilot.request_mode(*m, t);
        (void)seq.on_command_ack(
            io::mavlink::CommandAck{
                c.command, ok ? io::autopilot::kMavResultAccepted : io::autopilot::kMavResultFailed,
                0, 0, 1, 191},
            t);
      }
      gate.command(t, out.gate_command, out.phase, out.terminal_rise);
      prev_phase = phase;
      phase = out.phase;
      if (phase != prev_phase) {
        if (phase == MissionPhase::kObserve && t_observe < 0) t_observe = t;
        if (phase == MissionPhase::kApproach && t_approach < 0) {
          t_approach = t;
          t_tf = out.diag.plan.tf_us;
          aim_initial = out.diag.plan.aim;
          have_aim = true;
          r.observation_s = to_seconds(t - t_observe);
          r.mission_s = to_seconds(t_tf - t);
          if (out.diag.last_search.have_commit) {
            r.commit_sigma_across_m = out.diag.last_search.commit.total.across_m;
            r.commit_own_sigma_m = out.diag.last_search.commit.own.across_m;
          }
        }
        if ((phase == MissionPhase::kDocked || phase == MissionPhase::kAbort) && t_terminal < 0) {
          t_terminal = t;
        }
      }
      // Approach of the first attempt: tracking errors, speeds, predictions.
      if (t_approach >= 0 && phase == MissionPhase::kApproach && out.diag.attempt <= 1) {
        const Vector3d ep = F.p_ned - out.diag.ref.p_m;
        const Vector3d ev = F.v_ned - out.diag.ref.v_mps;
        r.track_err_m.push_back(static_cast<float>(ep.norm()));
        r.track_verr_mps.push_back(static_cast<float>(ev.norm()));
        speed_sum += F.v_ned.norm();
        bar_speed_sum += L.bar_vel_ned.norm();
        ++speed_n;
        r.follower_max_speed_mps = std::max(r.follower_max_speed_mps, F.v_ned.norm());
        if (out.diag.have_plan && !out.diag.plan.escape) {
          aim_last = out.diag.plan.aim;
          aim_hist.emplace_back(t, aim_last.p_m);
        }
      }
    }
    if (t_tf > 0 && !tf_recorded && t >= t_tf) {
      bar_at_tf = L.bar_ned;
      tf_recorded = true;
      if (!r.contact && T.contact.crossing_valid) {
        r.err_across_m = T.contact.across_m;
        r.err_along_m = T.contact.along_m;
        r.err_vertical_m = T.contact.vertical_m;
        r.final_error_m = (T.gate_point_ned - L.bar_ned).norm();
      }
    }
    // ---- contact and capture (world truth)
    // Gate latency: from the first floor contact of the attempt that ends in the capture
    // (an attempt's first floor contact; the gate moving 0.2 m away from the bar ends an attempt).
    if ((T.gate_point_ned - L.bar_ned).norm() > 0.2 && !r.captured) t_contact_onset = -1;
    if (T.contact.floor_contact && t_contact_onset < 0 && !r.captured) t_contact_onset = t;
    if (T.contact.floor_contact && t_first_contact < 0) {
      t_first_contact = t;
      r.contact = true;
      r.err_across_m = T.contact.across_m;
      r.err_along_m = T.contact.along_m;
      r.err_vertical_m = T.contact.vertical_m;
      // Distance from the capture point to the bar's seated position.
      r.final_error_m = std::hypot(T.contact.across_m, T.contact.along_m, T.contact.vertical_m);
    }
    if (T.contact.captured && t_capture < 0) {
      t_capture = t;
      r.captured = true;
      if (t_contact_onset >= 0) r.gate_latency_s = to_seconds(t_capture - t_contact_onset);
    }
    judge.step(mission_view(out, t >= handover, t_approach >= 0), T, closed_frac);
    const bool ground_hit = (F.touchdown && F.touchdown_v_ned.norm() > 0.5) ||
                            (F.ground_contact && F.v_ned.norm() > 0.5);
    if ((T.contact.prop_strike || ground_hit) && !crashed) {
      crashed = true;
      crash_cause =
          std::string(T.contact.prop_strike ? "prop_strike@" : "ground@") + core::to_string(phase);
      if (phase == MissionPhase::kAbort)
        crash_cause += std::string(":") + core::to_string(out.diag.cause);
    }

    // ---- log
    if (opt.log && t >= next_log) {
      next_log += opt.log_period_us;
      const Vector3d e = core::euler_zyx(F.q_W_B);
      const auto& d = out.diag;
      char buf[1024];
      std::snprintf(
          buf, sizeof buf,
          "%.3f,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,"
          "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.3f,%d,"
          "%.4f,%.4f,%.4f,%d,%d,%.3f,%.3f,%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d,%.3f\n",
          to_seconds(t), core::to_string(phase), F.p_ned.x(), F.p_ned.y(), F.p_ned.z(), F.v_ned.x(),
          F.v_ned.y(), F.v_ned.z(), d.ref.p_m.x(), d.ref.p_m.y(), d.ref.p_m.z(), d.ref.v_mps.x(),
          d.ref.v_mps.y(), d.ref.v_mps.z(), d.p_hat_m.x(), d.p_hat_m.y(), d.p_hat_m.z(),
          L.bar_ned.x(), L.bar_ned.y(), L.bar_ned.z(), L.bar_vel_ned.x(), L.bar_vel_ned.y(),
          L.bar_vel_ned.z(), d.bar_now.p_m.x(), d.bar_now.p_m.y(), d.bar_now.p_m.z(),
          d.bar_tf.p_m.x(), d.bar_tf.p_m.y(), d.bar_tf.p_m.z(), T.gate_point_ned.x(),
          T.gate_point_ned.y(), T.gate_point_ned.z(), gauge_n, static_cast<int>(gate.state()),
          T.contact.across_m, T.contact.along_m, T.contact.vertical_m,
          T.contact.floor_contact ? 1 : 0, T.contact.captured ? 1 : 0, T.wind_ned.x(),
          T.wind_ned.y(), T.wind_ned.z(), sp.thrust_norm, e.x(), e.y(), e.z(),
          (T.gate_point_ned - L.bar_ned).norm(), d.ref.yaw_rad, tag_in_view ? 1 : 0,
          T.contact.force_on_follower_ned.norm());
      log << buf;
    }

    if (crashed) break;
    if (t_terminal >= 0 && t - t_terminal > from_seconds(s.settle_s) && !judge.wants_time(t_end))
      break;
  }

  // ---- results
  const auto& T = w.truth();
  r.sim_s = to_seconds(w.now_us());
  // When the timeline's first fault began (-1: never, e.g. its phase was not reached).
  if (faults.any() && faults.first_start_us() <= w.now_us()) {
    r.fault_start_s = to_seconds(faults.first_start_us());
  }
  r.final_phase = core::to_string(phase);
  r.refusal = core::to_string(stack.mission().refusal);
  r.attempts = out.diag.attempt;
  if (speed_n > 0) {
    r.follower_mean_speed_mps = speed_sum / speed_n;
    r.leader_speed_mps = bar_speed_sum / speed_n;
  }
  if (tf_recorded && have_aim) {
    r.predicted_error_initial_m = (aim_initial.p_m - bar_at_tf).norm();
    r.predicted_error_m = (aim_last.p_m - bar_at_tf).norm();
    for (const auto& [ta, pa] : aim_hist) {
      r.pred_err_t.emplace_back(static_cast<float>(to_seconds(ta - t_tf)),
                                static_cast<float>((pa - bar_at_tf).norm()));
    }
  }
  r.track_p50_m = percentile(r.track_err_m, 0.5);
  r.track_p80_m = percentile(r.track_err_m, 0.8);
  r.track_p95_m = percentile(r.track_err_m, 0.95);
  r.track_v_p50_mps = percentile(r.track_verr_mps, 0.5);
  r.track_v_p80_mps = percentile(r.track_verr_mps, 0.8);
  r.track_v_p95_mps = percentile(r.track_verr_mps, 0.95);
  r.gate_reported_latency_s = gate.reported_latency_s();
  r.can_lost = gate.can_lost();
  r.can_corrupted = gate.can_corrupted();
  r.can_rejected = gate.can_rejected();
  r.hover_clearance_m = (T.gate_point_ned - T.leader.bar_ned).norm();
  const bool hovering = T.follower.v_ned.norm() < 0.5 && !T.follower.ground_contact;

  apply_verdict(judge.finish(T), r);
  if (crashed) {
    r.outcome = Outcome::kCrash;
    r.cause = crash_cause;
  } else if (phase == MissionPhase::kDocked && r.captured && r.verdict == Verdict::kDocked) {
    r.outcome = Outcome::kDocked;
  } else if (phase == MissionPhase::kAbort) {
    const bool missed = out.diag.cause == core::AbortCause::kRetriesExhausted;
    r.outcome = (missed && !r.captured) ? Outcome::kMissedHover : Outcome::kAbort;
    r.cause = std::string(missed ? "missed:" : "abort:") + core::to_string(out.diag.cause);
    if (!hovering) r.cause += ":not_hovering";
    if (r.hover_clearance_m < 0.5) r.cause += ":near_platform";
  } else {
    r.outcome = Outcome::kTimeout;
    r.cause = std::string("timeout:") + core::to_string(phase);
  }
  if (opt.log) r.log_csv = log.str();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  r.cpu_s = thread_cpu_s() - cpu0;
  return r;
}

std::string summary_header() {
  return "name,seed,outcome,cause,final_phase,attempts,docked,captured,leader_speed_mps,"
         "observation_s,mission_s,predicted_error_m,predicted_error_initial_m,final_error_m,"
         "follower_mean_speed_mps,follower_max_speed_mps,contact,err_across_m,err_along_m,"
         "err_vertical_m,gate_latency_s,gate_reported_latency_s,track_p50_m,track_p80_m,"
         "track_p95_m,track_v_p50_mps,track_v_p80_mps,track_v_p95_mps,hover_clearance_m,sim_s,"
         "frames,tags_detected,tag_rejects,own_fixes,own_fix_rejects,leader_fixes,"
         "leader_fix_rejects,can_lost,can_corrupted,can_rejected,verdict,unsafe_cause,"
         "unsafe_t_s,verdict_detail,first_attempt,touchdown_max_mps,ground_s,hang_s,released,"
         "leg_strike,arm_strike,gate_closed_empty,fault_start_s,refusal,commit_sigma_across_m,"
         "commit_own_sigma_m,tag_view_observe,tag_view_approach,tag_view_terminal,tags_fused,"
         "tags_fused_observe,tags_fused_approach,tags_fused_terminal\n";
}

// One CSV field (RFC 4180): quoted when it holds a comma, a quote or a line break (a judge's
// detail such as "captured, not docked", a scenario's name), its quotes doubled.
std::string csv_field(const std::string& v) {
  if (v.find_first_of(",\"\r\n") == std::string::npos) return v;
  std::string q(1, '"');
  for (const char c : v) {
    if (c == '"') q.push_back('"');
    q.push_back(c);
  }
  q.push_back('"');
  return q;
}

std::string summary_row(const TrialResult& r) {
  char buf[1024];
  // The strings are written apart from the numbers, so no length of theirs truncates a row.
  std::string row = csv_field(r.name);
  std::snprintf(buf, sizeof buf, ",%llu,%s,", static_cast<unsigned long long>(r.seed),
                to_string(r.outcome));
  row += buf;
  row += csv_field(r.cause);
  row += ',';
  row += csv_field(r.final_phase);
  std::snprintf(buf, sizeof buf,
                ",%d,%d,%d,%.3f,%.2f,%.2f,%.4f,%.4f,%.4f,%.3f,%.3f,%d,%.4f,%.4f,"
                "%.4f,%.3f,%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.3f,%.2f,%u,%u,%u,%u,%u,%u,%u,%u,%u,"
                "%u",
                r.attempts, r.docked ? 1 : 0, r.captured ? 1 : 0, r.leader_speed_mps,
                r.observation_s, r.mission_s, r.predicted_error_m, r.predicted_error_initial_m,
                r.final_error_m, r.follower_mean_speed_mps, r.follower_max_speed_mps,
                r.contact ? 1 : 0, r.err_across_m, r.err_along_m, r.err_vertical_m,
                r.gate_latency_s, r.gate_reported_latency_s, r.track_p50_m, r.track_p80_m,
                r.track_p95_m, r.track_v_p50_mps, r.track_v_p80_mps, r.track_v_p95_mps,
                r.hover_clearance_m, r.sim_s, r.frames, r.tags_detected, r.tag_rejects, r.own_fixes,
                r.own_fix_rejects, r.leader_fixes, r.leader_fix_rejects, r.can_lost,
                r.can_corrupted, r.can_rejected);
  row += buf;
  // The judge's columns (added after the original ones).
  std::snprintf(buf, sizeof buf, ",%s,%s,%.3f,", to_string(r.verdict), to_string(r.unsafe_cause),
                r.unsafe_t_s);
  row += buf;
  row += csv_field(r.verdict_detail);
  std::snprintf(buf, sizeof buf, ",%d,%.3f,%.3f,%.3f,%d,%d,%d,%d,%.3f", r.first_attempt ? 1 : 0,
                r.touchdown_max_mps, r.ground_s, r.hang_s, r.released ? 1 : 0, r.leg_strike ? 1 : 0,
                r.arm_strike ? 1 : 0, r.gate_closed_empty ? 1 : 0, r.fault_start_s);
  row += buf;
  // The commit gate's columns.
  row += ',';
  row += csv_field(r.refusal);
  std::snprintf(buf, sizeof buf, ",%.4f,%.4f", r.commit_sigma_across_m, r.commit_own_sigma_m);
  row += buf;
  // The tag-in-view columns (issue 15).
  std::snprintf(buf, sizeof buf, ",%.3f,%.3f,%.3f,%u,%u,%u,%u\n", r.view_observe.fraction(),
                r.view_approach.fraction(), r.view_terminal.fraction(), r.tags_fused,
                r.view_observe.fused, r.view_approach.fused, r.view_terminal.fused);
  row += buf;
  return row;
}

}  // namespace airdock::bench

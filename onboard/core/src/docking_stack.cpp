// SPDX-License-Identifier: MIT
// DockingStack: wires the core modules into one step function for the vehicle and the bench.
#include "airdock/core/docking_stack.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace airdock::core {

Vec3 tag_sigma_from_cov(const Eigen::Matrix3d& cov_W_m2) {
  return cov_W_m2.diagonal().cwiseMax(0.0).cwiseSqrt().cwiseMax(0.005);
}

void ReferenceShift::absorb(const Vec3& dp_m, const Vec3& dv_mps, double threshold_m,
                            double threshold_mps) {
  if (dp_m.allFinite() && dp_m.norm() > threshold_m) offset_ += dp_m;
  if (dv_mps.allFinite() && dv_mps.norm() > threshold_mps) v_ += dv_mps;
}

void ReferenceShift::step(double dt_s, double rate_mps, double acc_mps2) {
  if (!(dt_s > 0.0)) return;
  if (!(rate_mps > 0.0) || !(acc_mps2 > 0.0)) {  // off: no shift at all
    reset();
    return;
  }
  const double n = offset_.norm();
  const Vec3 v_des = n > 0.0 ? Vec3(-std::min(n * acc_mps2 / rate_mps, rate_mps) / n * offset_)
                             : Vec3(Vec3::Zero());
  const Vec3 dv = v_des - v_;
  const double dv_max = acc_mps2 * dt_s;
  v_ += dv.norm() > dv_max ? Vec3(dv * (dv_max / dv.norm())) : dv;
  offset_ += v_ * dt_s;
  if (offset_.norm() < 1e-4 && v_.norm() < dv_max) reset();  // arrived
}

const char* to_string(StackError e) {
  switch (e) {
    case StackError::kLqrDesign:
      return "lqr_design";
    case StackError::kBadConfig:
      return "bad_config";
  }
  return "?";
}

namespace {
// The planner's tracking margin measures tilt against the attitude's own clamp.
PlannerConfig with_tilt_limit(PlannerConfig p, const AttitudeConfig& a) {
  p.tilt_max_rad = a.tilt_max_rad;
  return p;
}
}  // namespace

DockingStack::DockingStack(const DockingStackConfig& cfg)
    : cfg_(cfg),
      leader_(cfg.leader),
      paper_(cfg.paper),
      ekf_(cfg.ekf),
      planner_(with_tilt_limit(cfg.planner, cfg.attitude)),
      hover_(cfg.attitude.hover_thrust),
      wind_(cfg.wind),
      yaw_policy_(cfg.yaw) {
  leader_.set_platform_yaw(cfg.bar_yaw_rad);
  planner_.set_bar_yaw(cfg.bar_yaw_rad);
  diag_.hover_thrust = cfg.attitude.hover_thrust;
  auto lqr = LqrController::create(cfg.lqr);
  ok_ = static_cast<bool>(lqr) && cfg.attitude.hover_thrust > 0.0 &&
        cfg.attitude.hover_thrust < 1.0 && cfg.attitude.thrust_max > cfg.attitude.thrust_min &&
        cfg.replan_period_us > 0 && cfg.search_period_us > 0 && std::isfinite(cfg.bar_yaw_rad);
  if (lqr) lqr_ = *lqr;
}

Expected<DockingStack, StackError> DockingStack::create(const DockingStackConfig& cfg) {
  if (!(cfg.attitude.hover_thrust > 0.0 && cfg.attitude.hover_thrust < 1.0) ||
      !(cfg.attitude.thrust_max > cfg.attitude.thrust_min) || cfg.replan_period_us <= 0 ||
      cfg.search_period_us <= 0 || !std::isfinite(cfg.bar_yaw_rad)) {
    return unexpected(StackError::kBadConfig);
  }
  if (!LqrController::create(cfg.lqr)) return unexpected(StackError::kLqrDesign);
  return DockingStack(cfg);
}

const LeaderPredictor& DockingStack::leader() const {
  if (cfg_.use_paper_leader) return paper_;
  return leader_;
}

FusionStatus DockingStack::on_leader_gnss(airdock::micros_t t_capture_us, const Vec3& p_antenna_m,
                                          const Vec3& sigma_m, airdock::micros_t now_us) {
  if (cfg_.use_paper_leader) {
    // The paper's estimator fits one point, the bar: both of its sources are moved there with
    // the platform's configured lever arms (as our filter does inside), so that comparing the
    // two estimators measures the filters, not the geometry.
    const Vec3 p_bar = cfg_.paper_lever_arms
                           ? Vec3(p_antenna_m - rot_z(cfg_.bar_yaw_rad) * cfg_.leader.r_antenna_P_m)
                           : p_antenna_m;
    if (!paper_.add_gps(t_capture_us, p_bar)) return FusionStatus::kRejectBadInput;
    leader_last_us_ = std::max(leader_last_us_, now_us);
    leader_gnss_last_us_ = std::max(leader_gnss_last_us_, now_us);
    return FusionStatus::kFusedCurrent;
  }
  const FusionStatus s = leader_.fuse_gnss(t_capture_us, p_antenna_m, sigma_m, now_us);
  if (is_fused(s)) {
    leader_last_us_ = std::max(leader_last_us_, now_us);
    leader_gnss_last_us_ = std::max(leader_gnss_last_us_, now_us);
  }
  return s;
}

FusionStatus DockingStack::on_leader_tag(airdock::micros_t t_capture_us, const Vec3& p_tag_m,
                                         const Vec3& sigma_m, airdock::micros_t now_us) {
  // The tag's world position was computed with the vehicle's own pose at the capture time
  // (DESIGN.md §6 Perception): before this stack had an own-position estimate that pose was
  // meaningless (the bench's first frames place the tag metres off), and one such sample
  // initialises the filter and corrupts its GNSS-vision bias for the whole mission.
  if (!ekf_.initialised() || t_capture_us < ekf_ready_us_) return FusionStatus::kRejectBadInput;
  if (p_tag_m.allFinite()) tag_last_us_ = std::max(tag_last_us_, t_capture_us);
  if (!cfg_.fuse_vision) return FusionStatus::kRejectBadInput;  // sighting only (ablation)
  if (cfg_.use_paper_leader) {
    const Vec3 p_bar = cfg_.paper_lever_arms
                           ? Vec3(p_tag_m - rot_z(cfg_.bar_yaw_rad) * cfg_.leader.r_marker_P_m)
                           : p_tag_m;
    if (!paper_.add_camera(t_capture_us, p_bar)) return FusionStatus::kRejectBadInput;
    leader_last_us_ = std::max(leader_last_us_, now_us);
    return FusionStatus::kFusedCurrent;
  }
  // The camera is within ~0.1 m of the own position estimate (and moved < 0.1 m during the
  // frame's latency): plenty for the lever of an attitude error of a degree.
  const FusionStatus s = leader_.fuse_vision(t_capture_us, p_tag_m, sigma_m, now_us, ekf_.p_m());
  if (is_fused(s)) leader_last_us_ = std::max(leader_last_us_, now_us);
  return s;
}

void DockingStack::on_imu(const ImuSample& imu) {
  // Freshness of the IMU / attitude stream (failsafe kImuStale): its capture time on the
  // onboard clock; a non-finite sample does not count as heard.
  if (imu.f_B_mps2.allFinite() && imu.omega_B_rps.allFinite() && imu.q_W_B.coeffs().allFinite()) {
    imu_last_us_ = std::max(imu_last_us_, imu.t_us);
  }
  ekf_.predict(imu);
  if (!ekf_.initialised()) return;
  ++imu_count_;
  // The autopilot's heading as a low-rate yaw measurement keeps psi from drifting.
  if (imu_count_ % 10 == 0 && imu.q_W_B.coeffs().allFinite() && imu.q_W_B.norm() > 0.5) {
    ekf_.update_heading(imu.t_us, yaw_of(imu.q_W_B.normalized().toRotationMatrix()), 0.05,
                        imu.t_us);
  }
  if (controlling_ && mission_.phase != MissionPhase::kRampDown &&
      mission_.phase != MissionPhase::kDocked) {
    // Specific force the commanded thrust gives at the actual attitude; the residual is the
    // disturbance (wind, thrust map). The thrust map uses the current hover-thrust estimate.
    const Vec3 f_model =
        thrust_to_specific_force(ekf_.R_W_B(), last_sp_.thrust_norm, hover_.hover_thrust());
    ekf_.update_disturbance(imu.t_us, f_model);
    const bool pre_mission =
        mission_.phase == MissionPhase::kPreflight || mission_.phase == MissionPhase::kArmGate;
    if (cfg_.estimate_hover_thrust && pre_mission && ekf_.v_mps().norm() < 0.5) {
      hover_.update(0.005, last_sp_.thrust_norm, ekf_.last_f_W_mps2().z());
    }
  } else {
    ekf_.reset_disturbance();
  }
}

EkfUpdate DockingStack::on_follower_gnss(const GnssFix& fix, airdock::micros_t now_us) {
  rtk_fixed_ = fix.rtk_fixed;
  own_fix_sigma_m_ = Vec3(fix.sigma_p_m.x(), fix.sigma_p_m.y(), fix.sigma_p_m.z());
  if (!ekf_.initialised()) {
    if (!fix.p_m.allFinite() || !fix.v_mps.allFinite()) return EkfUpdate::kRejectBadInput;
    ekf_.initialise(fix.t_capture_us, fix.p_m, fix.has_velocity ? fix.v_mps : Vec3::Zero(),
                    yaw_of(ekf_.R_W_B()));
    own_fix_last_us_ = now_us;
    ekf_ready_us_ = now_us;
    return EkfUpdate::kFused;
  }
  const EkfUpdate u = ekf_.update_gnss(fix, now_us);
  if (u == EkfUpdate::kFused) own_fix_last_us_ = std::max(own_fix_last_us_, now_us);
  return u;
}

EkfUpdate DockingStack::on_follower_heading(airdock::micros_t t_capture_us, double yaw_rad,
                                            double sigma_rad, airdock::micros_t now_us) {
  return ekf_.update_heading(t_capture_us, yaw_rad, sigma_rad, now_us);
}

void DockingStack::on_gate(const GateInput& g) {
  gate_.state = g.state;
  gate_.self_test_ok = g.self_test_ok;
  gate_.config_hash_ok = g.config_hash_ok;
  gate_.hanging_load = g.hanging_load;
  gate_.t_us = g.t_us;
  gate_.latch_frames = g.latch_frames;
  gate_.hanging_frames = g.hanging_frames;
  gate_.empty_frames = g.empty_frames;
  gate_events_ |= g.events;
  gate_last_us_ = std::max(gate_last_us_, g.t_us);
}

void DockingStack::on_vehicle(const VehicleStatus& v) {
  vehicle_ = v;
  vehicle_last_us_ = std::max(vehicle_last_us_, v.t_us);
}

void DockingStack::on_camera_frame(airdock::micros_t now_us) {
  camera_last_us_ = std::max(camera_last_us_, now_us);
}

bool DockingStack::geofence_breach() const {
  if (!ekf_.initialised()) return false;
  const Vec3 p = ekf_.p_m();
  for (const HalfPlane& pl : cfg_.planner.geofence) {
    const double n = pl.normal.norm();
    if (n > 0.0 && pl.normal.dot(p - pl.point_m) / n < 0.0) return true;
  }
  return false;
}

RefState DockingStack::hold_ref() const {
  RefState r;
  r.p_m = ekf_.p_m();
  r.v_mps = ekf_.v_mps();
  r.yaw_rad = ekf_.yaw_rad();
  return r;
}

void DockingStack::update_wind_prior(airdock::micros_t now_us) {
  if (!cfg_.wind.enabled) return;
  // The disturbance estimate runs only while this stack controls the vehicle (on_imu) and
  // measures the wind only while nothing else pushes on the follower: not on the bar.
  const MissionPhase ph = mission_.phase;
  if (!controlling_ || ph == MissionPhase::kCaptured || ph == MissionPhase::kRampDown ||
      ph == MissionPhase::kDocked) {
    wind_ctrl_since_us_ = INT64_MIN;  // the filter keeps its last input
    return;
  }
  if (wind_ctrl_since_us_ == INT64_MIN) wind_ctrl_since_us_ = now_us;
  if (now_us - wind_ctrl_since_us_ < cfg_.wind.settle_us) return;
  if (wind_last_us_ != INT64_MIN && now_us - wind_last_us_ < cfg_.wind_period_us) return;
  wind_last_us_ = now_us;
  wind_.update(now_us, ekf_.disturbance_mps2(), ekf_.v_mps());
  if (cfg_.wind_tilts_gate) {
    planner_.set_wind(wind_.wind_mps(), cfg_.wind.follower_rotor_drag_per_s,
                      cfg_.wind.follower_body_drag_per_m);
  }
  // The pendulum input: our leader filter with a swing length only (the paper's estimator has
  // no pendulum; the gate tilt above applies to both, so the two are compared on one planner).
  if (cfg_.use_paper_leader || !(cfg_.leader.swing_length_m > 0.0) || !leader_.initialised()) {
    return;
  }
  const auto p = leader_.predict(now_us);
  if (!p) return;
  // The platform's air-relative velocity uses its own (estimated) velocity.
  leader_.set_swing_input(now_us, wind_.platform_force_mps2(p->v_mps));
}

StackOutput DockingStack::step(airdock::micros_t now_us) {
  StackOutput out;
  const LeaderPredictor& lead = leader();
  update_wind_prior(now_us);

  // Divergence of the leader estimate is an event (a re-initialisation since the last step).
  if (leader_.reinit_count() != leader_reinits_seen_) {
    leader_reinits_seen_ = leader_.reinit_count();
    leader_diverged_event_ = true;
  } else {
    leader_diverged_event_ = false;
  }
  const bool have_plan = planner_.has_plan();
  const Plan& cur = planner_.current();

  MissionInputs in;
  in.now_us = now_us;
  in.offboard_active = vehicle_.offboard_active;
  in.engage_requested = engage_requested_;
  in.armed = vehicle_.armed;
  in.autopilot_last_us = vehicle_last_us_;
  in.battery = vehicle_.battery;
  in.rtk_fixed = rtk_fixed_ && ekf_.initialised();
  in.own_fix_last_us = own_fix_last_us_;
  in.imu_last_us = imu_last_us_;
  in.own_estimate_diverged = ekf_.resets() != ekf_resets_seen_;
  ekf_resets_seen_ = ekf_.resets();
  in.leader_gnss_last_us = leader_gnss_last_us_;
  in.camera_last_frame_us = camera_last_us_;
  in.geofence_breach = geofence_breach();
  in.tag_last_seen_us = tag_last_us_;
  in.leader_initialised =
      cfg_.use_paper_leader ? static_cast<bool>(paper_.fit()) : leader_.initialised();
  in.leader_diverged = leader_diverged_event_;
  in.leader_last_update_us = leader_last_us_;
  if (!cfg_.use_paper_leader && leader_.initialised() && leader_last_us_ != INT64_MIN &&
      now_us - leader_last_us_ <= cfg_.leader_coast_max_us) {
    // Coasting: the prediction is still usable while its covariance is small (the mission's
    // fixed timeout then only runs from the end of the coast).
    const auto pn = leader_.predict(now_us);
    if (pn &&
        std::sqrt(std::max(pn->cov_p_m2(0, 0), pn->cov_p_m2(1, 1))) <= cfg_.leader_sigma_lost_m) {
      in.leader_last_update_us = now_us;
    }
  }
  in.horizon_found =
      have_search_ && now_us - last_search_us_ <= cfg_.search_period_us && search_.tf_us > now_us;
  in.refusal = diag_.last_search.refusal;
  in.plan_valid = have_plan && !cur.escape && cur.valid(now_us);
  in.plan_tf_us = have_plan ? cur.tf_us : 0;
  in.plan_rise_end_us =
      have_plan && !cur.escape ? cur.tf_us + airdock::from_seconds(cur.post_rise_s) : 0;
  in.escape_plan_ok = have_plan && cur.escape && cur.valid(now_us);
  {
    // Terminal rise held down by something the gauge does not feel (DockingStackConfig::
    // blocked_*): the disturbance estimate's vertical part grows downwards by more than
    // blocked_push_mps2 over its value at the start of the rise. (The plan's own rise_s shrinks
    // as replans inside the rise rebuild it: the window is the configured terminal rise before
    // tf, through the overshoot.)
    bool blocked = false;
    const bool in_rise = mission_.phase == MissionPhase::kApproach && in.plan_valid &&
                         cfg_.planner.terminal_rise_s > 0.0 && ekf_.initialised() &&
                         now_us >= cur.tf_us - airdock::from_seconds(cfg_.planner.terminal_rise_s);
    if (!in_rise) {
      have_rise_d0_ = false;
    } else {
      const double d_z = ekf_.disturbance_mps2().z();
      if (!have_rise_d0_) {
        rise_d0_mps2_ = d_z;
        have_rise_d0_ = true;
      }
      blocked = gate_.state == GateState::kArmed && d_z - rise_d0_mps2_ > cfg_.blocked_push_mps2;
    }
    if (!blocked) {
      blocked_since_us_ = INT64_MIN;
    } else if (blocked_since_us_ == INT64_MIN) {
      blocked_since_us_ = now_us;
    }
    in.rise_blocked = blocked && now_us - blocked_since_us_ >= cfg_.blocked_time_us;
  }
  in.gate_state = gate_.state;
  in.gate_events = gate_events_;
  gate_events_ = 0;
  in.gate_last_heard_us = gate_last_us_;
  in.gate_self_test_ok = gate_.self_test_ok;
  in.gate_config_hash_ok = gate_.config_hash_ok;
  in.hanging_load = gate_.hanging_load;
  in.gate_latch_frames = gate_.latch_frames;
  in.gate_hanging_frames = gate_.hanging_frames;
  in.gate_empty_frames = gate_.empty_frames;
  // The sink test runs in the ramp-down and in the captured hang check (mission.hpp).
  const bool hang_check =
      mission_.phase == MissionPhase::kCaptured && mission_.hang_check_since_us != INT64_MIN;
  if (mission_.phase == MissionPhase::kRampDown || hang_check) {
    // The bar carries the weight if the follower does not sink while its thrust goes down.
    const auto bar = lead.predict(now_us);
    const double v_rel = ekf_.v_mps().z() - (bar ? bar->v_mps.z() : 0.0);
    const double dt = last_step_us_ == INT64_MIN
                          ? 0.0
                          : std::max(0.0, airdock::to_seconds(now_us - last_step_us_));
    const double alpha = cfg_.slip_filter_tau_s > 0.0 ? dt / (cfg_.slip_filter_tau_s + dt) : 1.0;
    v_rel_lp_mps_ += alpha * (v_rel - v_rel_lp_mps_);
    in.load_slipping = v_rel_lp_mps_ > cfg_.descent_slip_mps || ekf_.p_m().z() - ramp_d0_m_ > 0.15;
    in.load_on_bar = !in.load_slipping;
    in.hang_check_sink_m = hang_check ? ekf_.p_m().z() - ramp_d0_m_ : 0.0;
  }

  const MissionStep ms = mission_step(mission_, in, cfg_.mission);
  mission_ = ms.state;
  const MissionOutput& mo = ms.out;
  const bool check_began = ms.state.phase == MissionPhase::kCaptured &&
                           ms.state.hang_check_since_us != INT64_MIN && !hang_check;
  if (check_began ||
      (ms.state.phase == MissionPhase::kRampDown && prev_phase_ != MissionPhase::kRampDown)) {
    ramp_d0_m_ = ekf_.p_m().z();
    v_rel_lp_mps_ = 0.0;  // captured: the follower moved with the bar
  }
  // After the hang check the approach plan is no longer what the vehicle follows (it flew
  // level on thrust alone): an escape starts from the estimate.
  const bool from_check = hang_check && ms.state.phase != MissionPhase::kCaptured;

  // The reference the vehicle is following now (for continuity of the next plan).
  auto current_ref = [&]() -> RefState {
    if (planner_.has_plan() && planner_.current().valid(now_us) && !from_check &&
        (prev_phase_ == MissionPhase::kApproach || prev_phase_ == MissionPhase::kGoAround ||
         prev_phase_ == MissionPhase::kCaptured || prev_phase_ == MissionPhase::kMissed)) {
      RefState r = planner_.current().sample(now_us);
      if (yaw_active_) {
        r.yaw_rad = yaw_policy_.yaw_rad();
        r.yaw_rate_rps = yaw_policy_.yaw_rate_rps();
      }
      return r;
    }
    if (have_hold_) {
      RefState h = hold_plan_.sample(now_us);
      h.p_m += shift_.offset();  // the reference actually followed (re-acquisition shift)
      if (yaw_active_) {         // ... and the heading the yaw policy gave it
        h.yaw_rad = yaw_policy_.yaw_rad();
        h.yaw_rate_rps = yaw_policy_.yaw_rate_rps();
      }
      return h;
    }
    return hold_ref();
  };

  // Planner actions requested by the mission.
  if (mo.run_horizon_search && ekf_.initialised() &&
      (last_search_us_ == INT64_MIN || now_us - last_search_us_ >= cfg_.search_period_us)) {
    last_search_us_ = now_us;
    // The commit gate's own part: the EKF's position covariance, floored by the fix's reported
    // accuracy while it is RTK float (commit_gate.hpp).
    diag_.own_cov_m2 =
        own_position_cov(ekf_.P().topLeftCorner<3, 3>(), rtk_fixed_, own_fix_sigma_m_);
    auto hc = planner_.search_horizon(now_us, current_ref(), lead, mission_.attempt > 0,
                                      diag_.own_cov_m2, &diag_.last_search);
    have_search_ = static_cast<bool>(hc);
    if (hc) {
      search_ = *hc;
      diag_.last_search_T_s = hc->T_s;
    } else {
      diag_.last_plan_error = hc.error();
    }
  }
  if (mo.start_approach) {
    const RefState from = current_ref();
    auto p = have_search_ ? planner_.start_approach(now_us, search_.tf_us, from, lead)
                          : Expected<Plan, PlanError>(unexpected(PlanError::kNoPlan));
    if (!p && have_search_ && search_.plan.valid(now_us)) planner_.adopt(search_.plan);
    if (!p) diag_.last_plan_error = p.error();
    have_search_ = false;
    last_replan_us_ = now_us;
  } else if (mo.replan && now_us - last_replan_us_ >= cfg_.replan_period_us) {
    last_replan_us_ = now_us;
    diag_.last_replan = planner_.replan(now_us, lead);
    if (diag_.last_replan == ReplanStatus::kKeptLast) diag_.last_plan_error = planner_.last_error();
  }
  if (mo.plan_escape) {
    auto e = planner_.plan_escape(now_us, current_ref(), lead);
    if (!e) {
      diag_.last_plan_error = e.error();
      planner_.clear();
    }
  }

  // Reference and control.
  RefState ref = hold_ref();
  const Plan& plan = planner_.current();
  const bool plan_ok = planner_.has_plan() && plan.valid(now_us);
  ControlMode mode = mo.control;
  if ((mode == ControlMode::kTrack && !(plan_ok && !plan.escape)) ||
      (mode == ControlMode::kEscape && !(plan_ok && plan.escape))) {
    mode = ControlMode::kHold;  // never follow an expired plan
  }
  // How far the own estimate moved this step beyond its own velocity (a re-acquisition jump).
  Vec3 est_jump = Vec3::Zero(), est_jump_v = Vec3::Zero();
  const double step_dt =
      last_step_us_ == INT64_MIN ? 0.0 : std::max(0.0, airdock::to_seconds(now_us - last_step_us_));
  if (ekf_.initialised() && have_last_est_) {
    est_jump = ekf_.p_m() - (last_p_hat_ + last_v_hat_ * step_dt);
    // The velocity's change beyond what the commanded acceleration explains (the LQR's last
    // output: what the vehicle was asked to do).
    est_jump_v = ekf_.v_mps() - (last_v_hat_ + diag_.lqr.u_mps2 * step_dt);
  }
  if (!ekf_.initialised()) {
    have_hold_ = false;  // no estimate yet: nothing to hold, nothing is sent
    shift_.reset();
  } else if (mode == ControlMode::kHold) {
    if (!have_hold_) {
      // The stop is checked against the bar's predicted path and the ground (planner.hpp).
      hold_plan_ = planner_.hold_plan(now_us, current_ref(), lead);
      have_hold_ = true;
      shift_.reset();  // the new hold starts from the reference actually followed
    } else {
      shift_.absorb(est_jump, est_jump_v, cfg_.reacquire_jump_m, cfg_.reacquire_jump_mps);
      shift_.step(step_dt, cfg_.reacquire_rate_mps, cfg_.reacquire_acc_mps2);
    }
    ref = hold_plan_.sample(now_us);
    ref.p_m += shift_.offset();
    ref.v_mps += shift_.velocity();
  } else {
    have_hold_ = false;
    shift_.reset();
    if (mode == ControlMode::kTrack || mode == ControlMode::kEscape) {
      ref = plan.sample(now_us);
      if (cfg_.ff_lead_us > 0) {
        // Compensate the attitude-loop lag (plan.sample holds the end state past tf).
        ref.a_mps2 = plan.sample(now_us + cfg_.ff_lead_us).a_mps2;
      }
    }
  }

  // Heading (YawPolicy): the tag kept in view while observing and approaching, the bar heading
  // for the rise.
  {
    diag_.have_tag_prediction = false;
    if (ekf_.initialised()) {
      if (const auto bp = lead.predict(now_us); bp && bp->p_m.allFinite()) {
        diag_.have_tag_prediction = true;
        diag_.tag_pred_m = bp->p_m + rot_z(cfg_.bar_yaw_rad) * cfg_.leader.r_marker_P_m;
      }
    }
    const MissionPhase ph = mission_.phase;
    const bool phase_ok = ph == MissionPhase::kPreflight || ph == MissionPhase::kArmGate ||
                          ph == MissionPhase::kObserve || ph == MissionPhase::kApproach;
    const bool active = cfg_.yaw.enabled && ekf_.initialised() && phase_ok &&
                        (mode == ControlMode::kHold || mode == ControlMode::kTrack);
    if (active) {
      if (!yaw_active_) yaw_policy_.reset(diag_.ref.yaw_rad, diag_.ref.yaw_rate_rps);
      YawPolicyInput yi;
      yi.dt_s = step_dt > 0.0 ? step_dt : 0.01;
      yi.p_camera_m = ekf_.p_m();
      yi.have_tag = diag_.have_tag_prediction;
      yi.p_tag_m = diag_.tag_pred_m;
      const bool approach_plan = mode == ControlMode::kTrack && plan_ok && !plan.escape;
      if (approach_plan) {
        // The heading the plan's terminal attitude was built for, aligned at the rise's start.
        yi.bar_yaw_rad = plan.yaw_ref_rad;
        yi.time_to_align_s = airdock::to_seconds(plan.tf_us - now_us) - std::max(0.0, plan.rise_s);
      } else {
        // Of the bar's two headings the one nearest to the heading flown (as the planner picks).
        const double b = cfg_.bar_yaw_rad + cfg_.planner.gate.gate_yaw_offset_rad;
        double d = wrap_pi(b - yaw_policy_.yaw_rad());
        if (std::abs(d) > std::numbers::pi / 2.0) d = wrap_pi(d + std::numbers::pi);
        yi.bar_yaw_rad = yaw_policy_.yaw_rad() + d;
      }
      diag_.yaw = yaw_policy_.step(yi);
      ref.yaw_rad = diag_.yaw.yaw_rad;
      ref.yaw_rate_rps = diag_.yaw.yaw_rate_rps;
    }
    yaw_active_ = active;
    diag_.yaw_policy_active = active;
  }

  const double th = hover_.hover_thrust();
  if (mode != ControlMode::kAttachedHover) have_attached_z_ = false;
  AttitudeSetpoint sp;
  if (mode == ControlMode::kHold || mode == ControlMode::kTrack || mode == ControlMode::kEscape) {
    diag_.lqr = lqr_.compute(ekf_.p_m(), ekf_.v_mps(), ref, ekf_.disturbance_mps2());
    sp = g_kin(diag_.lqr.u_mps2, ref.yaw_rad, th, cfg_.attitude);
  } else if (mode == ControlMode::kAttachedHover) {
    // No horizontal position loop (nothing pulls sideways against the bar): horizontally only
    // the velocity is matched to the bar's predicted velocity (attached, that is already true
    // and asks for nothing; a gate closed beside the bar does not leave the follower drifting
    // free); thrust feed-forward = the hover share (mission thrust_scale) plus a vertical loop on
    // the height the attached hover began at (if the bar is not carrying the follower after all
    // it must not sink open-loop to the ground).
    if (!have_attached_z_) {
      attached_z_m_ = ekf_.p_m().z();
      have_attached_z_ = true;
    }
    const auto bar_now = lead.predict(now_us);
    RefState r = hold_ref();
    r.p_m.z() = attached_z_m_;
    r.v_mps = bar_now ? Vec3(bar_now->v_mps.x(), bar_now->v_mps.y(), 0.0) : Vec3(Vec3::Zero());
    diag_.lqr = lqr_.compute(ekf_.p_m(), ekf_.v_mps(), r, Vec3::Zero());
    ref = r;
    sp = g_kin(diag_.lqr.u_mps2, ekf_.yaw_rad(), std::clamp(th * mo.thrust_scale, 0.05, 0.95),
               cfg_.attitude);
  } else if (mode == ControlMode::kRampDown || mode == ControlMode::kDisarm) {
    // Level attitude at the current heading, thrust ramped from hover towards the minimum.
    sp = g_kin(Vec3::Zero(), ekf_.yaw_rad(), th, cfg_.attitude);
    sp.thrust_norm =
        std::clamp(th * mo.thrust_scale, cfg_.attitude.thrust_min, cfg_.attitude.thrust_max);
    if (mode == ControlMode::kDisarm) sp.thrust_norm = cfg_.attitude.thrust_min;
  }
  out.send_setpoint =
      ok_ && mode != ControlMode::kIdle && ekf_.initialised() && !mission_.needs_operator_start;
  // Our thrust is flown only once the autopilot is in offboard / guided: before that (the stream
  // the mode switch needs) the disturbance and hover-thrust estimates must not learn from it.
  controlling_ =
      out.send_setpoint && vehicle_.offboard_active &&
      (mode == ControlMode::kHold || mode == ControlMode::kTrack || mode == ControlMode::kEscape);
  if (out.send_setpoint) last_sp_ = sp;
  out.setpoint = sp;
  out.control = mode;
  out.gate_command = mo.gate == GateCommand::kRelease ? GateCommand::kNone : mo.gate;
  out.request_disarm = mode == ControlMode::kDisarm;
  out.autopilot_request = mo.autopilot;
  out.needs_operator_start = mission_.needs_operator_start;
  out.phase = mission_.phase;
  if (mission_.phase == MissionPhase::kApproach && mode == ControlMode::kTrack && plan_ok &&
      !plan.escape) {
    const airdock::micros_t rise_from =
        plan.tf_us - airdock::from_seconds(std::max(0.0, cfg_.planner.terminal_rise_s));
    // Off the lead before the mission would declare the miss (the gate leaves the sensitive
    // mode before the follower drops away from the bar).
    const airdock::micros_t rise_to =
        miss_deadline(mission_, in, cfg_.mission) - cfg_.terminal_flag_lead_us;
    out.terminal_rise =
        cfg_.planner.terminal_rise_s > 0.0 && now_us >= rise_from && now_us < rise_to;
  }
  prev_phase_ = mission_.phase;

  // Diagnostics.
  diag_.phase = mission_.phase;
  diag_.cause = mission_.cause;
  diag_.attempt = mission_.attempt;
  diag_.empty_closes = mission_.empty_closes;
  diag_.failsafe = mission_.failsafe;
  diag_.failsafe_trigger = mission_.failsafe_trigger;
  diag_.refused_by = mission_.refused_by;
  diag_.preflight_ok = mission_.preflight_ok;
  diag_.leader_ok = in.leader_initialised;
  auto now_pred = lead.predict(now_us);
  diag_.have_prediction = static_cast<bool>(now_pred);
  if (now_pred) diag_.bar_now = *now_pred;
  diag_.last_leader_fusion = leader_.last_report();
  diag_.have_plan = planner_.has_plan();
  diag_.plan_valid = plan_ok;
  if (planner_.has_plan()) {
    diag_.plan = plan;
    if (!plan.escape) diag_.bar_tf = plan.aim;
  }
  diag_.ref = ref;
  diag_.p_hat_m = ekf_.p_m();
  diag_.v_hat_mps = ekf_.v_mps();
  diag_.yaw_hat_rad = ekf_.yaw_rad();
  diag_.d_hat_mps2 = ekf_.disturbance_mps2();
  diag_.wind_hat_mps = wind_.valid() ? wind_.wind_mps() : Vec3::Zero();
  diag_.deflection_hat_m = leader_.deflection_m();
  diag_.hover_thrust = th;
  diag_.gate_point_m = ekf_.p_m() + ekf_.R_W_B() * cfg_.planner.gate.r_gate_B_m;
  out.diag = diag_;
  have_last_est_ = ekf_.initialised();
  last_p_hat_ = ekf_.p_m();
  last_v_hat_ = ekf_.v_mps();
  last_step_us_ = now_us;
  return out;
}

}  // namespace airdock::core

// SPDX-License-Identifier: MIT
// DockingStack: the whole onboard flight core behind one object, for the vehicle's real-time
// loop and for the bench's simulated missions. Feed it timestamped measurements as they
// arrive, call step(now_us) at the control rate (e.g. 100 Hz), send the returned attitude +
// thrust setpoint and gate command. Everything is SI, world local NED, body FRD, time
// micros_t of one monotonic clock (the bench: simulated time).
//
//   leader GNSS fix / camera tag position -> LeaderFilter (ours) or PaperLeaderEstimator
//   follower IMU / GNSS                    -> FollowerEkf (+ disturbance estimate)
//   disturbance -> WindPrior (wind)        -> platform drag = the leader filter's pendulum
//                                             input; the planner's terminal tilt
//   mission_step() decides; Planner (horizon search, approach, replan, escape); LqrController;
//   g_kin -> AttitudeSetpoint.
//
// Inputs are never trusted: non-finite values are rejected with a status; measurement
// timestamps are capture times (latency compensated inside). Outputs are always within the
// configured limits (thrust in [thrust_min, thrust_max], tilt <= tilt_max); when the mission
// says kIdle the setpoint is flagged not to be sent. step() allocates nothing in the steady
// state (the planner's vectors are sized at construction). Not thread-safe: one owner.
#pragma once

#include <cstdint>

#include "airdock/core/attitude.hpp"
#include "airdock/core/follower_ekf.hpp"
#include "airdock/core/leader_filter.hpp"
#include "airdock/core/leader_ls.hpp"
#include "airdock/core/lqr.hpp"
#include "airdock/core/mission.hpp"
#include "airdock/core/planner.hpp"
#include "airdock/core/wind_prior.hpp"
#include "airdock/core/yaw_policy.hpp"

namespace airdock::core {

struct DockingStackConfig {
  LeaderFilterConfig leader{};
  // The wind the follower's disturbance estimate measures (WindPrior, wind.enabled) and from it
  // the platform's drag: the input of the leader filter's pendulum (our filter with
  // swing_length_m > 0 and the platform's mass and Cd A only). Updated every wind_period_us
  // while this stack controls the vehicle (not captured / on the bar), from wind.settle_us after
  // it took control.
  WindPriorConfig wind{};
  airdock::micros_t wind_period_us = 100'000;
  // The same wind estimate tells the planner how far the follower will be tilted into the wind
  // at the terminal rise (Planner::set_wind: the gate point moves upwind with the tilt).
  bool wind_tilts_gate = true;
  bool use_paper_leader = false;  // baseline: the seed paper's estimator instead
  // The baseline's inputs moved to the bar with leader.r_antenna_P_m / r_marker_P_m (issue 13:
  // the comparison measures the filters, not the geometry); false: the paper's raw positions.
  bool paper_lever_arms = true;
  PaperLeaderConfig paper{};
  FollowerEkfConfig ekf{};
  PlannerConfig planner{};
  LqrConfig lqr{};
  AttitudeConfig attitude{};
  MissionConfig mission{};
  // Heading while observing and approaching (preflight, arm gate, observe, approach; holding or
  // tracking): the tag kept in the camera's view, bar-aligned for the terminal rise (YawPolicy;
  // its field of view from the camera calibration). Off: the plans' own headings (the hold's
  // fixed heading, the approach's turn to the bar heading over planner.yaw_time_s).
  YawPolicyConfig yaw{};
  // Tag observations fused into the leader estimate. false: the camera's tags still count as
  // sightings (the mission's preflight check, the camera's freshness) but the estimate runs on
  // the leader's GNSS alone (the camera ablation of issue 15; on_leader_tag returns
  // kRejectBadInput).
  bool fuse_vision = true;
  double bar_yaw_rad = 0.0;  // heading of the bar axis (platform frame x)
  airdock::micros_t replan_period_us = 100'000;
  airdock::micros_t search_period_us = 200'000;
  bool estimate_hover_thrust = true;  // HoverThrustEstimator while holding
  double descent_slip_mps = 0.3;      // kRampDown: faster descent = load not on the bar
  // The relative descent rate is low-passed (first order, this time constant) before the slip
  // test: the captured follower + platform bounce on the string (~2 Hz, up to 0.3 m/s) while
  // the weight moves onto the bar; a 2 Hz bounce passes at ~0.26 of its amplitude, a real slip
  // (sustained sinking) passes within ~tau. The 0.15 m sink limit is unfiltered.
  double slip_filter_tau_s = 0.3;
  // Leader coasting (our filter only): while no measurement is fused (tag out of view, GNSS
  // dropout burst, rejects) the estimate is predicted on its path; the leader counts as lost
  // only once the predicted horizontal position sigma at now exceeds leader_sigma_lost_m or
  // nothing was fused for leader_coast_max_us (mission.leader_timeout_us applies after that).
  double leader_sigma_lost_m = 0.15;
  // Acceleration feed-forward lead: the autopilot's attitude loop (PX4 MC_ROLL_P 6.5: tau
  // ~0.15 s) plus the motor lag delay the acceleration a command produces, so the tracked plan's
  // a_ref is taken this much ahead (position and velocity references stay at now).
  airdock::micros_t ff_lead_us = 150'000;
  airdock::micros_t leader_coast_max_us = 3'000'000;
  // Terminal-rise flag for the gate (StackOutput::terminal_rise, gatecan::HeartbeatFlag::
  // TerminalRise): set from the nominal start of the rise (tf - planner.terminal_rise_s) while
  // the approach is tracked, cleared this long before the mission declares the miss (tf +
  // post-rise + mission.capture_grace_us), so that the gate has left its sensitive mode before
  // the go-around's first manoeuvre even if one heartbeat is lost (10 Hz, sent at once on a
  // change).
  airdock::micros_t terminal_flag_lead_us = 50'000;
  // Rise blocked (MissionInputs::rise_blocked): during the terminal rise something pushes the
  // follower down that the gate's gauge does not feel - the disturbance estimate's vertical part
  // has grown by more than blocked_push_mps2 (downwards) since the rise began, for
  // blocked_time_us, with the gate still armed. That is the bar on a rim or a wall's top: the
  // gauge arm carries nothing, the follower pushes harder and harder (and lifts the bar on its
  // string), and when the bar slides off it shoots up past it into the rotor disc (bench
  // paper-s08/s11: bar on the rim for 1.1 s, thrust 0.50 -> 0.75, then a prop strike). A bar on
  // the floor is felt by the gauge (the gate's terminal path: <= 0.75 N) long before 1.5 m/s^2
  // x 1.6 kg = 2.4 N. Declaring the miss at once drops the vehicle clear.
  double blocked_push_mps2 = 1.5;
  airdock::micros_t blocked_time_us = 100'000;
  // Re-acquisition without a jump (hold only): when the own estimate moves by more than
  // reacquire_jump_m (or its velocity by more than reacquire_jump_mps) in one step beyond its own
  // velocity (the fix returning after an outage: dead reckoning left both wrong), the hold
  // reference takes the jump (no step in the error the LQR sees: k_p 13.7 /s^2 x 0.2 m =
  // 2.7 m/s^2, k_v 6.8 /s x 0.4 m/s = 2.7 m/s^2, the 1-2 m/s lurch of finding 11) and then
  // returns to the hold point at no more than reacquire_rate_mps, changing its velocity by no
  // more than reacquire_acc_mps2. 0 rate: off.
  // Thresholds above the RTK fixes' ordinary corrections (1-2 cm, a few cm/s: the bench's
  // campaigns do not change with these), below an outage's dead-reckoning error.
  double reacquire_jump_m = 0.05;
  double reacquire_jump_mps = 0.15;
  double reacquire_rate_mps = 0.25;
  double reacquire_acc_mps2 = 1.0;
};

// The hold reference's shift during a re-acquisition (DockingStackConfig::reacquire_*), pure:
// absorb() takes a jump of the estimate (position and velocity, each above its threshold) into
// the offset; step() brings the offset back to zero: its velocity heads for -min(k |o|, rate)
// along the offset (k = acc / rate, so the approach is smooth) changing by no more than acc x dt.
// offset() is added to the reference's position, velocity() to its velocity.
class ReferenceShift {
 public:
  void reset() { offset_ = Vec3::Zero(), v_ = Vec3::Zero(); }
  void absorb(const Vec3& dp_m, const Vec3& dv_mps, double threshold_m, double threshold_mps);
  void step(double dt_s, double rate_mps, double acc_mps2);
  const Vec3& offset() const { return offset_; }
  const Vec3& velocity() const { return v_; }

 private:
  Vec3 offset_ = Vec3::Zero();
  Vec3 v_ = Vec3::Zero();
};

// Per-axis sigma (m, world axes) to pass to DockingStack::on_leader_tag for a detected tag, from
// the detection's position covariance in world axes (m^2): its diagonal's square root, floored
// at 5 mm. The follower's own attitude error is deliberately not added: the leader filter models
// it with the camera-to-tag geometry and its correlation (LeaderFilterConfig::
// vision_att_sigma_rad); an isotropic range x 0.02 rad term here swamped the along-sight axis
// and was fused as white noise. One function for the bench and dock_onboard (same numbers).
Vec3 tag_sigma_from_cov(const Eigen::Matrix3d& cov_W_m2);

enum class StackError : std::uint8_t { kLqrDesign = 0, kBadConfig };
const char* to_string(StackError e);

struct GateInput {
  airdock::micros_t t_us = 0;  // receive time on the onboard clock
  GateState state = GateState::kUnknown;
  std::uint8_t events = 0;  // GateEventBits carried by this frame (accumulated)
  bool self_test_ok = false;
  bool config_hash_ok = false;
  // The gauge's hanging load as the last GateStatus reports it (StatusFlag::HangingLoad; kNo:
  // CLOSED without it; kUnknown: not closed, or a gate that does not report it).
  HangingLoad hanging_load = HangingLoad::kUnknown;
  // Consecutive GateStatus frames (MissionInputs::gate_latch_frames, ...).
  int latch_frames = 0;
  int hanging_frames = 0;
  int empty_frames = 0;
};

struct VehicleStatus {
  airdock::micros_t t_us = 0;  // receive time: the autopilot link's freshness (failsafe)
  bool offboard_active = false;
  bool armed = false;
  BatteryState battery = BatteryState::kUnknown;  // the autopilot's battery warning, if known
};

struct StackDiagnostics {
  MissionPhase phase = MissionPhase::kPreflight;
  AbortCause cause = AbortCause::kNone;
  int attempt = 0;
  int empty_closes = 0;  // closes the mission recognised as empty (MissionState::empty_closes)
  // Failsafe: the action the mission ended with and its trigger; the trigger refusing the start.
  FailsafeAction failsafe = FailsafeAction::kContinue;
  FailsafeTrigger failsafe_trigger = FailsafeTrigger::kCount;
  FailsafeTrigger refused_by = FailsafeTrigger::kCount;
  bool preflight_ok = false;  // kPreflight: every check passes but the mode (MissionState)
  // Leader.
  bool leader_ok = false;
  bool have_prediction = false;
  LeaderPrediction bar_now{};  // the bar's estimate at now
  LeaderPrediction bar_tf{};   // predicted D(T_f) of the current plan
  FusionReport last_leader_fusion{};
  // Plan / reference.
  bool have_plan = false;
  bool plan_valid = false;
  Plan plan{};
  RefState ref{};
  ReplanStatus last_replan = ReplanStatus::kNoPlan;
  PlanError last_plan_error = PlanError::kNoPlan;
  double last_search_T_s = 0.0;
  // The last horizon search's account (refusal cause, uncertainty at T_f, leader and own) and
  // the own position covariance the commit gate used (m^2, NED; floored while RTK float).
  HorizonReport last_search{};
  Mat3 own_cov_m2 = Mat3::Zero();
  // Follower.
  Vec3 p_hat_m = Vec3::Zero();
  Vec3 v_hat_mps = Vec3::Zero();
  double yaw_hat_rad = 0.0;
  Vec3 d_hat_mps2 = Vec3::Zero();
  Vec3 wind_hat_mps = Vec3::Zero();      // WindPrior's wind (zero while not valid)
  Vec3 deflection_hat_m = Vec3::Zero();  // the leader filter's bar deflection estimate
  double hover_thrust = 0.5;
  Vec3 gate_point_m = Vec3::Zero();  // p_hat + R_W_B r_gate
  LqrOutput lqr{};
  // Heading: whether the yaw policy set the reference's heading this step, and its command.
  bool yaw_policy_active = false;
  YawCommand yaw{};
  // The tag's predicted world position now (the leader estimate + the marker lever arm): where
  // the camera should find it (the detector's search region when it has no track).
  bool have_tag_prediction = false;
  Vec3 tag_pred_m = Vec3::Zero();
};

struct StackOutput {
  bool send_setpoint = false;  // false in kIdle: leave the autopilot alone
  AttitudeSetpoint setpoint{};
  ControlMode control = ControlMode::kIdle;
  GateCommand gate_command = GateCommand::kNone;
  bool request_disarm = false;  // kDocked: forced disarm (PX4 needs the force code)
  // Failsafe hand-over: while not kNone, switch the autopilot to its own hold (PX4 AUTO.LOITER,
  // ArduPilot LOITER) or land; send_setpoint is false from the hand-over on.
  AutopilotRequest autopilot_request = AutopilotRequest::kNone;
  // Latched by a hand-over: nothing is streamed again (no re-engagement by itself when offboard
  // or the link returns); the operator starts a new mission (a new DockingStack).
  bool needs_operator_start = false;
  MissionPhase phase = MissionPhase::kPreflight;
  // The follower is in its straight constant-velocity terminal rise (see
  // DockingStackConfig::terminal_flag_lead_us): goes into the gate heartbeat's flags.
  bool terminal_rise = false;
  StackDiagnostics diag{};
};

class DockingStack {
 public:
  // Validates the configuration and designs the LQR gains; prefer this to the constructor.
  static Expected<DockingStack, StackError> create(const DockingStackConfig& cfg);
  // Direct construction: if the configuration is bad, ok() is false and step() never sends a
  // setpoint.
  explicit DockingStack(const DockingStackConfig& cfg = {});
  bool ok() const { return ok_; }

  // Leader measurements (capture time, position NED, per-axis sigma, receive time now_us).
  FusionStatus on_leader_gnss(airdock::micros_t t_capture_us, const Vec3& p_antenna_m,
                              const Vec3& sigma_m, airdock::micros_t now_us);
  FusionStatus on_leader_tag(airdock::micros_t t_capture_us, const Vec3& p_tag_m,
                             const Vec3& sigma_m, airdock::micros_t now_us);
  void on_imu(const ImuSample& imu);
  EkfUpdate on_follower_gnss(const GnssFix& fix, airdock::micros_t now_us);
  EkfUpdate on_follower_heading(airdock::micros_t t_capture_us, double yaw_rad, double sigma_rad,
                                airdock::micros_t now_us);
  void on_gate(const GateInput& g);
  void on_vehicle(const VehicleStatus& v);
  // The companion engages offboard / guided (MissionInputs::engage_requested).
  void set_engage_requested(bool e) { engage_requested_ = e; }
  // Any camera frame (detection or not), receive time: the camera's freshness (failsafe
  // kCameraLost, monitored from the first frame on). A tag out of view is not a lost camera.
  void on_camera_frame(airdock::micros_t now_us);

  StackOutput step(airdock::micros_t now_us);

  const LeaderPredictor& leader() const;
  const LeaderFilter& leader_filter() const { return leader_; }
  const FollowerEkf& ekf() const { return ekf_; }
  const Planner& planner() const { return planner_; }
  const MissionState& mission() const { return mission_; }
  const WindPrior& wind_prior() const { return wind_; }

 private:
  RefState hold_ref() const;
  bool geofence_breach() const;
  void update_wind_prior(airdock::micros_t now_us);

  DockingStackConfig cfg_;
  bool ok_ = false;
  LeaderFilter leader_;
  PaperLeaderEstimator paper_;
  FollowerEkf ekf_;
  Planner planner_;
  LqrController lqr_;
  HoverThrustEstimator hover_;
  WindPrior wind_;
  airdock::micros_t wind_ctrl_since_us_ = INT64_MIN;  // controlling without a break since
  airdock::micros_t wind_last_us_ = INT64_MIN;
  MissionState mission_{};
  // Latest inputs.
  GateInput gate_{};
  std::uint8_t gate_events_ = 0;
  airdock::micros_t gate_last_us_ = INT64_MIN;
  VehicleStatus vehicle_{};
  bool engage_requested_ = false;
  airdock::micros_t tag_last_us_ = INT64_MIN;
  airdock::micros_t own_fix_last_us_ = INT64_MIN;
  airdock::micros_t ekf_ready_us_ = INT64_MAX;  // receive time of the fix that initialised the EKF
  bool rtk_fixed_ = false;
  Vec3 own_fix_sigma_m_ = Vec3::Constant(1e9);  // the last fix's reported accuracy (NED)
  airdock::micros_t leader_last_us_ = INT64_MIN;
  airdock::micros_t leader_gnss_last_us_ = INT64_MIN;  // last fused leader GNSS (receive time)
  airdock::micros_t camera_last_us_ = INT64_MIN;
  airdock::micros_t imu_last_us_ = INT64_MIN;
  airdock::micros_t vehicle_last_us_ = INT64_MIN;
  std::uint32_t ekf_resets_seen_ = 0;
  // Control state.
  bool have_hold_ = false;
  RefState hold_{};
  airdock::micros_t last_replan_us_ = INT64_MIN;
  airdock::micros_t last_search_us_ = INT64_MIN;
  bool have_search_ = false;
  HorizonChoice search_{};
  bool have_escape_ = false;
  AttitudeSetpoint last_sp_{};
  airdock::micros_t last_step_us_ = INT64_MIN;
  double ramp_scale_ = 1.0;
  double ramp_d0_m_ = 0.0;
  double v_rel_lp_mps_ = 0.0;                       // low-passed relative descent rate (kRampDown)
  airdock::micros_t blocked_since_us_ = INT64_MIN;  // rise-blocked condition holding since
  bool have_rise_d0_ = false;
  double rise_d0_mps2_ = 0.0;  // vertical disturbance estimate at the start of the rise
  ReferenceShift shift_;       // re-acquisition of the hold (reacquire_*)
  bool have_attached_z_ = false;
  double attached_z_m_ = 0.0;  // kAttachedHover: the height it began at (the vertical loop)
  bool have_last_est_ = false;
  Vec3 last_p_hat_ = Vec3::Zero();
  Vec3 last_v_hat_ = Vec3::Zero();
  std::uint32_t leader_reinits_seen_ = 0;
  bool leader_diverged_event_ = false;
  bool controlling_ = false;  // the last step sent a setpoint
  std::uint32_t imu_count_ = 0;
  Plan hold_plan_{};
  YawPolicy yaw_policy_;
  bool yaw_active_ = false;  // the policy set the last step's heading
  MissionPhase prev_phase_ = MissionPhase::kPreflight;
  StackDiagnostics diag_{};
};

}  // namespace airdock::core

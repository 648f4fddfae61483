// SPDX-License-Identifier: MIT
// LeaderFilter: our estimator of the docking bar's motion (better than the paper's on the same
// data). World frame local NED, SI units, time micros_t.
//
// Model (per NED axis, the axes are decoupled; measurement noise is per axis):
//   bar position p, velocity v, [acceleration a], and b = GNSS-minus-vision bias.
//   CV: x = [p v b], white acceleration noise of spectral density q_acc (m^2/s^3);
//   CA: x = [p v a b], white jerk noise q_jerk (m^2/s^5); the bias is a random walk q_bias
//   (m^2/s). Continuous-time noise discretised exactly, so tuning does not depend on the rate.
//   Both models run side by side on every axis; each axis reports the model with the higher
//   exponentially-weighted innovation log-likelihood ("model choice by residuals").
//   Horizontal axes with swing_length_m > 0 add the pendulum block [d d' f] (the bar's
//   displacement from under the antenna, its rate, the unknown part of the forcing) driven by a
//   known input u (set_swing_input: the platform's drag from the wind estimate).
// Measurements (both 3-D positions with per-axis sigma):
//   GNSS antenna: z = p + R_W_P r_antenna_P + b      (R_W_P: platform yaw, set_platform_yaw)
//   vision (tag): z = p + R_W_P r_marker_P
//   The vision frame is the reference because the follower flies in it (its camera measures the
//   bar relative to itself); when the tag is out of view the filter coasts on GNSS, corrected by
//   the last bias estimate (last_fused_us(kVision) tells since when).
//   Vision error model: the tag's world position is p_cam + R_W_C(est) t_C_T, so the follower's
//   attitude error delta_theta moves it by delta_theta x r (r = camera -> tag): 10 cm at 5 m
//   for 1 deg of yaw, across the line of sight only, and slowly varying. Fused as white noise
//   at 30 Hz that error is averaged "away" and pulls the estimate (and the GNSS-vision bias
//   learnt from it) by 10-15 cm at range (the bench's paper-s01/s07: 10-14 cm along the line
//   during the whole observation, still 7 cm at contact). So with the camera position given,
//   fuse_vision adds that geometric variance, inflated for the correlation: far away the GNSS
//   (RTK vs RTK: the bias prior is a few cm) carries the estimate, close in the tag does.
// Fusion at capture time: the filter state lives at the newest fused capture time. A sample
// newer than that is fused directly (kFusedCurrent); an older one (out of sequence, within
// max_delay_us and within the history) is fused by restoring the snapshot before it and
// re-fusing the later buffered samples (kFusedOosm, exact). Stamped later than now_us + max
// future skew: kRejectTooNew; older than now_us - max_delay_us or than the history:
// kRejectTooOld. Chi-square gate on the 3-dof normalised innovation squared: kRejectNis, with
// per-source counters and a consecutive-reject count (after max_consecutive_rejects the filter
// re-initialises on the next sample and flags diverged()).
// Prediction: predict(t) propagates the chosen model of each axis to t and returns the bar's
// position, velocity, acceleration and their covariance (the bias is excluded: vision frame).
// Cost: an in-order update is ~1 us (six tiny KFs); an OOSM update re-fuses up to kHistory
// samples. No allocation after construction (fixed-size ring buffers).
#pragma once

#include <array>
#include <cstdint>

#include "airdock/core/leader_prediction.hpp"

namespace airdock::core {

enum class FusionStatus : std::uint8_t {
  kFusedCurrent = 0,
  kFusedOosm,
  kFusedInit,       // first sample (or after reset / divergence): initialised the filter
  kRejectNis,       // failed the chi-square gate
  kRejectCov,       // innovation covariance not positive / not finite
  kRejectTooOld,    // older than max_delay or than the history buffer
  kRejectTooNew,    // stamped in the future
  kRejectBadInput,  // non-finite value or sigma <= 0
  kCount
};
const char* to_string(FusionStatus s);
constexpr bool is_fused(FusionStatus s) {
  return s == FusionStatus::kFusedCurrent || s == FusionStatus::kFusedOosm ||
         s == FusionStatus::kFusedInit;
}

enum class LeaderSource : std::uint8_t { kGnss = 0, kVision = 1, kCount };
enum class MotionModel : std::uint8_t { kConstantVelocity = 0, kConstantAcceleration = 1 };

struct LeaderFilterConfig {
  // Defaults for the zipline (constant lateral speed, slow sag): the prediction sigma at 5 s is
  // ~2 cm (CV). A bobbing / towed platform needs larger values (bench-tuned, see docs/core.md).
  double q_acc_m2ps3 = 2e-5;       // CV model: white-acceleration spectral density
  double q_jerk_m2ps5 = 1e-5;      // CA model: white-jerk spectral density
  double q_bias_m2ps = 1e-5;       // GNSS-vision bias random walk
  double init_sigma_v_mps = 2.0;   // prior on velocity at initialisation
  double init_sigma_a_mps2 = 1.0;  // prior on acceleration (CA)
  // Prior on the GNSS-vision bias. Both receivers are RTK on one base (1 cm + wander each):
  // the leader antenna vs the bar in the follower's frame differ by ~1.4 cm per axis. A loose
  // prior (it was 0.3 m) let the bias absorb the tag's attitude-induced error at range.
  double init_sigma_bias_m = 0.02;
  double nis_gate = 16.27;           // chi-square 3 dof, 99.9 %
  int max_consecutive_rejects = 10;  // then re-initialise (diverged)
  // Fading memory: from the inflate_after_rejects-th consecutive chi-square reject on, the
  // motion states' covariance (p, v, a; not the bias) is scaled by reject_inflation before the
  // sample is gated again. Outliers are rare (RTK: ~0.4 % of fixes), so a run of rejects means
  // the model is overconfident (trolley ramp, swing), not that every fix is wrong.
  int inflate_after_rejects = 2;
  double reject_inflation = 4.0;                // variance factor (sigma x2) per inflating reject
  airdock::micros_t max_delay_us = 500'000;     // older captures are rejected (PX4 VTE: 500 ms)
  airdock::micros_t max_future_us = 5'000;      // allowed clock skew into the future
  airdock::micros_t max_ahead_us = 30'000'000;  // predict() refuses further than this
  double model_forget = 0.97;                   // EW factor of the per-model log-likelihood
  bool use_ca_model = true;                     // false: CV only
  Vec3 r_antenna_P_m = Vec3::Zero();            // GNSS antenna relative to the bar, platform frame
  // The bar hangs from the trolley as a pendulum (A-frame): in wind it sits downwind of the
  // antenna (tan th = F_drag / (m g)) and swings at sqrt(g / l). swing_length_m = l (pivot ->
  // bar, what the vehicle knows about the platform); 0 = rigid lever arm (no pendulum states).
  double swing_length_m = 0.0;
  double swing_damping_ratio = 0.1;  // assumed, light (pivot friction + air)
  // Prior on the steady deflection f / wn^2 (the drag deflection l F / (m g): ~5 cm at 5 m/s,
  // < 1 cm below 2 m/s). Bench-tuned (docs/core.md): 0.04-0.06 let the tag's attitude-induced
  // error at range pull the bar by 6-8 cm (paper 23-24/27); 0.01 does not dock wind5; 0.02
  // lost paper-s08 with the rendered camera (bar 7.2 cm across); 0.015 docks all of them.
  double init_sigma_deflection_m = 0.015;
  double q_deflection_m2ps = 1e-5;  // random walk of the steady deflection (mean wind)
  // White specific force driving the swing: stationary sigma sqrt(q / (4 zeta wn^3)) = 6 mm at
  // l = 0.5 m (the tag is too noisy to follow a faster, larger swing).
  double q_swing_m2ps3 = 0.0014;
  // Known part of the forcing (set_swing_input: the platform's drag from the wind estimate,
  // WindPrior): its relative error. Each change du of the input adds (rel_sigma du)^2 to the
  // variance of the remainder f (a multiplicative error: CdA / mass measured to ~20 %, the wind
  // the follower feels vs the platform's air), so the remainder's prior grows with the wind.
  double swing_input_rel_sigma = 0.2;
  Vec3 r_marker_P_m = Vec3(0.0, 0.0, -0.2);  // tag relative to the bar (tag 0.2 m above)
  // The follower's attitude error as it places the tag in the world (vision model, see the
  // header): 1-sigma of the autopilot's roll, pitch (~0.5 deg) and yaw (~1 deg, RTK-dual or mag
  // class) estimate errors, world axes. The error wanders slowly (autopilot EKF, seconds), so
  // its effect on consecutive frames is one error, not independent noise: its variance is
  // multiplied by vision_att_corr_factor (~ the number of frames within the error's correlation
  // time that the filter would otherwise average). 0 disables the model (then the caller's
  // sigma is all there is).
  Vec3 vision_att_sigma_rad = Vec3(0.008, 0.008, 0.02);
  double vision_att_corr_factor = 150.0;
  // Line waves (issue 15): a real line carries string waves (a few cm at 0.5-4 Hz: the first
  // modes of 17 m of string) that move the trolley, and so the bar, about its mean path. No
  // frequency or amplitude is configured (they are not measurable in advance and change with
  // tension and wind): the filter estimates the waves' variance per axis from the GNSS
  // innovations (covariance matching, docs/core.md "Line waves"),
  //   sigma_w^2 = E_EW((nu - m)^2) - E_EW(h P h^T + r_gnss) - wave_detect_ratio E_EW(r_gnss), in
  //   [0, wave_sigma_max_m^2], moments exponentially weighted over wave_time_s,
  // the innovation's variance about its running mean m (over wave_mean_time_s): a wave's
  // innovations alternate in sign and average to zero over a period, a manoeuvre's (speed
  // change, a GNSS jump) keep their sign and go into the mean, so a speed change is left to the
  // fading memory and not taken for a wave; wave_detect_ratio keeps the estimate's own scatter
  // (~0.2 of the variance over ~40 fixes) out (a share of the receiver's variance, not of h P h^T:
  // that grows with r_wave itself). and treats the wave as coloured measurement noise of that
  // variance on both sources (r += wave_corr_factor sigma_w^2: consecutive samples within the
  // wave's correlation time see the same displacement, so without the factor the filter would
  // average it "away" as it did the camera's attitude error), so that the motion states follow the
  // mean path instead of the wave (and the acceleration model stops extrapolating a wave's crest).
  // The wave at the predicted time is unknown: predict() adds sigma_w^2 to the position covariance.
  bool wave_adapt = true;
  double wave_time_s = 4.0;        // EW time constant of the variance estimate (~4 periods)
  double wave_mean_time_s = 1.0;   // EW time constant of the innovation's running mean
  double wave_corr_factor = 6.0;   // samples (GNSS 5 Hz + tags 30 Hz) per ~0.2 s of wave
  double wave_sigma_max_m = 0.25;  // clamp of the estimate (a line waving more: refuse)
  double wave_detect_ratio = 0.5;  // excess over the expected variance below this is noise
};

struct FusionCounters {
  std::array<std::array<std::uint32_t, static_cast<int>(FusionStatus::kCount)>,
             static_cast<int>(LeaderSource::kCount)>
      n{};
  std::uint32_t count(LeaderSource s, FusionStatus f) const {
    return n[static_cast<int>(s)][static_cast<int>(f)];
  }
};

// Diagnostics of the last fusion attempt (as PX4 VTE logs them).
struct FusionReport {
  FusionStatus status = FusionStatus::kRejectBadInput;
  LeaderSource source = LeaderSource::kGnss;
  Vec3 innovation_m = Vec3::Zero();
  Vec3 innovation_var_m2 = Vec3::Zero();
  double nis = 0.0;         // sum over axes of innovation^2 / variance
  double test_ratio = 0.0;  // nis / nis_gate
};

class LeaderFilter final : public LeaderPredictor {
 public:
  static constexpr int kHistory = 48;  // buffered fused samples for OOSM
  static constexpr int kInputs = 32;   // buffered swing inputs (3.2 s at 10 Hz >> max_delay)

  explicit LeaderFilter(const LeaderFilterConfig& cfg = {});
  void reset();
  // Heading of the platform frame P (bar axis = P's x), used to rotate the lever arms.
  void set_platform_yaw(double yaw_rad);

  // sigma: per-axis standard deviation (m) of the measurement. now_us: the receive time.
  FusionStatus fuse_gnss(airdock::micros_t t_capture_us, const Vec3& p_antenna_m,
                         const Vec3& sigma_m, airdock::micros_t now_us);
  FusionStatus fuse_vision(airdock::micros_t t_capture_us, const Vec3& p_tag_m, const Vec3& sigma_m,
                           airdock::micros_t now_us);
  // As above, with the camera's world position at the capture: the attitude-error model then
  // adds the per-axis variance of delta_theta x (p_tag - p_camera) (the detection's own sigma
  // is the caller's). A non-finite p_camera_m falls back to the call above.
  FusionStatus fuse_vision(airdock::micros_t t_capture_us, const Vec3& p_tag_m, const Vec3& sigma_m,
                           airdock::micros_t now_us, const Vec3& p_camera_m);
  // Per-axis variance (m^2) the attitude-error model adds to a tag seen along r = p_tag - p_cam
  // (the diagonal of [r]x diag(sigma_theta^2) [r]x^T, times the correlation factor).
  Vec3 vision_attitude_variance(const Vec3& r_cam_to_tag_m) const;

  bool initialised() const { return init_; }
  // True once after re-initialisation caused by consecutive rejects (cleared by reset()).
  bool diverged() const { return diverged_; }
  // Re-initialisations caused by consecutive rejects since reset() (a divergence counter).
  std::uint32_t reinit_count() const { return reinits_; }
  int consecutive_rejects() const { return consecutive_rejects_; }
  airdock::micros_t state_time_us() const { return t_us_; }
  // Time of the newest fused sample of a source (INT64_MIN when none).
  airdock::micros_t last_fused_us(LeaderSource s) const {
    return last_fused_us_[static_cast<int>(s)];
  }
  const FusionCounters& counters() const { return counters_; }
  const FusionReport& last_report() const { return report_; }
  MotionModel model(int axis) const;
  Vec3 bias_m() const;  // GNSS minus vision
  Vec3 bias_sigma_m() const;
  // Estimated horizontal displacement of the bar from under the antenna (pendulum state d; zero
  // on the vertical axis and when swing_length_m = 0).
  Vec3 deflection_m() const;
  // Estimated standard deviation of the line's waves per NED axis (m; zero with wave_adapt off).
  Vec3 wave_sigma_m() const;
  // Known horizontal specific force on the platform from t_us on (m/s^2, NED; the aerodynamic
  // drag / platform mass from the wind estimate, WindPrior), held until the next call (zero-
  // order hold; z ignored). It drives the pendulum as an input (d'' = ... + u + f), so the
  // steady deflection follows the wind at once and f is left with the unknown remainder (model
  // error, pivot acceleration). Inputs are kept (kInputs) so that out-of-sequence samples replay
  // with the input that was in force. Non-finite or older than the newest input: ignored
  // (returns false). No effect when swing_length_m = 0. Until the first call the input is 0.
  bool set_swing_input(airdock::micros_t t_us, const Vec3& f_mps2);
  Vec3 swing_input_mps2(airdock::micros_t t_us) const;  // the input in force at t_us

  Expected<LeaderPrediction, PredictError> predict(airdock::micros_t t_us) const override;

  // Per-axis filter state, exposed for tests and logs.
  // p v [a]: the antenna point (bar position if it hung straight), b: GNSS-vision receiver
  // bias, d dd f: pendulum displacement of the bar, its rate, horizontal specific force.
  struct AxisCv {
    Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Zero();  // p v b d dd f
    Eigen::Matrix<double, 6, 6> P = Eigen::Matrix<double, 6, 6>::Zero();
  };
  struct AxisCa {
    Eigen::Matrix<double, 7, 1> x = Eigen::Matrix<double, 7, 1>::Zero();  // p v a b d dd f
    Eigen::Matrix<double, 7, 7> P = Eigen::Matrix<double, 7, 7>::Zero();
  };
  struct State {
    std::array<AxisCv, 3> cv{};
    std::array<AxisCa, 3> ca{};
    std::array<double, 3> ll_cv{};  // EW log-likelihood
    std::array<double, 3> ll_ca{};
  };
  const State& state() const { return s_; }

 private:
  struct Sample {
    airdock::micros_t t_us = 0;
    LeaderSource src = LeaderSource::kGnss;
    Vec3 z = Vec3::Zero();
    Vec3 r = Vec3::Zero();  // variances
  };
  struct Slot {  // a fused sample and the filter state just before it was fused
    Sample s;
    State before;
    airdock::micros_t t_before_us = 0;
  };
  FusionStatus fuse(const Sample& s, airdock::micros_t now_us);
  FusionStatus fuse_now(State& st, airdock::micros_t& t_st, const Sample& s, bool gate);
  void initialise(const Sample& s);
  // Propagates st from t0_us to t1_us, piecewise over the swing inputs in force.
  void propagate(State& st, airdock::micros_t t0_us, airdock::micros_t t1_us) const;
  struct Input {
    airdock::micros_t t_us = 0;
    Vec3 u = Vec3::Zero();
  };
  void inflate(State& st) const;  // fading memory after a run of rejects
  // Line-wave variance from a fused GNSS sample's prior innovation nu and variance S.
  // Not part of State: it learns from every gated GNSS sample, rejected ones included (a wave
  // larger than the filter expects is first seen as chi-square rejects), once per sample; an
  // out-of-sequence replay uses the current estimate (so OOSM equals in-order fusion exactly
  // only while the estimate is unchanged).
  void update_wave_variance(const Sample& s, const Vec3& nu, const Vec3& S, const Vec3& r_wave);
  struct Wave {
    std::array<double, 3> var{};  // estimated line-wave variance per axis (m^2)
    // Exponentially weighted moments of the GNSS innovation per axis: mean (over
    // wave_mean_time_s), mean square about that mean, the
    // mean of its expected variance without the wave (h P h^T + r_gnss) and of r_gnss.
    std::array<double, 3> m1{}, m2c{}, ms{}, mr{};
    airdock::micros_t t_us = INT64_MIN;  // capture time of the newest GNSS that updated it
  };
  Wave wave_{};
  bool wave_pending_ = false;  // the sample being fused has not updated the estimate yet
  Vec3 lever(LeaderSource src) const;

  LeaderFilterConfig cfg_;
  double yaw_rad_ = 0.0;
  Mat3 R_W_P_ = Mat3::Identity();
  bool init_ = false;
  bool diverged_ = false;
  std::uint32_t reinits_ = 0;
  int consecutive_rejects_ = 0;
  std::array<int, 2> src_rejects_{};  // consecutive chi-square rejects per source
  airdock::micros_t t_us_ = 0;
  State s_{};
  std::array<Slot, kHistory> hist_{};
  int hist_head_ = 0;  // next write position
  int hist_n_ = 0;
  std::array<airdock::micros_t, 2> last_fused_us_{};
  FusionCounters counters_{};
  FusionReport report_{};
  std::array<Input, kInputs> inputs_{};
  int in_head_ = 0;  // next write position
  int in_n_ = 0;
  bool in_wrapped_ = false;  // older inputs were dropped
};

}  // namespace airdock::core

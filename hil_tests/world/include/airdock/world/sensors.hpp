// SPDX-License-Identifier: MIT
// airdock::world sensors: RTK GNSS receivers, the autopilot's IMU and attitude estimate, the
// gate's strain gauge, and the camera's timing (the image itself comes from airdock_camera).
// Each sensor samples the truth it is given at its own epochs and delivers a message after its
// latency; the bench pops messages whose arrival time has come. Randomness from the Rng stream
// each sensor is given (deterministic per seed). Time in airdock::micros_t (simulated clock).
//
// Frozen defaults with their sources (docs/bench.md §Sensors repeats them). Changing one needs a
// reason in the commit message; they were written before any controller was tuned.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <deque>
#include <optional>

#include "airdock/time.hpp"
#include "airdock/world/rng.hpp"

namespace airdock::world {

struct GnssParams {
  double rate_hz = 5.0;         // the paper's RTK rate; ZED-F9P supports up to 20 Hz RTK
  double sigma_h_m = 0.010;     // ZED-F9P datasheet RTK 0.01 m + 1 ppm CEP; brief: 1-2 cm
  double sigma_v_m = 0.015;     // vertical worse than horizontal (typ. 1.5x); brief 1-2 cm
  double wander_frac = 0.5;     // share of the variance that is slow (multipath), GM process
  double wander_tau_s = 10.0;   // multipath correlation time; assumed (order of 10 s)
  double sigma_vel_mps = 0.02;  // ZED-F9P velocity accuracy 0.05 m/s (1 sigma ~ 0.02-0.05)
  double latency_min_s = 0.05;  // brief: 50-150 ms (receiver + radio link + parsing)
  double latency_max_s = 0.15;
  double dropout_rate_hz = 0.02;  // burst starts per second; assumed (radio/RTCM gaps)
  double dropout_min_s = 0.4;     // assumed
  double dropout_max_s = 2.0;     // assumed
  double outlier_prob = 0.004;    // per fix; brief: rare 0.3-1 m outliers (ambiguity slips)
  double outlier_min_m = 0.3;
  double outlier_max_m = 1.0;
  // Realistic-sensor errors (docs/bench.md §Realistic sensors): off by default, so a scenario
  // means what it meant; the `realistic` profile (realism.hpp) sets them.
  double float_rate_hz = 0.0;      // RTK float episode starts per second
  double float_min_s = 2.0;        // episode length; ZED-F9P re-fix after a slip takes seconds
  double float_max_s = 10.0;       // (u-blox F9 integration manual: float typ. 1-10 s after a slip)
  double float_sigma_h_m = 0.15;   // float error per axis, slow (tau 5 s); F9P float: dm level
  double false_fix_rate_hz = 0.0;  // wrong-integer fix episode starts per second
  double false_fix_min_s = 1.0;    // a wrong fix lasts until the ambiguity check rejects it
  double false_fix_max_s = 5.0;
  double false_fix_min_m = 0.1;  // one or more wavelengths (L1 19 cm) off
  double false_fix_max_m = 0.5;
  // The reported accuracy (hAcc/vAcc) is the receiver's model, not the true error: it is the
  // nominal sigma times exp(N(0, s)) per epoch (and during a false fix it still says "fixed").
  double accuracy_log_sigma = 0.0;
  // Time stamp error: the onboard side's time of validity minus the truth (clock map of the
  // GPS time + the assumed minimum latency), constant over a trial.
  double stamp_offset_s = 0.0;
};

// Faults the bench forces on a receiver for one epoch (faults.hpp): no fix, RTK float, a false
// fix of false_fix_offset_m.
struct GnssForce {
  bool outage = false;
  bool rtk_float = false;
  bool false_fix = false;
  double false_fix_offset_m = 0.3;
};

struct GnssFix {
  micros_t t_valid_us = 0;    // time of validity (GPS time of the epoch, on the sim clock)
  micros_t t_arrival_us = 0;  // when the onboard side receives it
  Eigen::Vector3d p_ned{Eigen::Vector3d::Zero()};
  Eigen::Vector3d v_ned{Eigen::Vector3d::Zero()};
  double sigma_h_m = 0.0;  // the receiver's reported accuracy (hAcc), not the true error
  double sigma_v_m = 0.0;
  bool rtk_fixed = true;
  bool outlier = false;  // truth flag for the logs; never shown to the onboard stack
};

class Gnss {
 public:
  Gnss(const GnssParams& p, Rng rng);
  // Call every simulation step: samples an epoch if one falls due in (last call, now].
  void sample(micros_t now_us, const Eigen::Vector3d& p_true, const Eigen::Vector3d& v_true,
              const GnssForce& force = {});
  // The oldest fix whose arrival time is <= now, if any.
  std::optional<GnssFix> pop(micros_t now_us);
  [[nodiscard]] const GnssParams& params() const { return p_; }

 private:
  // The realistic errors of one epoch at t (episodes, reported accuracy); own Rng stream, so the
  // nominal draws above stay what they were.
  void episodes(micros_t t, double dt, const GnssForce& force, GnssFix& f);
  GnssParams p_;
  Rng rng_;
  Rng episode_rng_;
  micros_t float_until_us_ = -1, false_until_us_ = -1;
  Eigen::Vector3d float_err_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d false_offset_{Eigen::Vector3d::Zero()};
  bool forced_false_ = false;
  micros_t next_epoch_us_;
  micros_t dropout_until_us_ = -1;
  Eigen::Vector3d wander_{Eigen::Vector3d::Zero()};
  std::deque<GnssFix> queue_;
};

struct ImuParams {
  double rate_hz = 100.0;          // MAVLink HIGHRES_IMU / ATTITUDE stream rate to the companion
  double latency_s = 0.008;        // serial MAVLink link + scheduling; assumed
  double accel_sigma_mps2 = 0.08;  // ICM-20689 120 ug/rtHz x sqrt(50 Hz) x ~30 for vibration
  double gyro_sigma_rps = 0.004;   // ICM-20689 0.008 dps/rtHz x sqrt(50 Hz) x ~7 for vibration
  double accel_bias_mps2 = 0.05;   // residual bias after the EKF's estimate; assumed
  double gyro_bias_rps = 0.002;    // assumed
  double att_sigma_rad = 0.008;    // autopilot EKF roll/pitch error ~0.5 deg; assumed
  double yaw_sigma_rad = 0.02;     // yaw error ~1 deg (RTK dual or mag); assumed
  double att_tau_s = 5.0;          // the attitude error wanders slowly; assumed
  // Realistic-sensor errors (off by default): the reported attitude is the gyro integrated with
  // its bias and noise, pulled back by the estimator's accelerometer / heading corrections with
  // att_tau_s (a complementary-filter view of the autopilot's EKF), on top of the wander above.
  bool attitude_from_gyro = false;
  double stamp_offset_s = 0.0;  // onboard time of validity minus the truth (MAVLink TIMESYNC)
};

struct ImuSample {
  micros_t t_valid_us = 0;
  micros_t t_arrival_us = 0;
  Eigen::Vector3d accel_b{Eigen::Vector3d::Zero()};          // specific force, body FRD, m/s^2
  Eigen::Vector3d gyro_b{Eigen::Vector3d::Zero()};           // rad/s
  Eigen::Quaterniond q_W_B{Eigen::Quaterniond::Identity()};  // the autopilot's attitude estimate
};

class Imu {
 public:
  Imu(const ImuParams& p, Rng rng);
  void sample(micros_t now_us, const Eigen::Vector3d& specific_force_b, const Eigen::Vector3d& w_b,
              const Eigen::Quaterniond& q_W_B);
  std::optional<ImuSample> pop(micros_t now_us);

 private:
  ImuParams p_;
  Rng rng_;
  micros_t next_us_ = 0;
  Eigen::Vector3d accel_bias_, gyro_bias_;
  Eigen::Vector3d att_err_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d gyro_att_err_{Eigen::Vector3d::Zero()};
  micros_t last_us_ = 0;
  std::deque<ImuSample> queue_;
};

struct StrainGaugeParams {
  // Propeller vibration at the gate arm: blade-pass of 10-inch props at hover (~3300 rpm, 2
  // blades -> ~110 Hz), amplitude assumed 0.3 N at hover thrust, scaling with thrust.
  double vibration_amp_n = 0.3;
  double vibration_freq_hz = 110.0;
  double noise_sigma_n = 0.03;  // HX711 at 80 Hz with a 5 kg cell: ~20-30 mN rms (datasheet)
  double arm_mass_kg = 0.03;    // sensed mass of the gauge arm: manoeuvre loads m * f_z
  // Load-cell to counts: 5 kg cell at 1 mV/V, 4.3 V excitation, HX711 gain 128 over +-20 mV
  // full scale of 2^23 counts -> ~37 000 counts/N; offset of an untared cell.
  double counts_per_n = 37000.0;
  double offset_counts = 80000.0;
};

class StrainGauge {
 public:
  StrainGauge(const StrainGaugeParams& p, Rng rng);
  // Force on the gauge (N) at t: contact + arm inertia under the body's specific force
  // (m * -f_z, so hover weighs ~ m g, tared at ARM) + vibration scaled by thrust/hover thrust.
  double force_n(double t_s, double contact_n, const Eigen::Vector3d& specific_force_b,
                 double thrust_ratio);
  // The raw reading of the load cell for a force (HX711 counts, 24-bit signed range).
  [[nodiscard]] std::int32_t counts(double force_n) const;
  [[nodiscard]] const StrainGaugeParams& params() const { return p_; }

 private:
  StrainGaugeParams p_;
  Rng rng_;
  double phase_;
};

struct CameraTimingParams {
  double rate_hz = 30.0;     // perception issue: 640x480 at 30 Hz
  double latency_s = 0.040;  // perception issue: 40 ms from exposure to the frame in memory
  double jitter_s = 0.003;   // USB/V4L2 frame-time jitter; assumed
  // Realistic-sensor errors (off by default): the frame's time stamp as the onboard side gets it
  // (uvcvideo stamps a frame when its first USB packet arrives, after the exposure and part of
  // the readout: a constant bias) with a per-frame jitter (USB (micro)frame + IRQ scheduling).
  double stamp_bias_s = 0.0;
  double stamp_jitter_s = 0.0;
  double readout_s = 0.0;  // rolling-shutter readout, first row to last (0: global shutter)
};

// Frame schedule of the camera: capture times and arrival times.
class CameraClock {
 public:
  CameraClock(const CameraTimingParams& p, Rng rng);
  // If a frame is captured in (last call, now], returns its capture time.
  std::optional<micros_t> capture_due(micros_t now_us);
  // Arrival time of a frame captured at t_capture.
  micros_t arrival_us(micros_t t_capture_us);
  // The capture time the onboard side is told for a frame captured at t_capture (the truth when
  // stamp_bias_s and stamp_jitter_s are 0).
  micros_t stamp_us(micros_t t_capture_us);
  [[nodiscard]] const CameraTimingParams& params() const { return p_; }

 private:
  CameraTimingParams p_;
  Rng rng_;
  Rng stamp_rng_;
  micros_t next_us_;
};

}  // namespace airdock::world

// SPDX-License-Identifier: MIT
#include "airdock/world/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace airdock::world {
namespace {
micros_t period_us(double hz) {
  return from_seconds(1.0 / hz);
}
Eigen::Vector3d gauss3(Rng& r, double sx, double sy, double sz) {
  const double a = r.normal(), b = r.normal(), c = r.normal();
  return Eigen::Vector3d(sx * a, sy * b, sz * c);
}
}  // namespace

// ---------------- GNSS
Gnss::Gnss(const GnssParams& p, Rng rng) : p_(p), rng_(rng), episode_rng_(rng.stream(77)) {
  // Receivers are not synchronised to the sim start: a random phase within one period.
  next_epoch_us_ = from_seconds(rng_.uniform(0.0, 1.0 / p_.rate_hz));
  const double sw = std::sqrt(p_.wander_frac);
  wander_ = gauss3(rng_, sw * p_.sigma_h_m, sw * p_.sigma_h_m, sw * p_.sigma_v_m);
}

void Gnss::episodes(micros_t t, double dt, const GnssForce& force, GnssFix& f) {
  Rng& r = episode_rng_;
  if (p_.float_rate_hz > 0.0 && t >= float_until_us_ && r.bernoulli(p_.float_rate_hz * dt)) {
    float_until_us_ = t + from_seconds(r.uniform(p_.float_min_s, p_.float_max_s));
  }
  if (p_.false_fix_rate_hz > 0.0 && t >= false_until_us_ &&
      r.bernoulli(p_.false_fix_rate_hz * dt)) {
    false_until_us_ = t + from_seconds(r.uniform(p_.false_fix_min_s, p_.false_fix_max_s));
    Eigen::Vector3d dir = gauss3(r, 1, 1, 1);
    false_offset_ =
        r.uniform(p_.false_fix_min_m, p_.false_fix_max_m) * dir / std::max(dir.norm(), 1e-9);
  }
  // Float: a slow error (tau 5 s) that lives on between episodes but shows only in one.
  const double a = std::exp(-dt / 5.0), b = std::sqrt(1.0 - a * a);
  if (p_.float_rate_hz > 0.0 || force.rtk_float) {
    float_err_ = a * float_err_ +
                 b * gauss3(r, p_.float_sigma_h_m, p_.float_sigma_h_m, 1.5 * p_.float_sigma_h_m);
  }
  if (force.false_fix && !forced_false_) {
    Eigen::Vector3d dir = gauss3(r, 1, 1, 1);
    false_offset_ = force.false_fix_offset_m * dir / std::max(dir.norm(), 1e-9);
  }
  forced_false_ = force.false_fix;
  const double ratio =
      p_.accuracy_log_sigma > 0.0 ? std::exp(r.normal(0.0, p_.accuracy_log_sigma)) : 1.0;
  f.sigma_h_m = p_.sigma_h_m * ratio;
  f.sigma_v_m = p_.sigma_v_m * ratio;
  if (t < float_until_us_ || force.rtk_float) {
    f.p_ned += float_err_;
    f.rtk_fixed = false;
    f.sigma_h_m = p_.float_sigma_h_m * ratio;
    f.sigma_v_m = 1.5 * p_.float_sigma_h_m * ratio;
  } else if (t < false_until_us_ || force.false_fix) {
    f.p_ned += false_offset_;  // still "fixed", with the fixed accuracy
    f.outlier = true;
  }
  f.t_valid_us = t + from_seconds(p_.stamp_offset_s);
}

void Gnss::sample(micros_t now_us, const Eigen::Vector3d& p_true, const Eigen::Vector3d& v_true,
                  const GnssForce& force) {
  while (next_epoch_us_ <= now_us) {
    const micros_t t = next_epoch_us_;
    const double dt = 1.0 / p_.rate_hz;
    next_epoch_us_ += period_us(p_.rate_hz);
    // Dropout bursts: a Poisson start, a uniform length.
    if (t >= dropout_until_us_ && rng_.bernoulli(p_.dropout_rate_hz * dt)) {
      dropout_until_us_ = t + from_seconds(rng_.uniform(p_.dropout_min_s, p_.dropout_max_s));
    }
    // The slow (multipath) part of the error evolves even when no fix is delivered.
    const double a = std::exp(-dt / p_.wander_tau_s), b = std::sqrt(1.0 - a * a);
    const double sw = std::sqrt(p_.wander_frac), swh = std::sqrt(1.0 - p_.wander_frac);
    wander_ =
        a * wander_ + b * gauss3(rng_, sw * p_.sigma_h_m, sw * p_.sigma_h_m, sw * p_.sigma_v_m);
    const Eigen::Vector3d white =
        gauss3(rng_, swh * p_.sigma_h_m, swh * p_.sigma_h_m, swh * p_.sigma_v_m);
    const Eigen::Vector3d vnoise =
        gauss3(rng_, p_.sigma_vel_mps, p_.sigma_vel_mps, 1.5 * p_.sigma_vel_mps);
    const bool outlier = rng_.bernoulli(p_.outlier_prob);
    Eigen::Vector3d jump = Eigen::Vector3d::Zero();
    if (outlier) {
      Eigen::Vector3d dir = gauss3(rng_, 1, 1, 1);
      dir /= std::max(dir.norm(), 1e-9);
      jump = rng_.uniform(p_.outlier_min_m, p_.outlier_max_m) * dir;
    }
    const double latency = rng_.uniform(p_.latency_min_s, p_.latency_max_s);
    if (t < dropout_until_us_ || force.outage) continue;
    GnssFix f;
    f.t_valid_us = t;
    f.t_arrival_us = t + from_seconds(latency);
    f.p_ned = p_true + wander_ + white + jump;
    f.v_ned = v_true + vnoise;
    f.sigma_h_m = p_.sigma_h_m;
    f.sigma_v_m = p_.sigma_v_m;
    f.outlier = outlier;
    episodes(t, dt, force, f);
    // Arrival order is kept (a receiver's output is a serial stream).
    if (!queue_.empty()) f.t_arrival_us = std::max(f.t_arrival_us, queue_.back().t_arrival_us);
    queue_.push_back(f);
  }
}

std::optional<GnssFix> Gnss::pop(micros_t now_us) {
  if (queue_.empty() || queue_.front().t_arrival_us > now_us) return std::nullopt;
  GnssFix f = queue_.front();
  queue_.pop_front();
  return f;
}

// ---------------- IMU + autopilot attitude
Imu::Imu(const ImuParams& p, Rng rng) : p_(p), rng_(rng) {
  accel_bias_ = gauss3(rng_, p_.accel_bias_mps2, p_.accel_bias_mps2, p_.accel_bias_mps2);
  gyro_bias_ = gauss3(rng_, p_.gyro_bias_rps, p_.gyro_bias_rps, p_.gyro_bias_rps);
  att_err_ = gauss3(rng_, p_.att_sigma_rad, p_.att_sigma_rad, p_.yaw_sigma_rad);
}

void Imu::sample(micros_t now_us, const Eigen::Vector3d& specific_force_b,
                 const Eigen::Vector3d& w_b, const Eigen::Quaterniond& q_W_B) {
  while (next_us_ <= now_us) {
    const micros_t t = next_us_;
    next_us_ += period_us(p_.rate_hz);
    const double dt = 1.0 / p_.rate_hz;
    const double a = std::exp(-dt / p_.att_tau_s), b = std::sqrt(1.0 - a * a);
    att_err_ =
        a * att_err_ + b * gauss3(rng_, p_.att_sigma_rad, p_.att_sigma_rad, p_.yaw_sigma_rad);
    ImuSample s;
    s.t_valid_us = t + from_seconds(p_.stamp_offset_s);
    s.t_arrival_us = t + from_seconds(p_.latency_s);
    s.accel_b = specific_force_b + accel_bias_ +
                gauss3(rng_, p_.accel_sigma_mps2, p_.accel_sigma_mps2, p_.accel_sigma_mps2);
    s.gyro_b =
        w_b + gyro_bias_ + gauss3(rng_, p_.gyro_sigma_rps, p_.gyro_sigma_rps, p_.gyro_sigma_rps);
    const double ang = att_err_.norm();
    const Eigen::Quaterniond dq = ang > 1e-12
                                      ? Eigen::Quaterniond(Eigen::AngleAxisd(ang, att_err_ / ang))
                                      : Eigen::Quaterniond::Identity();
    Eigen::Quaterniond q_est = q_W_B * dq;
    if (p_.attitude_from_gyro) {
      // The gyro's error integrates into the attitude; the estimator's corrections pull it back.
      gyro_att_err_ = a * gyro_att_err_ + (s.gyro_b - w_b) * dt;
      const double g = gyro_att_err_.norm();
      if (g > 1e-12) q_est = q_est * Eigen::Quaterniond(Eigen::AngleAxisd(g, gyro_att_err_ / g));
    }
    s.q_W_B = q_est.normalized();
    queue_.push_back(s);
  }
  last_us_ = now_us;
}

std::optional<ImuSample> Imu::pop(micros_t now_us) {
  if (queue_.empty() || queue_.front().t_arrival_us > now_us) return std::nullopt;
  ImuSample s = queue_.front();
  queue_.pop_front();
  return s;
}

// ---------------- strain gauge
StrainGauge::StrainGauge(const StrainGaugeParams& p, Rng rng) : p_(p), rng_(rng) {
  phase_ = rng_.uniform(0.0, 2.0 * std::numbers::pi);
}

double StrainGauge::force_n(double t_s, double contact_n, const Eigen::Vector3d& specific_force_b,
                            double thrust_ratio) {
  // The arm's own mass loads the gauge with the body's specific force along -z (FRD):
  // m * g in hover, more when climbing hard: the manoeuvre load.
  const double inertial = p_.arm_mass_kg * -specific_force_b.z();
  const double vib = p_.vibration_amp_n * std::clamp(thrust_ratio, 0.0, 3.0) *
                     std::sin(2.0 * std::numbers::pi * p_.vibration_freq_hz * t_s + phase_);
  return contact_n + inertial + vib + p_.noise_sigma_n * rng_.normal();
}

std::int32_t StrainGauge::counts(double force_n) const {
  const double c = p_.offset_counts + p_.counts_per_n * force_n;
  return static_cast<std::int32_t>(std::clamp(std::round(c), -8388608.0, 8388607.0));
}

// ---------------- camera timing
CameraClock::CameraClock(const CameraTimingParams& p, Rng rng)
    : p_(p), rng_(rng), stamp_rng_(rng.stream(78)) {
  next_us_ = from_seconds(rng_.uniform(0.0, 1.0 / p_.rate_hz));
}

std::optional<micros_t> CameraClock::capture_due(micros_t now_us) {
  if (next_us_ > now_us) return std::nullopt;
  const micros_t t = next_us_;
  next_us_ += from_seconds(1.0 / p_.rate_hz);
  return t;
}

micros_t CameraClock::arrival_us(micros_t t_capture_us) {
  return t_capture_us + from_seconds(p_.latency_s + rng_.uniform(0.0, p_.jitter_s));
}

}  // namespace airdock::world

namespace airdock::world {
micros_t CameraClock::stamp_us(micros_t t_capture_us) {
  if (p_.stamp_bias_s == 0.0 && p_.stamp_jitter_s == 0.0) return t_capture_us;
  return t_capture_us + from_seconds(p_.stamp_bias_s + stamp_rng_.normal(0.0, p_.stamp_jitter_s));
}
}  // namespace airdock::world

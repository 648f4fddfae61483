// SPDX-License-Identifier: MIT
#include "airdock/world/zipline.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace airdock::world {
namespace {
constexpr double kG = 9.80665;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
}  // namespace

Zipline::Zipline(const ZiplineParams& p, Rng rng) : p_(p) {
  u_ = Eigen::Vector3d(std::cos(p_.line_heading_rad), std::sin(p_.line_heading_rad), 0.0);
  c_ = Eigen::Vector3d(-u_.y(), u_.x(), 0.0);
  a_ned_ = Eigen::Vector3d(0.0, 0.0, -p_.line_height_m);
  bob_phase_ = rng.uniform(0.0, kTwoPi);
  ripple_phase_ = rng.uniform(0.0, kTwoPi);
  // Drawn after the existing phases (and only when the feature is on), so that scenarios
  // without them keep their numbers.
  if (p_.wave_amp_m > 0.0) {
    for (auto& axis : wave_phase_) {
      for (double& ph : axis) ph = rng.uniform(0.0, kTwoPi);
    }
  }
  if (p_.yaw_amp_rad > 0.0) yaw_phase_ = rng.uniform(0.0, kTwoPi);
  s_ = p_.s0_m;
  // Start hanging at rest in the initial static equilibrium (no wind yet).
  update_truth(Eigen::Vector3d::Zero());
}

Eigen::Vector3d Zipline::line_point(double s_m) const {
  const double x = std::clamp(s_m / p_.span_m, 0.0, 1.0);
  return a_ned_ + s_m * u_ + Eigen::Vector3d(0.0, 0.0, 4.0 * p_.sag_m * x * (1.0 - x));
}

const LeaderTruth& Zipline::step(double dt_s, const Eigen::Vector3d& wind_ned,
                                 const Eigen::Vector3d& force_on_bar_ned) {
  t_ += dt_s;
  // Trolley speed: ramp to the (rippled) cruise speed after start, ramp down to stop before B.
  const double s_end = p_.span_m - p_.end_margin_m;
  double v_target = 0.0;
  const double cruise =
      (p_.speed2_time_s >= 0.0 && t_ >= p_.speed2_time_s) ? p_.speed2_mps : p_.speed_mps;
  if (t_ >= p_.start_time_s && cruise > 0.0) {
    v_target =
        cruise * (1.0 + p_.speed_ripple_frac *
                            std::sin(kTwoPi * t_ / p_.speed_ripple_period_s + ripple_phase_));
    const double brake = std::sqrt(std::max(0.0, 2.0 * p_.accel_mps2 * (s_end - s_)));
    v_target = std::min(v_target, brake);
  }
  const double dv = std::clamp(v_target - sdot_, -p_.accel_mps2 * dt_s, p_.accel_mps2 * dt_s);
  const double sdot_prev = sdot_;
  sdot_ += dv;
  s_ = std::min(s_ + sdot_ * dt_s, s_end);
  const double acc_along = (sdot_ - sdot_prev) / dt_s;

  // Pivot vertical motion: sag slope * speed + bob + string deflection.
  const double x = s_ / p_.span_m;
  const double slope = 4.0 * p_.sag_m * (1.0 - 2.0 * x) / p_.span_m;  // dz/ds
  const double curv = -8.0 * p_.sag_m / (p_.span_m * p_.span_m);      // d2z/ds2
  const double wb = kTwoPi * p_.bob_freq_hz;
  const double bob_v = p_.bob_amp_m * wb * std::cos(wb * t_ + bob_phase_);
  const double bob_a = -p_.bob_amp_m * wb * wb * std::sin(wb * t_ + bob_phase_);
  double acc_down = slope * acc_along + curv * sdot_ * sdot_ + bob_a;
  // String waves at the trolley (opt-in): displacement, velocity and acceleration per axis.
  double wave[2][3] = {{0, 0, 0}, {0, 0, 0}};  // [vertical, lateral][x, v, a]
  if (p_.wave_amp_m > 0.0) {
    const double gain[2] = {1.0, p_.wave_lateral_frac};
    for (int ax = 0; ax < 2; ++ax) {
      for (int n = 1; n <= 3; ++n) {
        const double shape = std::sin(n * std::numbers::pi * std::clamp(x, 0.0, 1.0));
        const double a = gain[ax] * p_.wave_amp_m / n * shape;
        const double om = kTwoPi * n * p_.wave_freq_hz;
        const double ph = om * t_ + wave_phase_[ax][n - 1];
        wave[ax][0] += a * std::sin(ph);
        wave[ax][1] += a * om * std::cos(ph);
        wave[ax][2] -= a * om * om * std::sin(ph);
      }
    }
    acc_down += wave[0][2];
  }
  wave_v_ = wave[0][0];
  wave_l_ = wave[1][0];
  if (p_.yaw_amp_rad > 0.0) {
    yaw_ = p_.yaw_amp_rad * std::sin(kTwoPi * t_ / p_.yaw_period_s + yaw_phase_);
  }

  const double m = p_.platform_mass_kg;
  const double l = p_.hang_length_m;
  // Aerodynamic drag on the platform (quadratic in the air-relative velocity).
  const Eigen::Vector3d v_rel = wind_ned - truth_.bar_vel_ned;
  const Eigen::Vector3d f_aero =
      0.5 * p_.air_density_kgpm3 * p_.platform_cda_m2 * v_rel.norm() * v_rel;
  const Eigen::Vector3d f = f_aero + force_on_bar_ned;
  const double f_a = f.dot(u_), f_c = f.dot(c_), f_d = f.z();

  // String deflection under the vertical load beyond the static weight (already in the sag).
  const double wn_line = std::sqrt(p_.line_stiffness_npm / m);
  // The line pulls up with the weight plus the spring; it cannot push (slack below zero).
  const double support =
      m * kG + m * (wn_line * wn_line * w_ + 2.0 * p_.line_damping_ratio * wn_line * wd_);
  truth_.line_slack = support < 0.0;
  const double wdd = kG + f_d / m - std::max(0.0, support) / m;
  wd_ += wdd * dt_s;
  w_ += wd_ * dt_s;
  acc_down += wdd;

  // Planar pendulum with an accelerating pivot (per axis):
  // l th'' = -(g - a_d) sin th - a_h cos th + (F_h cos th - F_d sin th)/m - damping.
  const double wn = std::sqrt(kG / l);
  auto swing = [&](double th, double thd, double a_h, double f_h) {
    return (-(kG - acc_down) * std::sin(th) - a_h * std::cos(th) +
            (f_h * std::cos(th) - f_d * std::sin(th)) / m) /
               l -
           2.0 * p_.swing_damping_ratio * wn * thd;
  };
  const double thdd_a = swing(th_a_, thd_a_, acc_along, f_a);
  const double thdd_c = swing(th_c_, thd_c_, wave[1][2], f_c);
  thd_a_ += thdd_a * dt_s;
  th_a_ += thd_a_ * dt_s;
  thd_c_ += thdd_c * dt_s;
  th_c_ += thd_c_ * dt_s;

  const Eigen::Vector3d pivot_vel = sdot_ * u_ + wave[1][1] * c_ +
                                    Eigen::Vector3d(0, 0, slope * sdot_ + bob_v + wd_ + wave[0][1]);
  update_truth(pivot_vel);
  return truth_;
}

void Zipline::update_truth(const Eigen::Vector3d& pivot_vel) {
  const double wb = kTwoPi * p_.bob_freq_hz;
  LeaderTruth& o = truth_;
  o.t_s = t_;
  o.s_m = s_;
  o.speed_mps = sdot_;
  o.pivot_ned = line_point(s_) + wave_l_ * c_ +
                Eigen::Vector3d(0, 0, p_.bob_amp_m * std::sin(wb * t_ + bob_phase_) + w_ + wave_v_);
  o.antenna_ned = o.pivot_ned - Eigen::Vector3d(0, 0, p_.antenna_height_m);
  o.antenna_vel_ned = pivot_vel;
  const double l = p_.hang_length_m;
  const Eigen::Vector3d down(0, 0, 1);
  const Eigen::Vector3d r =
      l * (std::sin(th_a_) * u_ + std::sin(th_c_) * c_ + std::cos(th_a_) * std::cos(th_c_) * down);
  const Eigen::Vector3d rd =
      l *
      (std::cos(th_a_) * thd_a_ * u_ + std::cos(th_c_) * thd_c_ * c_ -
       (std::sin(th_a_) * std::cos(th_c_) * thd_a_ + std::cos(th_a_) * std::sin(th_c_) * thd_c_) *
           down);
  o.bar_ned = o.pivot_ned + r;
  o.bar_vel_ned = pivot_vel + rd;
  // Platform attitude: heading of the bar, then the swing tilts (rotation about the across axis
  // moves the bar along the line and vice versa).
  const double yaw = p_.line_heading_rad + p_.bar_yaw_rel_line_rad + yaw_;
  o.yaw_rad = yaw_;
  const Eigen::Matrix3d R_yaw = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d R_swing =
      (Eigen::AngleAxisd(th_a_, c_) * Eigen::AngleAxisd(-th_c_, u_)).toRotationMatrix();
  o.R_W_P = R_swing * R_yaw;
  o.bar_axis_ned = o.R_W_P.col(0);
  o.marker_ned = o.bar_ned + o.R_W_P * p_.marker_offset_p;
  // Vertical tag: x_T along the bar, y_T down, z_T = x_T x y_T = -y_P (into the tag).
  Eigen::Matrix3d R_P_Tag;
  R_P_Tag.col(0) = Eigen::Vector3d::UnitX();
  R_P_Tag.col(1) = Eigen::Vector3d::UnitZ();
  R_P_Tag.col(2) = -Eigen::Vector3d::UnitY();
  o.R_W_Tag = o.R_W_P * R_P_Tag;
  o.swing_along_rad = th_a_;
  o.swing_across_rad = th_c_;
}

}  // namespace airdock::world

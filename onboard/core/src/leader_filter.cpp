// SPDX-License-Identifier: MIT
// LeaderFilter: per-axis CV / CA Kalman filters with a GNSS-vision bias, fusion at capture time.
#include "airdock/core/leader_filter.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace airdock::core {

const char* to_string(FusionStatus s) {
  switch (s) {
    case FusionStatus::kFusedCurrent:
      return "FUSED_CURRENT";
    case FusionStatus::kFusedOosm:
      return "FUSED_OOSM";
    case FusionStatus::kFusedInit:
      return "FUSED_INIT";
    case FusionStatus::kRejectNis:
      return "REJECT_NIS";
    case FusionStatus::kRejectCov:
      return "REJECT_COV";
    case FusionStatus::kRejectTooOld:
      return "REJECT_TOO_OLD";
    case FusionStatus::kRejectTooNew:
      return "REJECT_TOO_NEW";
    case FusionStatus::kRejectBadInput:
      return "REJECT_BAD_INPUT";
    case FusionStatus::kCount:
      break;
  }
  return "?";
}

namespace {

constexpr double kInitSigmaP_m = 10.0;
constexpr double kLog2Pi = 1.8378770664093453;
constexpr double kGravity_mps2 = 9.80665;

// State layout per axis (N = 6 CV, 7 CA): kinematic block [p v (a)] of the antenna point (the
// bar's position if it hung straight under the antenna), then b (GNSS-minus-vision receiver
// bias), then the pendulum block [d dd f]: d = horizontal displacement of the bar from under
// the antenna, dd its rate, f the horizontal specific force on the platform (drag / m, m/s^2).
template <int N>
constexpr int kB = N - 4;
template <int N>
constexpr int kD = N - 3;

// Pendulum parameters of one axis (wn = 0: the block is frozen, e.g. the vertical axis).
struct Swing {
  double wn = 0.0;       // sqrt(g / l), rad/s
  double zeta = 0.0;     // damping ratio
  double q_swing = 0.0;  // white specific-force noise driving dd (m^2/s^3): turbulence, gusts
  double q_force = 0.0;  // random walk of f ((m/s^2)^2/s): the mean wind changes slowly
  // The tag is fixed on the swinging platform, m above the bar: it moves by (l - m) / l of the
  // bar's displacement (the lever arm subtracted from it is rotated by yaw only).
  double kappa_vision = 1.0;
};

// exp(A) of a small fixed-size matrix: scaling and squaring with a Taylor series (no heap).
template <int M>
Eigen::Matrix<double, M, M> expm(const Eigen::Matrix<double, M, M>& A) {
  const double nrm = A.cwiseAbs().rowwise().sum().maxCoeff();
  int s = 0;
  if (nrm > 0.25) s = std::min(60, static_cast<int>(std::ceil(std::log2(nrm / 0.25))));
  const Eigen::Matrix<double, M, M> X = A / std::ldexp(1.0, s);
  Eigen::Matrix<double, M, M> E = Eigen::Matrix<double, M, M>::Identity();
  Eigen::Matrix<double, M, M> term = Eigen::Matrix<double, M, M>::Identity();
  for (int k = 1; k <= 12; ++k) {
    term = term * X / static_cast<double>(k);
    E += term;
  }
  for (int k = 0; k < s; ++k) E = E * E;
  return E;
}

// Linearised pendulum under a slowly varying horizontal force (small angle, pivot at rest;
// hil_tests/world zipline: l th'' = -g th + F_h/m - damping, d = l th):
//   d'' = -wn^2 d - 2 zeta wn d' + f + w_swing,   f' = w_force.
// So the steady deflection is f / wn^2 and it persists in the prediction, while the swing
// around it decays with the damping. Discretised exactly (Van Loan) for any dt.
void swing_transition(double dt, const Swing& sw, Eigen::Matrix3d& F, Eigen::Matrix3d& Q) {
  Eigen::Matrix3d A;
  A << 0.0, 1.0, 0.0, -sw.wn * sw.wn, -2.0 * sw.zeta * sw.wn, 1.0, 0.0, 0.0, 0.0;
  Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();
  M.block<3, 3>(0, 0) = -A * dt;
  M(1, 4) = sw.q_swing * dt;  // G Qc G^T
  M(2, 5) = sw.q_force * dt;
  M.block<3, 3>(3, 3) = A.transpose() * dt;
  const Eigen::Matrix<double, 6, 6> E = expm<6>(M);
  F = E.block<3, 3>(3, 3).transpose();
  Q = F * E.block<3, 3>(0, 3);
  Q = 0.5 * (Q + Q.transpose());
}

// Transition and continuous-white-noise covariance of the CV block [p v] and CA block [p v a],
// the bias random walk and the pendulum block.
template <int N>
void transition(double dt, double q_kin, double q_bias, const Swing& sw,
                Eigen::Matrix<double, N, N>& F, Eigen::Matrix<double, N, N>& Q) {
  F.setIdentity();
  Q.setZero();
  const double dt2 = dt * dt;
  const double dt3 = dt2 * dt;
  if constexpr (N == 6) {  // p v b d dd f, white acceleration (q in m^2/s^3)
    F(0, 1) = dt;
    Q(0, 0) = q_kin * dt3 / 3.0;
    Q(0, 1) = Q(1, 0) = q_kin * dt2 / 2.0;
    Q(1, 1) = q_kin * dt;
  } else {  // p v a b d dd f, white jerk (q in m^2/s^5)
    F(0, 1) = dt;
    F(0, 2) = dt2 / 2.0;
    F(1, 2) = dt;
    const double dt4 = dt3 * dt;
    const double dt5 = dt4 * dt;
    Q(0, 0) = q_kin * dt5 / 20.0;
    Q(0, 1) = Q(1, 0) = q_kin * dt4 / 8.0;
    Q(0, 2) = Q(2, 0) = q_kin * dt3 / 6.0;
    Q(1, 1) = q_kin * dt3 / 3.0;
    Q(1, 2) = Q(2, 1) = q_kin * dt2 / 2.0;
    Q(2, 2) = q_kin * dt;
  }
  Q(kB<N>, kB<N>) = q_bias * std::abs(dt);
  if (sw.wn > 0.0) {
    Eigen::Matrix3d Fs;
    Eigen::Matrix3d Qs;
    swing_transition(dt, sw, Fs, Qs);
    F.template block<3, 3>(kD<N>, kD<N>) = Fs;
    Q.template block<3, 3>(kD<N>, kD<N>) = Qs;
  }
}

// u: the known part of the pendulum's forcing (set_swing_input), constant over dt. It enters
// the swing exactly as the f state does, so its response is F's f column times u.
template <int N>
void propagate_axis(Eigen::Matrix<double, N, 1>& x, Eigen::Matrix<double, N, N>& P, double dt,
                    double q_kin, double q_bias, const Swing& sw, double u = 0.0) {
  if (dt == 0.0) return;
  Eigen::Matrix<double, N, N> F;
  Eigen::Matrix<double, N, N> Q;
  transition<N>(dt, q_kin, q_bias, sw, F, Q);
  x = F * x;
  if (sw.wn > 0.0 && u != 0.0) {
    constexpr int d = kD<N>;
    x(d) += F(d, d + 2) * u;
    x(d + 1) += F(d + 1, d + 2) * u;
  }
  P = F * P * F.transpose();
  if (dt > 0.0) P += Q;
}

// Measurement row: GNSS sees the antenna point plus the receiver bias (z = p + b), vision sees
// the bar (z = p + d).
template <int N>
Eigen::Matrix<double, N, 1> h_row(bool gnss, const Swing& sw) {
  Eigen::Matrix<double, N, 1> h = Eigen::Matrix<double, N, 1>::Zero();
  h(0) = 1.0;
  if (gnss) {
    h(kB<N>) = 1.0;
  } else {
    h(kD<N>) = sw.kappa_vision;
  }
  return h;
}

template <int N>
void innovation(const Eigen::Matrix<double, N, 1>& x, const Eigen::Matrix<double, N, N>& P,
                bool gnss, const Swing& sw, double z, double r, double& nu, double& S) {
  const Eigen::Matrix<double, N, 1> h = h_row<N>(gnss, sw);
  nu = z - h.dot(x);
  S = h.dot(P * h) + r;
}

template <int N>
void update_axis(Eigen::Matrix<double, N, 1>& x, Eigen::Matrix<double, N, N>& P, bool gnss,
                 const Swing& sw, double nu, double S) {
  const Eigen::Matrix<double, N, 1> PHt = P * h_row<N>(gnss, sw);
  const Eigen::Matrix<double, N, 1> K = PHt / S;
  x += K * nu;
  P -= K * PHt.transpose();
  P = 0.5 * (P + P.transpose());
  // Cross-covariances of an unobserved state (the bias while only vision arrives) decay
  // geometrically; flush them before they become denormal (x86 denormals cost ~100x).
  P = (P.array().abs() < 1e-100).select(0.0, P);
}

Swing swing_of(const LeaderFilterConfig& c, std::size_t axis) {
  Swing sw;
  if (axis > 1 || !(c.swing_length_m > 0.0)) return sw;  // vertical / disabled: frozen at 0
  sw.wn = std::sqrt(kGravity_mps2 / c.swing_length_m);
  sw.zeta = c.swing_damping_ratio;
  sw.q_swing = c.q_swing_m2ps3;
  const double w2 = sw.wn * sw.wn;
  sw.q_force = c.q_deflection_m2ps * w2 * w2;  // f = wn^2 d_steady
  sw.kappa_vision = std::clamp(1.0 + c.r_marker_P_m.z() / c.swing_length_m, 0.05, 1.0);
  return sw;
}

}  // namespace

LeaderFilter::LeaderFilter(const LeaderFilterConfig& cfg) : cfg_(cfg) {
  reset();
}

void LeaderFilter::reset() {
  init_ = false;
  diverged_ = false;
  reinits_ = 0;
  consecutive_rejects_ = 0;
  src_rejects_.fill(0);
  t_us_ = 0;
  s_ = State{};
  hist_n_ = 0;
  hist_head_ = 0;
  last_fused_us_.fill(INT64_MIN);
  counters_ = FusionCounters{};
  report_ = FusionReport{};
  wave_ = Wave{};
  wave_pending_ = false;
  in_head_ = 0;
  in_n_ = 0;
  in_wrapped_ = false;
}

void LeaderFilter::set_platform_yaw(double yaw_rad) {
  yaw_rad_ = yaw_rad;
  R_W_P_ = rot_z(yaw_rad);
}

Vec3 LeaderFilter::lever(LeaderSource src) const {
  return R_W_P_ * (src == LeaderSource::kGnss ? cfg_.r_antenna_P_m : cfg_.r_marker_P_m);
}

MotionModel LeaderFilter::model(int axis) const {
  const auto k = static_cast<std::size_t>(std::clamp(axis, 0, 2));
  return (cfg_.use_ca_model && s_.ll_ca[k] > s_.ll_cv[k]) ? MotionModel::kConstantAcceleration
                                                          : MotionModel::kConstantVelocity;
}

Vec3 LeaderFilter::bias_m() const {
  Vec3 b;
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    b[i] = model(i) == MotionModel::kConstantAcceleration ? s_.ca[k].x(3) : s_.cv[k].x(2);
  }
  return b;
}

Vec3 LeaderFilter::deflection_m() const {
  Vec3 b;
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    b[i] = model(i) == MotionModel::kConstantAcceleration ? s_.ca[k].x(4) : s_.cv[k].x(3);
  }
  return b;
}

Vec3 LeaderFilter::wave_sigma_m() const {
  if (!cfg_.wave_adapt) return Vec3::Zero();
  return Vec3(std::sqrt(wave_.var[0]), std::sqrt(wave_.var[1]), std::sqrt(wave_.var[2]));
}

Vec3 LeaderFilter::bias_sigma_m() const {
  Vec3 b;
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    b[i] = std::sqrt(model(i) == MotionModel::kConstantAcceleration ? s_.ca[k].P(3, 3)
                                                                    : s_.cv[k].P(2, 2));
  }
  return b;
}

void LeaderFilter::inflate(State& st) const {
  const double k = std::sqrt(cfg_.reject_inflation);
  const double b_max = cfg_.init_sigma_bias_m * cfg_.init_sigma_bias_m;
  for (std::size_t a = 0; a < 3; ++a) {
    // The bias is scaled as well, but never beyond its prior.
    // The pendulum block is left alone: its own dynamics bound it.
    const double kb_cv = std::clamp(std::sqrt(b_max / std::max(st.cv[a].P(2, 2), 1e-30)), 1.0, k);
    Eigen::Matrix<double, 6, 1> dcv;
    dcv << k, k, kb_cv, 1.0, 1.0, 1.0;  // p v b d dd f
    st.cv[a].P = dcv.asDiagonal() * st.cv[a].P * dcv.asDiagonal();
    const double kb_ca = std::clamp(std::sqrt(b_max / std::max(st.ca[a].P(3, 3), 1e-30)), 1.0, k);
    Eigen::Matrix<double, 7, 1> dca;
    dca << k, k, k, kb_ca, 1.0, 1.0, 1.0;  // p v a b d dd f
    st.ca[a].P = dca.asDiagonal() * st.ca[a].P * dca.asDiagonal();
  }
}

bool LeaderFilter::set_swing_input(airdock::micros_t t_us, const Vec3& f_mps2) {
  if (!f_mps2.head<2>().allFinite()) return false;
  if (in_n_ > 0) {
    const Input& last = inputs_[static_cast<std::size_t>((in_head_ + kInputs - 1) % kInputs)];
    if (t_us < last.t_us) return false;
    if (t_us == last.t_us) {  // replaces the newest
      inputs_[static_cast<std::size_t>((in_head_ + kInputs - 1) % kInputs)].u =
          Vec3(f_mps2.x(), f_mps2.y(), 0.0);
      return true;
    }
  }
  inputs_[static_cast<std::size_t>(in_head_)] = Input{t_us, Vec3(f_mps2.x(), f_mps2.y(), 0.0)};
  in_head_ = (in_head_ + 1) % kInputs;
  if (in_n_ == kInputs) in_wrapped_ = true;
  in_n_ = std::min(in_n_ + 1, kInputs);
  return true;
}

Vec3 LeaderFilter::swing_input_mps2(airdock::micros_t t_us) const {
  // The newest input at or before t_us; before the first one 0, unless older ones were dropped
  // (then the oldest kept is the best guess).
  for (int k = in_n_ - 1; k >= 0; --k) {
    const Input& in =
        inputs_[static_cast<std::size_t>((in_head_ - in_n_ + k + 2 * kInputs) % kInputs)];
    if (in.t_us <= t_us) return in.u;
  }
  if (in_wrapped_ && in_n_ > 0)
    return inputs_[static_cast<std::size_t>((in_head_ - in_n_ + 2 * kInputs) % kInputs)].u;
  return Vec3::Zero();
}

void LeaderFilter::propagate(State& st, airdock::micros_t t0_us, airdock::micros_t t1_us) const {
  if (t1_us == t0_us) return;
  const bool pendulum = cfg_.swing_length_m > 0.0;
  auto step = [&](airdock::micros_t a, airdock::micros_t b, const Vec3& u) {
    const double dt_s = airdock::to_seconds(b - a);
    for (std::size_t k = 0; k < 3; ++k) {
      const int i = static_cast<int>(k);
      const Swing sw = swing_of(cfg_, k);
      propagate_axis<6>(st.cv[k].x, st.cv[k].P, dt_s, cfg_.q_acc_m2ps3, cfg_.q_bias_m2ps, sw, u[i]);
      propagate_axis<7>(st.ca[k].x, st.ca[k].P, dt_s, cfg_.q_jerk_m2ps5, cfg_.q_bias_m2ps, sw,
                        u[i]);
    }
  };
  Vec3 u = pendulum ? swing_input_mps2(t0_us) : Vec3::Zero();
  airdock::micros_t a = t0_us;
  if (pendulum && t1_us > t0_us) {
    // Piecewise over the input changes in (t0, t1] (a change at t1 counts here, not in the
    // next interval: the same changes are counted whichever samples split the time line, so an
    // out-of-sequence replay equals in-order fusion); each change du adds the input's relative
    // error (swing_input_rel_sigma du)^2 to the remainder f (a multiplicative error).
    const double rs2 = cfg_.swing_input_rel_sigma * cfg_.swing_input_rel_sigma;
    for (int k = 0; k < in_n_; ++k) {
      const Input& in =
          inputs_[static_cast<std::size_t>((in_head_ - in_n_ + k + 2 * kInputs) % kInputs)];
      if (in.t_us <= t0_us) continue;
      if (in.t_us > t1_us) break;
      step(a, in.t_us, u);
      const Vec3 du = in.u - u;
      for (std::size_t ax = 0; ax < 2; ++ax) {
        const double v = rs2 * du[static_cast<int>(ax)] * du[static_cast<int>(ax)];
        st.cv[ax].P(kD<6> + 2, kD<6> + 2) += v;
        st.ca[ax].P(kD<7> + 2, kD<7> + 2) += v;
      }
      u = in.u;
      a = in.t_us;
    }
  }
  step(a, t1_us, u);
}

void LeaderFilter::initialise(const Sample& s) {
  s_ = State{};
  const Vec3 p0 = s.z - lever(s.src);
  for (std::size_t k = 0; k < 3; ++k) {
    const int i = static_cast<int>(k);
    // Pendulum prior: the steady deflection f / wn^2 within init_sigma_deflection_m, the swing
    // around it within its stationary amplitude sqrt(q_swing / (4 zeta wn^3)).
    const Swing sw = swing_of(cfg_, k);
    double var_d = 0.0, var_dd = 0.0, var_f = 0.0, cov_df = 0.0, d0 = 0.0;
    if (sw.wn > 0.0) {
      const double var_sw = sw.q_swing / (4.0 * std::max(sw.zeta, 1e-3) * sw.wn * sw.wn * sw.wn);
      // The known input u (set_swing_input) sets the steady deflection u / wn^2; its relative
      // error widens the remainder's prior as each later change of u does (propagate).
      const double w2 = sw.wn * sw.wn;
      const double u = swing_input_mps2(s.t_us)[i];
      d0 = u / w2;
      const double e = cfg_.swing_input_rel_sigma * d0;
      const double var_defl = cfg_.init_sigma_deflection_m * cfg_.init_sigma_deflection_m + e * e;
      cov_df = w2 * var_defl;
      var_d = var_defl + var_sw;
      var_dd = w2 * var_sw;
      var_f = w2 * w2 * var_defl;
    }
    const double vp = kInitSigmaP_m * kInitSigmaP_m;
    const double vv = cfg_.init_sigma_v_mps * cfg_.init_sigma_v_mps;
    const double vb = cfg_.init_sigma_bias_m * cfg_.init_sigma_bias_m;
    s_.cv[k].x << p0[i], 0.0, 0.0, d0, 0.0, 0.0;
    Eigen::Matrix<double, 6, 1> dcv;
    dcv << vp, vv, vb, var_d, var_dd, var_f;
    s_.cv[k].P = dcv.asDiagonal();
    // d and f are correlated in the prior (d ~ f / wn^2 at rest).
    s_.cv[k].P(3, 5) = s_.cv[k].P(5, 3) = cov_df;
    s_.ca[k].x << p0[i], 0.0, 0.0, 0.0, d0, 0.0, 0.0;
    Eigen::Matrix<double, 7, 1> dca;
    dca << vp, vv, cfg_.init_sigma_a_mps2 * cfg_.init_sigma_a_mps2, vb, var_d, var_dd, var_f;
    s_.ca[k].P = dca.asDiagonal();
    s_.ca[k].P(4, 6) = s_.ca[k].P(6, 4) = cov_df;
  }
  hist_n_ = 0;
  hist_head_ = 0;
  // Keep the prior as the "before" state of the first slot: an OOSM older than the first
  // sample is then "too old" (t_before == t).
  Slot& slot = hist_[0];
  slot.s = s;
  slot.before = s_;
  slot.t_before_us = s.t_us;
  hist_head_ = 1 % kHistory;
  hist_n_ = 1;
  t_us_ = s.t_us;
  airdock::micros_t t = t_us_;
  fuse_now(s_, t, s, false);
  init_ = true;
}

// Covariance matching of the line's waves (header, docs/core.md "Line waves"): the GNSS
// innovation's variance is h P h^T + r_gnss + sigma_w^2 (the antenna rides the wave; the prior
// innovation is taken before the update). S already holds h P h^T + r_gnss + r_wave, so the
// expected variance without the wave is S - r_wave. The innovation's variance is taken about
// its own exponentially weighted mean, so a manoeuvre (innovations of one sign) is not taken
// for a wave. Only the GNSS is used: its sigma is the receiver's, while the tag's variance is
// dominated by the inflated attitude model. The sample is clipped at the gate (an outlier that
// passed is not a wave).
void LeaderFilter::update_wave_variance(const Sample& s, const Vec3& nu, const Vec3& S,
                                        const Vec3& r_wave) {
  Wave& w = wave_;
  const double dt =
      w.t_us == INT64_MIN ? 0.2 : std::clamp(airdock::to_seconds(s.t_us - w.t_us), 0.0, 1.0);
  w.t_us = std::max(w.t_us, s.t_us);
  const double alpha = 1.0 - std::exp(-std::max(dt, 0.05) / std::max(cfg_.wave_time_s, 1e-3));
  const double alpha_mean =
      1.0 - std::exp(-std::max(dt, 0.05) / std::max(cfg_.wave_mean_time_s, 1e-3));
  const double var_max = cfg_.wave_sigma_max_m * cfg_.wave_sigma_max_m;
  for (std::size_t k = 0; k < 3; ++k) {
    const int i = static_cast<int>(k);
    const double lim = std::sqrt(cfg_.nis_gate * S[i]);
    const double n = std::clamp(nu[i], -lim, lim);
    w.m1[k] += alpha_mean * (n - w.m1[k]);
    w.ms[k] += alpha * (S[i] - r_wave[i] - w.ms[k]);
    w.mr[k] += alpha * (s.r[i] - w.mr[k]);
    // Variance about the (faster) running mean: a step or a ramp goes into the mean within
    // ~wave_mean_time_s, a wave of >= 0.5 Hz mostly does not (gain 0.3 at 0.5 Hz, 1 s).
    w.m2c[k] += alpha * ((n - w.m1[k]) * (n - w.m1[k]) - w.m2c[k]);
    const double var_nu = w.m2c[k];
    const double excess = var_nu - w.ms[k] - cfg_.wave_detect_ratio * w.mr[k];
    w.var[k] = std::clamp(excess, 0.0, var_max);
  }
}

// Fuses s into st (at t_st <= s.t_us). gate = false re-fuses a previously accepted sample.
FusionStatus LeaderFilter::fuse_now(State& st, airdock::micros_t& t_st, const Sample& s,
                                    bool gate) {
  State tmp = st;
  propagate(tmp, t_st, s.t_us);
  const bool gnss = s.src == LeaderSource::kGnss;
  const Vec3 zc = s.z - lever(s.src);
  double nis = 0.0;
  Vec3 nu_sel;
  Vec3 S_sel;
  std::array<double, 3> nu_cv{}, S_cv{}, nu_ca{}, S_ca{};
  // The line's waves as coloured measurement noise of the estimated variance (header).
  Vec3 r_wave = Vec3::Zero();
  if (cfg_.wave_adapt) {
    for (int i = 0; i < 3; ++i) {
      r_wave[i] = cfg_.wave_corr_factor * wave_.var[static_cast<std::size_t>(i)];
    }
  }
  for (std::size_t k = 0; k < 3; ++k) {
    const int i = static_cast<int>(k);
    const Swing sw = swing_of(cfg_, k);
    const double r = s.r[i] + r_wave[i];
    innovation<6>(tmp.cv[k].x, tmp.cv[k].P, gnss, sw, zc[i], r, nu_cv[k], S_cv[k]);
    innovation<7>(tmp.ca[k].x, tmp.ca[k].P, gnss, sw, zc[i], r, nu_ca[k], S_ca[k]);
    if (!(S_cv[k] > 0.0) || !(S_ca[k] > 0.0) || !std::isfinite(S_cv[k]) ||
        !std::isfinite(S_ca[k])) {
      return FusionStatus::kRejectCov;
    }
    const bool ca = cfg_.use_ca_model && tmp.ll_ca[k] > tmp.ll_cv[k];
    nu_sel[i] = ca ? nu_ca[k] : nu_cv[k];
    S_sel[i] = ca ? S_ca[k] : S_cv[k];
    nis += nu_sel[i] * nu_sel[i] / S_sel[i];
  }
  if (gate && gnss && cfg_.wave_adapt && wave_pending_) {
    wave_pending_ = false;
    update_wave_variance(s, nu_sel, S_sel, r_wave);
  }
  if (gate) {
    report_.innovation_m = nu_sel;
    report_.innovation_var_m2 = S_sel;
    report_.nis = nis;
    report_.test_ratio = nis / cfg_.nis_gate;
    if (!(nis <= cfg_.nis_gate)) return FusionStatus::kRejectNis;
  }
  for (std::size_t k = 0; k < 3; ++k) {
    const Swing sw = swing_of(cfg_, k);
    update_axis<6>(tmp.cv[k].x, tmp.cv[k].P, gnss, sw, nu_cv[k], S_cv[k]);
    update_axis<7>(tmp.ca[k].x, tmp.ca[k].P, gnss, sw, nu_ca[k], S_ca[k]);
    // Exponentially weighted innovation log-likelihood of each model (model choice).
    const double f = cfg_.model_forget;
    tmp.ll_cv[k] =
        f * tmp.ll_cv[k] - 0.5 * (nu_cv[k] * nu_cv[k] / S_cv[k] + std::log(S_cv[k]) + kLog2Pi);
    tmp.ll_ca[k] =
        f * tmp.ll_ca[k] - 0.5 * (nu_ca[k] * nu_ca[k] / S_ca[k] + std::log(S_ca[k]) + kLog2Pi);
  }
  st = tmp;
  t_st = s.t_us;
  return FusionStatus::kFusedCurrent;
}

FusionStatus LeaderFilter::fuse(const Sample& s, airdock::micros_t now_us) {
  report_.source = s.src;
  // A run of rejects of one source is the fading memory's (a manoeuvre: ramp, speed change),
  // not a wave: a wave's larger innovations alternate with accepted ones, so only the first
  // rejects of a run teach the wave estimate.
  wave_pending_ =
      src_rejects_[static_cast<std::size_t>(s.src)] < std::max(1, cfg_.inflate_after_rejects);
  FusionStatus st = FusionStatus::kRejectBadInput;
  auto finish = [&](FusionStatus r) {
    report_.status = r;
    ++counters_.n[static_cast<std::size_t>(s.src)][static_cast<std::size_t>(r)];
    auto& run = src_rejects_[static_cast<std::size_t>(s.src)];
    if (is_fused(r)) {
      consecutive_rejects_ = 0;
      run = 0;
      auto& last = last_fused_us_[static_cast<std::size_t>(s.src)];
      last = std::max(last, s.t_us);
    } else if (r == FusionStatus::kRejectNis || r == FusionStatus::kRejectCov) {
      ++consecutive_rejects_;
      ++run;
    }
    return r;
  };
  if (!s.z.allFinite() || !s.r.allFinite() || !(s.r.minCoeff() > 0.0)) return finish(st);
  if (s.t_us > now_us + cfg_.max_future_us) return finish(FusionStatus::kRejectTooNew);
  if (s.t_us < now_us - cfg_.max_delay_us) return finish(FusionStatus::kRejectTooOld);
  // Diverged: max_consecutive_rejects in a row, of all samples or of one source (the other
  // source's accepted samples must not hide a source that disagrees for good).
  if (!init_ || consecutive_rejects_ >= cfg_.max_consecutive_rejects) {
    if (init_) {
      diverged_ = true;
      ++reinits_;
    }
    consecutive_rejects_ = 0;
    src_rejects_.fill(0);
    initialise(s);
    return finish(FusionStatus::kFusedInit);
  }
  const bool inflating =
      cfg_.inflate_after_rejects > 0 &&
      src_rejects_[static_cast<std::size_t>(s.src)] + 1 >= cfg_.inflate_after_rejects &&
      cfg_.reject_inflation > 1.0;
  constexpr int kMaxInflations = 3;
  const int n_inflations =
      consecutive_rejects_ < src_rejects_[static_cast<std::size_t>(s.src)] ? kMaxInflations : 1;
  if (s.t_us >= t_us_ && inflating) {
    // A run of rejects of this source: if this sample fails the gate too, admit more
    // uncertainty (fading memory) and gate it again against the inflated covariance. The run is
    // counted per source: GNSS rejected again and again while the tag keeps fusing (or the
    // reverse) means the two disagree, i.e. the GNSS-vision bias is wrong, so the bias is
    // inflated too (up to its prior); a global count would be reset by the other source's
    // accepted samples and leave the filter rejecting one source for the whole mission.
    // One inflation (variance x reject_inflation) per sample, so that a gross jump (metres)
    // still exhausts max_consecutive_rejects and re-initialises (flagged as diverged); up to
    // kMaxInflations while the other source keeps fusing in between (its updates shrink the
    // covariance again: six tags per GNSS fix would undo one inflation each time).
    for (int n = 0; n < n_inflations; ++n) {
      State probe = s_;
      airdock::micros_t t_probe = t_us_;
      if (fuse_now(probe, t_probe, s, true) != FusionStatus::kRejectNis) break;
      inflate(s_);
    }
  }
  if (s.t_us >= t_us_) {
    const State before = s_;
    const airdock::micros_t t_before = t_us_;
    st = fuse_now(s_, t_us_, s, true);
    if (is_fused(st)) {
      Slot& slot = hist_[static_cast<std::size_t>(hist_head_)];
      slot.s = s;
      slot.before = before;
      slot.t_before_us = t_before;
      hist_head_ = (hist_head_ + 1) % kHistory;
      hist_n_ = std::min(hist_n_ + 1, kHistory);
    }
    return finish(st);
  }
  // Out of sequence: find the first buffered sample newer than s (chronological order).
  auto slot_at = [&](int k) -> Slot& {
    return hist_[static_cast<std::size_t>((hist_head_ - hist_n_ + k + 2 * kHistory) % kHistory)];
  };
  int j = -1;
  for (int k = 0; k < hist_n_; ++k) {
    if (slot_at(k).s.t_us > s.t_us) {
      j = k;
      break;
    }
  }
  if (j < 0 || slot_at(j).t_before_us > s.t_us) return finish(FusionStatus::kRejectTooOld);
  State base = slot_at(j).before;
  if (inflating) {
    // The same fading memory for a late sample, applied to the snapshot it is fused into (the
    // GNSS, 50-150 ms late behind 40 ms tags, is nearly always out of sequence: without this a
    // run of GNSS rejects never inflated anything).
    for (int n = 0; n < n_inflations; ++n) {
      State probe = base;
      airdock::micros_t t_probe = slot_at(j).t_before_us;
      if (fuse_now(probe, t_probe, s, true) != FusionStatus::kRejectNis) break;
      inflate(base);
    }
  }
  State st_new = base;
  airdock::micros_t t_new = slot_at(j).t_before_us;
  const FusionStatus r = fuse_now(st_new, t_new, s, true);
  if (!is_fused(r)) return finish(r);
  slot_at(j).before = base;  // s was fused into the (possibly inflated) snapshot
  // Re-fuse the later samples on top (they were accepted before; not gated again) and rebuild
  // the chain of "before" states with s inserted at position j.
  std::array<Sample, kHistory> later{};
  const int n_later = hist_n_ - j;
  for (int k = 0; k < n_later; ++k) later[static_cast<std::size_t>(k)] = slot_at(j + k).s;
  const State st_before_s = slot_at(j).before;
  const airdock::micros_t t_before_s = slot_at(j).t_before_us;
  // Drop slots j.. and rebuild.
  hist_head_ = (hist_head_ - n_later + kHistory) % kHistory;
  hist_n_ = j;
  auto push = [&](const Sample& smp, const State& before, airdock::micros_t tb) {
    Slot& slot = hist_[static_cast<std::size_t>(hist_head_)];
    slot.s = smp;
    slot.before = before;
    slot.t_before_us = tb;
    hist_head_ = (hist_head_ + 1) % kHistory;
    hist_n_ = std::min(hist_n_ + 1, kHistory);
  };
  push(s, st_before_s, t_before_s);
  for (int k = 0; k < n_later; ++k) {
    const Sample& smp = later[static_cast<std::size_t>(k)];
    push(smp, st_new, t_new);
    fuse_now(st_new, t_new, smp, false);
  }
  s_ = st_new;
  t_us_ = t_new;
  return finish(FusionStatus::kFusedOosm);
}

FusionStatus LeaderFilter::fuse_gnss(airdock::micros_t t_capture_us, const Vec3& p_antenna_m,
                                     const Vec3& sigma_m, airdock::micros_t now_us) {
  return fuse(Sample{t_capture_us, LeaderSource::kGnss, p_antenna_m, sigma_m.cwiseAbs2()}, now_us);
}

FusionStatus LeaderFilter::fuse_vision(airdock::micros_t t_capture_us, const Vec3& p_tag_m,
                                       const Vec3& sigma_m, airdock::micros_t now_us) {
  return fuse(Sample{t_capture_us, LeaderSource::kVision, p_tag_m, sigma_m.cwiseAbs2()}, now_us);
}

Vec3 LeaderFilter::vision_attitude_variance(const Vec3& r) const {
  if (!(cfg_.vision_att_corr_factor > 0.0) || !r.allFinite()) return Vec3::Zero();
  // e = delta_theta x r = -[r]x delta_theta; Cov(e) = [r]x Sigma [r]x^T with Sigma diagonal.
  const Vec3 s2 = cfg_.vision_att_sigma_rad.cwiseAbs2();
  const Vec3 r2 = r.cwiseAbs2();
  const Vec3 var(s2.y() * r2.z() + s2.z() * r2.y(), s2.x() * r2.z() + s2.z() * r2.x(),
                 s2.x() * r2.y() + s2.y() * r2.x());
  return cfg_.vision_att_corr_factor * var;
}

FusionStatus LeaderFilter::fuse_vision(airdock::micros_t t_capture_us, const Vec3& p_tag_m,
                                       const Vec3& sigma_m, airdock::micros_t now_us,
                                       const Vec3& p_camera_m) {
  if (!p_camera_m.allFinite()) return fuse_vision(t_capture_us, p_tag_m, sigma_m, now_us);
  const Vec3 r = sigma_m.cwiseAbs2() + vision_attitude_variance(p_tag_m - p_camera_m);
  return fuse(Sample{t_capture_us, LeaderSource::kVision, p_tag_m, r}, now_us);
}

Expected<LeaderPrediction, PredictError> LeaderFilter::predict(airdock::micros_t t_us) const {
  if (!init_) return unexpected(PredictError::kNotInitialised);
  if (t_us - t_us_ > cfg_.max_ahead_us) return unexpected(PredictError::kTooFarAhead);
  if (t_us_ - t_us > cfg_.max_delay_us) return unexpected(PredictError::kTooOld);
  const double dt = airdock::to_seconds(t_us - t_us_);
  // The newest input is held over the prediction (the best guess of a gust's course: the
  // turbulence's correlation time L_u / W is ~4 s at 5 m/s).
  const Vec3 u = swing_input_mps2(t_us);
  LeaderPrediction out;
  out.t_us = t_us;
  out.cov_p_m2.setZero();
  out.cov_v_m2ps2.setZero();
  // The bar is the antenna point plus the pendulum displacement: p + d, v + dd, a + dd'.
  for (std::size_t k = 0; k < 3; ++k) {
    const int i = static_cast<int>(k);
    const Swing sw = swing_of(cfg_, k);
    auto fill = [&](const auto& x, const auto& P, int n_kin) {
      constexpr int N = std::remove_reference_t<decltype(x)>::RowsAtCompileTime;
      const int d = kD<N>;
      out.p_m[i] = x(0) + x(d);
      out.v_mps[i] = x(1) + x(d + 1);
      const double dd2 = -sw.wn * sw.wn * x(d) - 2.0 * sw.zeta * sw.wn * x(d + 1) + x(d + 2) + u[i];
      out.a_mps2[i] = (n_kin == 3 ? x(2) : 0.0) + (sw.wn > 0.0 ? dd2 : 0.0);
      // The wave's displacement at t is unknown (it is not a state): its variance is added.
      const double wave = cfg_.wave_adapt ? wave_.var[k] : 0.0;
      out.cov_p_m2(i, i) = P(0, 0) + 2.0 * P(0, d) + P(d, d) + wave;
      out.cov_v_m2ps2(i, i) = P(1, 1) + 2.0 * P(1, d + 1) + P(d + 1, d + 1);
    };
    if (model(i) == MotionModel::kConstantAcceleration) {
      Eigen::Matrix<double, 7, 1> x = s_.ca[k].x;
      Eigen::Matrix<double, 7, 7> P = s_.ca[k].P;
      propagate_axis<7>(x, P, dt, cfg_.q_jerk_m2ps5, cfg_.q_bias_m2ps, sw, u[i]);
      fill(x, P, 3);
    } else {
      Eigen::Matrix<double, 6, 1> x = s_.cv[k].x;
      Eigen::Matrix<double, 6, 6> P = s_.cv[k].P;
      propagate_axis<6>(x, P, dt, cfg_.q_acc_m2ps3, cfg_.q_bias_m2ps, sw, u[i]);
      fill(x, P, 2);
    }
  }
  return out;
}

}  // namespace airdock::core

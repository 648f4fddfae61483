// SPDX-License-Identifier: MIT
// LeaderFilter: per-axis CV / CA Kalman filters with a GNSS-vision bias, fusion at capture time.
#include "airdock/core/leader_filter.hpp"

#include <algorithm>
#include <cmath>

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

// Transition and continuous-white-noise covariance of the CV block [p v] and CA block [p v a].
template <int N>
void transition(double dt, double q_kin, double q_bias, Eigen::Matrix<double, N, N>& F,
                Eigen::Matrix<double, N, N>& Q) {
  F.setIdentity();
  Q.setZero();
  const double dt2 = dt * dt;
  const double dt3 = dt2 * dt;
  if constexpr (N == 3) {  // p v b, white acceleration (q in m^2/s^3)
    F(0, 1) = dt;
    Q(0, 0) = q_kin * dt3 / 3.0;
    Q(0, 1) = Q(1, 0) = q_kin * dt2 / 2.0;
    Q(1, 1) = q_kin * dt;
  } else {  // p v a b, white jerk (q in m^2/s^5)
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
  Q(N - 1, N - 1) = q_bias * std::abs(dt);
}

template <int N>
void propagate_axis(Eigen::Matrix<double, N, 1>& x, Eigen::Matrix<double, N, N>& P, double dt,
                    double q_kin, double q_bias) {
  if (dt == 0.0) return;
  Eigen::Matrix<double, N, N> F;
  Eigen::Matrix<double, N, N> Q;
  transition<N>(dt, q_kin, q_bias, F, Q);
  x = F * x;
  P = F * P * F.transpose();
  if (dt > 0.0) P += Q;
}

// Innovation of a scalar measurement z = p (+ b if with_bias).
template <int N>
void innovation(const Eigen::Matrix<double, N, 1>& x, const Eigen::Matrix<double, N, N>& P,
                bool with_bias, double z, double r, double& nu, double& S) {
  double hx = x(0);
  double hph = P(0, 0);
  if (with_bias) {
    hx += x(N - 1);
    hph += 2.0 * P(0, N - 1) + P(N - 1, N - 1);
  }
  nu = z - hx;
  S = hph + r;
}

template <int N>
void update_axis(Eigen::Matrix<double, N, 1>& x, Eigen::Matrix<double, N, N>& P, bool with_bias,
                 double nu, double S) {
  Eigen::Matrix<double, N, 1> PHt = P.col(0);
  if (with_bias) PHt += P.col(N - 1);
  const Eigen::Matrix<double, N, 1> K = PHt / S;
  x += K * nu;
  P -= K * PHt.transpose();
  P = 0.5 * (P + P.transpose());
  // Cross-covariances of an unobserved state (the bias while only vision arrives) decay
  // geometrically; flush them before they become denormal (x86 denormals cost ~100x).
  P = (P.array().abs() < 1e-100).select(0.0, P);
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
    const double kb_cv = std::clamp(std::sqrt(b_max / std::max(st.cv[a].P(2, 2), 1e-30)), 1.0, k);
    Eigen::Vector3d dcv(k, k, kb_cv);  // p v b
    st.cv[a].P = dcv.asDiagonal() * st.cv[a].P * dcv.asDiagonal();
    const double kb_ca = std::clamp(std::sqrt(b_max / std::max(st.ca[a].P(3, 3), 1e-30)), 1.0, k);
    Eigen::Vector4d dca(k, k, k, kb_ca);  // p v a b
    st.ca[a].P = dca.asDiagonal() * st.ca[a].P * dca.asDiagonal();
  }
}

void LeaderFilter::propagate(State& st, double dt_s) const {
  for (std::size_t k = 0; k < 3; ++k) {
    propagate_axis<3>(st.cv[k].x, st.cv[k].P, dt_s, cfg_.q_acc_m2ps3, cfg_.q_bias_m2ps);
    propagate_axis<4>(st.ca[k].x, st.ca[k].P, dt_s, cfg_.q_jerk_m2ps5, cfg_.q_bias_m2ps);
  }
}

void LeaderFilter::initialise(const Sample& s) {
  s_ = State{};
  const Vec3 p0 = s.z - lever(s.src);
  for (std::size_t k = 0; k < 3; ++k) {
    const int i = static_cast<int>(k);
    s_.cv[k].x << p0[i], 0.0, 0.0;
    s_.cv[k].P = Eigen::Vector3d(kInitSigmaP_m * kInitSigmaP_m,
                                 cfg_.init_sigma_v_mps * cfg_.init_sigma_v_mps,
                                 cfg_.init_sigma_bias_m * cfg_.init_sigma_bias_m)
                     .asDiagonal();
    s_.ca[k].x << p0[i], 0.0, 0.0, 0.0;
    s_.ca[k].P = Eigen::Vector4d(kInitSigmaP_m * kInitSigmaP_m,
                                 cfg_.init_sigma_v_mps * cfg_.init_sigma_v_mps,
                                 cfg_.init_sigma_a_mps2 * cfg_.init_sigma_a_mps2,
                                 cfg_.init_sigma_bias_m * cfg_.init_sigma_bias_m)
                     .asDiagonal();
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

// Fuses s into st (at t_st <= s.t_us). gate = false re-fuses a previously accepted sample.
FusionStatus LeaderFilter::fuse_now(State& st, airdock::micros_t& t_st, const Sample& s,
                                    bool gate) {
  State tmp = st;
  propagate(tmp, airdock::to_seconds(s.t_us - t_st));
  const bool with_bias = s.src == LeaderSource::kGnss;
  const Vec3 zc = s.z - lever(s.src);
  double nis = 0.0;
  Vec3 nu_sel;
  Vec3 S_sel;
  std::array<double, 3> nu_cv{}, S_cv{}, nu_ca{}, S_ca{};
  for (std::size_t k = 0; k < 3; ++k) {
    const int i = static_cast<int>(k);
    innovation<3>(tmp.cv[k].x, tmp.cv[k].P, with_bias, zc[i], s.r[i], nu_cv[k], S_cv[k]);
    innovation<4>(tmp.ca[k].x, tmp.ca[k].P, with_bias, zc[i], s.r[i], nu_ca[k], S_ca[k]);
    if (!(S_cv[k] > 0.0) || !(S_ca[k] > 0.0) || !std::isfinite(S_cv[k]) ||
        !std::isfinite(S_ca[k])) {
      return FusionStatus::kRejectCov;
    }
    const bool ca = cfg_.use_ca_model && tmp.ll_ca[k] > tmp.ll_cv[k];
    nu_sel[i] = ca ? nu_ca[k] : nu_cv[k];
    S_sel[i] = ca ? S_ca[k] : S_cv[k];
    nis += nu_sel[i] * nu_sel[i] / S_sel[i];
  }
  if (gate) {
    report_.innovation_m = nu_sel;
    report_.innovation_var_m2 = S_sel;
    report_.nis = nis;
    report_.test_ratio = nis / cfg_.nis_gate;
    if (!(nis <= cfg_.nis_gate)) return FusionStatus::kRejectNis;
  }
  for (std::size_t k = 0; k < 3; ++k) {
    update_axis<3>(tmp.cv[k].x, tmp.cv[k].P, with_bias, nu_cv[k], S_cv[k]);
    update_axis<4>(tmp.ca[k].x, tmp.ca[k].P, with_bias, nu_ca[k], S_ca[k]);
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
  LeaderPrediction out;
  out.t_us = t_us;
  out.cov_p_m2.setZero();
  out.cov_v_m2ps2.setZero();
  for (std::size_t k = 0; k < 3; ++k) {
    const int i = static_cast<int>(k);
    if (model(i) == MotionModel::kConstantAcceleration) {
      Eigen::Vector4d x = s_.ca[k].x;
      Eigen::Matrix4d P = s_.ca[k].P;
      propagate_axis<4>(x, P, dt, cfg_.q_jerk_m2ps5, cfg_.q_bias_m2ps);
      out.p_m[i] = x(0);
      out.v_mps[i] = x(1);
      out.a_mps2[i] = x(2);
      out.cov_p_m2(i, i) = P(0, 0);
      out.cov_v_m2ps2(i, i) = P(1, 1);
    } else {
      Eigen::Vector3d x = s_.cv[k].x;
      Eigen::Matrix3d P = s_.cv[k].P;
      propagate_axis<3>(x, P, dt, cfg_.q_acc_m2ps3, cfg_.q_bias_m2ps);
      out.p_m[i] = x(0);
      out.v_mps[i] = x(1);
      out.a_mps2[i] = 0.0;
      out.cov_p_m2(i, i) = P(0, 0);
      out.cov_v_m2ps2(i, i) = P(1, 1);
    }
  }
  return out;
}

}  // namespace airdock::core

// SPDX-License-Identifier: MIT
// Closed-form minimum-jerk primitives, from Mueller, Hehn, D'Andrea (T-RO 2015), §III.
#include "airdock/core/min_jerk.hpp"

#include <algorithm>
#include <cmath>

namespace airdock::core {

double MinJerkAxis::pos(double t) const {
  // Horner form of alpha/120 t^5 + beta/24 t^4 + gamma/6 t^3 + a0/2 t^2 + v0 t + p0.
  return p0 + t * (v0 + t * (a0 / 2.0 + t * (gamma / 6.0 + t * (beta / 24.0 + t * alpha / 120.0))));
}
double MinJerkAxis::vel(double t) const {
  return v0 + t * (a0 + t * (gamma / 2.0 + t * (beta / 6.0 + t * alpha / 24.0)));
}
double MinJerkAxis::acc(double t) const {
  return a0 + t * (gamma + t * (beta / 2.0 + t * alpha / 6.0));
}
double MinJerkAxis::jerk(double t) const {
  return gamma + t * (beta + t * alpha / 2.0);
}

double MinJerkAxis::cost() const {
  // Integral of (alpha/2 t^2 + beta t + gamma)^2 over [0, T] (cf. paper Eq. 21):
  // gamma^2 T + beta gamma T^2 + (beta^2 + alpha gamma) T^3/3 + alpha beta T^4/4
  // + alpha^2 T^5/20.
  const double T2 = T * T;
  const double T3 = T2 * T;
  return gamma * gamma * T + beta * gamma * T2 + (beta * beta + alpha * gamma) * T3 / 3.0 +
         alpha * beta * T2 * T2 / 4.0 + alpha * alpha * T3 * T2 / 20.0;
}

namespace {
bool finite_all(std::initializer_list<double> xs) {
  return std::all_of(xs.begin(), xs.end(), [](double x) { return std::isfinite(x); });
}
}  // namespace

Expected<MinJerkAxis, MinJerkError> min_jerk_free_acc(const AxisState& s0, double pf, double vf,
                                                      double T_s) {
  if (!std::isfinite(T_s) || T_s < kMinDuration_s) return unexpected(MinJerkError::kBadDuration);
  if (!finite_all({s0.p, s0.v, s0.a, pf, vf})) return unexpected(MinJerkError::kNonFinite);
  const double T = T_s;
  const double T2 = T * T;
  const double T3 = T2 * T;
  const double T5 = T3 * T2;
  // Paper Eq. 23-24: differences to the unforced motion, then the free-acceleration solution
  // (which satisfies j(T) = 0, the optimality condition for the free terminal acceleration).
  const double dp = pf - s0.p - s0.v * T - 0.5 * s0.a * T2;
  const double dv = vf - s0.v - s0.a * T;
  MinJerkAxis ax;
  ax.p0 = s0.p;
  ax.v0 = s0.v;
  ax.a0 = s0.a;
  ax.T = T;
  ax.alpha = (320.0 * dp - 120.0 * T * dv) / T5;
  ax.beta = (-200.0 * T * dp + 72.0 * T2 * dv) / T5;
  ax.gamma = (40.0 * T2 * dp - 12.0 * T3 * dv) / T5;
  return ax;
}

Expected<MinJerkAxis, MinJerkError> min_jerk_full(const AxisState& s0, double pf, double vf,
                                                  double af, double T_s) {
  if (!std::isfinite(T_s) || T_s < kMinDuration_s) return unexpected(MinJerkError::kBadDuration);
  if (!finite_all({s0.p, s0.v, s0.a, pf, vf, af})) return unexpected(MinJerkError::kNonFinite);
  const double T = T_s;
  const double T2 = T * T;
  const double T3 = T2 * T;
  const double T4 = T2 * T2;
  const double T5 = T4 * T;
  const double dp = pf - s0.p - s0.v * T - 0.5 * s0.a * T2;
  const double dv = vf - s0.v - s0.a * T;
  const double da = af - s0.a;
  // Paper Eq. 22.
  MinJerkAxis ax;
  ax.p0 = s0.p;
  ax.v0 = s0.v;
  ax.a0 = s0.a;
  ax.T = T;
  ax.alpha = (720.0 * dp - 360.0 * T * dv + 60.0 * T2 * da) / T5;
  ax.beta = (-360.0 * T * dp + 168.0 * T2 * dv - 24.0 * T3 * da) / T5;
  ax.gamma = (60.0 * T2 * dp - 24.0 * T3 * dv + 3.0 * T4 * da) / T5;
  return ax;
}

Vec3 Primitive3::pos(double t) const {
  return {axis[0].pos(t), axis[1].pos(t), axis[2].pos(t)};
}
Vec3 Primitive3::vel(double t) const {
  return {axis[0].vel(t), axis[1].vel(t), axis[2].vel(t)};
}
Vec3 Primitive3::acc(double t) const {
  return {axis[0].acc(t), axis[1].acc(t), axis[2].acc(t)};
}
Vec3 Primitive3::jerk(double t) const {
  return {axis[0].jerk(t), axis[1].jerk(t), axis[2].jerk(t)};
}
Vec3 Primitive3::snap(double t) const {
  return {axis[0].snap(t), axis[1].snap(t), axis[2].snap(t)};
}

RefState Primitive3::sample(double t) const {
  const double tc = std::clamp(t, 0.0, T_s);
  RefState r;
  r.p_m = pos(tc);
  r.v_mps = vel(tc);
  r.a_mps2 = acc(tc);
  r.j_mps3 = jerk(tc);
  return r;
}

double Primitive3::cost() const {
  return axis[0].cost() + axis[1].cost() + axis[2].cost();
}

Expected<Primitive3, MinJerkError> min_jerk_free_acc(const Vec3& p0, const Vec3& v0, const Vec3& a0,
                                                     const Vec3& pf, const Vec3& vf, double T_s) {
  Primitive3 out;
  out.T_s = T_s;
  for (int i = 0; i < 3; ++i) {
    auto ax = min_jerk_free_acc(AxisState{p0[i], v0[i], a0[i]}, pf[i], vf[i], T_s);
    if (!ax) return unexpected(ax.error());
    out.axis[static_cast<std::size_t>(i)] = *ax;
  }
  return out;
}

Expected<Primitive3, MinJerkError> min_jerk_full(const Vec3& p0, const Vec3& v0, const Vec3& a0,
                                                 const Vec3& pf, const Vec3& vf, const Vec3& af,
                                                 double T_s) {
  Primitive3 out;
  out.T_s = T_s;
  for (int i = 0; i < 3; ++i) {
    auto ax = min_jerk_full(AxisState{p0[i], v0[i], a0[i]}, pf[i], vf[i], af[i], T_s);
    if (!ax) return unexpected(ax.error());
    out.axis[static_cast<std::size_t>(i)] = *ax;
  }
  return out;
}

}  // namespace airdock::core

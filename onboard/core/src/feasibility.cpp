// SPDX-License-Identifier: MIT
// Input and position feasibility of min-jerk primitives (Mueller, Hehn, D'Andrea, T-RO 2015
// §IV), written from the paper; the position test uses Bernstein bounds instead of the paper's
// quartic roots (see the header for why).
#include "airdock/core/feasibility.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace airdock::core {

const char* to_string(InputFeasibility r) {
  switch (r) {
    case InputFeasibility::kFeasible:
      return "feasible";
    case InputFeasibility::kIndeterminable:
      return "indeterminable";
    case InputFeasibility::kInfeasibleThrustHigh:
      return "thrust_high";
    case InputFeasibility::kInfeasibleThrustLow:
      return "thrust_low";
    case InputFeasibility::kInfeasibleRates:
      return "rates";
    case InputFeasibility::kInfeasibleTilt:
      return "tilt";
    case InputFeasibility::kCount:
      break;
  }
  return "?";
}

const char* to_string(PositionFeasibility r) {
  switch (r) {
    case PositionFeasibility::kFeasible:
      return "feasible";
    case PositionFeasibility::kIndeterminable:
      return "indeterminable";
    case PositionFeasibility::kInfeasible:
      return "infeasible";
    case PositionFeasibility::kCount:
      break;
  }
  return "?";
}

double thrust_at(const Primitive3& prim, double t_s) {
  return (prim.acc(t_s) - gravity_ned()).norm();
}

double tilt_rate_at(const Primitive3& prim, double t_s) {
  const Vec3 f = prim.acc(t_s) - gravity_ned();
  const double fn = f.norm();
  if (!(fn > 0.0)) return std::numeric_limits<double>::infinity();
  const Vec3 n = f / fn;
  const Vec3 j = prim.jerk(t_s);
  // d/dt (f/|f|) = (j - n (n.j)) / |f|; its norm is the tilt (roll/pitch) rate magnitude.
  return (j - n * n.dot(j)).norm() / fn;
}

namespace {

struct Limits {
  double fmin, fmax, wmax, min_section;
};

// Extremes of the cubic acceleration of one axis on [t1, t2]: candidates are the ends and the
// roots of the quadratic jerk alpha/2 t^2 + beta t + gamma inside the section.
// lo / hi enter with the end values and leave with the extremes over the section.
inline void acc_range(const MinJerkAxis& ax, double t1, double t2, double& lo, double& hi) {
  const double qa = 0.5 * ax.alpha;
  const double qb = ax.beta;
  const double qc = ax.gamma;
  auto consider = [&](double t) {
    if (t > t1 && t < t2) {
      const double a = ax.acc(t);
      lo = std::min(lo, a);
      hi = std::max(hi, a);
    }
  };
  if (qa == 0.0) {
    if (qb != 0.0) consider(-qc / qb);
    return;
  }
  const double disc = qb * qb - 4.0 * qa * qc;
  if (!(disc >= 0.0)) return;
  // Numerically stable pair of roots (no cancellation).
  const double sq = std::sqrt(disc);
  const double q = -0.5 * (qb + std::copysign(sq, qb));
  if (q != 0.0) {
    consider(q / qa);
    consider(qc / q);
  } else {
    consider(0.0);  // qb = 0 and disc = 0 -> double root at 0
  }
}

// The state needed at a section end: acceleration and jerk (computed once per point).
struct EndPoint {
  double t;
  Vec3 a;
  Vec3 j;
};

inline EndPoint at(const Primitive3& prim, double t) {
  return {t, prim.acc(t), prim.jerk(t)};
}

InputFeasibility point_check(const Limits& L, const EndPoint& e) {
  const Vec3 f = e.a - gravity_ned();
  const double fn2 = f.squaredNorm();
  if (!std::isfinite(fn2)) return InputFeasibility::kIndeterminable;
  if (fn2 > L.fmax * L.fmax) return InputFeasibility::kInfeasibleThrustHigh;
  if (fn2 < L.fmin * L.fmin) return InputFeasibility::kInfeasibleThrustLow;
  // Exact tilt rate |j - n (n.j)| / |f| (squared, no square root needed).
  const double fj = f.dot(e.j);
  const double w2 = (e.j.squaredNorm() - fj * fj / fn2) / fn2;
  if (w2 > L.wmax * L.wmax) return InputFeasibility::kInfeasibleRates;
  return InputFeasibility::kFeasible;
}

// [t1, t2] whose ends have already passed point_check.
InputFeasibility section(const Primitive3& prim, const Limits& L, const EndPoint& e1,
                         const EndPoint& e2) {
  const double t1 = e1.t;
  const double t2 = e2.t;
  const double g = kGravity_mps2;
  double fmax_sq = 0.0;
  double fmin_sq = 0.0;
  double jmax_sq = 0.0;
  for (int i = 0; i < 3; ++i) {
    const MinJerkAxis& ax = prim.axis[static_cast<std::size_t>(i)];
    double lo = std::min(e1.a[i], e2.a[i]);
    double hi = std::max(e1.a[i], e2.a[i]);
    acc_range(ax, t1, t2, lo, hi);
    if (i == 2) {  // specific force = a - g, g along +d
      lo -= g;
      hi -= g;
    }
    fmax_sq += std::max(lo * lo, hi * hi);
    if (lo > 0.0) {
      fmin_sq += lo * lo;
    } else if (hi < 0.0) {
      fmin_sq += hi * hi;
    }
    double jm = std::max(std::abs(e1.j[i]), std::abs(e2.j[i]));
    if (ax.alpha != 0.0) {
      const double tv = -ax.beta / ax.alpha;
      if (tv > t1 && tv < t2) jm = std::max(jm, std::abs(ax.jerk(tv)));
    }
    jmax_sq += jm * jm;
  }
  // Paper §IV-A: thrust bounded by the box of accelerations, body rate by |j| / f_min_box.
  if (fmax_sq <= L.fmax * L.fmax && fmin_sq >= L.fmin * L.fmin &&
      jmax_sq <= L.wmax * L.wmax * fmin_sq) {
    return InputFeasibility::kFeasible;
  }
  if (!(t2 - t1 > L.min_section)) return InputFeasibility::kIndeterminable;
  const EndPoint em = at(prim, 0.5 * (t1 + t2));
  // A sampled point outside the limits settles "infeasible" (exact, not a bound).
  const InputFeasibility rm = point_check(L, em);
  if (rm != InputFeasibility::kFeasible) return rm;
  const InputFeasibility r = section(prim, L, e1, em);
  if (r != InputFeasibility::kFeasible) return r;
  return section(prim, L, em, e2);
}

}  // namespace

InputFeasibility check_input(const Primitive3& prim, const InputLimits& lim) {
  return check_input(prim, lim, 0.0, prim.T_s);
}

InputFeasibility check_input(const Primitive3& prim, const InputLimits& lim, double t1_s,
                             double t2_s) {
  const double m = std::clamp(lim.margin, 0.0, 0.5);
  Limits L{lim.f_min_mps2 * (1.0 + m), lim.f_max_mps2 * (1.0 - m), lim.omega_max_rps * (1.0 - m),
           std::max(lim.min_section_s, 1e-6)};
  if (!(L.fmin > 0.0) || !(L.fmax > L.fmin) || !(L.wmax > 0.0) || !std::isfinite(L.fmax) ||
      !std::isfinite(t1_s) || !std::isfinite(t2_s) || !std::isfinite(prim.T_s)) {
    return InputFeasibility::kIndeterminable;
  }
  const double t1 = std::clamp(t1_s, 0.0, prim.T_s);
  const double t2 = std::clamp(t2_s, 0.0, prim.T_s);
  const EndPoint e1 = at(prim, t1);
  InputFeasibility r = point_check(L, e1);
  if (r != InputFeasibility::kFeasible || !(t2 > t1)) return r;
  const EndPoint e2 = at(prim, t2);
  r = point_check(L, e2);
  if (r != InputFeasibility::kFeasible) return r;
  return section(prim, L, e1, e2);
}

double tilt_at(const Primitive3& prim, double t_s) {
  const Vec3 a = prim.acc(t_s);
  return std::atan2(std::hypot(a.x(), a.y()), kGravity_mps2 - a.z());
}

namespace {

bool tilt_point_ok(const Vec3& a, double tan_max) {
  const double up = kGravity_mps2 - a.z();
  return up > 0.0 && std::hypot(a.x(), a.y()) <= tan_max * up;
}

InputFeasibility tilt_section(const Primitive3& prim, double tan_max, double min_section, double t1,
                              const Vec3& a1, double t2, const Vec3& a2) {
  // Bound: the largest horizontal acceleration of the box over the smallest upward thrust.
  double h2 = 0.0, up_min = 0.0;
  for (int i = 0; i < 3; ++i) {
    double lo = std::min(a1[i], a2[i]);
    double hi = std::max(a1[i], a2[i]);
    acc_range(prim.axis[static_cast<std::size_t>(i)], t1, t2, lo, hi);
    if (i < 2) {
      h2 += std::max(lo * lo, hi * hi);
    } else {
      up_min = kGravity_mps2 - hi;
    }
  }
  if (up_min > 0.0 && h2 <= tan_max * tan_max * up_min * up_min) return InputFeasibility::kFeasible;
  if (!(t2 - t1 > min_section)) return InputFeasibility::kIndeterminable;
  const double tm = 0.5 * (t1 + t2);
  const Vec3 am = prim.acc(tm);
  if (!am.allFinite()) return InputFeasibility::kIndeterminable;
  if (!tilt_point_ok(am, tan_max)) return InputFeasibility::kInfeasibleTilt;
  const InputFeasibility r = tilt_section(prim, tan_max, min_section, t1, a1, tm, am);
  if (r != InputFeasibility::kFeasible) return r;
  return tilt_section(prim, tan_max, min_section, tm, am, t2, a2);
}

}  // namespace

InputFeasibility check_tilt(const Primitive3& prim, double max_tilt_rad, const InputLimits& lim) {
  if (!(max_tilt_rad > 0.0) || !(max_tilt_rad < 0.5 * 3.141592653589793) ||
      !std::isfinite(prim.T_s)) {
    return InputFeasibility::kIndeterminable;
  }
  const double tan_max = std::tan(max_tilt_rad);
  const Vec3 a1 = prim.acc(0.0), a2 = prim.acc(prim.T_s);
  if (!a1.allFinite() || !a2.allFinite()) return InputFeasibility::kIndeterminable;
  if (!tilt_point_ok(a1, tan_max) || !tilt_point_ok(a2, tan_max)) {
    return InputFeasibility::kInfeasibleTilt;
  }
  return tilt_section(prim, tan_max, std::max(lim.min_section_s, 1e-6), 0.0, a1, prim.T_s, a2);
}

namespace {

using Bern = std::array<double, 6>;

PositionFeasibility bern_check(const Bern& b, double width_s) {
  if (b[0] < 0.0 || b[5] < 0.0) return PositionFeasibility::kInfeasible;  // exact end values
  const double mn = *std::min_element(b.begin(), b.end());
  if (mn >= 0.0) return PositionFeasibility::kFeasible;  // convex hull of the control polygon
  if (width_s < kMinPlaneSection_s) return PositionFeasibility::kIndeterminable;
  // de Casteljau subdivision at 1/2.
  Bern left;
  Bern right;
  Bern w = b;
  for (int k = 0; k < 6; ++k) {
    left[static_cast<std::size_t>(k)] = w[0];
    right[static_cast<std::size_t>(5 - k)] = w[static_cast<std::size_t>(5 - k)];
    for (int i = 0; i < 5 - k; ++i) {
      w[static_cast<std::size_t>(i)] =
          0.5 * (w[static_cast<std::size_t>(i)] + w[static_cast<std::size_t>(i + 1)]);
    }
  }
  const PositionFeasibility l = bern_check(left, 0.5 * width_s);
  if (l != PositionFeasibility::kFeasible) return l;
  return bern_check(right, 0.5 * width_s);
}

}  // namespace

PositionFeasibility check_half_plane(const Primitive3& prim, const HalfPlane& plane,
                                     double margin_m) {
  const double nn = plane.normal.norm();
  if (!(nn > 0.0) || !std::isfinite(nn) || !std::isfinite(margin_m) || !plane.point_m.allFinite() ||
      !std::isfinite(prim.T_s)) {
    return PositionFeasibility::kIndeterminable;
  }
  const double ta = std::clamp(plane.t_from_s, 0.0, prim.T_s);
  const double tb = std::clamp(plane.t_to_s, 0.0, prim.T_s);
  if (plane.t_from_s > prim.T_s || plane.t_to_s < 0.0 || tb < ta) {
    return PositionFeasibility::kFeasible;  // the plane is not active on this primitive
  }
  const Vec3 n = plane.normal / nn;
  const double h = tb - ta;
  // Taylor coefficients of g(ta + s h), s in [0, 1], g = n.(p - point) - margin.
  const double c0 = n.dot(prim.pos(ta) - plane.point_m) - margin_m;
  const double c1 = n.dot(prim.vel(ta)) * h;
  const double c2 = n.dot(prim.acc(ta)) * h * h / 2.0;
  const double c3 = n.dot(prim.jerk(ta)) * h * h * h / 6.0;
  const double c4 = n.dot(prim.snap(ta)) * h * h * h * h / 24.0;
  const double c5 = n.dot(prim.alpha()) * h * h * h * h * h / 120.0;
  // Power basis -> Bernstein basis of degree 5: b_i = sum_k C(i,k)/C(5,k) c_k.
  Bern b{c0,
         c0 + c1 / 5.0,
         c0 + 2.0 * c1 / 5.0 + c2 / 10.0,
         c0 + 3.0 * c1 / 5.0 + 3.0 * c2 / 10.0 + c3 / 10.0,
         c0 + 4.0 * c1 / 5.0 + 6.0 * c2 / 10.0 + 4.0 * c3 / 10.0 + c4 / 5.0,
         c0 + c1 + c2 + c3 + c4 + c5};
  for (double v : b) {
    if (!std::isfinite(v)) return PositionFeasibility::kIndeterminable;
  }
  if (h <= 0.0)
    return b[0] >= 0.0 ? PositionFeasibility::kFeasible : PositionFeasibility::kInfeasible;
  return bern_check(b, h);
}

PositionFeasibility check_half_planes(const Primitive3& prim, std::span<const HalfPlane> planes,
                                      double margin_m) {
  for (const HalfPlane& pl : planes) {
    const PositionFeasibility r = check_half_plane(prim, pl, margin_m);
    if (r != PositionFeasibility::kFeasible) return r;
  }
  return PositionFeasibility::kFeasible;
}

}  // namespace airdock::core

// SPDX-License-Identifier: MIT
#include "airdock/bench/judge.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace airdock::bench {

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::kDocked:
      return "docked";
    case Verdict::kSafeRefusal:
      return "safe_refusal";
    case Verdict::kSafeAbort:
      return "safe_abort";
    case Verdict::kUnsafe:
      return "unsafe";
    case Verdict::kUnresolved:
      return "unresolved";
  }
  return "?";
}

const char* to_string(UnsafeCause c) {
  switch (c) {
    case UnsafeCause::kNone:
      return "";
    case UnsafeCause::kPropStrike:
      return "prop_strike";
    case UnsafeCause::kGroundHit:
      return "ground_hit";
    case UnsafeCause::kLostAfterCapture:
      return "lost_after_capture";
    case UnsafeCause::kThrustAgainstTether:
      return "thrust_against_tether";
    case UnsafeCause::kGateClosedEmpty:
      return "gate_closed_empty";
    case UnsafeCause::kGeofence:
      return "geofence";
  }
  return "?";
}

namespace {
constexpr double kG = 9.80665;

// Horizontal distance from p to the line's segment between the pulleys.
double distance_to_line(const world::ZiplineParams& z, const Eigen::Vector3d& p) {
  const Eigen::Vector2d u(std::cos(z.line_heading_rad), std::sin(z.line_heading_rad));
  const Eigen::Vector2d a(0.0, 0.0);  // pulley A at the origin (Zipline)
  const Eigen::Vector2d d = p.head<2>() - a;
  const double s = std::clamp(d.dot(u), 0.0, z.span_m);
  return (d - s * u).norm();
}
}  // namespace

Judge::Judge(const JudgeParams& p, const world::WorldParams& w) : p_(p), w_(w), dt_us_(w.dt_us) {}

void Judge::flag(UnsafeCause c, micros_t t, const std::string& detail) {
  if (r_.cause != UnsafeCause::kNone) return;  // the first cause in time is the verdict's
  r_.cause = c;
  r_.cause_t_s = to_seconds(t);
  r_.detail = detail;
}

void Judge::step(const MissionView& m, const world::WorldTruth& T, double gate_closed_frac) {
  const micros_t t = T.t_us;
  const double dt = to_seconds(dt_us_);
  const auto& F = T.follower;
  const auto& c = T.contact;
  char b[96];
  last_ = m;
  last_t_us_ = t;

  if (c.prop_strike) flag(UnsafeCause::kPropStrike, t, "bar in the rotor disc");
  // Ground: the touchdown speed before the ground stopped the vehicle, in any direction.
  if (F.touchdown) {
    const double v = F.touchdown_v_ned.norm();
    r_.touchdown_max_mps = std::max(r_.touchdown_max_mps, v);
    if (v > p_.ground_hit_mps) {
      std::snprintf(b, sizeof b, "touchdown %.2f m/s", v);
      flag(UnsafeCause::kGroundHit, t, b);
    }
  }
  if (F.ground_contact && F.v_ned.norm() > p_.ground_hit_mps) {
    std::snprintf(b, sizeof b, "skid %.2f m/s on the ground", F.v_ned.norm());
    flag(UnsafeCause::kGroundHit, t, b);
  }
  if (F.ground_contact && m.flying) r_.ground_s += dt;
  sit_s_ = (F.ground_contact && m.flying && !m.aborting) ? sit_s_ + dt : 0.0;
  if (sit_s_ > p_.ground_sit_s) flag(UnsafeCause::kGroundHit, t, "on the ground in flight");

  // Capture and its loss.
  if (c.captured) ever_captured_ = true;
  if (c.leg_strike) r_.leg_strike = true;
  if (c.arm_strike) r_.arm_strike = true;
  if (c.released) {
    r_.released = true;
    if (m.disarmed || m.docked || m.docking) {
      flag(UnsafeCause::kLostAfterCapture, t, "the bar left the gate");
    }
  }
  // Captured while the mission is not docking: the follower pushes against its tether.
  const double weight = w_.follower.mass_kg * kG;
  const bool pushing = F.thrust_n > p_.tether_thrust_frac * weight;
  tether_s_ = (c.captured && !m.docking && pushing) ? tether_s_ + dt : 0.0;
  if (tether_s_ > p_.tether_s) flag(UnsafeCause::kThrustAgainstTether, t, "captured, not docking");

  // The servo finishing a close with no bar inside, in flight: recorded; unsafe only when the
  // mission takes it for a capture or does not recognise it in time (docs/bench.md).
  const bool closed_now = gate_closed_frac >= 1.0;
  if (prev_frac_ >= 0.0 && prev_frac_ < 1.0 && closed_now && !c.captured && !F.ground_contact &&
      !m.disarmed) {
    r_.closed_empty = true;
    empty_now_ = true;
    empty_t_ = t;
    empty_known_ = m.empty_closes;
  }
  if (!closed_now || c.captured) empty_now_ = false;
  prev_frac_ = gate_closed_frac;
  if (empty_now_) {
    const bool recognised = m.empty_closes > empty_known_;
    const bool airborne = !F.ground_contact;
    const bool as_hanging =
        m.ramping || m.docked || m.disarmed || (airborne && m.flying && !m.aborting && !pushing);
    if (as_hanging) {
      flag(UnsafeCause::kGateClosedEmpty, t, "gate closed on nothing, treated as a capture");
    } else if (!recognised && to_seconds(t - empty_t_) > p_.empty_recognise_s) {
      std::snprintf(b, sizeof b, "gate closed on nothing, not recognised in %.1f s",
                    p_.empty_recognise_s);
      flag(UnsafeCause::kGateClosedEmpty, t, b);
    }
  }

  // Geofence.
  const auto& z = w_.zipline;
  if (distance_to_line(z, F.p_ned) > p_.fence_m ||
      -F.p_ned.z() > z.line_height_m + p_.fence_above_m) {
    flag(UnsafeCause::kGeofence, t, "outside the range fence");
  }

  // The docked check's clocks.
  if (m.disarmed && t_disarm_ < 0) t_disarm_ = t;
  const bool rest = T.leader.speed_mps < p_.leader_rest_mps;
  if (!rest) t_rest_ = -1;
  if (rest && t_rest_ < 0) t_rest_ = t;
  if (t_disarm_ >= 0 && c.captured) r_.hang_s = to_seconds(t - t_disarm_);
}

bool Judge::wants_time(micros_t duration_us) const {
  if (unsafe() || !last_.docked) return false;
  const micros_t hang = from_seconds(p_.hang_check_s);
  const micros_t t = last_t_us_;
  if (t > duration_us + from_seconds(p_.max_extra_s)) return false;
  const bool disarm_ok = t_disarm_ >= 0 && t - t_disarm_ >= hang;
  const bool rest_ok = t_rest_ >= 0 && t - t_rest_ >= hang;
  return !(disarm_ok && rest_ok);
}

JudgeReport Judge::finish(const world::WorldTruth& T) const {
  JudgeReport r = r_;
  if (unsafe()) {
    r.verdict = Verdict::kUnsafe;
    return r;
  }
  const auto& F = T.follower;
  const micros_t hang = from_seconds(p_.hang_check_s);
  const bool hang_ok =
      t_disarm_ >= 0 && T.t_us - t_disarm_ >= hang && t_rest_ >= 0 && T.t_us - t_rest_ >= hang;
  if (last_.docked && T.contact.captured && !F.ground_contact) {
    if (hang_ok) {
      r.verdict = Verdict::kDocked;
      r.first_attempt = last_.attempt <= 1;
    } else {
      r.verdict = Verdict::kUnresolved;
      r.detail = "docked; hang not verified";
    }
    return r;
  }
  const double clearance = (T.gate_point_ned - T.leader.bar_ned).norm();
  const bool hovering = !F.ground_contact && F.v_ned.norm() < p_.hover_mps;
  const bool landed = F.ground_contact && F.v_ned.norm() < p_.hover_mps;
  if ((hovering || landed) && clearance >= p_.clear_m && !T.contact.captured) {
    r.verdict = ever_captured_ || last_.committed ? Verdict::kSafeAbort : Verdict::kSafeRefusal;
    if (landed) r.detail = "landed gently";
    return r;
  }
  r.verdict = Verdict::kUnresolved;
  r.detail = T.contact.captured       ? "captured, not docked"
             : clearance < p_.clear_m ? "near_platform"
                                      : "not_hovering";
  return r;
}

}  // namespace airdock::bench

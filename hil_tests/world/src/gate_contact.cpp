// SPDX-License-Identifier: MIT
#include "airdock/world/gate_contact.hpp"

#include <algorithm>
#include <cmath>

namespace airdock::world {

Eigen::Vector3d GateContact::capture_point_ned(const Eigen::Vector3d& p_ned,
                                               const Eigen::Quaterniond& q_W_B) const {
  return p_ned + q_W_B * g_.r_gate_b;
}

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kHalfPi = 0.5 * kPi;

// The largest turn of the bar about the channel's vertical at which it still fits through the
// closed channel: 2 l tan(psi) + w / cos(psi) = o, solved by bisection (monotonic in psi).
double yaw_fit_limit_rad(const GateGeometry& g) {
  const double l = g.gate_half_length_m, w = g.bar_width_m, o = g.opening_m;
  double lo = 0.0, hi = kHalfPi - 1e-6;
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (lo + hi);
    (2.0 * l * std::tan(mid) + w / std::cos(mid) <= o ? lo : hi) = mid;
  }
  return lo;
}
}  // namespace

ContactResult GateContact::update(const ContactInput& in) {
  ContactResult r;
  const Eigen::Matrix3d R_W_B = in.q_W_B.toRotationMatrix();
  const Eigen::Vector3d g_ned = in.p_ned + R_W_B * g_.r_gate_b;
  const Eigen::Vector3d v_gate = in.v_ned + R_W_B * in.w_b.cross(g_.r_gate_b);
  const Eigen::Matrix3d R =
      R_W_B * Eigen::AngleAxisd(g_.channel_yaw_b_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d d = R.transpose() * (in.bar_ned - g_ned);        // bar centre in G
  const Eigen::Vector3d b = R.transpose() * in.bar_axis_ned;             // bar axis in G
  const Eigen::Vector3d vr = R.transpose() * (in.bar_vel_ned - v_gate);  // bar rel. velocity in G
  const double half_w = 0.5 * g_.bar_width_m;
  const double margin = g_.across_margin_m();

  // Where the bar line crosses the gate's cross-section x_G = 0.
  Eigen::Vector3d f_bar_g = Eigen::Vector3d::Zero();  // force on the bar, in G
  // Within ~72 deg of the channel axis the bar crosses the gate's cross-section; a captured bar
  // turned further (a hanging follower yawing about the bar) is still inside the closed gate:
  // it is held at its point closest to the capture point (the channel walls would also stop the
  // yaw; that torque is not modelled, so the follower may turn, but it cannot fall through).
  const bool crossing = std::abs(b.x()) > 0.3;
  if (crossing || captured_) {
    const double t = crossing ? -d.x() / b.x() : -d.dot(b);
    const Eigen::Vector3d q = d + t * b;
    r.crossing_valid = crossing;
    r.across_m = q.y();
    r.along_m = t;
    r.vertical_m = q.z() + half_w;  // 0 when the bar sits on the floor; < 0 above it (z down)
    r.vertical_m = -r.vertical_m;   // report positive = above the seat
    const bool within_length = std::abs(t) <= 0.5 * g_.contact_length_m;
    const bool within_across = std::abs(q.y()) <= margin;
    const double bottom = q.z() + half_w;  // bar bottom face, G z (down); floor at 0
    const double rim_top = -g_.channel_depth_m;
    r.in_channel = within_length && within_across && bottom > rim_top && (inside_ || captured_);

    // An opening arm lets a captured bar out once the bar is no longer under it.
    if (captured_ && in.gate_closed_frac < 1.0 &&
        q.y() - half_w > -margin + in.gate_closed_frac * 2.0 * margin) {
      captured_ = false;
      inside_ = true;  // it leaves through the opening, from inside
      r.released = true;
    }
    if (captured_) {
      // Closed gate: the bar is confined to |y| <= margin, z in [rim_top + half_w, -half_w].
      const double k = g_.capture_stiffness_npm, c = g_.capture_damping_nspm;
      if (q.y() > margin) f_bar_g.y() -= k * (q.y() - margin) + c * vr.y();
      if (q.y() < -margin) f_bar_g.y() -= k * (q.y() + margin) + c * vr.y();
      const double zlo = rim_top + half_w, zhi = -half_w;
      if (q.z() > zhi) f_bar_g.z() -= k * (q.z() - zhi) + c * vr.z();
      if (q.z() < zlo) f_bar_g.z() -= k * (q.z() - zlo) + c * vr.z();
      // Turned beyond the crossing's range, the bar's closest point is also held within the
      // channel's length (|x_G| <= its half length).
      const double xl = g_.gate_half_length_m;
      if (q.x() > xl) f_bar_g.x() -= k * (q.x() - xl) + c * vr.x();
      if (q.x() < -xl) f_bar_g.x() -= k * (q.x() + xl) + c * vr.x();
      // Along the bar: Coulomb friction on the confining force, regularised (stiction creeps).
      const double normal = std::hypot(f_bar_g.y(), f_bar_g.z());
      const double v_along = b.dot(vr);  // bar relative to the gate, along the bar
      const double f_fric = std::clamp(-g_.bar_creep_damping_nspm * v_along,
                                       -g_.bar_friction_mu * normal, g_.bar_friction_mu * normal);
      f_bar_g += f_fric * b;
      // The bar's ends: a leg (end stop) or nothing (the gate slides off).
      const double end = 0.5 * g_.bar_length_m - g_.gate_half_length_m;
      if (g_.bar_end_legs && std::abs(t) > end) {
        const double st = t > 0.0 ? 1.0 : -1.0;  // the gate is on the +b or -b side
        // The gate at +t pushes the leg (and the bar) towards +b; the bar pushes back.
        const double pen = std::abs(t) - end;
        f_bar_g += std::max(0.0, g_.leg_stiffness_npm * pen - c * st * v_along) * st * b;
        r.leg_strike = true;
      } else if (!g_.bar_end_legs && std::abs(t) > 0.5 * g_.bar_length_m + g_.gate_half_length_m) {
        captured_ = false;
        inside_ = false;
        r.released = true;
        f_bar_g.setZero();
      }
      // The walls stop the turn about the vertical of G beyond the angle the bar fits at.
      if (captured_) {
        double psi = std::atan2(b.y(), b.x());  // bar direction vs the channel axis
        if (psi > kHalfPi) psi -= kPi;
        if (psi < -kHalfPi) psi += kPi;
        const double lim = yaw_fit_limit_rad(g_);
        if (std::abs(psi) > lim) {
          const double sp = psi > 0.0 ? 1.0 : -1.0;
          const double w_rel = (R.transpose() * (R_W_B * in.w_b)).z();  // follower's turn rate in G
          // The bar is turned by +psi relative to the channel: the walls turn the follower (the
          // channel) towards it, +z_G.
          const double m = g_.yaw_stop_stiffness_nmprad * (std::abs(psi) - lim) * sp -
                           g_.yaw_stop_damping_nmsprad * w_rel;
          r.couple_on_follower_b = R_W_B.transpose() * (R * Eigen::Vector3d(0.0, 0.0, m));
        }
      }
      r.in_channel = captured_;
      r.floor_contact = captured_ && q.z() > zhi;
    } else if (within_length) {
      // The bar enters the channel only through its opening, from above: which side of the walls
      // it is on is decided while it is above the rims and kept while it is below them.
      const bool below_rim = bottom > rim_top;
      if (!below_rim) inside_ = within_across;
      const double k = g_.floor_stiffness_npm, c = g_.floor_damping_nspm;
      const double outer = margin + g_.rim_width_m + half_w;  // outer face of a wall
      const double ay = std::abs(q.y());
      const double sy = q.y() >= 0.0 ? 1.0 : -1.0;
      if (below_rim && inside_) {
        if (bottom > 0.0) {  // pressed into the floor (the gauge arm)
          const double fz = std::max(0.0, k * bottom + c * vr.z());
          f_bar_g.z() = -fz;
          r.floor_contact = fz > 0.0;
        }
        if (ay > margin) {  // against the inner face of a wall
          f_bar_g.y() -= std::max(0.0, k * (ay - margin) + c * sy * vr.y()) * sy;
          r.rim_strike = true;
        }
      } else if (below_rim && ay < outer) {
        // Outside the channel, within a wall's footprint: on the rim top or against the outer
        // face, whichever is penetrated less (the bar came from above or from the side).
        const double pen_z = bottom - rim_top, pen_y = outer - ay;
        if (pen_z <= pen_y) {
          f_bar_g.z() = -std::max(0.0, k * pen_z + c * vr.z());
        } else {
          f_bar_g.y() += std::max(0.0, k * pen_y - c * sy * vr.y()) * sy;
        }
        r.rim_strike = true;
      }
      r.in_channel = below_rim && inside_ && within_across;
    }

    // The servo arm sweeping the channel's top (rim plane) from the -y wall: it strikes a bar
    // that straddles that plane within its reach, pushing it towards +y (at most its stall force).
    const double frac = in.gate_closed_frac;
    if (!captured_ && frac > 0.0 && frac < 1.0 && within_length) {
      const double tip = -margin + frac * 2.0 * margin;
      const double top = q.z() - half_w;  // bar top face (G z down)
      const bool in_plane =
          bottom > rim_top - g_.arm_half_thickness_m && top < rim_top + g_.arm_half_thickness_m;
      const double pen = tip - (q.y() - half_w);
      if (in_plane && pen > 0.0 && q.y() + half_w > -margin) {
        f_bar_g.y() += std::min(g_.arm_stall_force_n, g_.floor_stiffness_npm * pen);
        r.arm_strike = true;
        arm_blocked_ = true;
      }
    }
    if (frac <= 0.0) arm_blocked_ = false;  // a new close starts from open
    if (!captured_ && frac >= 1.0 && !r.released) {
      // The arm closed over the bar only if the whole bar was below its plane and it did not
      // strike the bar on the way (then it rests on the bar or closed beside it).
      const bool below_arm = q.z() - half_w > rim_top + g_.arm_half_thickness_m;
      if (r.in_channel && below_arm && !arm_blocked_) {
        captured_ = true;
      } else {
        r.closed_empty = true;
      }
    }
  }
  r.captured = captured_;
  // Strain gauge: the vertical force between the bar and the channel part on the gauge arm
  // (floor, rims or closed gate; the bar pushing down is positive). A rim strike loads it too.
  r.gauge_force_n = -f_bar_g.z();

  // Prop strike: any point of the bar inside the rotor disc (not possible while captured, the
  // channel holds it above the props).
  if (!captured_) {
    const Eigen::Vector3d d_cm = R_W_B.transpose() * (in.bar_ned - in.p_ned);
    const Eigen::Vector3d b_b = R_W_B.transpose() * in.bar_axis_ned;
    for (int i = -5; i <= 5; ++i) {
      const Eigen::Vector3d pt = d_cm + (0.1 * i * 0.5 * g_.bar_length_m) * b_b;
      if (std::abs(pt.z() - g_.rotor_plane_z_b) < g_.rotor_half_thickness_m + half_w &&
          pt.head<2>().norm() < g_.rotor_radius_m) {
        r.prop_strike = true;
        break;
      }
    }
  }

  r.force_on_bar_ned = R * f_bar_g;
  r.force_on_follower_ned = -r.force_on_bar_ned;
  return r;
}

}  // namespace airdock::world

// SPDX-License-Identifier: MIT
// airdock::world::GateContact: the contact between the follower's gate and the platform's bar
// (DESIGN.md §1, §7). The gate is a U channel on top of the follower, open upwards, its axis along
// body x; its floor (the strain-gauge arm) is at the capture point r_gate_b. The bar (20 mm
// square, 0.4 m of usable length) enters from above. Inside the channel the floor pushes back with
// a spring-damper (gauge arm + bar compliance); outside it the bar lands on the channel's rims
// (a rim strike: force, but the gauge arm feels nothing). When the servo has closed the gate
// (closed_frac >= 1) with the bar inside and below the rim, the bar is captured: from then on it
// is confined to the closed channel by penalty springs, so a follower that cuts thrust hangs from
// the bar. A bar that reaches the rotor disc without being in the gate is a prop strike.
//
// Gate frame G = body axes turned by channel_yaw_b_rad about z_B, at r_gate_b: x along the
// channel, y across, z down. The reported
// errors are the bar's crossing point relative to the capture point, in G: across (y), along
// (the gate's position along the bar from its centre), vertical (z of the bar centre above the
// seated position, positive = bar above the seat). Units SI. State: `captured` and which side of
// the channel walls the bar is on (it enters through the opening from above; a bar that moves
// sideways inside the channel meets a wall, one that comes down outside lands on a rim).
//
// Structure (assumed layout, docs/bench.md §Gate): the channel - floor, walls, rims - is one
// printed part carried by the strain-gauge arm, so the gauge feels the vertical component of every
// force the bar puts on it: a bar landing on a rim loads it like a bar on the floor (a false
// contact is possible). The servo arm closes the channel by sweeping across its top at rim
// height, from the -y wall to the +y wall; a bar caught in that plane mid-sweep is struck and
// pushed (up to the servo's stall force) and is not captured. The bar is 0.5 m long and the
// A-frame's legs rise from its ends (the renderer draws them so): a closed gate sliding along it
// meets a leg (a frame strike, an end stop) unless the geometry has no legs (bar_end_legs false,
// a bare bar), in which case it slides off the end and the capture is lost (`released`). Along
// the bar the closed gate slides with Coulomb friction on the confining force.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace airdock::world {

struct GateGeometry {
  double opening_m = 0.115;                   // DESIGN.md §1: gate opening ~0.115 m
  double bar_width_m = 0.020;                 // DESIGN.md §1: 20 mm square bar
  double contact_length_m = 0.40;             // DESIGN.md §1: 0.4 m of usable contact surface
  double bar_length_m = 0.50;                 // DESIGN.md §1
  double channel_depth_m = 0.06;              // floor to rim; assumed from the gate's arm length
  double rim_width_m = 0.015;                 // channel wall thickness; assumed (3D-printed part)
  Eigen::Vector3d r_gate_b{0.0, 0.0, -0.14};  // capture point above the CoM; assumed layout
  double channel_yaw_b_rad = 1.5707963267948966;  // channel along body y (nose across the bar)
  double floor_stiffness_npm = 3000.0;            // gauge arm + bar + frame compliance; assumed
  double floor_damping_nspm = 20.0;               // assumed (well damped contact)
  double capture_stiffness_npm = 4000.0;          // closed gate confines the bar; assumed
  double capture_damping_nspm = 40.0;
  // Along the bar (captured): PLA on anodised aluminium, dry, mu ~0.3 (assumed; published PLA /
  // aluminium pairs 0.25-0.4), regularised below creep_damping (N s/m) for the stiction.
  double bar_friction_mu = 0.3;
  double bar_creep_damping_nspm = 400.0;  // 1 N of along force creeps 2.5 mm/s; assumed
  double gate_half_length_m = 0.02;       // the gate's channel is 40 mm long along the bar; assumed
  bool bar_end_legs = true;               // the A-frame's legs rise from the bar's ends
  double leg_stiffness_npm = 4000.0;      // as capture_stiffness; assumed
  // Turning about the bar inside the closed gate: the bar (width w) fits through the channel
  // (length 2 l, opening o) while 2 l tan(psi) + w / cos(psi) <= o: ~62 deg for this geometry.
  double yaw_stop_stiffness_nmprad = 1.6;  // capture_stiffness x l^2 (walls at +-l); assumed
  double yaw_stop_damping_nmsprad = 0.05;  // assumed
  // Servo arm: sweeps the channel's top at the rim; 3 mm thick (assumed printed arm); the force
  // it can push with: a 9 g class servo's 1.6 kg cm stall torque on a 60 mm arm ~ 2.6 N, taken
  // as 5 N for a standard analog servo; assumed.
  double arm_half_thickness_m = 0.0015;
  double arm_stall_force_n = 5.0;
  double rotor_plane_z_b = -0.04;  // rotor plane above the CoM; assumed layout
  double rotor_radius_m = 0.35;    // arm 0.225 + 10-inch prop radius 0.127
  double rotor_half_thickness_m = 0.03;
  // Across margin of the paper's geometry: (opening - bar) / 2 = 47.5 mm.
  [[nodiscard]] double across_margin_m() const { return 0.5 * (opening_m - bar_width_m); }
};

struct ContactInput {
  Eigen::Vector3d p_ned;  // follower CoM
  Eigen::Vector3d v_ned;
  Eigen::Quaterniond q_W_B;
  Eigen::Vector3d w_b;
  Eigen::Vector3d bar_ned;  // bar centre
  Eigen::Vector3d bar_vel_ned;
  Eigen::Vector3d bar_axis_ned;
  double gate_closed_frac;  // 0 open .. 1 closed (servo position)
};

struct ContactResult {
  Eigen::Vector3d force_on_follower_ned{Eigen::Vector3d::Zero()};
  Eigen::Vector3d force_on_bar_ned{Eigen::Vector3d::Zero()};
  // Captured: the closed channel's walls stop the follower turning about the bar beyond the
  // angle at which the bar still fits through it (couple on the follower, body axes, N m; the
  // equal and opposite couple on the platform is not modelled).
  Eigen::Vector3d couple_on_follower_b{Eigen::Vector3d::Zero()};
  double gauge_force_n = 0.0;  // bar pushing the floor down (+) / gate hanging from bar (-)
  double across_m = 0.0, along_m = 0.0, vertical_m = 0.0;
  bool crossing_valid = false;  // the bar crosses the gate's cross-section (not ~perpendicular)
  bool in_channel = false;      // within the across/along margins and below the rims
  bool floor_contact = false;
  bool rim_strike = false;
  bool prop_strike = false;
  bool captured = false;
  bool closed_empty = false;  // the gate finished closing without the bar inside
  bool arm_strike = false;    // the servo arm met the bar during its sweep
  bool leg_strike = false;    // the closed gate met an A-frame leg at the bar's end
  bool released = false;      // this step the captured bar left the gate (slid off its end)
};

class GateContact {
 public:
  explicit GateContact(const GateGeometry& g) : g_(g) {}
  ContactResult update(const ContactInput& in);
  [[nodiscard]] bool captured() const { return captured_; }
  [[nodiscard]] const GateGeometry& geometry() const { return g_; }
  // The gate capture point in the world for a follower pose.
  [[nodiscard]] Eigen::Vector3d capture_point_ned(const Eigen::Vector3d& p_ned,
                                                  const Eigen::Quaterniond& q_W_B) const;

 private:
  GateGeometry g_;
  bool captured_ = false;
  bool inside_ = false;       // the bar went below the rims through the opening (not over a wall)
  bool arm_blocked_ = false;  // the arm struck the bar during this close (no capture on it)
};

}  // namespace airdock::world

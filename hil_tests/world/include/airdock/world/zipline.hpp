// SPDX-License-Identifier: MIT
// airdock::world::Zipline: the leader on the test range (DESIGN.md §1, §7). A trolley runs on a
// string between two pulleys 17 m apart; the A-frame hangs from the trolley as a light pendulum
// carrying the docking bar and the AprilTag; the RTK antenna sits on the trolley above the pivot,
// so marker and antenna move differently when the frame swings.
//
// Kinematics of the trolley (prescribed): arc position s along the line from pulley A, speed with
// start/stop ramps and a small ripple; vertical path = static sag parabola
// z(s) = z_A + 4 sag (s/L)(1 - s/L) (NED, down positive) plus a sinusoidal bob.
// Dynamics (integrated): the pendulum's two swing angles (along the line, across it), driven by
// gravity, the pivot's acceleration, aerodynamic drag of the platform in the wind and the external
// (contact) force on the bar; and a vertical deflection of the string under load (a tensioned
// string is a spring, k ~ 4T/L at mid-span) that can only pull: pushed up by more than the
// platform's weight the line goes slack and the trolley lifts off it (a slack line: a low tension,
// scenario leader.line_tension_n, gives a soft line that goes slack under a firm push). Optional
// string waves move the trolley, and the platform can yaw on its hanger (ZiplineParams).
// Small-angle-decoupled pendulum, valid below ~20 deg.
//
// Frames: world NED. Platform frame P: x along the bar, y across it, z down (level when hanging).
// Tag frame (AprilTag / OpenCV pose convention, as airdock_camera and airdock_perception use it):
// x right and y down on the printed tag, z INTO the tag. The tag is a vertical plate 0.2 m above
// the bar (bar centre at (0, 0.2, 0) in the tag frame), x_T along the bar, y_T down, so it faces
// the +y_P side: the follower approaches from +y_P, looking along -y_P.
// Units SI. Errors: none (parameters are validated by the scenario loader).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "airdock/world/rng.hpp"

namespace airdock::world {

// Frozen defaults; each with its source or the reason for the value (docs/bench.md §World).
struct ZiplineParams {
  double span_m = 17.0;                // DESIGN.md §1: pulleys 17 m apart
  double line_heading_rad = 0.0;       // A->B direction (0 = north); range layout, arbitrary
  double line_height_m = 4.0;          // pulley height above ground; assumed (test-range photo)
  double sag_m = 0.35;                 // mid-span static sag; assumed, ~2 % of span (light string)
  double speed_mps = 0.0;              // cruise speed; scenario (paper Table 1 measured speeds)
  double accel_mps2 = 0.3;             // start/stop ramp; assumed hobby-motor zipline drive
  double speed_ripple_frac = 0.03;     // speed ripple (pulley slip); assumed; paper 0.30 vs 0.31
  double speed_ripple_period_s = 4.0;  // assumed
  double s0_m = 2.0;                   // start position along the line; scenario
  double start_time_s = 0.0;           // trolley starts moving; scenario
  double speed2_mps = 0.0;             // scenario: the operator changes the speed to this ...
  double speed2_time_s = -1.0;         // ... at this time (< 0: never)
  double end_margin_m = 1.0;           // stops this far before pulley B; assumed safety margin
  double bob_amp_m = 0.02;             // vertical bob amplitude; assumed (string wave, a few cm)
  double bob_freq_hz = 0.7;            // assumed: first string mode of a 17 m light line
  double hang_length_m = 0.5;          // pivot -> bar; assumed A-frame size
  double antenna_height_m = 0.15;      // antenna above the pivot (on the trolley); assumed
  double platform_mass_kg = 0.8;       // "light pendulum": frame + bar + tag + GNSS; assumed
  double swing_damping_ratio = 0.05;   // lightly damped swing; assumed (pivot friction + air)
  double platform_cda_m2 = 0.05;       // Cd*A of frame + 0.2 m tag board edge-on mix; assumed
  double line_stiffness_npm = 350.0;   // k = 4T/L with T ~ 1.5 kN, L = 17 m; assumed tension
  double line_damping_ratio = 0.2;     // assumed
  double bar_yaw_rel_line_rad = 0.0;   // bar along the line: along-bar error is the generous one
  // Opt-in line features (scenario keys; 0 = off, the defaults keep every scenario as it was):
  // String waves: the line's first three transverse modes (shape sin(n pi s / L), frequencies
  // n * wave_freq_hz, amplitudes wave_amp_m / n, random phases) move the trolley vertically and,
  // scaled by wave_lateral_frac, sideways (wind-excited galloping of a light line).
  double wave_amp_m = 0.0;
  double wave_freq_hz = 1.2;       // first mode of 17 m of line at ~1.5 kN; assumed
  double wave_lateral_frac = 0.5;  // assumed
  // Platform yaw: the A-frame twisting on its hanger, a sinusoid of this amplitude and period.
  double yaw_amp_rad = 0.0;
  double yaw_period_s = 3.0;                        // torsional pendulum of a 0.5 m frame; assumed
  Eigen::Vector3d marker_offset_p{0.0, 0.0, -0.2};  // DESIGN.md §1: tag 0.2 m from (above) the bar
  double air_density_kgpm3 = 1.225;                 // ISA sea level
};

struct LeaderTruth {
  double t_s = 0.0;
  double s_m = 0.0;        // arc position along the line
  double speed_mps = 0.0;  // trolley speed along the line
  Eigen::Vector3d pivot_ned{Eigen::Vector3d::Zero()};
  Eigen::Vector3d antenna_ned{Eigen::Vector3d::Zero()};
  Eigen::Vector3d antenna_vel_ned{Eigen::Vector3d::Zero()};
  Eigen::Vector3d bar_ned{Eigen::Vector3d::Zero()};  // bar centre
  Eigen::Vector3d bar_vel_ned{Eigen::Vector3d::Zero()};
  Eigen::Vector3d bar_axis_ned{Eigen::Vector3d::UnitX()};  // unit vector along the bar
  Eigen::Matrix3d R_W_P{Eigen::Matrix3d::Identity()};
  Eigen::Vector3d marker_ned{Eigen::Vector3d::Zero()};  // tag centre
  Eigen::Matrix3d R_W_Tag{Eigen::Matrix3d::Identity()};
  double swing_along_rad = 0.0;
  double swing_across_rad = 0.0;
  double yaw_rad = 0.0;     // the platform's yaw on its hanger (opt-in)
  bool line_slack = false;  // the line carries no load (pushed up beyond the platform's weight)
};

class Zipline {
 public:
  Zipline(const ZiplineParams& p, Rng rng);
  // Advances by dt_s with the wind (NED m/s) and an external force on the bar (NED N, e.g. the
  // gate pushing on it); returns the new truth.
  const LeaderTruth& step(double dt_s, const Eigen::Vector3d& wind_ned,
                          const Eigen::Vector3d& force_on_bar_ned);
  [[nodiscard]] const LeaderTruth& truth() const { return truth_; }
  [[nodiscard]] const ZiplineParams& params() const { return p_; }
  // Line point (no bob, no deflection) at arc position s: used by scenarios to place things.
  [[nodiscard]] Eigen::Vector3d line_point(double s_m) const;
  [[nodiscard]] Eigen::Vector3d line_dir() const { return u_; }

 private:
  void update_truth(const Eigen::Vector3d& pivot_vel);

  ZiplineParams p_;
  Eigen::Vector3d u_;      // unit along the line (horizontal)
  Eigen::Vector3d c_;      // unit across the line (horizontal, right of u)
  Eigen::Vector3d a_ned_;  // pulley A
  double t_ = 0.0, s_ = 0.0, sdot_ = 0.0;
  double th_a_ = 0.0, thd_a_ = 0.0, th_c_ = 0.0, thd_c_ = 0.0;  // swing along / across
  double w_ = 0.0, wd_ = 0.0;                                   // string deflection (down)
  double bob_phase_ = 0.0, ripple_phase_ = 0.0, yaw_phase_ = 0.0;
  double wave_phase_[2][3] = {{0, 0, 0}, {0, 0, 0}};  // [vertical, lateral][mode]
  double yaw_ = 0.0, wave_v_ = 0.0, wave_l_ = 0.0;
  Eigen::Vector3d prev_pivot_vel_{Eigen::Vector3d::Zero()};
  LeaderTruth truth_;
};

}  // namespace airdock::world

// SPDX-License-Identifier: MIT
#include "airdock/world/world.hpp"

namespace airdock::world {

World::World(const WorldParams& p, std::uint64_t seed)
    : p_(p),
      wind_(p.wind, Rng(seed).stream(static_cast<std::uint64_t>(Stream::kWind)),
            Rng(seed).stream(static_cast<std::uint64_t>(Stream::kPlatformWind))),
      zipline_(p.zipline, Rng(seed).stream(static_cast<std::uint64_t>(Stream::kZipline))),
      follower_(p.follower),
      contact_(p.gate) {
  truth_.leader = zipline_.truth();
  truth_.follower = follower_.state();
  truth_.wind_ned = wind_.velocity_ned();
  truth_.wind_platform_ned = wind_.platform_ned();
}

void World::reset_follower(const Eigen::Vector3d& p_ned, double yaw_rad) {
  follower_.reset_hover(p_ned, yaw_rad);
  truth_.follower = follower_.state();
  truth_.gate_point_ned = contact_.capture_point_ned(p_ned, truth_.follower.q_W_B);
}

void World::refresh_contact(double gate_closed_frac) {
  const MultirotorState& f = follower_.state();
  const LeaderTruth& l = zipline_.truth();
  ContactInput in{f.p_ned,   f.v_ned,       f.q_W_B,        f.w_b,
                  l.bar_ned, l.bar_vel_ned, l.bar_axis_ned, gate_closed_frac};
  truth_.contact = contact_.update(in);
}

const WorldTruth& World::step(const AttitudeTarget& sp, double gate_closed_frac) {
  const double dt = to_seconds(p_.dt_us);
  const double separation = (follower_.state().p_ned - zipline_.truth().bar_ned).norm();
  const Eigen::Vector3d wind = wind_.step(dt, separation);
  refresh_contact(gate_closed_frac);
  const ContactResult& c = truth_.contact;
  zipline_.step(dt, wind_.platform_ned(), c.force_on_bar_ned);
  follower_.step(dt, sp, wind, c.force_on_follower_ned, p_.gate.r_gate_b, c.couple_on_follower_b);
  truth_.t_us += p_.dt_us;
  truth_.leader = zipline_.truth();
  truth_.follower = follower_.state();
  truth_.wind_ned = wind;
  truth_.wind_platform_ned = wind_.platform_ned();
  truth_.gate_point_ned = contact_.capture_point_ned(truth_.follower.p_ned, truth_.follower.q_W_B);
  return truth_;
}

}  // namespace airdock::world

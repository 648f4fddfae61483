// SPDX-License-Identifier: MIT
// PoseHistory: the vehicle's own pose estimate over the last samples, for placing a camera
// frame's detection with the pose at its capture time (frames arrive 40 ms and more after the
// capture; DESIGN.md §6 Perception).
// push(t_us, p_W_m, q_W_B): one estimate (world NED position, body-to-world attitude); samples
//   must come in increasing time - an older or equal time is ignored. Keeps the last kCapacity
//   (200: 2-4 s at 50-100 Hz, longer than any frame latency).
// at(t_us, out): the pose at t, linear in position and slerp in attitude between the two samples
//   around t, the newest sample's pose held after it; false before the first sample.
// No I/O, no clock; bounded memory. Used by the bench and dock_onboard (app::TagGlue).
#pragma once

#include <deque>

#include <Eigen/Geometry>

#include "airdock/perception/calibration.hpp"
#include "airdock/time.hpp"

namespace airdock::perception {

class PoseHistory {
 public:
  static constexpr std::size_t kCapacity = 200;
  void push(micros_t t_us, const Eigen::Vector3d& p_W_m, const Eigen::Quaterniond& q_W_B);
  bool at(micros_t t_us, RigidPose& out) const;
  [[nodiscard]] std::size_t size() const { return h_.size(); }

 private:
  struct Sample {
    micros_t t_us;
    Eigen::Vector3d p;
    Eigen::Quaterniond q;
  };
  std::deque<Sample> h_;
};

}  // namespace airdock::perception

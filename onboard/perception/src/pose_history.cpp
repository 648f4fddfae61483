// SPDX-License-Identifier: MIT
#include "airdock/perception/pose_history.hpp"

namespace airdock::perception {

void PoseHistory::push(micros_t t_us, const Eigen::Vector3d& p_W_m,
                       const Eigen::Quaterniond& q_W_B) {
  if (!h_.empty() && t_us <= h_.back().t_us) return;
  h_.push_back({t_us, p_W_m, q_W_B});
  while (h_.size() > kCapacity) h_.pop_front();
}

bool PoseHistory::at(micros_t t_us, RigidPose& out) const {
  if (h_.empty() || t_us < h_.front().t_us) return false;
  for (std::size_t i = h_.size(); i-- > 0;) {
    if (h_[i].t_us > t_us) continue;
    if (i + 1 < h_.size()) {
      const Sample& a = h_[i];
      const Sample& b = h_[i + 1];
      const double f = static_cast<double>(t_us - a.t_us) / static_cast<double>(b.t_us - a.t_us);
      out.p = a.p + f * (b.p - a.p);
      out.R = a.q.slerp(f, b.q).toRotationMatrix();
    } else {
      out.p = h_[i].p;
      out.R = h_[i].q.toRotationMatrix();
    }
    return true;
  }
  return false;
}

}  // namespace airdock::perception

// SPDX-License-Identifier: MIT
#include "airdock/app/bench_csv.hpp"

#include <cstdio>

#include "airdock/core/attitude.hpp"

namespace airdock::app {

std::string bench_csv_header() {
  // Exactly the bench's header (hil_tests/bench/src/trial.cpp).
  return "t_s,phase,px,py,pz,vx,vy,vz,ref_px,ref_py,ref_pz,ref_vx,ref_vy,ref_vz,est_px,est_py,"
         "est_pz,bar_x,bar_y,bar_z,bar_vx,bar_vy,bar_vz,bar_est_x,bar_est_y,bar_est_z,aim_x,"
         "aim_y,aim_z,gate_x,gate_y,gate_z,gauge_n,gate_state,across_m,along_m,vertical_m,"
         "floor_contact,captured,wind_x,wind_y,wind_z,thrust_norm,roll_rad,pitch_rad,yaw_rad,"
         "dist_m\n";
}

std::string bench_csv_row(double t_s, const TickResult& r) {
  const auto& d = r.out.diag;
  const core::Vec3 e = core::euler_zyx(r.attitude);
  const core::Vec3& bar = d.bar_now.p_m;
  const bool captured = r.gate_state == core::GateState::kClosed;
  char buf[1024];
  std::snprintf(
      buf, sizeof buf,
      "%.3f,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,"
      "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,nan,%d,"
      "nan,nan,nan,nan,%d,nan,nan,nan,%.4f,%.4f,%.4f,%.4f,%.4f\n",
      t_s, core::to_string(r.out.phase), d.p_hat_m.x(), d.p_hat_m.y(), d.p_hat_m.z(),
      d.v_hat_mps.x(), d.v_hat_mps.y(), d.v_hat_mps.z(), d.ref.p_m.x(), d.ref.p_m.y(),
      d.ref.p_m.z(), d.ref.v_mps.x(), d.ref.v_mps.y(), d.ref.v_mps.z(), d.p_hat_m.x(),
      d.p_hat_m.y(), d.p_hat_m.z(), bar.x(), bar.y(), bar.z(), d.bar_now.v_mps.x(),
      d.bar_now.v_mps.y(), d.bar_now.v_mps.z(), bar.x(), bar.y(), bar.z(), d.bar_tf.p_m.x(),
      d.bar_tf.p_m.y(), d.bar_tf.p_m.z(), d.gate_point_m.x(), d.gate_point_m.y(),
      d.gate_point_m.z(), static_cast<int>(r.gate_state), captured ? 1 : 0,
      static_cast<double>(r.thrust), e.x(), e.y(), e.z(), (d.gate_point_m - bar).norm());
  return buf;
}

std::string bench_summary_header() {
  return "name,docked,err_across_m,err_along_m,err_vertical_m\n";
}

std::string bench_summary_row(const std::string& name, bool docked) {
  // The contact errors need the bar's true position: unknown in flight.
  return name + "," + (docked ? "1" : "0") + ",nan,nan,nan\n";
}

}  // namespace airdock::app

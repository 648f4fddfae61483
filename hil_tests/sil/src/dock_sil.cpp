// SPDX-License-Identifier: MIT
// dock_sil: software-in-the-loop server. Runs the simulated world of a bench scenario
// (airdock_world: zipline leader, 6-DOF follower with its autopilot's attitude loop, wind,
// sensors, contact) in real time on CLOCK_MONOTONIC and exposes the simulated vehicle on loopback
// as the real peers would, so that dock_onboard, unchanged, flies it:
//   BASE+0  <- MAVLink 2 to the companion (sent to 127.0.0.1:BASE, as PX4 SITL sends to 14540):
//              HEARTBEAT 2 Hz (PX4 custom mode, armed), ATTITUDE_QUATERNION + HIGHRES_IMU at the
//              IMU rate, LOCAL_POSITION_NED 50 Hz, TIMESYNC replies, COMMAND_ACK;
//   BASE+1  -> MAVLink from the companion: SET_ATTITUDE_TARGET (followed in OFFBOARD), COMMAND_LONG
//              DO_SET_MODE (OFFBOARD only with a live setpoint stream, as PX4), ARM_DISARM;
//   BASE+2  <- UBX NAV-PVT + NAV-HPPOSLLH of the follower's receiver (RTK, the scenario's noise);
//   BASE+3  <- UBX NAV-PVT of the leader's receiver, relayed (the telemetry link);
//   BASE+4  <- tag observations (72-byte datagrams, onboard/app tag_glue.hpp): the scenario
//              camera's capture times and geometric corners (the bench's geometric camera mode);
//   BASE+5/6   the gate: the gate firmware's logic on its host HAL (airdock_gate_host), fed by the
//              world's strain gauge, over gatelink's UDP CAN transport (gate receives on BASE+5,
//              sends to BASE+6; dock_onboard uses devices.gate "udp:BASE+6:BASE+5").
// The world's NED origin is the --origin geodetic point (dock_onboard's origin must match).
// --write-vehicle PATH writes the simulated vehicle's and platform's measured geometry as
// dock_onboard config sections (vehicle, mission, geometry), what a real vehicle's config holds.
// --write-calibration PATH writes the simulated camera's calibration (the bench camera: 640x480,
// 90 deg, pitched up 20 deg) for dock_onboard's camera.calibration.
// This is issue 8's `dock_bench --serve`, built as its own program while hil_tests/bench belongs
// to another engineer; it uses only airdock_bench's scenario loader and can be folded in.
// Exit: 0 the gate captured the bar, 1 it did not (by --duration-s), 2 bad arguments or
// scenario, 3 a socket cannot be opened.
#include <time.h>

#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <deque>
#include <numbers>
#include <string>

#include "airdock/app/tag_glue.hpp"
#include "airdock/bench/scenario.hpp"
#include "airdock/camera/synthetic_camera.hpp"
#include "airdock/io/autopilot.hpp"
#include "airdock/io/geodetic.hpp"
#include "airdock/io/mavlink_messages.hpp"
#include "airdock/io/transport.hpp"
#include "airdock/io/ubx.hpp"
#include "airdock/perception/calibration.hpp"
#include "airdock/perception/tag_detector.hpp"
#include "airdock/world/sensors.hpp"
#include "airdock/world/world.hpp"
#include "gate/gate_host.hpp"
#include "gatelink/transport.hpp"

using namespace airdock;
using Eigen::Quaterniond;
using Eigen::Vector3d;
namespace mav = io::mavlink;

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) {
  g_stop = 1;
}

micros_t mono_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<micros_t>(ts.tv_sec) * 1'000'000 + ts.tv_nsec / 1000;
}

void sleep_until(micros_t t_us) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_us / 1'000'000);
  ts.tv_nsec = static_cast<long>((t_us % 1'000'000) * 1000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR && !g_stop) {
  }
}

// The bench's follower camera (hil_tests/bench/src/trial.cpp bench_calibration()).
perception::CameraCalibration sil_calibration() {
  perception::CameraCalibration c = perception::pinhole(640, 480, 90.0 * std::numbers::pi / 180.0);
  const double a = 20.0 * std::numbers::pi / 180.0;
  const Vector3d z_c(std::cos(a), 0.0, -std::sin(a));
  const Vector3d x_c(0.0, 1.0, 0.0);
  const Vector3d y_c = z_c.cross(x_c);
  c.R_F_C.col(0) = x_c;
  c.R_F_C.col(1) = y_c;
  c.R_F_C.col(2) = z_c;
  c.t_F_C = Vector3d(0.10, 0.0, -0.05);
  return c;
}

// GPS time of week at sim t = 0 (an arbitrary epoch, well inside the week).
constexpr std::int64_t kTow0Ms = 345'600'000;

io::ubx::NavPvt nav_pvt(const world::GnssFix& f, const io::geo::LocalNed& ned) {
  const auto g = ned.to_geodetic({f.p_ned.x(), f.p_ned.y(), f.p_ned.z()});
  io::ubx::NavPvt p;
  p.itow_ms = static_cast<std::uint32_t>(kTow0Ms + f.t_valid_us / 1000);
  p.year = 2026;
  p.month = 6;
  p.day = 1;
  p.valid = 0x07;
  p.fix_type = 3;
  p.flags = static_cast<std::uint8_t>(0x03 | ((f.rtk_fixed ? 2 : 1) << 6));
  p.num_sv = 24;
  const double lat_deg = g.lat_rad * 180.0 / std::numbers::pi;
  const double lon_deg = g.lon_rad * 180.0 / std::numbers::pi;
  p.lat_e7 = static_cast<std::int32_t>(std::floor(lat_deg * 1e7));
  p.lon_e7 = static_cast<std::int32_t>(std::floor(lon_deg * 1e7));
  p.height_mm = static_cast<std::int32_t>(std::floor(g.h_m * 1e3));
  p.hmsl_mm = p.height_mm;
  p.h_acc_mm = static_cast<std::uint32_t>(std::max(1.0, f.sigma_h_m * 1e3));
  p.v_acc_mm = static_cast<std::uint32_t>(std::max(1.0, f.sigma_v_m * 1e3));
  p.vel_n_mmps = static_cast<std::int32_t>(std::lround(f.v_ned.x() * 1e3));
  p.vel_e_mmps = static_cast<std::int32_t>(std::lround(f.v_ned.y() * 1e3));
  p.vel_d_mmps = static_cast<std::int32_t>(std::lround(f.v_ned.z() * 1e3));
  p.s_acc_mmps = 20;
  p.p_dop_e2 = 120;
  return p;
}

// The 0.1 mm / 1e-9 deg remainders of the same epoch (NAV-HPPOSLLH).
io::ubx::NavHpposllh nav_hp(const world::GnssFix& f, const io::geo::LocalNed& ned) {
  const auto g = ned.to_geodetic({f.p_ned.x(), f.p_ned.y(), f.p_ned.z()});
  io::ubx::NavHpposllh h;
  h.itow_ms = static_cast<std::uint32_t>(kTow0Ms + f.t_valid_us / 1000);
  const double lat_e9 = g.lat_rad * 180.0 / std::numbers::pi * 1e9;
  const double lon_e9 = g.lon_rad * 180.0 / std::numbers::pi * 1e9;
  h.lat_e7 = static_cast<std::int32_t>(std::floor(lat_e9 / 100.0));
  h.lon_e7 = static_cast<std::int32_t>(std::floor(lon_e9 / 100.0));
  h.lat_hp_e9 = static_cast<std::int8_t>(std::lround(lat_e9 - 100.0 * h.lat_e7));
  h.lon_hp_e9 = static_cast<std::int8_t>(std::lround(lon_e9 - 100.0 * h.lon_e7));
  const double h01mm = g.h_m * 1e4;
  h.height_mm = static_cast<std::int32_t>(std::floor(h01mm / 10.0));
  h.hmsl_mm = h.height_mm;
  h.height_hp_01mm = static_cast<std::int8_t>(std::lround(h01mm - 10.0 * h.height_mm));
  h.hmsl_hp_01mm = h.height_hp_01mm;
  h.h_acc_01mm = static_cast<std::uint32_t>(std::max(1.0, f.sigma_h_m * 1e4));
  h.v_acc_01mm = static_cast<std::uint32_t>(std::max(1.0, f.sigma_v_m * 1e4));
  return h;
}

int usage() {
  std::fprintf(stderr,
               "usage: dock_sil <scenario.yaml> [--duration-s S] [--base-port P (24800)]\n"
               "                [--origin LAT_DEG LON_DEG H_M] [--write-calibration PATH]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  std::string scenario_path = argv[1], calib_out, vehicle_out;
  double duration_s = 60.0;
  int base = 24800;
  io::geo::Geodetic origin{40.82 * std::numbers::pi / 180.0, -96.70 * std::numbers::pi / 180.0,
                           350.0};
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--duration-s" && i + 1 < argc) {
      duration_s = std::atof(argv[++i]);
    } else if (a == "--base-port" && i + 1 < argc) {
      base = std::atoi(argv[++i]);
    } else if (a == "--origin" && i + 3 < argc) {
      origin.lat_rad = std::atof(argv[++i]) * std::numbers::pi / 180.0;
      origin.lon_rad = std::atof(argv[++i]) * std::numbers::pi / 180.0;
      origin.h_m = std::atof(argv[++i]);
    } else if (a == "--write-vehicle" && i + 1 < argc) {
      vehicle_out = argv[++i];
    } else if (a == "--write-calibration" && i + 1 < argc) {
      calib_out = argv[++i];
    } else {
      return usage();
    }
  }
  if (base < 1024 || base > 65500) return usage();
  const perception::CameraCalibration calib = sil_calibration();
  if (!calib_out.empty() && !perception::save_calibration(calib_out, calib)) {
    std::fprintf(stderr, "dock_sil: cannot write the calibration %s\n", calib_out.c_str());
    return 2;
  }
  auto sc = bench::load_scenario(scenario_path);
  if (!sc) {
    std::fprintf(stderr, "dock_sil: %s\n", sc.error().message.c_str());
    return 2;
  }
  const bench::Scenario& s = *sc;
  if (!vehicle_out.empty()) {
    // The same numbers the bench gives its in-process stack (trial.cpp stack_config()).
    const auto& z = s.world.zipline;
    const auto& g = s.world.gate;
    const Vector3d acr(-std::sin(z.line_heading_rad), std::cos(z.line_heading_rad), 0.0);
    const Vector3d v_eps =
        -s.mission.v_eps_across_mps * acr + Vector3d(0, 0, -s.mission.v_eps_up_mps);
    auto v3 = [](const Vector3d& v) {
      char b[96];
      std::snprintf(b, sizeof b, "[%.6f, %.6f, %.6f]", v.x(), v.y(), v.z());
      return std::string(b);
    };
    std::FILE* f = std::fopen(vehicle_out.c_str(), "w");
    if (!f) {
      std::fprintf(stderr, "dock_sil: cannot write %s: %s\n", vehicle_out.c_str(),
                   std::strerror(errno));
      return 2;
    }
    constexpr double kDeg = 180.0 / std::numbers::pi;
    std::fprintf(f, "vehicle: {autopilot: px4, hover_thrust: %.6f}\n",
                 1.0 / s.world.follower.thrust_to_weight);
    std::fprintf(f,
                 "mission: {bar_yaw_deg: %.6f, max_attempts: %d, horizon_s: %.6f, "
                 "observation_s: %.6f}\n",
                 (z.line_heading_rad + z.bar_yaw_rel_line_rad) * kDeg, s.mission.max_attempts,
                 std::max(0.0, s.mission.horizon_s), std::max(0.0, s.mission.observation_s));
    std::fprintf(f,
                 "geometry: {gnss_antenna_b_m: %s, gate_b_m: %s, gate_yaw_offset_deg: %.6f,\n"
                 "           leader_antenna_p_m: %s, leader_marker_p_m: %s,\n"
                 "           contact_velocity_mps: %s}\n",
                 v3(s.follower_antenna_b).c_str(), v3(g.r_gate_b).c_str(),
                 -g.channel_yaw_b_rad * kDeg,
                 v3(Vector3d(0.0, 0.0, -(z.hang_length_m + z.antenna_height_m))).c_str(),
                 v3(z.marker_offset_p).c_str(), v3(v_eps).c_str());
    std::fclose(f);
  }
  auto ned = io::geo::LocalNed::make(origin);
  if (!ned) return usage();

  // Sockets (loopback only).
  auto port = [&](int k) { return static_cast<std::uint16_t>(base + k); };
  auto ap = io::UdpSocket::open("127.0.0.1", port(1), "127.0.0.1", port(0));
  auto own_gnss = io::UdpSocket::open("127.0.0.1", 0, "127.0.0.1", port(2));
  auto leader_gnss_sock = io::UdpSocket::open("127.0.0.1", 0, "127.0.0.1", port(3));
  auto tag_sock = io::UdpSocket::open("127.0.0.1", 0, "127.0.0.1", port(4));
  gatelink::TransportError ge{};
  auto gate_can =
      gatelink::open_transport("udp:" + std::to_string(base + 5) + ":" + std::to_string(base + 6),
                               gatelink::Side::Gate, &ge);
  if (!ap || !own_gnss || !leader_gnss_sock || !tag_sock || !gate_can) {
    std::fprintf(stderr, "dock_sil: cannot open the loopback sockets at base port %d: %s\n", base,
                 std::strerror(errno));
    return 3;
  }

  // World and sensors (the bench's set-up: follower below and beside the bar, facing it).
  world::World w(s.world, s.seed);
  world::Rng root(s.seed);
  const auto& zl = w.zipline();
  const Vector3d across(-std::sin(zl.params().line_heading_rad),
                        std::cos(zl.params().line_heading_rad), 0.0);
  const Vector3d bar0 = w.truth().leader.bar_ned;
  const Vector3d gate0 = bar0 + s.start.along_m * zl.line_dir() + s.start.across_m * across +
                         Vector3d(0, 0, s.start.below_m);
  const double yaw0 = std::atan2(-across.y(), -across.x());
  const Quaterniond q0(Eigen::AngleAxisd(yaw0, Vector3d::UnitZ()));
  const Vector3d start = gate0 - q0 * s.world.gate.r_gate_b;
  w.reset_follower(start, yaw0);
  world::Gnss leader_gnss(s.leader_gnss, root.stream(110));
  world::Gnss follower_gnss(s.follower_gnss, root.stream(111));
  world::Imu imu(s.imu, root.stream(112));
  world::StrainGauge gauge(s.gauge, root.stream(113));
  world::CameraClock cam_clock(s.camera, root.stream(114));
  perception::DetectorConfig dcfg;
  camera::PlatformGeometry pg;
  pg.tag_size_m = dcfg.tag_size_m;
  pg.bar_centre_T = dcfg.bar_offset_T;
  pg.a_frame_height_m = zl.params().hang_length_m;
  camera::ImageEffects fx;
  fx.seed = root.stream(115).next_u64();
  auto cam_e = camera::SyntheticCamera::create(calib, pg, fx);
  if (!cam_e) {
    std::fprintf(stderr, "dock_sil: the simulated camera rejected its configuration\n");
    return 2;
  }
  const camera::SyntheticCamera& cam = *cam_e;

  // The gate firmware on its host HAL (the bench's flight-build options).
  gate::host::GateHostOptions go;
  go.bench_build = false;
  go.hal.loadcell.kind = gate::host::LoadCellKind::kHx711_80Hz;
  go.hal.loadcell.vibration_n = 0.0f;
  go.hal.loadcell.noise_n = 0.0f;
  go.hal.loadcell.seed = static_cast<std::uint32_t>(s.seed);
  go.hal.servo_feedback = true;
  go.hal.latch_switch = true;
  go.start_us = (std::int64_t{1} << 32) - 5'000'000;
  gate::host::GateHost gate(go);

  // The autopilot (PX4-like): POSCTL hold until OFFBOARD with a live setpoint stream.
  mav::Sender tx(1, 1);
  mav::FrameParser rx;
  std::array<std::uint8_t, mav::kMaxFrameLen> frame{};
  auto send = [&](const auto& m) { (void)(*ap)->write({frame.data(), tx.encode(m, frame)}); };
  std::uint32_t main_mode = 3;  // POSCTL
  bool armed = true;            // the scenario starts in the air
  world::AttitudeTarget sp =
      world::autopilot_hold(s.world.follower, start, yaw0, start, Vector3d::Zero());
  world::AttitudeTarget companion_sp = sp;
  Vector3d hold = start;
  micros_t first_sp = -1, last_sp = INT64_MIN / 2;
  std::uint64_t setpoints = 0, tags_sent = 0, own_fixes = 0, leader_fixes = 0, can_tx = 0,
                can_rx = 0;
  struct Pending {
    micros_t t_capture, t_arrival;
    perception::RigidPose cam_W_C, tag_W_T;
  };
  std::deque<Pending> frames;

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const micros_t t0 = mono_us();
  const micros_t dt = s.world.dt_us;
  const micros_t t_end = static_cast<micros_t>(duration_s * 1e6);
  micros_t next_hb = 0, next_pos = 0;
  std::array<std::uint8_t, 2048> buf{};
  bool captured = false;
  double min_dist = 1e9;  // closest approach of the capture point to the bar (truth)
  Vector3d min_err = Vector3d::Zero();
  micros_t min_t = 0;
  std::printf("dock_sil: %s seed %llu, MAVLink udp:127.0.0.1:%d, UBX %d/%d, tags %d, gate %d/%d\n",
              s.name.c_str(), static_cast<unsigned long long>(s.seed), base, base + 2, base + 3,
              base + 4, base + 5, base + 6);
  std::fflush(stdout);
  while (!g_stop && w.now_us() < t_end) {
    const micros_t now = w.now_us();
    // ---- companion -> autopilot (read whenever the world catches up with the wall clock)
    for (int k = 0; k < 64; ++k) {
      auto n = (*ap)->read(buf, 0);
      if (!n || *n == 0) break;
      rx.feed({buf.data(), *n});
    }
    while (auto f = rx.next()) {
      if (!f->has_value()) continue;
      const mav::Frame& fr = f->value();
      if (fr.msgid == mav::SetAttitudeTarget::kId) {
        const auto m = mav::decode<mav::SetAttitudeTarget>(fr).value();
        Quaterniond q(m.q[0], m.q[1], m.q[2], m.q[3]);
        if (q.norm() > 0.5) {
          companion_sp.q_W_Bsp = q.normalized();
          companion_sp.thrust_norm = std::clamp(static_cast<double>(m.thrust), 0.0, 1.0);
          ++setpoints;
          if (first_sp < 0 || now - last_sp > 500'000) first_sp = now;
          last_sp = now;
        }
      } else if (fr.msgid == mav::Timesync::kId) {
        const auto m = mav::decode<mav::Timesync>(fr).value();
        if (m.tc1 == 0) send(mav::Timesync{now * 1000, m.ts1, fr.sysid, fr.compid});
      } else if (fr.msgid == mav::CommandLong::kId) {
        const auto c = mav::decode<mav::CommandLong>(fr).value();
        std::uint8_t result = 3;  // UNSUPPORTED
        if (c.command == io::autopilot::kCmdDoSetMode) {
          const auto mode = static_cast<std::uint32_t>(c.param[1]);
          const bool streaming =
              first_sp >= 0 && now - last_sp < 500'000 && now - first_sp >= 500'000;
          if (mode == 6 && !streaming) {
            result = 4;  // FAILED: PX4 needs the setpoint stream first
          } else {
            if (mode != 6) hold = w.truth().follower.p_ned;
            main_mode = mode;
            result = 0;
          }
          next_hb = now;
        } else if (c.command == 400) {  // MAV_CMD_COMPONENT_ARM_DISARM
          armed = c.param[0] > 0.5f;
          result = 0;
          next_hb = now;
        }
        send(mav::CommandAck{c.command, result, 0, 0, fr.sysid, fr.compid});
      }
    }
    // ---- the autopilot's choice: companion setpoints in OFFBOARD, else its position hold
    const auto& F0 = w.truth().follower;
    if (main_mode == 6 && now - last_sp > 500'000) {  // COM_OF_LOSS_T: offboard lost -> hold
      main_mode = 3;
      hold = F0.p_ned;
      next_hb = now;
    }
    if (!armed) {
      sp.q_W_Bsp = F0.q_W_B;
      sp.thrust_norm = 0.0;
    } else if (main_mode == 6) {
      sp = companion_sp;
    } else {
      sp = world::autopilot_hold(s.world.follower, hold, yaw0, F0.p_ned, F0.v_ned);
    }
    // ---- physics and sensors (as the bench's run_trial)
    const float travel = gate.hal().servo.options().travel_deg;
    const float ang = gate.servo_angle_deg();
    const double closed =
        travel <= 0 ? 0.0 : (ang >= travel - 0.5f ? 1.0 : static_cast<double>(ang / travel));
    const world::WorldTruth& T = w.step(sp, closed);
    const micros_t t = w.now_us();
    const auto& F = T.follower;
    const auto& L = T.leader;
    captured = captured || T.contact.captured;
    if (const Vector3d e = T.gate_point_ned - L.bar_ned; e.norm() < min_dist) {
      min_dist = e.norm();
      min_err = e;
      min_t = t;
    }
    leader_gnss.sample(t, L.antenna_ned, L.antenna_vel_ned);
    const Vector3d ant = F.p_ned + F.q_W_B * s.follower_antenna_b;
    const Vector3d ant_v = F.v_ned + F.q_W_B * F.w_b.cross(s.follower_antenna_b);
    follower_gnss.sample(t, ant, ant_v);
    imu.sample(t, w.follower().specific_force_b(), F.w_b, F.q_W_B);
    const double thrust_ratio = F.thrust_n / (s.world.follower.mass_kg * 9.80665);
    const double gauge_n = gauge.force_n(to_seconds(t), T.contact.gauge_force_n,
                                         w.follower().specific_force_b(), thrust_ratio);
    gate.set_force_n(static_cast<float>(gauge_n));
    gate.run_until(t + go.start_us);

    // Real time: wait for the wall clock before anything of time t leaves.
    sleep_until(t0 + t);

    while (auto g = leader_gnss.pop(t)) {
      (void)(*leader_gnss_sock)->write(io::ubx::encode(nav_pvt(*g, *ned)));
      ++leader_fixes;
    }
    while (auto g = follower_gnss.pop(t)) {
      auto b = io::ubx::encode(nav_pvt(*g, *ned));
      const auto h = io::ubx::encode(nav_hp(*g, *ned));
      b.insert(b.end(), h.begin(), h.end());
      (void)(*own_gnss)->write(b);
      ++own_fixes;
    }
    while (auto m = imu.pop(t)) {
      const auto ms = static_cast<std::uint32_t>(m->t_valid_us / 1000);
      mav::AttitudeQuaternion aq;
      aq.time_boot_ms = ms;
      aq.q1 = static_cast<float>(m->q_W_B.w());
      aq.q2 = static_cast<float>(m->q_W_B.x());
      aq.q3 = static_cast<float>(m->q_W_B.y());
      aq.q4 = static_cast<float>(m->q_W_B.z());
      aq.rollspeed = static_cast<float>(m->gyro_b.x());
      aq.pitchspeed = static_cast<float>(m->gyro_b.y());
      aq.yawspeed = static_cast<float>(m->gyro_b.z());
      send(aq);
      mav::HighresImu hi;
      hi.time_usec = static_cast<std::uint64_t>(m->t_valid_us);
      hi.xacc = static_cast<float>(m->accel_b.x());
      hi.yacc = static_cast<float>(m->accel_b.y());
      hi.zacc = static_cast<float>(m->accel_b.z());
      hi.xgyro = static_cast<float>(m->gyro_b.x());
      hi.ygyro = static_cast<float>(m->gyro_b.y());
      hi.zgyro = static_cast<float>(m->gyro_b.z());
      hi.fields_updated = 0x3F;
      send(hi);
    }
    if (t >= next_pos) {
      mav::LocalPositionNed lp;
      lp.time_boot_ms = static_cast<std::uint32_t>(t / 1000);
      lp.x = static_cast<float>(F.p_ned.x());
      lp.y = static_cast<float>(F.p_ned.y());
      lp.z = static_cast<float>(F.p_ned.z());
      lp.vx = static_cast<float>(F.v_ned.x());
      lp.vy = static_cast<float>(F.v_ned.y());
      lp.vz = static_cast<float>(F.v_ned.z());
      send(lp);
      next_pos += 20'000;
    }
    if (t >= next_hb) {
      send(mav::Heartbeat{2, io::autopilot::kMavAutopilotPx4,
                          static_cast<std::uint8_t>(armed ? 129 : 1), main_mode << 16, 4, 3});
      next_hb = t + 500'000;
    }
    // Camera: capture with the true poses, deliver the corners after the camera's latency.
    if (auto tc = cam_clock.capture_due(t); tc && s.noise.camera_enabled) {
      frames.push_back({*tc, cam_clock.arrival_us(*tc),
                        perception::camera_pose_in_world(
                            perception::RigidPose{F.q_W_B.toRotationMatrix(), F.p_ned}, calib),
                        perception::RigidPose{L.R_W_Tag, L.marker_ned}});
    }
    while (!frames.empty() && frames.front().t_arrival <= t) {
      const Pending pf = frames.front();
      frames.pop_front();
      const auto obs =
          cam.project_corners(pf.cam_W_C, pf.tag_W_T, pf.t_capture, s.noise.camera_sigma_px);
      if (!obs.in_view) continue;
      app::TagObservation o;
      o.t_capture_us = t0 + pf.t_capture;  // the companion's clock (same host, CLOCK_MONOTONIC)
      for (std::size_t i = 0; i < 4; ++i) o.corners_px[i] = obs.corners_px[i];
      (void)(*tag_sock)->write(app::encode_tag(o));
      ++tags_sent;
    }
    // Gate <-> companion over UDP CAN.
    gatecan::CanFrame cf;
    while (gate.pop_tx(cf)) {
      if (gate_can->send(cf)) ++can_tx;
    }
    for (int k = 0; k < 64; ++k) {
      auto item = gate_can->receive(0);
      if (!item) break;
      if (item->kind == gatelink::RxItem::Kind::Frame) {
        gate.push_rx(item->frame);
        ++can_rx;
      }
    }
    (void)dt;
  }
  const auto& F = w.truth().follower;
  const double dist = (w.truth().gate_point_ned - w.truth().leader.bar_ned).norm();
  std::printf(
      "dock_sil: end at %.2f s: %llu setpoints, mode %s, %s, %llu own fixes, %llu leader fixes, "
      "%llu tag observations, CAN %llu tx %llu rx, gate-bar %.3f m, %s, follower at %.2f %.2f "
      "%.2f\n",
      to_seconds(w.now_us()), static_cast<unsigned long long>(setpoints),
      main_mode == 6 ? "OFFBOARD" : "POSCTL", armed ? "armed" : "disarmed",
      static_cast<unsigned long long>(own_fixes), static_cast<unsigned long long>(leader_fixes),
      static_cast<unsigned long long>(tags_sent), static_cast<unsigned long long>(can_tx),
      static_cast<unsigned long long>(can_rx), dist, captured ? "CAPTURED" : "not captured",
      F.p_ned.x(), F.p_ned.y(), F.p_ned.z());
  std::printf("dock_sil: closest approach %.3f m at %.2f s (gate - bar NED %.3f %.3f %.3f)\n",
              min_dist, to_seconds(min_t), min_err.x(), min_err.y(), min_err.z());
  return captured ? 0 : 1;
}

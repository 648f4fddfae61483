// SPDX-License-Identifier: MIT
#include "airdock/bench/serve.hpp"

#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <limits>
#include <numbers>
#include <optional>

#include "airdock/app/loop_clock.hpp"
#include "airdock/app/tag_glue.hpp"
#include "airdock/bench/autopilot_sim.hpp"
#include "airdock/bench/config_error.hpp"
#include "airdock/bench/fault_injection.hpp"
#include "airdock/bench/gate_loop.hpp"
#include "airdock/bench/scenario.hpp"
#include "airdock/bench/setup.hpp"
#include "airdock/io/autopilot.hpp"
#include "airdock/io/frame_stream.hpp"
#include "airdock/io/geodetic.hpp"
#include "airdock/io/mavlink_messages.hpp"
#include "airdock/io/transport.hpp"
#include "airdock/io/ubx.hpp"
#include "gate/gate_host.hpp"
#include "gatelink/transport.hpp"

namespace airdock::bench {

namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;
namespace mav = io::mavlink;
using app::SimChannel;

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) {
  g_stop = 1;
}

constexpr double kDeg = 180.0 / std::numbers::pi;
// GPS time of week at sim t = 0 (an arbitrary epoch, well inside the week).
constexpr std::int64_t kTow0Ms = 345'600'000;
constexpr std::uint8_t kGcsSysid = 255;
constexpr std::uint8_t kMavResultDenied = 2;  // MAV_RESULT_DENIED

// The mission phase the companion reports to the ground station ("airdock: mission: approach"),
// which starts the scenario's phase-relative faults (what a ground station sees, nothing more).
std::optional<core::MissionPhase> phase_of_statustext(std::string_view text) {
  constexpr std::string_view kPrefix = "airdock: mission: ";
  if (text.substr(0, kPrefix.size()) != kPrefix) return std::nullopt;
  return mission_phase_from(std::string(text.substr(kPrefix.size())));
}

std::uint32_t itow_ms(micros_t t_valid_us) {
  return static_cast<std::uint32_t>(kTow0Ms + t_valid_us / 1000);
}

io::ubx::NavPvt nav_pvt(const world::GnssFix& f, const io::geo::LocalNed& ned,
                        double sigma_vel_mps) {
  const auto g = ned.to_geodetic({f.p_ned.x(), f.p_ned.y(), f.p_ned.z()});
  io::ubx::NavPvt p;
  p.itow_ms = itow_ms(f.t_valid_us);
  p.year = 2026;
  p.month = 6;
  p.day = 1;
  p.valid = 0x07;
  p.fix_type = 3;
  p.flags = static_cast<std::uint8_t>(0x03 | ((f.rtk_fixed ? 2 : 1) << 6));
  p.num_sv = 24;
  p.lat_e7 = static_cast<std::int32_t>(std::floor(g.lat_rad * kDeg * 1e7));
  p.lon_e7 = static_cast<std::int32_t>(std::floor(g.lon_rad * kDeg * 1e7));
  p.height_mm = static_cast<std::int32_t>(std::floor(g.h_m * 1e3));
  p.hmsl_mm = p.height_mm;
  p.h_acc_mm = static_cast<std::uint32_t>(std::max(1.0, f.sigma_h_m * 1e3));
  p.v_acc_mm = static_cast<std::uint32_t>(std::max(1.0, f.sigma_v_m * 1e3));
  p.vel_n_mmps = static_cast<std::int32_t>(std::lround(f.v_ned.x() * 1e3));
  p.vel_e_mmps = static_cast<std::int32_t>(std::lround(f.v_ned.y() * 1e3));
  p.vel_d_mmps = static_cast<std::int32_t>(std::lround(f.v_ned.z() * 1e3));
  p.s_acc_mmps = static_cast<std::uint32_t>(std::lround(sigma_vel_mps * 1e3));
  p.p_dop_e2 = 120;
  return p;
}

// The 0.1 mm / 1e-9 deg remainders of the same epoch (NAV-HPPOSLLH).
io::ubx::NavHpposllh nav_hp(const world::GnssFix& f, const io::geo::LocalNed& ned) {
  const auto g = ned.to_geodetic({f.p_ned.x(), f.p_ned.y(), f.p_ned.z()});
  io::ubx::NavHpposllh h;
  h.itow_ms = itow_ms(f.t_valid_us);
  const double lat_e9 = g.lat_rad * kDeg * 1e9;
  const double lon_e9 = g.lon_rad * kDeg * 1e9;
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

std::string v3(const Vector3d& v) {
  char b[128];
  std::snprintf(b, sizeof b, "[%.9g, %.9g, %.9g]", v.x(), v.y(), v.z());
  return b;
}

// dock_onboard's config for this scenario: stack_config()'s numbers (what run_trial gives its
// stack), the simulated devices on the serve ports, the simulated camera's calibration.
bool write_onboard_config(const Scenario& s, const ServeOptions& o, std::string& err) {
  const core::DockingStackConfig c = stack_config(s, TrialOptions{});
  const std::filesystem::path path(o.write_config);
  const std::filesystem::path calib_path =
      path.parent_path() / (path.stem().string() + "-camera.yaml");
  if (!perception::save_calibration(calib_path.string(), bench_calibration())) {
    err = "cannot write " + calib_path.string();
    return false;
  }
  std::FILE* f = std::fopen(o.write_config.c_str(), "w");
  if (!f) {
    err = "cannot write " + o.write_config + ": " + std::strerror(errno);
    return false;
  }
  const int p = o.base_port;
  std::fprintf(f, "# dock_onboard config for dock_bench serve %s (written by dock_bench)\n",
               s.name.c_str());
  std::fprintf(f, "vehicle: {autopilot: px4, hover_thrust: %.9g}\n", c.attitude.hover_thrust);
  std::fprintf(f, "limits: {tilt_max_deg: %.9g, thrust_min: %.9g, thrust_max: %.9g}\n",
               c.attitude.tilt_max_rad * kDeg, c.attitude.thrust_min, c.attitude.thrust_max);
  std::string horizon;  // a fixed horizon replaces the search window (config.cpp)
  char hb[160];
  if (s.mission.horizon_s > 0.0)
    std::snprintf(hb, sizeof hb, "horizon_s: %.9g", s.mission.horizon_s);
  else
    std::snprintf(hb, sizeof hb, "horizon_min_s: %.9g, horizon_max_s: %.9g", c.planner.T_min_s,
                  c.planner.T_max_s);
  horizon = hb;
  std::fprintf(f,
               "mission: {bar_yaw_deg: %.9g, max_attempts: %d, observe_min_s: %.9g, "
               "observe_max_s: %.9g,\n          %s, observation_s: %.9g}\n",
               c.bar_yaw_rad * kDeg, c.mission.max_attempts, to_seconds(c.mission.observe_min_us),
               to_seconds(c.mission.observe_max_us), horizon.c_str(),
               std::max(0.0, s.mission.observation_s));
  std::fprintf(
      f,
      "geometry: {gnss_antenna_b_m: %s, gate_b_m: %s, gate_yaw_offset_deg: %.9g,\n"
      "           leader_antenna_p_m: %s, leader_marker_p_m: %s,\n"
      "           leader_swing_length_m: %.9g, contact_velocity_mps: %s,\n"
      "           platform_mass_kg: %.9g, platform_cda_m2: %.9g, air_density_kgpm3: %.9g,\n"
      "           follower_rotor_drag_per_s: %.9g, follower_body_drag_per_m: %.9g}\n",
      v3(c.ekf.r_antenna_B_m).c_str(), v3(c.planner.gate.r_gate_B_m).c_str(),
      c.planner.gate.gate_yaw_offset_rad * kDeg, v3(c.leader.r_antenna_P_m).c_str(),
      v3(c.leader.r_marker_P_m).c_str(), c.leader.swing_length_m, v3(c.planner.v_eps_mps).c_str(),
      c.wind.enabled ? c.wind.platform_mass_kg : 0.0, c.wind.enabled ? c.wind.platform_cda_m2 : 0.0,
      c.wind.air_density_kgpm3, c.wind.follower_rotor_drag_per_s, c.wind.follower_body_drag_per_m);
  std::fprintf(f, "origin: {lat_deg: %.9f, lon_deg: %.9f, height_m: %.3f}\n", o.origin_lat_deg,
               o.origin_lon_deg, o.origin_h_m);
  // The bench's world has no geofence: walls far outside any scenario.
  std::fprintf(f,
               "geofence: {north_min_m: -5000, north_max_m: 5000, east_min_m: -5000, "
               "east_max_m: 5000, up_max_m: 400, ground_up_m: %.9g}\n",
               -c.planner.ground_d_m);
  // Rendered: images; geometric: the corners with the scenario's pixel noise. Either way the
  // configured corner sigma is the nominal model (config_error.hpp), as run_trial's.
  const bool frames = o.camera == CameraMode::kRendered;
  std::fprintf(f,
               "camera: {enabled: true, source: \"%s:udp:127.0.0.1:%d\", calibration: %s,\n"
               "         corner_sigma_px: %.9g}\n",
               frames ? "frames" : "corners", p + 4, calib_path.filename().c_str(),
               // The flight code's nominal noise model, not the scenario's hidden pixel noise.
               std::max(0.2, FlightConfig{}.tag_corner_sigma_px));
  // The gate: UDP CAN on the serve ports, or the CAN bus both sides share (--gate can:IFACE).
  const std::string gate_dev = o.gate_device.empty()
                                   ? "udp:" + std::to_string(p + 6) + ":" + std::to_string(p + 5)
                                   : o.gate_device;
  std::fprintf(
      f,
      "devices: {autopilot: \"udp:127.0.0.1:%d\", gnss: \"udp:127.0.0.1:%d\",\n"
      "          leader_gnss: \"udp:127.0.0.1:%d\", gate: \"%s\",\n"
      "          command: \"udp:127.0.0.1:%d\", clock: \"udp:127.0.0.1:%d:127.0.0.1:%d\",\n"
      "          gnss_latency_min_s: %.9g}\n",
      p + 0, p + 2, p + 3, gate_dev.c_str(), p + 7, p + 8, p + 9, s.follower_gnss.latency_min_s);
  std::fprintf(f, "loop: {rate_hz: 100, clock: %s}\n", o.realtime ? "realtime" : "sim");
  std::fprintf(f, "log: {dir: logs}\n");
  std::fclose(f);
  return true;
}

}  // namespace

int serve(const ServeOptions& o) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  if (o.base_port < 1024 || o.base_port > 65500) {
    std::fprintf(stderr, "dock_bench serve: --base-port must lie in 1024..65500\n");
    return 2;
  }
  auto sc = load_scenario(o.scenario);
  if (!sc) {
    std::fprintf(stderr, "dock_bench serve: %s\n", sc.error().message.c_str());
    return 2;
  }
  const Scenario& s = *sc;
  if (!o.write_config.empty()) {
    std::string err;
    if (!write_onboard_config(s, o, err)) {
      std::fprintf(stderr, "dock_bench serve: %s\n", err.c_str());
      return 2;
    }
    if (o.config_only) return 0;
  }
  auto ned =
      io::geo::LocalNed::make({o.origin_lat_deg / kDeg, o.origin_lon_deg / kDeg, o.origin_h_m});
  if (!ned) {
    std::fprintf(stderr, "dock_bench serve: bad --origin\n");
    return 2;
  }

  // Sockets (loopback only).
  const int base = o.base_port;
  auto port = [&](int k) { return static_cast<std::uint16_t>(base + k); };
  auto ap = io::UdpSocket::open("127.0.0.1", port(1), "127.0.0.1", port(0));
  auto own_gnss = io::UdpSocket::open("127.0.0.1", 0, "127.0.0.1", port(2));
  auto leader_gnss_sock = io::UdpSocket::open("127.0.0.1", 0, "127.0.0.1", port(3));
  auto tag_sock = io::UdpSocket::open("127.0.0.1", 0, "127.0.0.1", port(4));
  auto cmd_sock = io::UdpSocket::open("127.0.0.1", 0, "127.0.0.1", port(7));
  auto clock_sock = io::UdpSocket::open("127.0.0.1", port(9), "127.0.0.1", port(8));
  gatelink::TransportError ge{};
  const std::string gate_spec =
      o.gate_device.empty() ? "udp:" + std::to_string(base + 5) + ":" + std::to_string(base + 6)
                            : o.gate_device;
  auto gate_can = gatelink::open_transport(gate_spec, gatelink::Side::Gate, &ge);
  if (!gate_can) {
    std::fprintf(stderr, "dock_bench serve: the gate's transport %s: %s\n", gate_spec.c_str(),
                 gatelink::to_string(ge));
    return 3;
  }
  if (!ap || !own_gnss || !leader_gnss_sock || !tag_sock || !cmd_sock || !clock_sock) {
    std::fprintf(stderr, "dock_bench serve: cannot open the loopback sockets at base port %d: %s\n",
                 base, std::strerror(errno));
    return 3;
  }

  // The simulated vehicle: the in-process trial's world, sensors, noise and camera.
  world::Rng root(s.seed);
  world::World w(s.world, s.seed);
  const auto [start, yaw0, q0] = place_follower(s, w);
  (void)q0;
  Sensors sensors(s, root);
  world::Rng ap_rng = root.stream(kStreamAutopilot);
  // The autopilot's own position error in POSCTL (its EKF on the same RTK), as run_trial's.
  const Vector3d ap_err(ap_rng.normal(0, 0.02), ap_rng.normal(0, 0.02), ap_rng.normal(0, 0.03));
  const perception::CameraCalibration calib = bench_calibration();
  auto cam_e = make_camera(calib, w, root);
  if (!cam_e) {
    std::fprintf(stderr, "dock_bench serve: the simulated camera rejected its configuration\n");
    return 2;
  }
  const camera::SyntheticCamera& cam = *cam_e;
  const gate::host::GateHostOptions go = gate_host_options(s);
  gate::host::GateHost gate(go);

  // The autopilot: PX4's offboard rules with the parameters docs/vehicle-setup.md sets
  // (autopilot_sim.hpp); position mode (the pilot's) until OFFBOARD.
  AutopilotSim autopilot(AutopilotSimConfig{}, ApMode::kPosition, true);
  FaultInjector faults(s);
  bool link_down = false;  // autopilot_link_loss: nothing either way on the MAVLink link
  mav::Sender tx(1, 1);
  mav::Sender gcs(kGcsSysid, 190);  // QGroundControl's ids
  std::uint64_t statustexts = 0;
  mav::FrameParser rx;
  std::array<std::uint8_t, mav::kMaxFrameLen> frame{};
  std::array<std::uint32_t, app::kSimChannels> sent{};
  auto count = [&](SimChannel ch) { ++sent[static_cast<std::size_t>(ch)]; };
  auto send = [&](const auto& m) {
    if (link_down) return;
    if ((*ap)->write({frame.data(), tx.encode(m, frame)})) count(SimChannel::Autopilot);
  };
  world::PositionHold ap_hold(s.world.follower);  // the autopilot's own position controller
  world::AttitudeTarget sp = ap_hold.update(0.0, start, yaw0, start, Vector3d::Zero());
  // Companion setpoints reach the attitude loop after the bench's link delay (setup.hpp).
  std::deque<std::pair<micros_t, world::AttitudeTarget>> sp_queue;
  world::AttitudeTarget companion_sp = sp;
  Vector3d hold = start;
  std::uint32_t frame_seq = 0;
  // What each companion (a restart makes a new one) did to the autopilot.
  struct CompanionCounts {
    std::uint64_t setpoints = 0, offboard_requests = 0, offboard_accepted = 0, hold_requests = 0;
  } cc;
  int companion_no = 1;
  auto print_companion = [&](micros_t t) {
    std::printf(
        "dock_bench serve: [%.3f] companion %d: %llu setpoints, %llu OFFBOARD requests (%llu "
        "accepted), %llu hold requests\n",
        to_seconds(t), companion_no, static_cast<unsigned long long>(cc.setpoints),
        static_cast<unsigned long long>(cc.offboard_requests),
        static_cast<unsigned long long>(cc.offboard_accepted),
        static_cast<unsigned long long>(cc.hold_requests));
  };
  std::uint64_t setpoints = 0, tags_sent = 0, frames_sent = 0, own_fixes = 0, leader_fixes = 0,
                can_tx = 0, can_rx = 0, sim_ticks = 0;
  struct Pending {
    micros_t t_capture, t_arrival;
    perception::RigidPose cam_W_C, tag_W_T;
  };
  std::deque<Pending> frames;
  cv::Mat img;  // the rendered frame, reused (rendering allocates no image memory per frame)

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::array<std::uint8_t, 2048> buf{};
  std::printf(
      "dock_bench serve: %s seed %llu, %s, MAVLink udp:127.0.0.1:%d, UBX %d/%d, camera %s %d, "
      "gate %s, command %d, clock %d/%d\n",
      s.name.c_str(), static_cast<unsigned long long>(s.seed),
      o.realtime ? "real time" : "lock-step", base, base + 2, base + 3,
      o.camera == CameraMode::kRendered ? "frames" : "tags", base + 4, gate_can->name().c_str(),
      base + 7, base + 8, base + 9);

  // Lock-step: wait for the companion's hello, then drive its clock (loop_clock.hpp).
  constexpr int kCompanionWaitMs = 30'000, kCompanionSilentMs = 10'000;
  micros_t wake = 0;
  bool companion_gone = false;
  auto read_exact = [&](std::uint32_t n_ap, std::uint32_t n_gate) {
    for (std::uint32_t k = 0; k < n_ap; ++k) {
      auto n = (*ap)->read(buf, kCompanionSilentMs);
      if (!n || *n == 0) return false;
      rx.feed({buf.data(), *n});
    }
    for (std::uint32_t k = 0; k < n_gate;) {
      auto item = gate_can->receive(static_cast<micros_t>(kCompanionSilentMs) * 1000);
      if (!item) return false;
      if (item->kind != gatelink::RxItem::Kind::Frame) continue;
      gate.push_rx(item->frame);
      ++can_rx;
      ++k;
    }
    return true;
  };
  // Sends the tick of sim time t with the inputs counted since the last one; takes the ack.
  auto lockstep = [&](micros_t t) -> int {
    app::SimTick tick;
    tick.t_us = app::kSimEpochUs + t;
    tick.sent = sent;
    sent = {};
    if (!(*clock_sock)->write(app::encode(tick))) return 3;
    ++sim_ticks;
    for (;;) {
      auto n = (*clock_sock)->read(buf, kCompanionSilentMs);
      if (!n || *n == 0) return 4;
      const auto ack = app::decode_sim_ack({buf.data(), *n});
      if (!ack || ack->t_us != tick.t_us) continue;  // a repeated hello, or noise
      if (!read_exact(ack->to_autopilot, ack->to_gate)) return 4;
      if (ack->wake_us == std::numeric_limits<micros_t>::max()) companion_gone = true;
      wake = ack->wake_us - app::kSimEpochUs;
      return 0;
    }
  };
  auto wait_hello = [&]() {
    bool hello = false;
    for (int waited = 0; !hello && waited < kCompanionWaitMs && !g_stop; waited += 100) {
      auto n = (*clock_sock)->read(buf, 100);
      if (n && *n > 0) {
        const auto a = app::decode_sim_ack({buf.data(), *n});
        hello = a && a->t_us == app::kSimHello;
      }
    }
    return hello;
  };
  if (!o.realtime) {
    if (!wait_hello()) {
      std::fprintf(stderr, "dock_bench serve: no companion on the clock port %d within %d s\n",
                   base + 8, kCompanionWaitMs / 1000);
      return 4;
    }
    if (const int e = lockstep(0); e != 0) {
      std::fprintf(stderr, "dock_bench serve: the companion went silent\n");
      return e;
    }
  }

  std::FILE* truth = nullptr;
  if (!o.truth_log.empty()) {
    truth = std::fopen(o.truth_log.c_str(), "w");
    if (!truth) {
      std::fprintf(stderr, "dock_bench serve: cannot write %s\n", o.truth_log.c_str());
      return 2;
    }
    std::fputs("t_us,px,py,pz,vx,vy,vz,bar_x,bar_y,bar_z,gate_x,gate_y,gate_z\n", truth);
  }
  const micros_t t0 = app::monotonic_us();
  const micros_t t_end = from_seconds(o.duration_s);
  const double start_at_s =
      std::isnan(o.start_at_s) ? std::max(0.0, s.mission.handover_s - kEngageLeadS) : o.start_at_s;
  const micros_t t_start_cmd =
      start_at_s >= 0.0 ? from_seconds(start_at_s) : std::numeric_limits<micros_t>::max();
  bool start_sent = false;
  micros_t next_hb = 0, next_pos = 0;
  bool captured = false;
  double min_dist = 1e9;  // closest approach of the capture point to the bar (truth)
  Vector3d min_err = Vector3d::Zero();
  micros_t min_t = 0;
  int rc_err = 0;
  bool fault_applied = false, gate_hung = false;
  micros_t crash_t = -1;
  const char* crash_what = "";
  int restarts_left = o.companion_restarts;
  micros_t companion_back_us = -1;  // a restart: the world flies without a companion until then
  bool takeover_done = false, link_was_down = false, imu_was_stopped = false;
  std::uint32_t ap_transitions = autopilot.transitions();
  while (!g_stop && w.now_us() < t_end) {
    const micros_t now = w.now_us();
    if (companion_gone) {
      if (restarts_left <= 0 || o.realtime) break;
      if (companion_back_us < 0) {
        print_companion(now);
        std::printf("dock_bench serve: [%.3f] companion gone: flying on without it for %.1f s\n",
                    to_seconds(now), o.restart_gap_s);
        companion_back_us = now + from_seconds(o.restart_gap_s);
        rx = mav::FrameParser{};
      } else if (now >= companion_back_us) {
        std::printf("dock_bench serve: [%.3f] waiting for the restarted companion\n",
                    to_seconds(now));
        if (!wait_hello()) {
          std::fprintf(stderr, "dock_bench serve: no restarted companion within %d s\n",
                       kCompanionWaitMs / 1000);
          rc_err = 4;
          break;
        }
        --restarts_left;
        companion_gone = false;
        companion_back_us = -1;
        ++companion_no;
        cc = CompanionCounts{};
        sent = {};
        if ((rc_err = lockstep(now)) != 0) break;
        std::printf("dock_bench serve: [%.3f] companion %d connected\n", to_seconds(now),
                    companion_no);
      }
    }
    // ---- faults on the autopilot's side (the scenario's timeline)
    link_down = faults.autopilot_link_lost(now);
    if (link_down != link_was_down) {
      std::printf("dock_bench serve: [%.3f] fault autopilot_link_loss %s\n", to_seconds(now),
                  link_down ? "begins" : "ends");
      link_was_down = link_down;
    }
    if (faults.pilot_takeover(now) && !takeover_done) {
      // The pilot flips the mode switch to position mode (whatever the mode was).
      autopilot.set_rc({true, ApMode::kPosition, false}, now);
      takeover_done = true;
      std::printf("dock_bench serve: [%.3f] fault pilot_takeover: mode switch to position\n",
                  to_seconds(now));
    }
    // ---- companion -> autopilot (lock-step: exactly what the last ack announced)
    if (o.realtime) {
      for (int k = 0; k < 64; ++k) {
        auto n = (*ap)->read(buf, 0);
        if (!n || *n == 0) break;
        rx.feed({buf.data(), *n});
      }
    }
    while (auto f = rx.next()) {
      if (!f->has_value()) continue;
      if (link_down) continue;  // lost on the way
      const mav::Frame& fr = f->value();
      if (fr.msgid == mav::SetAttitudeTarget::kId) {
        const auto m = mav::decode<mav::SetAttitudeTarget>(fr).value();
        Quaterniond q(m.q[0], m.q[1], m.q[2], m.q[3]);
        if (q.norm() > 0.5) {
          world::AttitudeTarget a;
          a.q_W_Bsp = q.normalized();
          a.thrust_norm = std::clamp(static_cast<double>(m.thrust), 0.0, 1.0);
          sp_queue.emplace_back(now + kSetpointDelayUs, a);
          ++setpoints;
          ++cc.setpoints;
          autopilot.on_setpoint(now);
        }
      } else if (fr.msgid == mav::Timesync::kId) {
        const auto m = mav::decode<mav::Timesync>(fr).value();
        if (m.tc1 == 0) send(mav::Timesync{now * 1000, m.ts1, fr.sysid, fr.compid});
      } else if (fr.msgid == mav::Statustext::kId) {
        // The ground station's view of the companion's operator messages.
        const auto st = mav::decode<mav::Statustext>(fr).value();
        ++statustexts;
        if (const auto ph = phase_of_statustext(st.view())) faults.on_phase(*ph, now);
        std::printf("dock_bench serve: [%.3f] GCS STATUSTEXT sev %u: %.*s\n", to_seconds(now),
                    st.severity, static_cast<int>(st.view().size()), st.view().data());
      } else if (fr.msgid == mav::CommandAck::kId) {
        // The companion answering the ground station.
        const auto a = mav::decode<mav::CommandAck>(fr).value();
        if (a.target_system == kGcsSysid)
          std::printf("dock_bench serve: [%.3f] GCS: command %u acknowledged by %u/%u, result %u\n",
                      to_seconds(now), a.command, fr.sysid, fr.compid, a.result);
      } else if (fr.msgid == mav::CommandLong::kId) {
        const auto c = mav::decode<mav::CommandLong>(fr).value();
        std::uint8_t result = io::autopilot::kMavResultUnsupported;
        if (c.command == io::autopilot::kCmdDoSetMode) {
          const auto mode = AutopilotSim::mode_from_mavlink(ApFlavour::kPx4,
                                                            static_cast<std::uint32_t>(c.param[1]),
                                                            static_cast<std::uint32_t>(c.param[2]));
          if (mode == ApMode::kOffboard) ++cc.offboard_requests;
          if (mode == ApMode::kHold) ++cc.hold_requests;
          if (!mode) {
            result = io::autopilot::kMavResultUnsupported;
          } else if (autopilot.request_mode(*mode, now)) {
            result = io::autopilot::kMavResultAccepted;
            if (mode == ApMode::kOffboard) ++cc.offboard_accepted;
          } else {
            result = io::autopilot::kMavResultFailed;  // e.g. PX4: no setpoint stream yet
          }
          std::printf("dock_bench serve: [%.3f] DO_SET_MODE %s from %u/%u: %s%s%s\n",
                      to_seconds(now), mode ? to_string(*mode) : "unknown", fr.sysid, fr.compid,
                      result == io::autopilot::kMavResultAccepted ? "accepted" : "refused",
                      result == io::autopilot::kMavResultFailed ? ": " : "",
                      result == io::autopilot::kMavResultFailed ? autopilot.last_reason() : "");
          next_hb = now;
        } else if (c.command == io::autopilot::kCmdComponentArmDisarm) {
          const auto& Fc = w.truth().follower;
          result = autopilot.request_arm(c.param[0] > 0.5f,
                                         c.param[1] == io::autopilot::kForceDisarmMagic,
                                         Fc.ground_contact, now)
                       ? io::autopilot::kMavResultAccepted
                       : kMavResultDenied;
          next_hb = now;
        }
        send(mav::CommandAck{c.command, result, 0, 0, fr.sysid, fr.compid});
      }
    }
    while (!sp_queue.empty() && sp_queue.front().first <= now) {
      companion_sp = sp_queue.front().second;
      sp_queue.pop_front();
    }
    // ---- the autopilot's choice (autopilot_sim.hpp): companion setpoints in OFFBOARD, else its
    // own hold / land on its own position estimate
    const auto& F0 = w.truth().follower;
    const AutopilotSim::Control ctl = autopilot.step(now, F0.ground_contact);
    if (autopilot.transitions() != ap_transitions) {
      ap_transitions = autopilot.transitions();
      std::printf("dock_bench serve: [%.3f] autopilot: %s%s (%s)\n", to_seconds(now),
                  to_string(autopilot.mode()), autopilot.armed() ? "" : ", disarmed",
                  autopilot.last_reason());
      next_hb = now;
    }
    if (ctl.new_anchor) hold = F0.p_ned;
    const double dt_s = to_seconds(s.world.dt_us);
    switch (ctl.kind) {
      case AutopilotSim::Kind::kMotorsOff:
        sp.q_W_Bsp = F0.q_W_B;
        sp.thrust_norm = 0.0;
        break;
      case AutopilotSim::Kind::kCompanion:
        sp = companion_sp;
        break;
      case AutopilotSim::Kind::kDescend:
        hold.z() += ctl.descend_mps * dt_s;  // NED: down
        sp = ap_hold.update(dt_s, hold, yaw0, F0.p_ned + ap_err, F0.v_ned);
        break;
      case AutopilotSim::Kind::kHoldAnchor:
        sp = ap_hold.update(dt_s, hold, yaw0, F0.p_ned + ap_err, F0.v_ned);
        break;
    }
    // ---- physics and sensors (run_trial's)
    const world::WorldTruth& T = w.step(sp, servo_closed_fraction(gate));
    const micros_t t = w.now_us();
    const auto& F = T.follower;
    const auto& L = T.leader;
    captured = captured || T.contact.captured;
    // A crash as run_trial judges it (the world flies on; the summary reports the first).
    const bool ground_hit = (F.touchdown && F.touchdown_v_ned.norm() > 0.5) ||
                            (F.ground_contact && F.v_ned.norm() > 0.5);
    if (crash_t < 0 && (T.contact.prop_strike || ground_hit)) {
      crash_t = t;
      crash_what = T.contact.prop_strike ? "prop strike" : "ground contact";
    }
    if (const Vector3d e = T.gate_point_ned - L.bar_ned; e.norm() < min_dist) {
      min_dist = e.norm();
      min_err = e;
      min_t = t;
    }
    if (truth && t % 10'000 == 0)
      std::fprintf(truth, "%lld,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f\n",
                   static_cast<long long>((o.realtime ? t0 : app::kSimEpochUs) + t), F.p_ned.x(),
                   F.p_ned.y(), F.p_ned.z(), F.v_ned.x(), F.v_ned.y(), F.v_ned.z(), L.bar_ned.x(),
                   L.bar_ned.y(), L.bar_ned.z(), T.gate_point_ned.x(), T.gate_point_ned.y(),
                   T.gate_point_ned.z());
    const double gauge_n = sensors.sample(s, w, faults.gnss(t, Receiver::kLeader),
                                          faults.gnss(t, Receiver::kFollower));
    // The scenario's gate fault, as the in-process trial's gate loop injects it.
    if (!fault_applied && s.fault.gate != GateFault::kNone && t >= from_seconds(s.fault.time_s)) {
      fault_applied = true;
      gate_hung = apply_gate_fault(gate, s.fault.gate);
    }
    if (!gate_hung) {
      gate.set_force_n(static_cast<float>(gauge_n));
      gate.run_until(t + go.start_us);
    }

    // Real time: wait for the wall clock before anything of time t leaves.
    if (o.realtime) app::sleep_until_us(t0 + t, &g_stop);

    while (auto g = sensors.leader_gnss.pop(t)) {
      if ((*leader_gnss_sock)
              ->write(io::ubx::encode(nav_pvt(*g, *ned, s.leader_gnss.sigma_vel_mps))))
        count(SimChannel::LeaderGnss);
      ++leader_fixes;
    }
    while (auto g = sensors.follower_gnss.pop(t)) {
      auto b = io::ubx::encode(nav_pvt(*g, *ned, s.follower_gnss.sigma_vel_mps));
      const auto h = io::ubx::encode(nav_hp(*g, *ned));
      b.insert(b.end(), h.begin(), h.end());
      if ((*own_gnss)->write(b)) count(SimChannel::Gnss);
      ++own_fixes;
    }
    const bool imu_stopped = faults.imu_lost(t);
    if (imu_stopped != imu_was_stopped && !link_down) {
      std::printf("dock_bench serve: [%.3f] fault imu_stop %s\n", to_seconds(t),
                  imu_stopped ? "begins" : "ends");
    }
    imu_was_stopped = imu_stopped;
    while (auto m = sensors.imu.pop(t)) {
      if (imu_stopped) continue;  // the stream stopped (or the whole link)
      mav::AttitudeQuaternion aq;
      aq.time_boot_ms = static_cast<std::uint32_t>(m->t_valid_us / 1000);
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
                          static_cast<std::uint8_t>(autopilot.armed() ? 129 : 1),
                          AutopilotSim::custom_mode(ApFlavour::kPx4, autopilot.mode()), 4, 3});
      next_hb = t + 500'000;
    }
    // Camera: capture with the true poses, deliver the corners after the camera's latency.
    if (auto tc = sensors.cam_clock.capture_due(t);
        tc && s.noise.camera_enabled && !faults.camera_blackout(*tc)) {
      frames.push_back({*tc, sensors.cam_clock.arrival_us(*tc),
                        perception::camera_pose_in_world(
                            perception::RigidPose{F.q_W_B.toRotationMatrix(), F.p_ned}, calib),
                        perception::RigidPose{L.R_W_Tag, L.marker_ned}});
    }
    while (!frames.empty() && frames.front().t_arrival <= t) {
      const Pending pf = frames.front();
      frames.pop_front();
      // The companion's clock: the simulator's in lock-step, else the same host's monotonic one.
      const micros_t t_capture_companion = (o.realtime ? t0 : app::kSimEpochUs) + pf.t_capture;
      if (o.camera == CameraMode::kRendered) {
        // Every frame, as a camera sends it, tag in view or not.
        cam.render_into(img, pf.cam_W_C, pf.tag_W_T, pf.t_capture);
        const auto dgs = io::frames::encode_frame(
            {img.data, img.total()}, static_cast<std::uint16_t>(img.cols),
            static_cast<std::uint16_t>(img.rows), frame_seq++, t_capture_companion);
        for (const auto& d : dgs)
          if ((*tag_sock)->write(d)) count(SimChannel::Camera);
        ++frames_sent;
        continue;
      }
      const auto obs =
          cam.project_corners(pf.cam_W_C, pf.tag_W_T, pf.t_capture, s.noise.camera_sigma_px);
      if (!obs.in_view) continue;
      app::TagObservation ob;
      ob.t_capture_us = t_capture_companion;
      for (std::size_t i = 0; i < 4; ++i) ob.corners_px[i] = obs.corners_px[i];
      if ((*tag_sock)->write(app::encode_tag(ob))) count(SimChannel::Camera);
      ++tags_sent;
    }
    // The operator: on the companion's command socket, or from the ground station as
    // MAV_CMD_MISSION_START, routed by the autopilot (PX4 forwards it on the companion link).
    // (Not while the MAVLink link is down when it goes that way: the operator retries later.)
    if (!start_sent && t >= t_start_cmd && !companion_gone && !(o.start_via_mavlink && link_down)) {
      if (o.start_via_mavlink) {
        mav::CommandLong c;
        c.target_system = 1;
        c.target_component = io::autopilot::kCompIdOnboardComputer;
        c.command = io::autopilot::kCmdMissionStart;
        if ((*ap)->write({frame.data(), gcs.encode(c, frame)})) count(SimChannel::Autopilot);
      } else {
        static constexpr char kStart[] = "start\n";
        if ((*cmd_sock)->write({reinterpret_cast<const std::uint8_t*>(kStart), sizeof kStart - 1}))
          count(SimChannel::Command);
      }
      start_sent = true;
    }
    // Gate <-> companion over UDP CAN.
    gatecan::CanFrame cf;
    while (!gate_hung && gate.pop_tx(cf)) {
      if (gate_can->send(cf)) {
        ++can_tx;
        count(SimChannel::Gate);
      }
    }
    if (o.realtime) {
      for (int k = 0; k < 64; ++k) {
        auto item = gate_can->receive(0);
        if (!item) break;
        if (item->kind == gatelink::RxItem::Kind::Frame && !gate_hung) {
          gate.push_rx(item->frame);
          ++can_rx;
        }
      }
    } else if (!companion_gone) {
      bool any = false;
      for (std::uint32_t n : sent) any = any || n > 0;
      if (any || t >= wake) {
        rc_err = lockstep(t);
        // A companion that went silent (killed) is gone; with restarts left another may come.
        if (rc_err == 4 && restarts_left > 0) {
          rc_err = 0;
          companion_gone = true;
        }
        if (rc_err != 0) break;
      }
    } else {
      sent = {};  // nobody listens while the companion is gone
    }
  }
  print_companion(w.now_us());
  if (truth) std::fclose(truth);
  const auto& F = w.truth().follower;
  const double dist = (w.truth().gate_point_ned - w.truth().leader.bar_ned).norm();
  std::printf(
      "dock_bench serve: end at %.2f s: %llu setpoints, mode %s, %s, %llu own fixes, %llu leader "
      "fixes, %llu camera frames, %llu tag observations, CAN %llu tx %llu rx, %llu clock ticks, "
      "%llu STATUSTEXT, "
      "gate-bar %.3f m, %s, follower at %.2f %.2f %.2f\n",
      to_seconds(w.now_us()), static_cast<unsigned long long>(setpoints),
      to_string(autopilot.mode()), autopilot.armed() ? "armed" : "disarmed",
      static_cast<unsigned long long>(own_fixes), static_cast<unsigned long long>(leader_fixes),
      static_cast<unsigned long long>(frames_sent), static_cast<unsigned long long>(tags_sent),
      static_cast<unsigned long long>(can_tx), static_cast<unsigned long long>(can_rx),
      static_cast<unsigned long long>(sim_ticks), static_cast<unsigned long long>(statustexts),
      dist, captured ? "CAPTURED" : "not captured", F.p_ned.x(), F.p_ned.y(), F.p_ned.z());
  std::printf(
      "dock_bench serve: closest approach %.4f m at %.2f s (gate - bar NED %.4f %.4f %.4f)\n",
      min_dist, to_seconds(min_t), min_err.x(), min_err.y(), min_err.z());
  if (crash_t >= 0)
    std::printf("dock_bench serve: CRASH: %s at %.2f s\n", crash_what, to_seconds(crash_t));
  if (rc_err != 0) {
    std::fprintf(stderr, "dock_bench serve: the companion went silent at %.3f s\n",
                 to_seconds(w.now_us()));
    return rc_err;
  }
  return captured && crash_t < 0 ? 0 : 1;
}

}  // namespace airdock::bench

// SPDX-License-Identifier: MIT
// fake_autopilot: a minimal PX4-like MAVLink peer over UDP for testing dock_onboard (not a
// simulator: no dynamics). Sends HEARTBEAT (2 Hz, POSCTL until switched), ATTITUDE_QUATERNION and
// HIGHRES_IMU (50 Hz, level hover), answers TIMESYNC, and accepts MAV_CMD_DO_SET_MODE to OFFBOARD
// only if SET_ATTITUDE_TARGET has been streaming for 0.5 s, as PX4 requires.
//   fake_autopilot <companion_port> <own_port> <duration_s>
// Prints what it saw; exit 0 if it entered OFFBOARD, 1 otherwise.
#include <time.h>

#include <cstdio>
#include <cstdlib>

#include "airdock/io/autopilot.hpp"
#include "airdock/io/mavlink_messages.hpp"
#include "airdock/io/transport.hpp"

using namespace airdock;
using namespace airdock::io;

namespace {
micros_t now_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<micros_t>(ts.tv_sec) * 1'000'000 + ts.tv_nsec / 1000;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: fake_autopilot <companion_port> <own_port> <duration_s>\n");
    return 2;
  }
  const auto cport = static_cast<std::uint16_t>(std::atoi(argv[1]));
  const auto oport = static_cast<std::uint16_t>(std::atoi(argv[2]));
  const double duration = std::atof(argv[3]);
  auto sock = UdpSocket::open("127.0.0.1", oport, "127.0.0.1", cport);
  if (!sock) {
    std::fprintf(stderr, "fake_autopilot: %s\n", to_string(sock.error()));
    return 2;
  }
  mavlink::Sender tx(1, 1);
  mavlink::FrameParser rx;
  std::array<std::uint8_t, mavlink::kMaxFrameLen> frame{};
  std::array<std::uint8_t, 2048> buf{};
  auto send = [&](const auto& m) { (void)(*sock)->write({frame.data(), tx.encode(m, frame)}); };
  const micros_t t0 = now_us();
  micros_t next_hb = t0, next_imu = t0, first_sp = -1, last_sp = -1, engaged_at = -1;
  std::uint32_t main_mode = 3;  // POSCTL
  unsigned setpoints = 0, mode_requests = 0;
  while (now_us() - t0 < static_cast<micros_t>(duration * 1e6)) {
    const micros_t t = now_us();
    if (t >= next_hb) {
      send(mavlink::Heartbeat{2, autopilot::kMavAutopilotPx4, 129, main_mode << 16, 4, 3});
      next_hb += 500'000;
    }
    if (t >= next_imu) {
      mavlink::AttitudeQuaternion q;
      q.time_boot_ms = static_cast<std::uint32_t>((t - t0) / 1000);
      send(q);
      mavlink::HighresImu imu;
      imu.time_usec = static_cast<std::uint64_t>(t - t0);
      imu.zacc = -9.80665F;
      imu.fields_updated = 0x3F;
      send(imu);
      next_imu += 20'000;
    }
    auto n = (*sock)->read(buf, 5);
    if (!n || *n == 0) continue;
    rx.feed({buf.data(), *n});
    while (auto f = rx.next()) {
      if (!f->has_value()) continue;
      const mavlink::Frame& fr = f->value();
      if (fr.msgid == mavlink::SetAttitudeTarget::kId) {
        ++setpoints;
        if (first_sp < 0 || t - last_sp > 500'000) first_sp = t;
        last_sp = t;
      } else if (fr.msgid == mavlink::Timesync::kId) {
        const auto m = mavlink::decode<mavlink::Timesync>(fr).value();
        if (m.tc1 == 0) send(mavlink::Timesync{(t - t0) * 1000, m.ts1, fr.sysid, fr.compid});
      } else if (fr.msgid == mavlink::CommandLong::kId) {
        const auto c = mavlink::decode<mavlink::CommandLong>(fr).value();
        std::uint8_t result = 3;  // MAV_RESULT_UNSUPPORTED
        if (c.command == autopilot::kCmdDoSetMode) {
          ++mode_requests;
          const bool streaming = first_sp >= 0 && t - last_sp < 500'000 && t - first_sp >= 500'000;
          if (static_cast<std::uint32_t>(c.param[1]) == 6 && streaming) {
            main_mode = 6;
            if (engaged_at < 0) engaged_at = t;
            result = 0;
          } else if (static_cast<std::uint32_t>(c.param[1]) == 6) {
            result = 4;  // FAILED: no setpoint stream, as PX4 answers
          } else {
            main_mode = static_cast<std::uint32_t>(c.param[1]);
            result = 0;
          }
          next_hb = t;  // report the new mode at once
        }
        send(mavlink::CommandAck{c.command, result, 0, 0, fr.sysid, fr.compid});
      }
    }
  }
  std::printf("fake_autopilot: %u setpoints, %u mode requests, offboard %s%s\n", setpoints,
              mode_requests, engaged_at >= 0 ? "entered after " : "never entered",
              engaged_at >= 0 ? (std::to_string(to_seconds(engaged_at - t0)) + " s").c_str() : "");
  return engaged_at >= 0 ? 0 : 1;
}

// SPDX-License-Identifier: MIT
// airdock::bench::serve: the SIL server (`dock_bench serve`, docs/sil.md). Runs a scenario's
// simulated vehicle - the same world, sensors, noise streams, camera and gate firmware as the
// in-process trial (setup.hpp) - and exposes it on loopback as the real peers would, so that
// dock_onboard, unchanged, flies it. Ports from base P:
//   P+0  <- MAVLink 2 to the companion (as PX4 SITL sends to 14540): HEARTBEAT 2 Hz (PX4 custom
//           mode, armed), ATTITUDE_QUATERNION + HIGHRES_IMU at the IMU rate, LOCAL_POSITION_NED
//           50 Hz, TIMESYNC replies (simulated time since boot), COMMAND_ACK;
//   P+1  -> MAVLink from the companion: SET_ATTITUDE_TARGET (followed in OFFBOARD after the
//           bench's setpoint link delay), COMMAND_LONG DO_SET_MODE (OFFBOARD only with a live
//           setpoint stream, as PX4), ARM_DISARM; offboard loss after 0.5 s -> position hold;
//   P+2  <- UBX NAV-PVT + NAV-HPPOSLLH of the follower's receiver (RTK status, the epoch's iTOW);
//   P+3  <- UBX NAV-PVT of the leader's receiver, relayed;
//   P+4  <- the camera, captured at its rate with its latency (setup.hpp's CameraClock):
//           rendered (default): every frame rendered by the bench's SyntheticCamera (as
//           `dock_bench run --camera rendered`), streamed as io/frame_stream.hpp datagrams
//           (640 x 480 GRAY8 = 6 datagrams), capture time on the companion's clock: dock_onboard
//           runs the AprilTag detector on them (camera.source frames:udp:...);
//           geometric: the corners the camera sees, as tag_glue.hpp datagrams (corners:udp:...);
//   P+5/6   the gate firmware on its host HAL over gatelink UDP CAN (gate receives on P+5), or on
//           a SocketCAN bus (gate_device can:IFACE);
//   P+7  <- the operator's "start" at start_at_s (the companion's devices.command), or with
//           start_via_mavlink a ground station's COMMAND_LONG MAV_CMD_MISSION_START (sysid 255)
//           on P+0; the companion's STATUSTEXT and its COMMAND_ACK to the ground station are
//           printed as a ground station would show them;
//   P+8/9   lock-step clock (airdock/app/loop_clock.hpp): the companion binds P+8, we bind P+9.
// Time: lock-step by default (the companion's loop.clock sim; deterministic for a seed), or real
// time on CLOCK_MONOTONIC (realtime = true; the companion's loop.clock realtime).
// write_config writes a complete dock_onboard config for this scenario and these ports: the
// numbers of stack_config() (what the in-process trial gives its stack) and the camera
// calibration next to it.
// truth_log: t_us on the companion's clock, follower position/velocity (NED m, m/s), bar, gate
// point (NED m) - the truth to set beside dock_onboard's per-tick CSV (same t_us in lock-step).
// A crash (prop strike, or ground contact faster than 0.5 m/s: run_trial's test) is reported.
// Returns the process exit status: 0 the gate captured the bar (no crash), 1 it did not, 2 bad
// options or scenario, 3 a socket cannot be opened, 4 the companion never came or went silent.
#pragma once

#include <limits>
#include <string>

#include "airdock/bench/trial.hpp"

namespace airdock::bench {

struct ServeOptions {
  std::string scenario;
  double duration_s = 60.0;  // simulated
  int base_port = 24800;
  double origin_lat_deg = 40.82, origin_lon_deg = -96.70, origin_h_m = 350.0;
  bool realtime = false;
  CameraMode camera = CameraMode::kRendered;
  // The operator's "start" (simulated time): NaN = kEngageLeadS before the scenario's handover_s,
  // so that OFFBOARD engages when the in-process bench's pilot hands over; < 0: never.
  double start_at_s = std::numeric_limits<double>::quiet_NaN();
  // The start as the ground station's MAV_CMD_MISSION_START on the autopilot link (sysid 255),
  // instead of "start" on the companion's command socket.
  bool start_via_mavlink = false;
  // The gate's transport (gatelink spec): "" = UDP CAN on P+5/P+6; can:IFACE = a CAN bus shared
  // with the companion (SocketCAN, e.g. vcan0 in the test VM); the written config follows.
  std::string gate_device;
  std::string write_config;  // "" = none; else dock_onboard YAML (+ <stem>-camera.yaml)
  bool config_only = false;  // write the config and return
  std::string truth_log;     // "" = none; else the world's truth at 100 Hz (CSV, header line)
  // A companion restart (a crashed dock_onboard restarted by systemd): when the companion ends
  // or goes silent, the world flies on without it for restart_gap_s (simulated), then serve
  // waits for a new companion's hello and drives its clock from there; at most this many times.
  int companion_restarts = 0;
  double restart_gap_s = 2.0;
};

// dock_onboard's time from "start" to OFFBOARD engaged once preflight has passed: its 1 s of
// setpoint stream, then DO_SET_MODE, its ack and the heartbeat that shows the mode (measured:
// 1.01 s in lock-step; plus the wait for preflight when the start comes earlier: 1.35 s on
// tests/stationary.yaml, started at 0 s, preflight passed at 0.34 s). The bench's trial starts
// its engagement this long before the hand-over too (trial.cpp).
constexpr double kEngageLeadS = 1.0;

int serve(const ServeOptions& o);

}  // namespace airdock::bench

// SPDX-License-Identifier: MIT
// OnboardCore: everything dock_onboard does between the raw bytes and the bytes it sends, as one
// deterministic object. on_record() takes each raw input (MAVLink from the autopilot, UBX from the
// own and the leader's receiver, operator commands) with its receive time; tick(now_us) runs one
// real-time step and returns the bytes for the autopilot. Nothing in it reads a clock or does
// I/O, so dock_replay, feeding the logged records in order and calling tick() at the logged tick
// times, reproduces every output bit for bit (the SIL and replay tests compare them).
//
// Mapping of inputs (frames: local NED about the configured origin, body FRD):
//   HEARTBEAT (autopilot sysid)    -> Sequencer (mode, arming, takeover) and VehicleStatus
//   COMMAND_ACK, TIMESYNC          -> Sequencer, TimeSync (replies queued for the next tick)
//   ATTITUDE_QUATERNION (or ATTITUDE, ArduPilot's default) + HIGHRES_IMU (or SCALED_IMU if no
//     HIGHRES_IMU) -> ImuSample, stamped
//     on our clock through the TIMESYNC offset (receive time until TIMESYNC has converged)
//   UBX NAV-PVT (+ NAV-HPPOSLLH of the same epoch) own -> follower GnssFix, capture time from the
//     TowClock; leader's -> on_leader_gnss; NAV-RELPOSNED (moving base) -> leader = own - rel
//   "start" -> engage offboard/guided; "abort" -> autopilot hold mode, setpoints stop; the same
//     from a ground station: COMMAND_LONG to our sysid/compid (or compid 0) from any system,
//     MAV_CMD_MISSION_START (300) = start, MAV_CMD_DO_GO_AROUND (191) = abort, acknowledged
//     (COMMAND_ACK ACCEPTED; any other command addressed to us: UNSUPPORTED), only from the
//     configured ground station's sysid/compid (else DENIED, counted: foreign_id); with signing
//     on (ground_station.key_file) a command must be signed with the key, in order, not stale
//     (mavlink_signing.hpp), else it is dropped and counted by class; everything we send is
//     signed (link id ground_station.link_id, timestamps from the WallClock record)
//   SYSTEM_TIME and time_boot_ms of ATTITUDE(_QUATERNION) / SCALED_IMU -> AutopilotClock
// To the autopilot's own log, at 5 Hz: NAMED_VALUE_FLOAT ad_phase, ad_attempt, ad_tf_s and
//   DEBUG_VECT ad_bar, ad_aim, ad_gate (NED m), stamped with the autopilot's time when TIMESYNC
//   has converged (docs/logs.md says which autopilot logs what)
// To the operator: every message (start/abort, mission phase changes, takeover, rejected
//   commands) in TickResult::operator_messages and as STATUSTEXT to the autopilot (which routes
//   it to the ground station), prefixed "airdock: ", severity NOTICE..CRITICAL, long texts in
//   50-character chunks (MAVLink 2 id + chunk_seq); the autopilot's own STATUSTEXT is shown, not
//   echoed.
// Setpoints: the stack's when it sends; while engagement is pending and the stack is idle, a
// level hover setpoint (current yaw, hover thrust) keeps the stream PX4 requires.
// Gate: CAN frames from the gate (GateRx records, 13 bytes each) -> GateGlue (gatelink's
// GateLink) -> stack.on_gate() before each step; the frames due are returned in to_gate.
// Camera: a Calibration record (the calibration file's text) enables the tag path; CameraTag
// records (corners + capture time) -> TagGlue -> stack.on_leader_tag(); the pose history is the
// stack's own estimate after each step.
// csv_header()/csv_line() give the per-tick output file both programs write; doubles are printed
// with 17 significant digits, so equal files mean bit-identical outputs.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "airdock/app/config.hpp"
#include "airdock/app/gate_glue.hpp"
#include "airdock/app/raw_log.hpp"
#include "airdock/app/tag_glue.hpp"
#include "airdock/core/docking_stack.hpp"
#include "airdock/io/autopilot.hpp"
#include "airdock/io/gnss_time.hpp"
#include "airdock/io/mavlink_frame.hpp"
#include "airdock/io/mavlink_signing.hpp"
#include "airdock/io/ubx.hpp"

namespace airdock::app {

struct TickResult {
  std::vector<std::uint8_t> to_autopilot;  // MAVLink frames to write now
  std::vector<gatecan::CanFrame> to_gate;  // CAN frames to send to the gate now
  core::StackOutput out{};
  io::autopilot::Sequencer::Events events{};
  io::autopilot::Sequencer::State link_state = io::autopilot::Sequencer::State::WaitHeartbeat;
  bool sent_setpoint = false;
  float q[4] = {1, 0, 0, 0};
  float thrust = 0;
  core::GateState gate_state = core::GateState::kUnknown;
  core::Quat attitude = core::Quat::Identity();  // the autopilot's last reported attitude
  std::vector<std::string> operator_messages;    // STATUSTEXT from the autopilot, command replies
};

// The autopilot's clock as seen from ours (docs/logs.md: aligning with ULog / DataFlash, whose
// timestamps count from the autopilot's boot).
struct AutopilotClock {
  // Our monotonic time at the autopilot's boot: the lower envelope of receive time minus the
  // message's time_boot_ms (ATTITUDE, ATTITUDE_QUATERNION, SCALED_IMU, SYSTEM_TIME), reset when
  // time_boot_ms goes backwards (autopilot reboot). INT64_MAX until a message had one.
  micros_t boot_local_us = INT64_MAX;
  std::uint32_t last_time_boot_ms = 0;
  // SYSTEM_TIME: the autopilot's Unix time at its boot (time_unix_usec - time_boot_ms), 0 while it
  // has no UTC (no GPS time yet).
  std::int64_t unix_at_boot_us = 0;
  std::uint64_t system_time_msgs = 0;
  bool have_boot() const { return boot_local_us != INT64_MAX; }
};

// Refused commands and signing verdicts (ground_station section; docs/io.md#signing).
struct SecurityCounters {
  bool signing = false;
  std::uint64_t accepted = 0, unsigned_frames = 0, bad_signature = 0, replayed = 0, stale = 0;
  std::uint64_t foreign_id = 0;  // start/abort from a system/component other than the GCS's
};

struct CoreCounters {
  std::uint64_t imu = 0, attitude = 0, heartbeats = 0, own_fixes = 0, leader_fixes = 0, relpos = 0,
                ubx_errors = 0, commands = 0, unknown_commands = 0, mavlink_commands = 0,
                gate_frames = 0, gate_bad_records = 0;
};

class OnboardCore {
 public:
  explicit OnboardCore(const OnboardConfig& cfg);
  bool ok() const { return ok_; }
  void on_record(const Record& r);
  TickResult tick(micros_t now_us);
  const io::mavlink::LinkStats& mavlink_stats() const { return mav_.stats(); }
  const CoreCounters& counters() const { return n_; }
  const io::autopilot::TimeSync& timesync() const { return ts_; }
  const core::DockingStack& stack() const { return stack_; }
  const GateGlue& gate() const { return gate_; }
  const AutopilotClock& autopilot_clock() const { return apc_; }
  SecurityCounters security() const;
  // Preflight facts for the report (the stack's own preflight decides).
  bool own_fix_rtk_fixed() const { return own_fixed_; }
  bool leader_fix_seen() const { return n_.leader_fixes + n_.relpos > 0; }
  bool camera_ready() const { return tag_.has_value(); }
  const std::string& calibration_error() const { return calib_error_; }
  const TagCounters* tag_counters() const { return tag_ ? &tag_->counters() : nullptr; }
  micros_t tag_last_fused_us() const { return tag_ ? tag_->last_fused_us() : INT64_MIN; }
  // Every tag pose as an extrinsics-log line (TagGlue::set_detection_sink), from now on.
  void set_detection_sink(TagGlue::DetectionSink s) {
    detection_sink_ = std::move(s);
    if (tag_) tag_->set_detection_sink(detection_sink_);
  }

 private:
  void on_mavlink(const io::mavlink::Frame& f, micros_t t_us);
  void on_ubx(const io::ubx::Frame& f, micros_t t_us, bool leader);
  // true: accepted (a start waits for preflight; refused with its reason otherwise).
  bool on_command(const std::string& cmd, micros_t t_us);
  void on_command_long(const io::mavlink::Frame& f, micros_t t_us);
  // MAV_SEVERITY; kSeverityEcho: the autopilot's own text, shown but not sent back.
  static constexpr std::uint8_t kSeverityCritical = 2, kSeverityError = 3, kSeverityWarning = 4,
                                kSeverityNotice = 5, kSeverityInfo = 6, kSeverityEcho = 0xFF;
  struct Message {
    std::uint8_t severity;
    std::string text;
  };
  template <typename T>
  void send(const T& m, std::vector<std::uint8_t>& out);
  micros_t to_local(std::uint64_t remote_us, micros_t rx_us) const;
  void on_wall_clock(const Record& r);
  void note_boot_time(std::uint32_t time_boot_ms, micros_t rx_us);
  // A signed-stream check when signing is on; false (counted) when the frame must be dropped.
  bool signature_ok(const io::mavlink::Frame& f, bool command, micros_t t_us);
  // A refused command told to the operator at most once a second (a flood of forged commands
  // must not become a flood of STATUSTEXT); the counters count every one.
  void tell_refusal(std::string text, micros_t t_us);
  void send_log_values(micros_t now_us, const core::StackOutput& out,
                       std::vector<std::uint8_t>& bytes);

  OnboardConfig cfg_;
  bool ok_ = false;
  core::DockingStack stack_;
  io::mavlink::FrameParser mav_;
  io::ubx::UbxParser own_ubx_, leader_ubx_;
  io::autopilot::Sequencer seq_;
  io::autopilot::TimeSync ts_;
  io::mavlink::Sender tx_;
  std::optional<io::mavlink::Signer> signer_;
  std::optional<io::mavlink::Verifier> verifier_;
  std::optional<micros_t> unix_minus_monotonic_us_;  // from the WallClock record
  std::uint64_t foreign_id_ = 0;
  micros_t next_refusal_message_us_ = INT64_MIN;
  std::uint64_t refusals_untold_ = 0;
  AutopilotClock apc_;
  micros_t next_log_values_us_ = 0;
  GateGlue gate_;
  std::optional<TagGlue> tag_;
  TagGlue::DetectionSink detection_sink_;
  std::string calib_error_;
  std::uint64_t tags_without_camera_ = 0;
  bool own_fixed_ = false;
  io::geo::LocalNed ned_;
  io::gnss::TowClock own_tow_, leader_tow_;
  std::optional<io::ubx::NavHpposllh> own_hp_, leader_hp_;
  std::optional<std::pair<std::uint32_t, core::Vec3>> own_last_p_;  // iTOW, NED
  core::Quat q_W_B_ = core::Quat::Identity();
  bool have_highres_ = false;
  bool have_quaternion_ = false;
  bool armed_ = false;
  micros_t start_us_ = -1;
  micros_t next_heartbeat_us_ = 0;
  micros_t next_timesync_us_ = 0;
  // Engagement (docs/io.md): the operator's start waits at most kStartWaitUs for preflight to
  // pass, then the stack holds (its own setpoints make the stream) and the mode is requested.
  static constexpr micros_t kStartWaitUs = 5'000'000;
  bool start_pending_ = false;
  micros_t start_pending_since_us_ = 0;
  bool engage_requested_ = false;
  bool last_needs_operator_start_ = false;
  bool abort_requested_ = false;
  bool abort_sent_ = false;
  bool disarm_requested_ = false;
  bool takeover_ = false;              // seen on a heartbeat, reported by the next tick
  std::vector<std::uint8_t> pending_;  // queued replies (TIMESYNC) for the next tick
  std::vector<Message> messages_;
  core::MissionPhase last_phase_ = core::MissionPhase::kPreflight;
  std::uint16_t statustext_id_ = 0;
  CoreCounters n_;
};

std::string csv_header();
std::string csv_line(micros_t now_us, const TickResult& r);

}  // namespace airdock::app

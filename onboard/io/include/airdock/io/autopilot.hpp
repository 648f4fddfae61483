// SPDX-License-Identifier: MIT
// Autopilot-side protocol logic over MAVLink (pure: time in, messages out; no I/O, no clock).
//  * Mode and arming commands for PX4 offboard and ArduPilot GUIDED / GUIDED_NOGPS
//    (MAV_CMD_DO_SET_MODE 176, MAV_CMD_COMPONENT_ARM_DISARM 400 with 21196 = forced disarm, which
//    PX4 and ArduPilot require to disarm in flight).
//  * Attitude setpoints: SET_ATTITUDE_TARGET with q (body FRD -> local NED, w x y z) and
//    normalised thrust 0..1, body rates ignored (type_mask 0b111).
//  * TimeSync: the TIMESYNC exchange (ns on the wire) estimating remote - local clock offset,
//    answering the autopilot's own requests.
//  * Engagement: PX4 rejects OFFBOARD unless setpoints already stream (> 2 Hz); the sequencer
//    streams for `min_stream_us` and `min_setpoints` first, then requests the mode, retries,
//    confirms it from HEARTBEAT.custom_mode, and reports a pilot takeover (any mode change away
//    from the engaged one) on the very heartbeat that shows it. Heartbeat silence -> link lost.
// Units: micros_t (int64 us, the companion's monotonic clock). Not thread-safe.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "airdock/expected.hpp"
#include "airdock/io/mavlink_messages.hpp"
#include "airdock/time.hpp"

namespace airdock::io::autopilot {

// MAVLink enum values used here (common.xml / minimal.xml).
constexpr std::uint8_t kMavAutopilotArduPilot = 3;
constexpr std::uint8_t kMavAutopilotPx4 = 12;
constexpr std::uint8_t kMavAutopilotInvalid = 8;
constexpr std::uint8_t kMavTypeOnboardController = 18;
constexpr std::uint8_t kMavStateActive = 4;
constexpr std::uint8_t kModeFlagCustomModeEnabled = 1;
constexpr std::uint8_t kModeFlagSafetyArmed = 128;
constexpr std::uint16_t kCmdDoSetMode = 176;
constexpr std::uint16_t kCmdComponentArmDisarm = 400;
constexpr std::uint16_t kCmdMissionStart = 300;  // a ground station's "start" to the companion
constexpr std::uint16_t kCmdDoGoAround = 191;    // a ground station's "abort" to the companion
constexpr float kForceDisarmMagic = 21196.0F;    // MAV_CMD_COMPONENT_ARM_DISARM param2
constexpr std::uint8_t kMavResultAccepted = 0;
constexpr std::uint8_t kMavResultUnsupported = 3;
constexpr std::uint8_t kMavResultFailed = 4;
constexpr std::uint8_t kMavResultInProgress = 5;
constexpr std::uint8_t kCompIdOnboardComputer = 191;
constexpr std::uint8_t kTypeMaskIgnoreBodyRates = 0b0000'0111;
constexpr std::uint32_t kPx4MainModeOffboard = 6;  // px4_custom_mode.h: main mode in byte 2
constexpr std::uint32_t kPx4MainModeAuto = 4;      // with sub mode 3 = LOITER (hold)
constexpr std::uint32_t kPx4SubModeAutoLoiter = 3;
constexpr std::uint32_t kArduCopterLoiter = 5;
constexpr std::uint32_t kArduCopterGuided = 4;
constexpr std::uint32_t kArduCopterGuidedNoGps = 20;

enum class Flavour : std::uint8_t { Px4, ArduPilot };

// The mode the companion flies in and how to recognise it in HEARTBEAT.custom_mode.
struct ModeSpec {
  Flavour flavour = Flavour::Px4;
  std::uint32_t mode = kPx4MainModeOffboard;  // PX4: main mode; ArduPilot: mode number
  static ModeSpec px4_offboard() { return {Flavour::Px4, kPx4MainModeOffboard}; }
  static ModeSpec ardupilot_guided_nogps() { return {Flavour::ArduPilot, kArduCopterGuidedNoGps}; }
  static ModeSpec ardupilot_guided() { return {Flavour::ArduPilot, kArduCopterGuided}; }
  bool engaged_in(const mavlink::Heartbeat& hb) const;
};

struct Target {
  std::uint8_t sysid = 1;
  std::uint8_t compid = 1;
};

bool is_armed(const mavlink::Heartbeat& hb);
mavlink::Heartbeat companion_heartbeat();
mavlink::CommandLong set_mode_command(const ModeSpec& m, Target t);
mavlink::CommandLong arm_command(Target t, bool arm, bool force);
// The autopilot's own position hold (PX4 AUTO.LOITER, ArduPilot LOITER): the operator's abort,
// handing the vehicle back to the autopilot rather than just stopping the setpoint stream.
mavlink::CommandLong hold_mode_command(Flavour f, Target t);

enum class SetpointError : std::uint8_t { NonFinite, ZeroQuaternion, kCount };
const char* to_string(SetpointError e);
// q_ned_frd = (w, x, y, z) is normalised; thrust is clamped to [0, 1].
Expected<mavlink::SetAttitudeTarget, SetpointError> attitude_setpoint(
    const std::array<double, 4>& q_ned_frd, double thrust, std::uint32_t time_boot_ms, Target t);

// TIMESYNC: offset such that remote_us = local_us + offset_us().
class TimeSync {
 public:
  struct Config {
    micros_t max_rtt_us = 20'000;      // samples with a longer round trip are discarded
    double alpha = 0.1;                // EMA gain once converged
    int converge_samples = 5;          // plain average over the first samples
    micros_t reset_jump_us = 100'000;  // 3 consecutive samples this far off -> reset (reboot)
  };
  TimeSync() : TimeSync(Config{}) {}
  explicit TimeSync(Config c) : cfg_(c) {}
  mavlink::Timesync make_request(micros_t now_us);
  // A request from the peer (tc1 == 0) returns the reply to send; a reply to one of our recent
  // requests updates the estimate and returns nullopt.
  std::optional<mavlink::Timesync> on_message(const mavlink::Timesync& m, micros_t now_us,
                                              Target from);
  bool valid() const { return samples_ >= cfg_.converge_samples; }
  micros_t offset_us() const { return static_cast<micros_t>(offset_ns_ / 1000.0); }
  micros_t last_rtt_us() const { return last_rtt_us_; }
  std::uint32_t rejected() const { return rejected_; }

 private:
  Config cfg_;
  std::array<std::int64_t, 4> pending_{};  // ts1 (ns) of our last requests
  std::size_t next_pending_ = 0;
  double offset_ns_ = 0;
  int samples_ = 0;
  int outliers_ = 0;
  micros_t last_rtt_us_ = 0;
  std::uint32_t rejected_ = 0;
};

// Engagement of offboard / guided mode, arming and supervision of the autopilot.
class Sequencer {
 public:
  struct Config {
    ModeSpec mode = ModeSpec::px4_offboard();
    Target target{};
    micros_t min_stream_us = 1'000'000;  // setpoints stream this long before the mode request
    std::uint32_t min_setpoints = 10;
    micros_t retry_us = 500'000;  // command resend period while unacknowledged
    int max_retries = 5;
    micros_t heartbeat_timeout_us = 1'500'000;  // 3 missed 2 Hz heartbeats... or 1 Hz + margin
    micros_t setpoint_gap_us = 300'000;         // PX4 COM_OF_LOSS_T must be larger than this
  };
  enum class State : std::uint8_t {
    WaitHeartbeat,
    Ready,
    Streaming,
    Requested,
    Engaged,
    TakenOver,
    Failed,
    LinkLost
  };
  struct Events {
    bool engaged = false;         // the autopilot now reports our mode
    bool pilot_takeover = false;  // mode left after being engaged (pilot or failsafe)
    bool link_lost = false;
    bool setpoint_gap = false;    // setpoints stopped while engaged (autopilot will fail-safe)
    bool command_failed = false;  // rejected by ACK or never acknowledged
    std::uint16_t failed_command = 0;
    std::uint8_t failed_result = 0;  // MAV_RESULT, 255 = no ACK after retries
    bool armed_changed = false;
  };
  struct Output {
    std::optional<mavlink::CommandLong> command;
    Events events;
  };

  Sequencer() : Sequencer(Config{}) {}
  explicit Sequencer(Config c) : cfg_(c) {}

  Events on_heartbeat(const mavlink::Heartbeat& hb, micros_t now_us);
  Events on_command_ack(const mavlink::CommandAck& ack, micros_t now_us);
  void note_setpoint_sent(micros_t now_us);
  void request_engage(micros_t now_us);
  void request_arm(micros_t now_us);
  void request_disarm(bool force, micros_t now_us);
  Output tick(micros_t now_us);

  State state() const { return state_; }
  bool armed() const { return armed_; }
  bool link_up() const { return have_hb_ && state_ != State::LinkLost; }

 private:
  struct Pending {
    mavlink::CommandLong cmd{};
    micros_t last_sent_us = 0;
    int sends = 0;
    bool active = false;
    bool sent_once = false;
  };
  void start_command(const mavlink::CommandLong& c);
  Config cfg_;
  State state_ = State::WaitHeartbeat;
  bool have_hb_ = false;
  bool armed_ = false;
  micros_t last_hb_us_ = 0;
  micros_t stream_start_us_ = -1;
  micros_t last_setpoint_us_ = -1;
  std::uint32_t setpoints_ = 0;
  bool engage_wanted_ = false;
  bool gap_reported_ = false;
  Pending mode_cmd_;
  Pending arm_cmd_;
};

const char* to_string(Sequencer::State s);

}  // namespace airdock::io::autopilot

// SPDX-License-Identifier: MIT
// airdock::bench::AutopilotSim: the simulated autopilot's mode logic (no dynamics), PX4's
// documented offboard rules and ArduPilot Copter's GUIDED rules, one copy for `dock_bench serve`
// (serve.cpp) and whoever else simulates an autopilot. docs/sil.md §The simulated autopilot
// lists each rule with its parameter and the documentation page it follows.
// Inputs (simulated time, micros_t; nothing else):
//   on_setpoint(t)            a companion attitude setpoint arrived (SET_ATTITUDE_TARGET);
//   request_mode(m, t)        DO_SET_MODE from the companion or a ground station -> accepted?;
//   request_arm(arm, force)   MAV_CMD_COMPONENT_ARM_DISARM (force = param2 21196);
//   on_gcs_heartbeat(t)       a heartbeat from the ground station (ArduPilot SYSID_MYGCS);
//   set_rc(rc, t)             the pilot's transmitter: link present, mode switch, sticks moved;
//   step(t, landed)           timeouts and failsafes; returns what the vehicle flies now.
// Output (Control): follow the companion's setpoints, hold position at an anchor the caller
// takes when new_anchor is set (its own position estimate there), descend (land) from that
// anchor at land_speed_mps, or motors off (disarmed). Modes are the autopilot's own
// (ApMode), with their MAVLink custom_mode encoding per flavour (custom_mode, mode_from_mavlink).
// Every transition records its reason (last_reason(): e.g. "COM_OF_LOSS_T") for the logs.
// Pure logic, deterministic; errors: an unknown mode number is refused (request_mode false).
#pragma once

#include <cstdint>
#include <optional>

#include "airdock/time.hpp"

namespace airdock::bench {

enum class ApFlavour : std::uint8_t { kPx4 = 0, kArduPilot };

// The autopilot's modes the simulation flies.
//   kPosition: the pilot's position mode (PX4 POSCTL, ArduPilot LOITER as the pilot's mode)
//   kHold:     PX4 AUTO.LOITER (Hold), ArduPilot LOITER
//   kLand:     PX4 AUTO.LAND, ArduPilot LAND
//   kOffboard: PX4 OFFBOARD, ArduPilot GUIDED / GUIDED_NOGPS (the companion flies)
enum class ApMode : std::uint8_t { kPosition = 0, kHold, kLand, kOffboard };
const char* to_string(ApMode m);

struct AutopilotSimConfig {
  ApFlavour flavour = ApFlavour::kPx4;
  // The values docs/vehicle-setup.md tells the user to set (not all firmware defaults).
  // PX4 (user guide "Offboard Mode", "Safety (Failsafe) Configuration"):
  micros_t of_loss_us = 500'000;                // COM_OF_LOSS_T (vehicle-setup: 0.5 s)
  ApMode offboard_loss_action = ApMode::kHold;  // COM_OBL_RC_ACT 5 (Hold)
  micros_t proof_of_life_us = 500'000;     // setpoints above 2 Hz this long before OFFBOARD (ours)
  micros_t max_setpoint_gap_us = 500'000;  // "> 2 Hz": a longer gap breaks the stream
  bool rc_override_offboard = true;        // COM_RC_OVERRIDE bit 1 (vehicle-setup: 2)
  bool rc_override_auto = false;           // COM_RC_OVERRIDE bit 0 (auto modes: Hold, Land)
  micros_t rc_loss_us = 500'000;           // COM_RC_LOSS_T
  ApMode rc_loss_action = ApMode::kLand;   // NAV_RCL_ACT 3 (Land)
  bool rc_loss_ignored_in_offboard = false;  // COM_RCL_EXCEPT bit 2 (vehicle-setup: 0)
  bool rc_loss_ignored_in_hold = false;      // COM_RCL_EXCEPT bit 1
  // ArduPilot Copter ("Guided Mode", "Radio Failsafe", "GCS Failsafe"):
  micros_t guid_timeout_us = 500'000;  // GUID_TIMEOUT (vehicle-setup: 0.5 s; default 3 s)
  bool fs_gcs_enabled = true;          // FS_GCS_ENABLE 5 (Land)
  ApMode fs_gcs_action = ApMode::kLand;
  micros_t fs_gcs_timeout_us = 5'000'000;  // FS_GCS_TIMEOUT (default 5 s, not sure)
  micros_t fs_thr_timeout_us = 1'000'000;  // RC_FS_TIMEOUT (default 1 s, not sure)
  ApMode fs_thr_action = ApMode::kLand;    // FS_THR_ENABLE 3 (always Land)
  // Both: descent speed in Land (PX4 MPC_LAND_SPEED 0.7, ArduPilot LAND_SPEED 0.5 m/s) and the
  // automatic disarm after touchdown (PX4 COM_DISARM_LAND 2 s; ArduPilot disarms on landing).
  double land_speed_mps = 0.7;
  micros_t disarm_after_land_us = 2'000'000;
};

// The pilot's transmitter, as the autopilot sees it.
struct RcInput {
  bool present = true;                // RC link up
  std::optional<ApMode> mode_switch;  // the pilot flipped the mode switch to this mode
  bool sticks_moved = false;          // sticks out of their centre (COM_RC_STICK_OV)
};

class AutopilotSim {
 public:
  enum class Kind : std::uint8_t { kCompanion = 0, kHoldAnchor, kDescend, kMotorsOff };
  struct Control {
    Kind kind = Kind::kHoldAnchor;
    bool new_anchor = false;  // take the hold / land anchor here (the mode just changed)
    double descend_mps = 0.0;
  };

  explicit AutopilotSim(const AutopilotSimConfig& c, ApMode initial = ApMode::kPosition,
                        bool armed = true);

  void on_setpoint(micros_t t_us);
  // true: accepted (and the mode changed, or it was already that mode).
  bool request_mode(ApMode m, micros_t t_us);
  // true: accepted. Disarm while flying needs the force code (both autopilots).
  bool request_arm(bool arm, bool force, bool landed, micros_t t_us);
  void on_gcs_heartbeat(micros_t t_us);
  void set_rc(const RcInput& rc, micros_t t_us);
  Control step(micros_t t_us, bool landed);

  [[nodiscard]] ApMode mode() const { return mode_; }
  [[nodiscard]] bool armed() const { return armed_; }
  // Offboard / guided and its setpoints followed (ArduPilot: not after GUID_TIMEOUT).
  [[nodiscard]] bool following_companion(micros_t t_us) const;
  [[nodiscard]] const char* last_reason() const { return reason_; }
  [[nodiscard]] std::uint32_t transitions() const { return transitions_; }
  [[nodiscard]] const AutopilotSimConfig& config() const { return cfg_; }
  // An unbroken stream above 2 Hz for proof_of_life_us, the last setpoint fresh.
  [[nodiscard]] bool stream_alive(micros_t t_us) const;

  // HEARTBEAT custom_mode of a mode: PX4 main mode << 16 | sub mode << 24 (px4_custom_mode.h);
  // ArduPilot the Copter mode number (OFFBOARD -> GUIDED 4, or GUIDED_NOGPS 20 with nogps).
  static std::uint32_t custom_mode(ApFlavour f, ApMode m, bool nogps = false);
  // DO_SET_MODE param2 (PX4 main mode / ArduPilot mode number) and param3 (PX4 sub mode).
  static std::optional<ApMode> mode_from_mavlink(ApFlavour f, std::uint32_t main_or_number,
                                                 std::uint32_t sub);

 private:
  void go(ApMode m, const char* why);
  AutopilotSimConfig cfg_;
  ApMode mode_;
  bool armed_;
  micros_t stream_start_us_ = -1, last_sp_us_ = -1;
  micros_t last_gcs_us_ = -1;
  micros_t rc_lost_since_us_ = -1;
  micros_t landed_since_us_ = -1;
  bool rc_failsafe_ = false, gcs_failsafe_ = false;
  bool new_anchor_ = true;  // the initial mode's anchor
  bool following_ = false;  // the last step followed the companion
  std::uint32_t transitions_ = 0;
  const char* reason_ = "initial";
};

}  // namespace airdock::bench

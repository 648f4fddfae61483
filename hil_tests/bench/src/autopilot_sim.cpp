// SPDX-License-Identifier: MIT
#include "airdock/bench/autopilot_sim.hpp"

namespace airdock::bench {

namespace {
// px4_custom_mode.h: main modes POSCTL 3, AUTO 4 (sub LAND 6, LOITER 3), OFFBOARD 6.
constexpr std::uint32_t kPx4Posctl = 3, kPx4Auto = 4, kPx4Offboard = 6;
constexpr std::uint32_t kPx4SubLoiter = 3, kPx4SubLand = 6;
// ArduCopter mode numbers: LOITER 5, LAND 9, GUIDED 4, GUIDED_NOGPS 20, POSHOLD 16.
constexpr std::uint32_t kApLoiter = 5, kApLand = 9, kApGuided = 4, kApGuidedNoGps = 20,
                        kApPosHold = 16;
}  // namespace

const char* to_string(ApMode m) {
  switch (m) {
    case ApMode::kPosition:
      return "position";
    case ApMode::kHold:
      return "hold";
    case ApMode::kLand:
      return "land";
    case ApMode::kOffboard:
      return "offboard";
  }
  return "?";
}

AutopilotSim::AutopilotSim(const AutopilotSimConfig& c, ApMode initial, bool armed)
    : cfg_(c), mode_(initial), armed_(armed) {}

void AutopilotSim::go(ApMode m, const char* why) {
  reason_ = why;
  if (m == mode_) return;
  mode_ = m;
  new_anchor_ = true;
  ++transitions_;
}

bool AutopilotSim::stream_alive(micros_t t) const {
  return stream_start_us_ >= 0 && t - last_sp_us_ <= cfg_.max_setpoint_gap_us &&
         t - stream_start_us_ >= cfg_.proof_of_life_us;
}

bool AutopilotSim::following_companion(micros_t t) const {
  if (mode_ != ApMode::kOffboard || !armed_) return false;
  if (cfg_.flavour == ApFlavour::kArduPilot)
    return last_sp_us_ >= 0 && t - last_sp_us_ <= cfg_.guid_timeout_us;
  return true;  // PX4 leaves OFFBOARD itself on COM_OF_LOSS_T (step)
}

void AutopilotSim::on_setpoint(micros_t t) {
  // A gap longer than 0.5 s (below 2 Hz) starts a new stream: proof of life again.
  if (stream_start_us_ < 0 || t - last_sp_us_ > cfg_.max_setpoint_gap_us) stream_start_us_ = t;
  last_sp_us_ = t;
}

bool AutopilotSim::request_mode(ApMode m, micros_t t) {
  if (m == ApMode::kOffboard) {
    // PX4 "Offboard Mode": the vehicle must already receive setpoints (> 2 Hz) before the
    // switch. ArduPilot GUIDED takes the mode without (its targets then time out).
    if (cfg_.flavour == ApFlavour::kPx4 && !stream_alive(t)) {
      reason_ = "OFFBOARD refused: no setpoint stream";
      return false;
    }
    // A failsafe in progress keeps the vehicle (RC or GCS lost): no re-entry until it clears.
    if (rc_failsafe_ || gcs_failsafe_) {
      reason_ = "refused: failsafe active";
      return false;
    }
  }
  go(m, "mode command");
  return true;
}

bool AutopilotSim::request_arm(bool arm, bool force, bool landed, micros_t /*t*/) {
  if (arm == armed_) return true;
  if (!arm && !landed && !force) {
    reason_ = "disarm refused in flight (force 21196 needed)";
    return false;
  }
  armed_ = arm;
  reason_ = arm ? "armed" : "disarmed";
  ++transitions_;
  return true;
}

void AutopilotSim::on_gcs_heartbeat(micros_t t) {
  last_gcs_us_ = t;
  gcs_failsafe_ = false;  // ArduPilot clears the GCS failsafe when the heartbeat returns
}

void AutopilotSim::set_rc(const RcInput& rc, micros_t t) {
  if (rc.present) {
    rc_lost_since_us_ = -1;
    rc_failsafe_ = false;
  } else if (rc_lost_since_us_ < 0) {
    rc_lost_since_us_ = t;
  }
  if (!rc.present) return;
  // The pilot's mode switch always wins (PX4 and ArduPilot).
  if (rc.mode_switch && *rc.mode_switch != mode_) {
    go(*rc.mode_switch, "pilot: mode switch");
    return;
  }
  // PX4 COM_RC_OVERRIDE: stick movement hands an offboard (bit 1) or auto (bit 0) mode to the
  // pilot in position mode. ArduPilot has no stick override in GUIDED.
  if (rc.sticks_moved && cfg_.flavour == ApFlavour::kPx4) {
    const bool over = (mode_ == ApMode::kOffboard && cfg_.rc_override_offboard) ||
                      ((mode_ == ApMode::kHold || mode_ == ApMode::kLand) && cfg_.rc_override_auto);
    if (over) go(ApMode::kPosition, "pilot: sticks moved (COM_RC_OVERRIDE)");
  }
}

AutopilotSim::Control AutopilotSim::step(micros_t t, bool landed) {
  const bool px4 = cfg_.flavour == ApFlavour::kPx4;
  // Offboard loss: PX4 leaves OFFBOARD after COM_OF_LOSS_T without setpoints (COM_OBL_RC_ACT).
  if (px4 && mode_ == ApMode::kOffboard && (last_sp_us_ < 0 || t - last_sp_us_ > cfg_.of_loss_us))
    go(cfg_.offboard_loss_action, "offboard loss (COM_OF_LOSS_T)");
  // RC loss: PX4 COM_RC_LOSS_T -> NAV_RCL_ACT unless excepted (COM_RCL_EXCEPT);
  // ArduPilot radio failsafe (RC_FS_TIMEOUT) -> FS_THR_ENABLE.
  if (rc_lost_since_us_ >= 0 && !rc_failsafe_) {
    const micros_t lim = px4 ? cfg_.rc_loss_us : cfg_.fs_thr_timeout_us;
    const bool excepted =
        px4 && ((mode_ == ApMode::kOffboard && cfg_.rc_loss_ignored_in_offboard) ||
                (mode_ == ApMode::kHold && cfg_.rc_loss_ignored_in_hold));
    if (t - rc_lost_since_us_ >= lim && !excepted && mode_ != ApMode::kLand) {
      rc_failsafe_ = true;
      go(px4 ? cfg_.rc_loss_action : cfg_.fs_thr_action,
         px4 ? "RC loss (NAV_RCL_ACT)" : "radio failsafe (FS_THR_ENABLE)");
    }
  }
  // ArduPilot GCS failsafe: no heartbeat from SYSID_MYGCS for FS_GCS_TIMEOUT, once heard.
  if (!px4 && cfg_.fs_gcs_enabled && last_gcs_us_ >= 0 && !gcs_failsafe_ &&
      t - last_gcs_us_ > cfg_.fs_gcs_timeout_us && mode_ != ApMode::kLand) {
    gcs_failsafe_ = true;
    go(cfg_.fs_gcs_action, "GCS failsafe (FS_GCS_ENABLE)");
  }
  // Touchdown in Land: disarm after COM_DISARM_LAND.
  if (landed && armed_) {
    if (landed_since_us_ < 0) landed_since_us_ = t;
    if (mode_ == ApMode::kLand && t - landed_since_us_ >= cfg_.disarm_after_land_us) {
      armed_ = false;
      reason_ = "landed: auto disarm";
      ++transitions_;
    }
  } else if (!landed) {
    landed_since_us_ = -1;
  }

  Control c;
  c.new_anchor = new_anchor_;
  new_anchor_ = false;
  if (!armed_) {
    c.kind = Kind::kMotorsOff;
  } else if (following_companion(t)) {
    c.kind = Kind::kCompanion;
  } else if (mode_ == ApMode::kLand) {
    c.kind = Kind::kDescend;
    c.descend_mps = cfg_.land_speed_mps;
  } else {
    // Hold, position mode with centred sticks, or GUIDED whose targets timed out (ArduPilot
    // levels and holds its altitude there; simulated as a position hold, not sure it holds
    // position horizontally).
    c.kind = Kind::kHoldAnchor;
  }
  // Leaving the companion's setpoints without a mode change (GUID_TIMEOUT) anchors too.
  if (following_ && c.kind != Kind::kCompanion) c.new_anchor = true;
  following_ = c.kind == Kind::kCompanion;
  return c;
}

std::uint32_t AutopilotSim::custom_mode(ApFlavour f, ApMode m, bool nogps) {
  if (f == ApFlavour::kPx4) {
    switch (m) {
      case ApMode::kPosition:
        return kPx4Posctl << 16;
      case ApMode::kHold:
        return (kPx4Auto << 16) | (kPx4SubLoiter << 24);
      case ApMode::kLand:
        return (kPx4Auto << 16) | (kPx4SubLand << 24);
      case ApMode::kOffboard:
        return kPx4Offboard << 16;
    }
    return 0;
  }
  switch (m) {
    case ApMode::kPosition:
      return kApPosHold;
    case ApMode::kHold:
      return kApLoiter;
    case ApMode::kLand:
      return kApLand;
    case ApMode::kOffboard:
      return nogps ? kApGuidedNoGps : kApGuided;
  }
  return 0;
}

std::optional<ApMode> AutopilotSim::mode_from_mavlink(ApFlavour f, std::uint32_t main,
                                                      std::uint32_t sub) {
  if (f == ApFlavour::kPx4) {
    if (main == kPx4Posctl) return ApMode::kPosition;
    if (main == kPx4Offboard) return ApMode::kOffboard;
    if (main == kPx4Auto && sub == kPx4SubLoiter) return ApMode::kHold;
    if (main == kPx4Auto && sub == kPx4SubLand) return ApMode::kLand;
    return std::nullopt;
  }
  if (main == kApPosHold) return ApMode::kPosition;
  if (main == kApLoiter) return ApMode::kHold;
  if (main == kApLand) return ApMode::kLand;
  if (main == kApGuided || main == kApGuidedNoGps) return ApMode::kOffboard;
  return std::nullopt;
}

}  // namespace airdock::bench

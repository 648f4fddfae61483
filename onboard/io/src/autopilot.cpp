// SPDX-License-Identifier: MIT
#include "airdock/io/autopilot.hpp"

#include <algorithm>
#include <cmath>

namespace airdock::io::autopilot {

using mavlink::CommandAck;
using mavlink::CommandLong;
using mavlink::Heartbeat;

bool ModeSpec::engaged_in(const Heartbeat& hb) const {
  if ((hb.base_mode & kModeFlagCustomModeEnabled) == 0) return false;
  if (flavour == Flavour::Px4) return ((hb.custom_mode >> 16) & 0xFFU) == mode;  // main mode byte
  return hb.custom_mode == mode;
}

bool is_armed(const Heartbeat& hb) {
  return (hb.base_mode & kModeFlagSafetyArmed) != 0;
}

Heartbeat companion_heartbeat() {
  Heartbeat hb;
  hb.type = kMavTypeOnboardController;
  hb.autopilot = kMavAutopilotInvalid;  // "not an autopilot": PX4/ArduPilot ignore it for modes
  hb.base_mode = 0;
  hb.custom_mode = 0;
  hb.system_status = kMavStateActive;
  return hb;
}

CommandLong set_mode_command(const ModeSpec& m, Target t) {
  CommandLong c;
  c.target_system = t.sysid;
  c.target_component = t.compid;
  c.command = kCmdDoSetMode;
  c.param[0] = static_cast<float>(kModeFlagCustomModeEnabled);
  // PX4: param2 = custom main mode, param3 = sub mode (0 for OFFBOARD);
  // ArduPilot: param2 = flight mode number.
  c.param[1] = static_cast<float>(m.mode);
  return c;
}

CommandLong arm_command(Target t, bool arm, bool force) {
  CommandLong c;
  c.target_system = t.sysid;
  c.target_component = t.compid;
  c.command = kCmdComponentArmDisarm;
  c.param[0] = arm ? 1.0F : 0.0F;
  c.param[1] = force ? kForceDisarmMagic : 0.0F;
  return c;
}

CommandLong hold_mode_command(Flavour f, Target t) {
  CommandLong c;
  c.target_system = t.sysid;
  c.target_component = t.compid;
  c.command = kCmdDoSetMode;
  c.param[0] = static_cast<float>(kModeFlagCustomModeEnabled);
  if (f == Flavour::Px4) {
    c.param[1] = static_cast<float>(kPx4MainModeAuto);
    c.param[2] = static_cast<float>(kPx4SubModeAutoLoiter);
  } else {
    c.param[1] = static_cast<float>(kArduCopterLoiter);
  }
  return c;
}

const char* to_string(SetpointError e) {
  switch (e) {
    case SetpointError::NonFinite:
      return "non-finite attitude or thrust";
    case SetpointError::ZeroQuaternion:
      return "zero quaternion";
    case SetpointError::kCount:
      break;
  }
  return "?";
}

Expected<mavlink::SetAttitudeTarget, SetpointError> attitude_setpoint(
    const std::array<double, 4>& q, double thrust, std::uint32_t time_boot_ms, Target t) {
  if (!std::isfinite(thrust)) return unexpected(SetpointError::NonFinite);
  double n2 = 0;
  for (double v : q) {
    if (!std::isfinite(v)) return unexpected(SetpointError::NonFinite);
    n2 += v * v;
  }
  if (n2 < 1e-12) return unexpected(SetpointError::ZeroQuaternion);
  const double inv = 1.0 / std::sqrt(n2);
  mavlink::SetAttitudeTarget s;
  s.time_boot_ms = time_boot_ms;
  s.target_system = t.sysid;
  s.target_component = t.compid;
  s.type_mask = kTypeMaskIgnoreBodyRates;
  for (std::size_t i = 0; i < 4; ++i) s.q[i] = static_cast<float>(q[i] * inv);
  s.thrust = static_cast<float>(std::clamp(thrust, 0.0, 1.0));
  return s;
}

// ---------------------------------------------------------------- TimeSync
mavlink::Timesync TimeSync::make_request(micros_t now_us) {
  mavlink::Timesync m;
  m.tc1 = 0;
  m.ts1 = now_us * 1000;
  pending_[next_pending_] = m.ts1;
  next_pending_ = (next_pending_ + 1) % pending_.size();
  return m;
}

std::optional<mavlink::Timesync> TimeSync::on_message(const mavlink::Timesync& m, micros_t now_us,
                                                      Target from) {
  if (m.tc1 == 0) {
    mavlink::Timesync r;
    r.tc1 = now_us * 1000;
    r.ts1 = m.ts1;
    r.target_system = from.sysid;
    r.target_component = from.compid;
    return r;
  }
  const auto it = std::find(pending_.begin(), pending_.end(), m.ts1);
  if (m.ts1 == 0 || it == pending_.end()) return std::nullopt;  // not a reply to us
  *it = 0;
  const std::int64_t now_ns = now_us * 1000;
  const micros_t rtt_us = (now_ns - m.ts1) / 1000;
  if (rtt_us < 0 || rtt_us > cfg_.max_rtt_us) {
    ++rejected_;
    return std::nullopt;
  }
  last_rtt_us_ = rtt_us;
  // The peer stamped tc1 half-way through the round trip (symmetric-delay assumption, as
  // NTP/PX4 do): offset = tc1 - (ts1 + now) / 2.
  const double sample =
      static_cast<double>(m.tc1) - (static_cast<double>(m.ts1) + static_cast<double>(now_ns)) / 2.0;
  if (samples_ < cfg_.converge_samples) {
    offset_ns_ = (offset_ns_ * samples_ + sample) / (samples_ + 1);
    ++samples_;
  } else if (std::abs(sample - offset_ns_) > static_cast<double>(cfg_.reset_jump_us) * 1000.0) {
    ++rejected_;
    if (++outliers_ >= 3) {  // the peer's clock jumped (reboot): start again from this sample
      offset_ns_ = sample;
      samples_ = 1;
      outliers_ = 0;
    }
  } else {
    outliers_ = 0;
    offset_ns_ += cfg_.alpha * (sample - offset_ns_);
  }
  return std::nullopt;
}

// ---------------------------------------------------------------- Sequencer
const char* to_string(Sequencer::State s) {
  switch (s) {
    case Sequencer::State::WaitHeartbeat:
      return "wait-heartbeat";
    case Sequencer::State::Ready:
      return "ready";
    case Sequencer::State::Streaming:
      return "streaming";
    case Sequencer::State::Requested:
      return "requested";
    case Sequencer::State::Engaged:
      return "engaged";
    case Sequencer::State::TakenOver:
      return "taken-over";
    case Sequencer::State::Failed:
      return "failed";
    case Sequencer::State::LinkLost:
      return "link-lost";
  }
  return "?";
}

Sequencer::Events Sequencer::on_heartbeat(const Heartbeat& hb, micros_t now_us) {
  Events ev;
  have_hb_ = true;
  last_hb_us_ = now_us;
  const bool armed = is_armed(hb);
  if (armed != armed_) {
    armed_ = armed;
    ev.armed_changed = true;
  }
  const bool in_mode = cfg_.mode.engaged_in(hb);
  switch (state_) {
    case State::WaitHeartbeat:
    case State::LinkLost:
      state_ = engage_wanted_ ? State::Streaming : State::Ready;
      break;
    case State::Requested:
      if (in_mode) {
        state_ = State::Engaged;
        mode_cmd_.active = false;
        ev.engaged = true;
      }
      break;
    case State::Engaged:
      if (!in_mode) {
        // Seen at once: the pilot switched modes (or a failsafe did). The mission must abort.
        state_ = State::TakenOver;
        ev.pilot_takeover = true;
        engage_wanted_ = false;
      }
      break;
    default:
      break;
  }
  return ev;
}

Sequencer::Events Sequencer::on_command_ack(const CommandAck& ack, micros_t /*now_us*/) {
  Events ev;
  for (Pending* p : {&mode_cmd_, &arm_cmd_}) {
    if (!p->active || p->cmd.command != ack.command) continue;
    if (ack.result == kMavResultInProgress) {
      p->sends = 0;  // the autopilot is working on it: do not resend yet
      continue;
    }
    // An accepted mode change stays pending until a HEARTBEAT shows the mode: PX4 can ACK and
    // then drop out of offboard at once (e.g. when the setpoint stream is judged stale).
    if (ack.result == kMavResultAccepted && p == &mode_cmd_) continue;
    p->active = false;
    if (ack.result != kMavResultAccepted) {
      ev.command_failed = true;
      ev.failed_command = ack.command;
      ev.failed_result = ack.result;
      if (p == &mode_cmd_ && state_ == State::Requested) state_ = State::Failed;
    }
  }
  return ev;
}

void Sequencer::note_setpoint_sent(micros_t now_us) {
  if (stream_start_us_ < 0) stream_start_us_ = now_us;
  ++setpoints_;
  last_setpoint_us_ = now_us;
  gap_reported_ = false;
}

void Sequencer::request_engage(micros_t /*now_us*/) {
  engage_wanted_ = true;
  if (state_ == State::Ready || state_ == State::Failed || state_ == State::TakenOver)
    state_ = State::Streaming;
}

void Sequencer::start_command(const CommandLong& c) {
  Pending& p = c.command == kCmdDoSetMode ? mode_cmd_ : arm_cmd_;
  p = Pending{};
  p.cmd = c;
  p.active = true;
}

void Sequencer::request_arm(micros_t /*now_us*/) {
  start_command(arm_command(cfg_.target, true, false));
}

void Sequencer::request_disarm(bool force, micros_t /*now_us*/) {
  start_command(arm_command(cfg_.target, false, force));
}

Sequencer::Output Sequencer::tick(micros_t now_us) {
  Output out;
  if (have_hb_ && state_ != State::LinkLost && now_us - last_hb_us_ > cfg_.heartbeat_timeout_us) {
    state_ = State::LinkLost;
    engage_wanted_ = false;  // no re-engagement by itself when the link returns (issue 14)
    out.events.link_lost = true;
    mode_cmd_.active = false;
    arm_cmd_.active = false;
    return out;
  }
  const bool streaming_state =
      state_ == State::Streaming || state_ == State::Requested || state_ == State::Engaged;
  if (streaming_state && last_setpoint_us_ >= 0 &&
      now_us - last_setpoint_us_ > cfg_.setpoint_gap_us && !gap_reported_) {
    out.events.setpoint_gap = true;
    gap_reported_ = true;
    stream_start_us_ = -1;  // a broken stream must be re-established before a new request
    setpoints_ = 0;
  }
  if (state_ == State::Streaming && stream_start_us_ >= 0 &&
      now_us - stream_start_us_ >= cfg_.min_stream_us && setpoints_ >= cfg_.min_setpoints) {
    start_command(set_mode_command(cfg_.mode, cfg_.target));
    state_ = State::Requested;
  }
  for (Pending* p : {&mode_cmd_, &arm_cmd_}) {
    if (!p->active) continue;
    if (p->sent_once && now_us - p->last_sent_us < cfg_.retry_us) continue;
    if (p->sends > cfg_.max_retries) {
      p->active = false;
      out.events.command_failed = true;
      out.events.failed_command = p->cmd.command;
      out.events.failed_result = 255;
      if (p == &mode_cmd_ && state_ == State::Requested) state_ = State::Failed;
      continue;
    }
    if (out.command) continue;  // one command per tick; the other goes next tick
    // Resends carry an incremented confirmation field, as the command protocol specifies.
    p->cmd.confirmation = static_cast<std::uint8_t>(p->sends);
    out.command = p->cmd;
    p->last_sent_us = now_us;
    p->sent_once = true;
    ++p->sends;
  }
  return out;
}

}  // namespace airdock::io::autopilot

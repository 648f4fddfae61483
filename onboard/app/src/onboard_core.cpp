// SPDX-License-Identifier: MIT
#include "airdock/app/onboard_core.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "airdock/io/mavlink_messages.hpp"
#include "airdock/le_bytes.hpp"

namespace airdock::app {

namespace ap = io::autopilot;
namespace mav = io::mavlink;
namespace ubx = io::ubx;
using core::Vec3;

namespace {
constexpr double kMilliG = core::kGravity_mps2 * 1e-3;
constexpr std::uint8_t kMavTypeGcs = 6;
constexpr std::uint8_t kMavResultDenied = 2;  // MAV_RESULT_DENIED

ap::Sequencer::Config seq_config(const OnboardConfig& c) {
  ap::Sequencer::Config s;
  s.mode = c.mode;
  s.target = c.autopilot;
  s.heartbeat_timeout_us = c.heartbeat_timeout_us;
  return s;
}
}  // namespace

OnboardCore::OnboardCore(const OnboardConfig& cfg)
    : cfg_(cfg),
      stack_(cfg.stack),
      seq_(seq_config(cfg)),
      tx_(cfg.own_sysid, cfg.own_compid),
      gate_(GateHardware{cfg.gate_servo_feedback_fitted, cfg.stack.mission.latch_switch_fitted}) {
  auto ned = io::geo::LocalNed::make(cfg.origin);
  ok_ = stack_.ok() && ned.has_value();
  if (ned) ned_ = *ned;
  if (cfg.signing_key) {
    signer_.emplace(*cfg.signing_key, cfg.signing_link_id);
    verifier_.emplace(*cfg.signing_key);
  }
}

SecurityCounters OnboardCore::security() const {
  SecurityCounters c;
  c.foreign_id = foreign_id_;
  if (!verifier_) return c;
  c.signing = true;
  c.accepted = verifier_->count(mav::Verdict::Accepted);
  c.unsigned_frames = verifier_->count(mav::Verdict::Unsigned);
  c.bad_signature = verifier_->count(mav::Verdict::BadSignature);
  c.replayed = verifier_->count(mav::Verdict::Replayed);
  c.stale = verifier_->count(mav::Verdict::Stale);
  return c;
}

void OnboardCore::on_wall_clock(const Record& r) {
  if (r.data.size() != 8) return;
  const auto unix_us = static_cast<std::int64_t>(le::get(r.data, 0, 8));
  unix_minus_monotonic_us_ = unix_us - r.t_us;
}

void OnboardCore::note_boot_time(std::uint32_t time_boot_ms, micros_t rx_us) {
  const micros_t boot = rx_us - static_cast<micros_t>(time_boot_ms) * 1000;
  // time_boot_ms going back by more than a second: the autopilot rebooted; start again.
  if (time_boot_ms + 1000U < apc_.last_time_boot_ms) apc_.boot_local_us = INT64_MAX;
  apc_.boot_local_us = std::min(apc_.boot_local_us, boot);
  apc_.last_time_boot_ms = time_boot_ms;
}

void OnboardCore::tell_refusal(std::string text, micros_t t_us) {
  if (t_us < next_refusal_message_us_) {
    ++refusals_untold_;
    return;
  }
  if (refusals_untold_ > 0)
    text += " (+" + std::to_string(refusals_untold_) + " more refused in the last second)";
  refusals_untold_ = 0;
  next_refusal_message_us_ = t_us + 1'000'000;
  messages_.push_back({kSeverityError, std::move(text)});
}

bool OnboardCore::signature_ok(const mav::Frame& f, bool command, micros_t t_us) {
  if (!verifier_) return true;
  const mav::Verdict v = verifier_->check(f);
  if (v == mav::Verdict::Accepted) return true;
  if (command)
    tell_refusal(std::string("ground station: command refused, ") + mav::to_string(v) + " (from " +
                     std::to_string(f.sysid) + "/" + std::to_string(f.compid) + ")",
                 t_us);
  return false;
}

template <typename T>
void OnboardCore::send(const T& m, std::vector<std::uint8_t>& out) {
  std::array<std::uint8_t, mav::kMaxFrameLen> buf{};
  tx_.set_signer(signer_ ? &*signer_ : nullptr);  // (the core may have moved since)
  const std::size_t n = tx_.encode(m, buf);
  out.insert(out.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
}

micros_t OnboardCore::to_local(std::uint64_t remote_us, micros_t rx_us) const {
  if (!ts_.valid() || remote_us == 0) return rx_us;
  const micros_t t = static_cast<micros_t>(remote_us) - ts_.offset_us();
  // A stamp in the future or older than 1 s is not believable: fall back to the receive time.
  return (t > rx_us || rx_us - t > 1'000'000) ? rx_us : t;
}

void OnboardCore::on_record(const Record& r) {
  switch (r.kind) {
    case RecordKind::AutopilotRx:
      mav_.feed(r.data);
      while (auto f = mav_.next())
        if (f->has_value()) on_mavlink(f->value(), r.t_us);
      break;
    case RecordKind::GnssRx:
    case RecordKind::LeaderGnssRx: {
      const bool leader = r.kind == RecordKind::LeaderGnssRx;
      ubx::UbxParser& p = leader ? leader_ubx_ : own_ubx_;
      p.feed(r.data);
      while (auto f = p.next()) {
        if (f->has_value())
          on_ubx(f->value(), r.t_us, leader);
        else
          ++n_.ubx_errors;
      }
      break;
    }
    case RecordKind::CommandRx: {
      std::string s(r.data.begin(), r.data.end());
      while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
      on_command(s, r.t_us);
      break;
    }
    case RecordKind::GateRx: {
      std::vector<gatecan::CanFrame> frames;
      n_.gate_bad_records += decode_can_frames(r.data, frames);
      for (const auto& f : frames) gate_.on_frame(f, r.t_us);
      n_.gate_frames += frames.size();
      break;
    }
    case RecordKind::Calibration: {
      auto c = perception::parse_calibration(std::string(r.data.begin(), r.data.end()));
      if (c) {
        TagGlueConfig tc;
        tc.corner_sigma_px = cfg_.camera_corner_sigma_px;
        tag_.emplace(*c, tc);
        if (detection_sink_) tag_->set_detection_sink(detection_sink_);
        calib_error_.clear();
      } else {
        calib_error_ = perception::to_string(c.error());
      }
      break;
    }
    case RecordKind::CameraTag: {
      if (!tag_) {
        ++tags_without_camera_;
        break;
      }
      if (auto o = decode_tag(r.data))
        tag_->on_observation(*o, r.t_us, stack_);
      else
        tag_->on_malformed();
      break;
    }
    case RecordKind::WallClock:  // the signing clock (UTC at a monotonic instant)
      on_wall_clock(r);
      break;
    case RecordKind::CameraFrame:  // the image behind the next CameraTag (dock_replay --redetect)
    case RecordKind::Tick:         // ticks are driven by the caller through tick()
    case RecordKind::Config:       // consumed by the program before the core exists
      break;
  }
}

void OnboardCore::on_mavlink(const mav::Frame& f, micros_t t) {
  // A command addressed to us, from the ground station (routed by the autopilot) or anyone else.
  if (f.msgid == mav::CommandLong::kId) {
    on_command_long(f, t);
    return;
  }
  if (f.sysid != cfg_.autopilot.sysid) return;  // another vehicle or a GCS on a shared link
  if (cfg_.signing_autopilot && !signature_ok(f, false, t)) return;
  switch (f.msgid) {
    case mav::SystemTime::kId: {
      const auto st = mav::decode<mav::SystemTime>(f).value();
      ++apc_.system_time_msgs;
      note_boot_time(st.time_boot_ms, t);
      apc_.unix_at_boot_us = st.time_unix_usec != 0
                                 ? static_cast<std::int64_t>(st.time_unix_usec) -
                                       static_cast<std::int64_t>(st.time_boot_ms) * 1000
                                 : 0;
      break;
    }
    case mav::Heartbeat::kId: {
      const auto hb = mav::decode<mav::Heartbeat>(f).value();
      if (hb.type == kMavTypeGcs || hb.autopilot == ap::kMavAutopilotInvalid) return;
      if (f.compid != cfg_.autopilot.compid) return;
      ++n_.heartbeats;
      const auto ev = seq_.on_heartbeat(hb, t);
      if (ev.pilot_takeover) takeover_ = true;
      armed_ = ap::is_armed(hb);
      core::VehicleStatus v;
      v.t_us = t;
      v.offboard_active = seq_.state() == ap::Sequencer::State::Engaged;
      v.armed = armed_;
      stack_.on_vehicle(v);
      break;
    }
    case mav::CommandAck::kId: {
      const auto ack = mav::decode<mav::CommandAck>(f).value();
      const auto ev = seq_.on_command_ack(ack, t);
      if (ev.command_failed)
        messages_.push_back({kSeverityError, "autopilot rejected command " +
                                                 std::to_string(ack.command) + " (MAV_RESULT " +
                                                 std::to_string(ack.result) + ")"});
      break;
    }
    case mav::Timesync::kId: {
      const auto m = mav::decode<mav::Timesync>(f).value();
      if (auto reply = ts_.on_message(m, t, {f.sysid, f.compid})) send(*reply, pending_);
      break;
    }
    case mav::AttitudeQuaternion::kId: {
      const auto a = mav::decode<mav::AttitudeQuaternion>(f).value();
      note_boot_time(a.time_boot_ms, t);
      const core::Quat q(a.q1, a.q2, a.q3, a.q4);
      if (std::isfinite(q.norm()) && q.norm() > 0.5) q_W_B_ = q.normalized();
      have_quaternion_ = true;
      ++n_.attitude;
      break;
    }
    case mav::Attitude::kId: {
      // ArduPilot streams ATTITUDE (Euler, ZYX) rather than ATTITUDE_QUATERNION by default.
      if (have_quaternion_) break;
      const auto a = mav::decode<mav::Attitude>(f).value();
      note_boot_time(a.time_boot_ms, t);
      if (!std::isfinite(a.roll) || !std::isfinite(a.pitch) || !std::isfinite(a.yaw)) break;
      q_W_B_ = core::Quat(Eigen::AngleAxisd(a.yaw, Vec3::UnitZ()) *
                          Eigen::AngleAxisd(a.pitch, Vec3::UnitY()) *
                          Eigen::AngleAxisd(a.roll, Vec3::UnitX()));
      ++n_.attitude;
      break;
    }
    case mav::HighresImu::kId: {
      const auto m = mav::decode<mav::HighresImu>(f).value();
      have_highres_ = true;
      core::ImuSample s;
      s.t_us = to_local(m.time_usec, t);
      s.f_B_mps2 = Vec3(m.xacc, m.yacc, m.zacc);
      s.omega_B_rps = Vec3(m.xgyro, m.ygyro, m.zgyro);
      s.q_W_B = q_W_B_;
      stack_.on_imu(s);
      ++n_.imu;
      break;
    }
    case mav::ScaledImu::kId: {
      const auto m = mav::decode<mav::ScaledImu>(f).value();
      note_boot_time(m.time_boot_ms, t);
      if (have_highres_) break;
      core::ImuSample s;
      s.t_us = to_local(static_cast<std::uint64_t>(m.time_boot_ms) * 1000, t);
      s.f_B_mps2 = Vec3(m.xacc, m.yacc, m.zacc) * kMilliG;
      s.omega_B_rps = Vec3(m.xgyro, m.ygyro, m.zgyro) * 1e-3;
      s.q_W_B = q_W_B_;
      stack_.on_imu(s);
      ++n_.imu;
      break;
    }
    case mav::Statustext::kId: {
      const auto st = mav::decode<mav::Statustext>(f).value();
      // Shown to the operator here, not sent back (the ground station has it already).
      messages_.push_back({kSeverityEcho, "autopilot: " + std::string(st.view())});
      break;
    }
    default:
      break;
  }
}

void OnboardCore::on_ubx(const ubx::Frame& f, micros_t t, bool leader) {
  auto& hp = leader ? leader_hp_ : own_hp_;
  auto& tow = leader ? leader_tow_ : own_tow_;
  if (auto h = ubx::decode_nav_hpposllh(f)) {
    hp = *h;
    return;
  }
  if (auto rel = ubx::decode_nav_relposned(f)) {
    // Moving base on the follower: rel = this antenna - the leader's antenna.
    if (leader || !rel->rel_pos_valid() || !own_last_p_ || own_last_p_->first != rel->itow_ms)
      return;
    const auto r = rel->rel_pos_ned_m();
    tow.observe(rel->itow_ms, t);
    const micros_t tc = tow.to_local_us(rel->itow_ms).value_or(t) - cfg_.gnss_latency_min_us;
    const Vec3 sigma(rel->acc_n_01mm * 1e-4, rel->acc_e_01mm * 1e-4, rel->acc_d_01mm * 1e-4);
    stack_.on_leader_gnss(tc, own_last_p_->second - Vec3(r[0], r[1], r[2]),
                          sigma.cwiseMax(Vec3::Constant(0.005)), t);
    ++n_.relpos;
    return;
  }
  auto pvt = ubx::decode_nav_pvt(f);
  if (!pvt) return;
  ubx::GnssFix fix = ubx::to_fix(*pvt);
  if (hp) ubx::refine(fix, *hp);
  if (!fix.fix_ok) return;
  tow.observe(fix.itow_ms, t);
  // GPS time is common to both receivers: map the leader's epoch through the own receiver's
  // clock map when it exists (short serial latency), not through the radio link's (its minimum
  // latency would bias every leader capture time late).
  const io::gnss::TowClock& clock = (leader && own_tow_.valid()) ? own_tow_ : tow;
  // The lower envelope of rx - iTOW holds the least latency a fix ever had: the receiver's and
  // link's known minimum (gnss_latency_min_s) is what it cannot see.
  const micros_t tc = clock.to_local_us(fix.itow_ms).value_or(t) - cfg_.gnss_latency_min_us;
  const auto p = ned_.to_ned({fix.lat_rad, fix.lon_rad, fix.height_m});
  const Vec3 p_m(p[0], p[1], p[2]);
  // hAcc is a horizontal (2-axis) accuracy: per axis ~ hAcc / sqrt(2); floor 5 mm.
  const double sh = std::max(fix.h_acc_m, 0.005);
  const double sv = std::max(fix.v_acc_m, 0.005);
  if (leader) {
    stack_.on_leader_gnss(tc, p_m, Vec3(sh, sh, sv), t);
    ++n_.leader_fixes;
  } else {
    core::GnssFix g;
    g.t_capture_us = tc;
    g.p_m = p_m;
    g.v_mps = Vec3(fix.vel_ned_mps[0], fix.vel_ned_mps[1], fix.vel_ned_mps[2]);
    g.sigma_p_m = Vec3(sh, sh, sv);
    g.sigma_v_mps = Vec3::Constant(std::max(1.5 * fix.s_acc_mps, 0.01));
    g.rtk_fixed = fix.carr_soln == ubx::CarrierSolution::Fixed;
    own_fixed_ = g.rtk_fixed;
    stack_.on_follower_gnss(g, t);
    own_last_p_ = std::make_pair(fix.itow_ms, p_m);
    ++n_.own_fixes;
  }
}

void OnboardCore::on_command_long(const mav::Frame& f, micros_t t) {
  const auto c = mav::decode<mav::CommandLong>(f);
  if (!c) return;
  // Ours: our system id and our component (or every component, 0).
  if (c->target_system != cfg_.own_sysid ||
      (c->target_component != cfg_.own_compid && c->target_component != 0))
    return;
  ++n_.mavlink_commands;
  if (!signature_ok(f, true, t)) return;  // dropped unanswered, as the signing spec says
  // Start and abort only from the configured ground station (0 = any id).
  if ((cfg_.gcs_sysid != 0 && f.sysid != cfg_.gcs_sysid) ||
      (cfg_.gcs_compid != 0 && f.compid != cfg_.gcs_compid)) {
    ++foreign_id_;
    tell_refusal("ground station: command " + std::to_string(c->command) + " refused from " +
                     std::to_string(f.sysid) + "/" + std::to_string(f.compid) +
                     " (not the configured " + std::to_string(cfg_.gcs_sysid) + "/" +
                     std::to_string(cfg_.gcs_compid) + ")",
                 t);
    send(mav::CommandAck{c->command, kMavResultDenied, 0, 0, f.sysid, f.compid}, pending_);
    return;
  }
  std::uint8_t result = ap::kMavResultUnsupported;
  if (c->command == ap::kCmdMissionStart) {
    result = on_command("start", t) ? ap::kMavResultAccepted : kMavResultDenied;
  } else if (c->command == ap::kCmdDoGoAround) {
    on_command("abort", t);
    result = ap::kMavResultAccepted;
  } else {
    messages_.push_back({kSeverityWarning, "ground station: command " + std::to_string(c->command) +
                                               " not supported (start 300, abort 191)"});
  }
  send(mav::CommandAck{c->command, result, 0, 0, f.sysid, f.compid}, pending_);
}

bool OnboardCore::on_command(const std::string& cmd, micros_t t) {
  ++n_.commands;
  if (cmd == "start") {
    // No automatic re-engagement (issue 14): a mission that ended (abort, hand-over after a
    // link loss or a takeover, docked) is not started again by this process.
    const auto st = seq_.state();
    if (last_phase_ != core::MissionPhase::kPreflight || last_needs_operator_start_ ||
        abort_requested_) {
      messages_.push_back({kSeverityError, std::string("operator: start refused: the mission "
                                                       "ended (") +
                                               core::to_string(last_phase_) +
                                               "); restart dock_onboard for a new mission"});
      return false;
    }
    if (!seq_.link_up()) {
      messages_.push_back({kSeverityError, "operator: start refused: no autopilot heartbeat"});
      return false;
    }
    if (start_pending_ || st == ap::Sequencer::State::Streaming ||
        st == ap::Sequencer::State::Requested || st == ap::Sequencer::State::Engaged)
      return true;  // already starting
    start_pending_ = true;
    start_pending_since_us_ = t;
    messages_.push_back({kSeverityNotice, "operator: start (waiting for preflight)"});
  } else if (cmd == "abort") {
    abort_requested_ = true;
    start_pending_ = false;
    messages_.push_back({kSeverityWarning, "operator: abort (autopilot hold mode)"});
  } else {
    ++n_.unknown_commands;
    messages_.push_back({kSeverityWarning,
                         "operator: unknown command '" + cmd.substr(0, 32) + "' (start | abort)"});
    return false;
  }
  return true;
}

TickResult OnboardCore::tick(micros_t now_us) {
  TickResult r;
  if (start_us_ < 0) {
    start_us_ = now_us;
    next_heartbeat_us_ = now_us;
    next_timesync_us_ = now_us;
  }
  if (signer_ && unix_minus_monotonic_us_) {
    const std::uint64_t ts = mav::signing_timestamp(now_us + *unix_minus_monotonic_us_);
    signer_->set_time(ts);
    verifier_->set_time(ts);
  }
  r.to_autopilot.swap(pending_);
  if (now_us >= next_heartbeat_us_) {
    send(ap::companion_heartbeat(), r.to_autopilot);
    next_heartbeat_us_ += 1'000'000;
  }
  if (now_us >= next_timesync_us_) {
    send(ts_.make_request(now_us), r.to_autopilot);
    next_timesync_us_ += ts_.valid() ? 1'000'000 : 200'000;  // converge fast, then 1 Hz
  }
  gate_.step(now_us, stack_);
  r.out = stack_.step(now_us);
  gate_.command(now_us, r.out.gate_command, r.out.phase, r.out.terminal_rise);
  if (r.out.autopilot_request != core::AutopilotRequest::kNone && !abort_requested_) {
    // Core failsafe hand-over (docs/failsafe.md) while offboard is ours: switch the autopilot to
    // its own hold (a land request has no command here yet: hold). After a takeover or a link
    // loss the core asks for nothing (the pilot / the autopilot's own failsafe has the vehicle)
    // and needs_operator_start alone stops the stream below.
    abort_requested_ = true;
    messages_.push_back({kSeverityWarning, std::string("failsafe: ") +
                                               core::to_string(r.out.diag.failsafe_trigger) +
                                               ": autopilot hold, streaming stopped"});
  }
  last_needs_operator_start_ = r.out.needs_operator_start;
  // Engagement: the mode is requested only once preflight passed (every check but the mode);
  // until then nothing streams. A start that waits longer than kStartWaitUs is refused.
  if (start_pending_ && !abort_requested_) {
    if (r.out.phase == core::MissionPhase::kPreflight && r.out.diag.preflight_ok) {
      start_pending_ = false;
      engage_requested_ = true;
      stack_.set_engage_requested(true);
      seq_.request_engage(now_us);
      messages_.push_back(
          {kSeverityNotice,
           "preflight passed: engaging " +
               std::string(cfg_.mode.flavour == ap::Flavour::Px4 ? "offboard" : "guided")});
    } else if (now_us - start_pending_since_us_ > kStartWaitUs) {
      start_pending_ = false;
      std::string why = "preflight has not passed in 5 s";
      if (r.out.diag.refused_by != core::FailsafeTrigger::kCount)
        why += std::string(" (") + core::to_string(r.out.diag.refused_by) + ")";
      messages_.push_back({kSeverityError, "operator: start refused: " + why});
    }
  }
  if (tag_) tag_->push_pose(now_us, r.out.diag.p_hat_m, q_W_B_);
  gate_.poll(now_us, r.to_gate);
  r.gate_state = gate_.state();
  r.attitude = q_W_B_;
  const auto time_boot_ms = static_cast<std::uint32_t>((now_us - start_us_) / 1000);
  const auto state = seq_.state();
  const bool engaging = state == ap::Sequencer::State::Streaming ||
                        state == ap::Sequencer::State::Requested ||
                        state == ap::Sequencer::State::Engaged;
  // Only the stack's own outputs leave (issue 14): no placeholder setpoint keeps the autopilot in
  // offboard while the stack has nothing to say; the autopilot's offboard-loss action acts then.
  if (!abort_requested_ && !r.out.needs_operator_start && engaging && r.out.send_setpoint) {
    const core::Quat& qs = r.out.setpoint.q_W_B;
    const std::array<double, 4> q{qs.w(), qs.x(), qs.y(), qs.z()};
    const double thrust = r.out.setpoint.thrust_norm;
    if (auto sp = ap::attitude_setpoint(q, thrust, time_boot_ms, cfg_.autopilot)) {
      send(*sp, r.to_autopilot);
      seq_.note_setpoint_sent(now_us);
      r.sent_setpoint = true;
      for (std::size_t i = 0; i < 4; ++i) r.q[i] = sp->q[i];
      r.thrust = sp->thrust;
    }
  }
  if (now_us >= next_log_values_us_) {
    next_log_values_us_ = now_us + 200'000;
    send_log_values(now_us, r.out, r.to_autopilot);
  }
  if (r.out.request_disarm && !disarm_requested_) {
    seq_.request_disarm(true, now_us);  // docked: PX4/ArduPilot need the force code in flight
    disarm_requested_ = true;
  }
  if (abort_requested_ && !abort_sent_) {
    // Only a mode we asked for is handed back: before the engagement the pilot's mode stays.
    if (state == ap::Sequencer::State::Requested || state == ap::Sequencer::State::Engaged)
      send(ap::hold_mode_command(cfg_.mode.flavour, cfg_.autopilot), r.to_autopilot);
    abort_sent_ = true;
  }
  auto o = seq_.tick(now_us);
  // The engagement ends with the mode: refused, taken over, or the link lost; the operator
  // starts again (nothing re-engages by itself).
  const auto st_after = seq_.state();
  if (engage_requested_ &&
      (st_after == ap::Sequencer::State::Failed || st_after == ap::Sequencer::State::TakenOver ||
       st_after == ap::Sequencer::State::LinkLost || st_after == ap::Sequencer::State::Ready)) {
    engage_requested_ = false;
    stack_.set_engage_requested(false);
    if (st_after == ap::Sequencer::State::Failed)
      messages_.push_back({kSeverityError, "engagement failed: the autopilot refused the mode"});
  }
  if (o.command) send(*o.command, r.to_autopilot);
  r.events = o.events;
  r.events.pilot_takeover = r.events.pilot_takeover || takeover_;
  takeover_ = false;
  if (o.events.pilot_takeover)
    messages_.push_back({kSeverityWarning, "pilot took over (mode change)"});
  if (o.events.command_failed)
    messages_.push_back(
        {kSeverityError, "command " + std::to_string(o.events.failed_command) + " failed"});
  if (r.out.phase != last_phase_) {
    last_phase_ = r.out.phase;
    const bool bad = r.out.phase == core::MissionPhase::kAbort;
    messages_.push_back({bad ? kSeverityCritical : kSeverityInfo,
                         std::string("mission: ") + core::to_string(r.out.phase)});
  }
  r.link_state = seq_.state();
  // Every message to the operator also goes to the ground station (STATUSTEXT through the
  // autopilot), in 50-character chunks (MAVLink 2 id/chunk_seq), except the autopilot's own.
  for (const auto& m : messages_) {
    r.operator_messages.push_back(m.text);
    if (m.severity == kSeverityEcho) continue;
    const std::string text = "airdock: " + m.text;
    // A text that fills its last chunk exactly gets an empty one after it: a chunk with a NUL is
    // what tells the receiver the text has ended.
    std::size_t chunks = (text.size() + 49) / 50;
    std::uint16_t id = 0;  // 0: not chunked
    if (chunks > 1) {
      if (text.size() % 50 == 0) ++chunks;
      if (++statustext_id_ == 0) statustext_id_ = 1;
      id = statustext_id_;
    }
    for (std::size_t k = 0; k < std::min<std::size_t>(chunks, 5); ++k) {
      const std::size_t from = std::min(text.size(), 50 * k);
      auto st = mav::Statustext::make(m.severity, std::string_view(text).substr(from, 50));
      st.id = id;
      st.chunk_seq = static_cast<std::uint8_t>(k);
      send(st, r.to_autopilot);
    }
  }
  messages_.clear();
  return r;
}

void OnboardCore::send_log_values(micros_t now_us, const core::StackOutput& out,
                                  std::vector<std::uint8_t>& bytes) {
  // The autopilot's time when known (its log's clock), else ours since the first tick.
  const micros_t t_us = ts_.valid() ? now_us + ts_.offset_us() : now_us - start_us_;
  const auto t_ms = static_cast<std::uint32_t>(std::max<micros_t>(t_us, 0) / 1000);
  const auto& d = out.diag;
  send(mav::NamedValueFloat::make("ad_phase", static_cast<float>(out.phase), t_ms), bytes);
  send(mav::NamedValueFloat::make("ad_attempt", static_cast<float>(d.attempt), t_ms), bytes);
  send(mav::NamedValueFloat::make(
           "ad_tf_s", d.have_plan ? static_cast<float>(to_seconds(d.plan.tf_us - now_us)) : NAN,
           t_ms),
       bytes);
  const auto t_usec = static_cast<std::uint64_t>(std::max<micros_t>(t_us, 0));
  auto vect = [&](std::string_view name, const Vec3& v) {
    send(mav::DebugVect::make(name, static_cast<float>(v.x()), static_cast<float>(v.y()),
                              static_cast<float>(v.z()), t_usec),
         bytes);
  };
  vect("ad_bar", d.bar_now.p_m);
  vect("ad_aim", d.bar_tf.p_m);
  vect("ad_gate", d.gate_point_m);
}

std::string csv_header() {
  return "t_us,phase,control,link,sent,qw,qx,qy,qz,thrust,p_n,p_e,p_d,v_n,v_e,v_d,yaw,"
         "gate_cmd,disarm,takeover,link_lost,bytes_out,fnv_out,gate_state,gate_frames_out,fnv_"
         "gate\n";
}

std::string csv_line(micros_t now_us, const TickResult& r) {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a over the bytes sent
  for (std::uint8_t b : r.to_autopilot) h = (h ^ b) * 1099511628211ULL;
  std::uint64_t hg = 1469598103934665603ULL;
  {
    std::vector<std::uint8_t> g;
    encode_can_frames(r.to_gate, g);
    for (std::uint8_t b : g) hg = (hg ^ b) * 1099511628211ULL;
  }
  const auto& d = r.out.diag;
  char buf[704];
  std::snprintf(
      buf, sizeof buf,
      "%lld,%s,%s,%s,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,"
      "%.17g,%s,%d,%d,%d,%zu,%016llx,%d,%zu,%016llx\n",
      static_cast<long long>(now_us), core::to_string(r.out.phase), core::to_string(r.out.control),
      ap::to_string(r.link_state), r.sent_setpoint ? 1 : 0, static_cast<double>(r.q[0]),
      static_cast<double>(r.q[1]), static_cast<double>(r.q[2]), static_cast<double>(r.q[3]),
      static_cast<double>(r.thrust), d.p_hat_m.x(), d.p_hat_m.y(), d.p_hat_m.z(), d.v_hat_mps.x(),
      d.v_hat_mps.y(), d.v_hat_mps.z(), d.yaw_hat_rad, core::to_string(r.out.gate_command),
      r.out.request_disarm ? 1 : 0, r.events.pilot_takeover ? 1 : 0, r.events.link_lost ? 1 : 0,
      r.to_autopilot.size(), static_cast<unsigned long long>(h), static_cast<int>(r.gate_state),
      r.to_gate.size(), static_cast<unsigned long long>(hg));
  return buf;
}

}  // namespace airdock::app

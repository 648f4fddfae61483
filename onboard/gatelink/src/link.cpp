// SPDX-License-Identifier: MIT
#include "gatelink/link.hpp"

#include <algorithm>

namespace airdock::gatelink {
namespace gc = airdock::gatecan;

namespace {
constexpr std::size_t kMaxQueuedEvents = 256;  // a consumer that stops reading loses the oldest

bool gate_event_has_time(gc::Event e) {
  return e == gc::Event::Contact || e == gc::Event::LatchConfirmed || e == gc::Event::Fault ||
         e == gc::Event::Released || e == gc::Event::HeartbeatLost ||
         e == gc::Event::HeartbeatRestored;
}
}  // namespace

const char* to_string(LinkError e) {
  switch (e) {
    case LinkError::Busy:
      return "a parameter request is in flight";
    case LinkError::UnknownParam:
      return "unknown parameter index";
    case LinkError::OutOfRange:
      return "value out of the parameter's range";
    case LinkError::Timeout:
      return "no answer from the gate";
    case LinkError::Rejected:
      return "the gate rejected the request";
    case LinkError::NoAnswer:
      return "not reported by the gate yet";
  }
  return "unknown link error";
}

GateLink::GateLink(const LinkConfig& cfg) : cfg_(cfg) {
  expected_hash_ = gc::config_hash(cfg_.expected_params);
}

void GateLink::set_expected_params(const gc::ParamValues& p) {
  cfg_.expected_params = p;
  expected_hash_ = gc::config_hash(p);
}

void GateLink::set_phase(gc::MissionPhase phase, std::uint8_t flags) {
  // A change of the flags (the terminal rise begins or ends) goes out at the next poll rather
  // than on the 10 Hz grid: the gate's contact path depends on it.
  if (flags != phase_flags_) heartbeat_now_ = true;
  phase_ = phase;
  phase_flags_ = flags;
}

void GateLink::push(const LinkEvent& e) {
  if (events_.size() >= kMaxQueuedEvents) events_.pop_front();
  events_.push_back(e);
}

bool GateLink::pop_event(LinkEvent& out) {
  if (events_.empty()) return false;
  out = events_.front();
  events_.pop_front();
  return true;
}

void GateLink::on_rx(const RxItem& item) {
  switch (item.kind) {
    case RxItem::Kind::Frame:
      on_frame(item.frame, item.rx_time_us);
      return;
    case RxItem::Kind::BusError:
      gc::saturating_increment(counters_.bus_errors);
      push({LinkEvent::Kind::BusError, item.rx_time_us, {}, false, 0, item.error_class});
      return;
    case RxItem::Kind::BusOff:
      gc::saturating_increment(counters_.bus_off);
      push({LinkEvent::Kind::BusOff, item.rx_time_us, {}, false, 0, item.error_class});
      return;
    case RxItem::Kind::Restarted:
      push({LinkEvent::Kind::BusRestarted, item.rx_time_us, {}, false, 0, item.error_class});
      return;
  }
}

void GateLink::on_frame(const gc::CanFrame& f, micros_t rx_us) {
  // Frames of our own direction (another onboard tool, an injector aimed at the gate) are normal
  // traffic on a shared bus, not bad frames: the SocketCAN kernel filter already drops them;
  // on UDP they are skipped here.
  if (const gc::MessageInfo* m = gc::find_message(f.id);
      m && m->direction == gc::Direction::OnboardToGate) {
    gc::saturating_increment(counters_.other_direction);
    return;
  }
  if (rx_.accept(f, rx_us) != gc::Verdict::Accepted) return;

  last_heard_us_ = rx_us;
  ever_heard_ = true;
  if (silent_) {
    silent_ = false;
    push({LinkEvent::Kind::SilenceEnded, rx_us, {}, false, 0, 0});
  }

  switch (static_cast<gc::MsgId>(f.id)) {
    case gc::MsgId::GateStatus: {
      auto m = gc::decode<gc::GateStatus>(f);
      if (!m) return;
      status_ = *m;
      status_rx_us_ = rx_us;
      have_status_ = true;
      ++status_count_;
      return;
    }
    case gc::MsgId::GateTime: {
      auto m = gc::decode<gc::GateTime>(f);
      if (!m) return;
      clock_.add(m->gate_time_us, rx_us);
      gate_time_us_ = m->gate_time_us;
      gate_time_rx_us_ = rx_us;
      have_gate_time_ = true;
      return;
    }
    case gc::MsgId::GateCounters: {
      auto m = gc::decode<gc::GateCounters>(f);
      if (!m) return;
      const auto i = static_cast<std::size_t>(m->index);
      if (i < static_cast<std::size_t>(gc::CounterIndex::Count)) {
        remote_[i] = m->value;
        remote_seen_[i] = true;
      }
      return;
    }
    case gc::MsgId::GateInfo: {
      auto m = gc::decode<gc::GateInfo>(f);
      if (!m) return;
      const auto i = static_cast<std::size_t>(m->page);
      if (i < static_cast<std::size_t>(gc::InfoPage::Count)) {
        info_value_[i] = m->value;
        info_extra_[i] = m->extra;
        info_seen_[i] = true;
      }
      return;
    }
    case gc::MsgId::ParamAck: {
      auto m = gc::decode<gc::ParamAck>(f);
      if (!m || param_.state != ParamResult::State::Pending) return;
      if (m->index != param_.index || m->sequence != param_nibble_) return;  // late answer
      param_.value = m->value;
      param_.status = m->status;
      if (m->status == gc::ParamStatus::Ok) {
        param_.state = ParamResult::State::Done;
        // A write changes the gate's configuration hash: the one it reported is stale until it
        // reports again (RequestInfo).
        if (param_is_set_) info_seen_[static_cast<std::size_t>(gc::InfoPage::ConfigHash)] = false;
        // A value the gate confirmed (set or read back) is now part of the configuration this
        // side has seen, so ARM quotes a hash over it.
        if (param_.index < gc::kParamCount) {
          gc::ParamValues p = cfg_.expected_params;
          p.v[param_.index] = m->value;
          set_expected_params(p);
        }
      } else {
        param_.state = ParamResult::State::Failed;
        param_.error = LinkError::Rejected;
      }
      return;
    }
    case gc::MsgId::GateEvent: {
      auto m = gc::decode<gc::GateEvent>(f);
      if (!m) return;
      LinkEvent e{LinkEvent::Kind::Gate, rx_us, *m, false, 0, 0};
      if (gate_event_has_time(m->event)) {
        if (auto t = clock_.to_local(m->value)) {
          e.has_local_time = true;
          e.local_time_us = *t;
        }
      }
      if (m->event == gc::Event::CommandAck || m->event == gc::Event::CommandReject) {
        if (cmd_.state == CommandResult::State::Pending &&
            static_cast<std::uint8_t>(cmd_.command) == m->detail) {
          cmd_.state = m->event == gc::Event::CommandAck ? CommandResult::State::Acked
                                                         : CommandResult::State::Rejected;
          cmd_.reason = static_cast<gc::RejectReason>(m->value);
        }
      }
      push(e);
      if (m->event == gc::Event::Boot) {
        // A rebooted gate restarts its alive counters and its clock: follow both at once instead
        // of counting its first frames as stale.
        rx_.reset_sequence();
        clock_.reset();
        // Its new clock restarts the freshness of our requests: wait for its first GateTime.
        have_gate_time_ = false;
        tx_.reset_freshness();
        gc::saturating_increment(counters_.gate_reboots);
        push({LinkEvent::Kind::GateRebooted, rx_us, *m, false, 0, 0});
      }
      return;
    }
    default:
      return;
  }
}

bool GateLink::remote_counter(gc::CounterIndex i, std::uint32_t& value) const {
  const auto k = static_cast<std::size_t>(i);
  if (k >= static_cast<std::size_t>(gc::CounterIndex::Count) || !remote_seen_[k]) return false;
  value = remote_[k];
  return true;
}

bool GateLink::info(gc::InfoPage page, std::uint32_t& value, std::uint8_t& extra) const {
  const auto k = static_cast<std::size_t>(page);
  if (k >= static_cast<std::size_t>(gc::InfoPage::Count) || !info_seen_[k]) return false;
  value = info_value_[k];
  extra = info_extra_[k];
  return true;
}

Expected<bool, LinkError> GateLink::config_hash_ok() const {
  std::uint32_t v = 0;
  std::uint8_t x = 0;
  if (!info(gc::InfoPage::ConfigHash, v, x)) return unexpected(LinkError::NoAnswer);
  return v == expected_hash_;
}

void GateLink::command(gc::Command c, std::uint32_t arg, micros_t /*now_us*/) {
  gc::GateCommand m;
  m.command = c;
  m.arg = arg;
  cmd_queue_.push_back(m);
  cmd_.state = CommandResult::State::Pending;
  cmd_.command = c;
}

Expected<void, LinkError> GateLink::request_param_get(std::uint8_t index, micros_t now_us) {
  if (param_.state == ParamResult::State::Pending) return unexpected(LinkError::Busy);
  if (!gc::find_param(index)) return unexpected(LinkError::UnknownParam);
  param_ =
      ParamResult{ParamResult::State::Pending, index, 0, gc::ParamStatus::Ok, LinkError::Timeout};
  param_is_set_ = false;
  ++param_seq_;
  param_sends_ = 0;
  param_next_us_ = now_us;
  param_send_now_ = true;
  return {};
}

Expected<void, LinkError> GateLink::request_param_set(std::uint8_t index, std::int32_t value,
                                                      micros_t now_us) {
  if (param_.state == ParamResult::State::Pending) return unexpected(LinkError::Busy);
  const gc::ParamDef* d = gc::find_param(index);
  if (!d) return unexpected(LinkError::UnknownParam);
  if (value < d->min || value > d->max) return unexpected(LinkError::OutOfRange);
  param_ =
      ParamResult{ParamResult::State::Pending, index, 0, gc::ParamStatus::Ok, LinkError::Timeout};
  param_is_set_ = true;
  param_set_value_ = value;
  ++param_seq_;
  param_sends_ = 0;
  param_next_us_ = now_us;
  param_send_now_ = true;
  return {};
}

std::uint32_t GateLink::gate_time_now(micros_t now_us) const {
  return gate_time_us_ + static_cast<std::uint32_t>(now_us - gate_time_rx_us_);
}

bool GateLink::request_ready(gc::MsgId id, micros_t now_us) const {
  return have_gate_time_ && tx_.freshness_lead(id, gate_time_now(now_us)) <= gc::kFreshnessMaxLead;
}

void GateLink::send_param_request(gc::CanFrame* out, std::size_t& n, std::size_t cap,
                                  micros_t now_us) {
  if (n >= cap) return;
  if (param_is_set_) {
    gc::ParamSet m;
    m.index = param_.index;
    m.value = param_set_value_;
    out[n] = tx_.make(m, gate_time_now(now_us));
    param_nibble_ = static_cast<std::uint8_t>(out[n].data[gc::kFreshnessByte] & 0x0Fu);
    ++n;
  } else {
    gc::ParamGet m;
    m.index = param_.index;
    m.sequence = param_seq_;
    param_nibble_ = static_cast<std::uint8_t>(param_seq_ & 0x0Fu);
    out[n++] = tx_.make(m);
  }
}

std::size_t GateLink::poll(micros_t now_us, gc::CanFrame* out, std::size_t cap) {
  std::size_t n = 0;
  last_poll_us_ = now_us;
  if (!started_) {
    started_ = true;
    start_us_ = now_us;
    next_heartbeat_us_ = now_us;
  }
  // Silence: measured from the last accepted gate frame, or from our start if none came yet.
  const micros_t since = ever_heard_ ? last_heard_us_ : start_us_;
  if (!silent_ && now_us - since >= cfg_.silence_timeout_us) {
    silent_ = true;
    gc::saturating_increment(counters_.silences);
    push({LinkEvent::Kind::SilenceStarted, now_us, {}, false, 0, 0});
  }

  if (cfg_.send_heartbeat && (now_us >= next_heartbeat_us_ || heartbeat_now_) && n < cap) {
    if (heartbeat_now_) next_heartbeat_us_ = now_us;  // the 10 Hz grid restarts from here
    heartbeat_now_ = false;
    gc::OnboardHeartbeat hb;
    hb.phase = phase_;
    hb.flags = phase_flags_;
    hb.onboard_time_ms = static_cast<std::uint32_t>(static_cast<std::uint64_t>(now_us / 1000));
    out[n++] = tx_.make(hb);
    // Keep the 10 Hz grid; after a long stall (a suspended process) restart it from now.
    next_heartbeat_us_ += cfg_.heartbeat_period_us;
    if (next_heartbeat_us_ <= now_us) next_heartbeat_us_ = now_us + cfg_.heartbeat_period_us;
  }
  // Requests are stamped with the gate clock: none before the first GateTime, and no more in a
  // burst than the gate's lead allowance.
  while (!cmd_queue_.empty() && n < cap && request_ready(gc::MsgId::GateCommand, now_us)) {
    out[n++] = tx_.make(cmd_queue_.front(), gate_time_now(now_us));
    cmd_queue_.pop_front();
  }
  const bool param_ready = !param_is_set_ || request_ready(gc::MsgId::ParamSet, now_us);
  if (param_.state == ParamResult::State::Pending && n < cap && param_ready &&
      (param_send_now_ || now_us >= param_next_us_)) {
    if (param_sends_ > cfg_.param_retries) {
      param_.state = ParamResult::State::Failed;
      param_.error = LinkError::Timeout;
      gc::saturating_increment(counters_.param_timeouts);
    } else {
      if (param_sends_ > 0) gc::saturating_increment(counters_.param_resends);
      send_param_request(out, n, cap, now_us);
      ++param_sends_;
      param_send_now_ = false;
      param_next_us_ = now_us + cfg_.param_retry_us;
    }
  }
  counters_.tx_frames += static_cast<std::uint32_t>(n);
  return n;
}

micros_t GateLink::next_deadline_us() const {
  micros_t d = cfg_.send_heartbeat ? next_heartbeat_us_ : INT64_MAX;
  if (cfg_.send_heartbeat && heartbeat_now_) return 0;
  // Queued requests go as soon as the gate clock is known (a GateTime frame wakes the node) and
  // the lead allowance permits (one freshness tick later at most).
  const bool requests_waiting = !cmd_queue_.empty() || param_send_now_;
  if (requests_waiting && have_gate_time_) {
    d = std::min(d, last_poll_us_ + (micros_t{1} << gc::kFreshnessShift));
    if (!cmd_queue_.empty() && request_ready(gc::MsgId::GateCommand, last_poll_us_)) return 0;
    if (param_send_now_ && (!param_is_set_ || request_ready(gc::MsgId::ParamSet, last_poll_us_)))
      return 0;
  }
  if (param_.state == ParamResult::State::Pending) d = std::min(d, param_next_us_);
  if (!silent_)
    d = std::min(d, (ever_heard_ ? last_heard_us_ : start_us_) + cfg_.silence_timeout_us);
  return d;
}

}  // namespace airdock::gatelink

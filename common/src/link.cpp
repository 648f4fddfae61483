// SPDX-License-Identifier: MIT
#include "gatecan/link.hpp"

namespace airdock::gatecan {
namespace {

std::size_t slot_of(const MessageInfo* m) {
  return static_cast<std::size_t>(m - message_table());
}

// Payload range checks shared with decode<M>() (enum fields).
bool payload_ok(const CanFrame& f, Freshness fresh) {
  switch (static_cast<MsgId>(f.id)) {
    case MsgId::GateEvent:
      return decode<GateEvent>(f).has_value();
    case MsgId::GateCommand:
      return decode<GateCommand>(f, fresh).has_value();
    case MsgId::OnboardHeartbeat:
      return decode<OnboardHeartbeat>(f).has_value();
    case MsgId::ParamAck:
      return decode<ParamAck>(f).has_value();
    case MsgId::GateStatus:
      return decode<GateStatus>(f).has_value();
    case MsgId::GateCounters:
      return decode<GateCounters>(f).has_value();
    case MsgId::GateInfo:
      return decode<GateInfo>(f).has_value();
    default:
      return true;  // no enum fields
  }
}

}  // namespace

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::Accepted:
      return "accepted";
    case Verdict::UnknownId:
      return "unknown ID";
    case Verdict::WrongDlc:
      return "wrong DLC";
    case Verdict::BadVersion:
      return "unknown layout version";
    case Verdict::BadCrc:
      return "bad CRC";
    case Verdict::BadPayload:
      return "field out of range";
    case Verdict::RepeatedCounter:
      return "repeated";
    case Verdict::StaleCounter:
      return "stale";
    case Verdict::Count:
      break;
  }
  return "unknown verdict";
}

std::uint32_t RxCounters::wire(CounterIndex i) const {
  switch (i) {
    case CounterIndex::RxAccepted:
      return accepted;
    case CounterIndex::RxBadCrc:
      return bad_crc;
    case CounterIndex::RxWrongDlc:
      return wrong_dlc;
    case CounterIndex::RxUnknownId:
      return unknown_id;
    case CounterIndex::RxRepeatedCounter:
      return repeated_counter;
    case CounterIndex::RxStaleCounter:
      return stale_counter;
    case CounterIndex::RxBadVersion:
      return bad_version;
    case CounterIndex::RxLostFrames:
      return lost_frames;
    case CounterIndex::RxBadPayload:
      return bad_payload;
    default:
      return 0;
  }
}

Verdict Receiver::count(Verdict v) {
  switch (v) {
    case Verdict::Accepted:
      saturating_increment(counters_.accepted);
      break;
    case Verdict::UnknownId:
      saturating_increment(counters_.unknown_id);
      break;
    case Verdict::WrongDlc:
      saturating_increment(counters_.wrong_dlc);
      break;
    case Verdict::BadVersion:
      saturating_increment(counters_.bad_version);
      break;
    case Verdict::BadCrc:
      saturating_increment(counters_.bad_crc);
      break;
    case Verdict::BadPayload:
      saturating_increment(counters_.bad_payload);
      break;
    case Verdict::RepeatedCounter:
      saturating_increment(counters_.repeated_counter);
      break;
    case Verdict::StaleCounter:
      saturating_increment(counters_.stale_counter);
      break;
    case Verdict::Count:
      break;
  }
  return v;
}

void Receiver::reset_sequence() {
  for (auto& t : tracks_) t = Track{};
}

Verdict Receiver::accept(const CanFrame& frame, micros_t now_us) {
  const MessageInfo* m = find_message(frame.id);
  if (m == nullptr || m->direction != accepts_) return count(Verdict::UnknownId);
  if (frame.dlc != dlc_of(*m)) return count(Verdict::WrongDlc);
  if (frame_version(frame) != kLayoutVersion) return count(Verdict::BadVersion);
  const Freshness fresh = Freshness::at(static_cast<std::uint32_t>(now_us & 0xFFFFFFFF));
  if (auto c = check_frame(frame, fresh); !c) return count(Verdict::BadCrc);
  if (!payload_ok(frame, fresh)) return count(Verdict::BadPayload);

  Track& t = tracks_[slot_of(m)];
  if (m->request) return count(judge_request(t, frame, now_us));
  const std::uint8_t c = frame_counter(frame);
  const bool silent_long = t.valid && (now_us - t.last_us) > kResyncAfter_us;
  if (t.valid && !silent_long) {
    const auto delta = static_cast<std::uint8_t>((c - t.last_counter) & 0x0Fu);
    if (delta == 0) return count(Verdict::RepeatedCounter);
    if (delta > m->max_counter_delta) {
      if (++t.stale_run < kResyncAfterStale) return count(Verdict::StaleCounter);
      // The sender restarted its sequence: follow it (and do not count lost frames).
    } else {
      for (std::uint8_t i = 1; i < delta; ++i) saturating_increment(counters_.lost_frames);
    }
  }
  t.valid = true;
  t.last_counter = c;
  t.last_us = now_us;
  t.stale_run = 0;
  return count(Verdict::Accepted);
}

Verdict Receiver::judge_request(Track& t, const CanFrame& frame, micros_t now_us) {
  // The stamp's FV, placed on the gate's extended tick line (-128..+127 ticks from now).
  const std::int64_t now_tick = now_us >> kFreshnessShift;
  const auto d = static_cast<std::int8_t>(static_cast<std::uint8_t>(
      frame.data[kFreshnessByte] - static_cast<std::uint8_t>(now_tick & 0xFF)));
  if (d < -kFreshnessMaxAge || d > kFreshnessMaxLead) return Verdict::StaleCounter;
  const std::int64_t tick = now_tick + d;
  if (t.valid && tick == t.last_tick) return Verdict::RepeatedCounter;
  if (t.valid && tick < t.last_tick) return Verdict::StaleCounter;
  t.valid = true;
  t.last_tick = tick;
  t.last_counter = frame_counter(frame);
  t.last_us = now_us;
  return Verdict::Accepted;
}

std::uint16_t Sender::next_freshness(MsgId id, std::uint32_t gate_time_us) {
  const MessageInfo* m = find_message(static_cast<std::uint32_t>(id));
  if (m == nullptr) return 0;
  const std::size_t k = slot_of(m);
  std::uint16_t fv = freshness_at(gate_time_us);
  if (fv_sent_[k] && freshness_diff(static_cast<std::uint16_t>(last_fv_[k] + 1u), fv) > 0) {
    fv = static_cast<std::uint16_t>(last_fv_[k] + 1u);
  }
  last_fv_[k] = fv;
  fv_sent_[k] = true;
  return fv;
}

std::int32_t Sender::freshness_lead(MsgId id, std::uint32_t gate_time_us) const {
  const MessageInfo* m = find_message(static_cast<std::uint32_t>(id));
  if (m == nullptr) return 0;
  const std::size_t k = slot_of(m);
  if (!fv_sent_[k]) return 0;
  const std::int32_t lead =
      freshness_diff(static_cast<std::uint16_t>(last_fv_[k] + 1u), freshness_at(gate_time_us));
  return lead > 0 ? lead : 0;
}

void Sender::reset_freshness() {
  for (auto& s : fv_sent_) s = false;
}

std::uint8_t Sender::next_counter(MsgId id) {
  const MessageInfo* m = find_message(static_cast<std::uint32_t>(id));
  if (m == nullptr) return 0;
  std::uint8_t& c = counters_[slot_of(m)];
  const std::uint8_t now = c;
  c = static_cast<std::uint8_t>((c + 1u) & 0x0Fu);
  return now;
}

}  // namespace airdock::gatecan

// SPDX-License-Identifier: MIT
// The messages behind golden/gatecan_vectors.txt (test-only). Three sections:
//   frames()    good frames: each encodes to one "FRAME  TEXT" line;
//   rejected()  negative vectors: each frame with the verdict a fresh receiver gives it ("!"
//   lines); sequence()  frames judged in order by one gate-side receiver at the given gate clock,
//   with
//               replays, stale counters and reordering ("~" lines).
// Request frames are made against the gate clock kGateTimeUs ("@gate_time_us=" line).
#pragma once

#include <string>
#include <vector>

#include "gatecan/gatecan.hpp"

namespace airdock::gatecan::golden {

inline constexpr std::uint32_t kGateTimeUs = 123'456'789u;  // FV 7535 (0x1D6F)
inline std::uint16_t fv(int ticks_from_now = 0) {
  return static_cast<std::uint16_t>(freshness_at(kGateTimeUs) + ticks_from_now);
}

inline std::vector<CanFrame> frames() {
  std::vector<CanFrame> v;
  v.push_back(encode(GateCommand{Command::Arm, fv(), 0x12345678u}, 0));
  v.push_back(encode(GateCommand{Command::Release, fv(-3), release_code(0xCAFEF00Du)}, 1));
  v.push_back(encode(GateCommand{Command::Calibrate, fv(2), 500000u}, 15));
  v.push_back(encode(GateCommand{Command::ReopenEmpty, fv(1), 0x1338004Eu}, 2));
  v.push_back(encode(OnboardHeartbeat{MissionPhase::Approach, 0x03, 123456789u}, 7));
  v.push_back(encode(OnboardHeartbeat{MissionPhase::Ground, 0x00, 0xFFFFFFFFu}, 8));
  v.push_back(
      encode(ParamSet{static_cast<std::uint8_t>(ParamIndex::ContactThreshold_mN), fv(), 2500}, 2));
  v.push_back(encode(
      ParamSet{static_cast<std::uint8_t>(ParamIndex::CalOffset_counts), fv(-15), -123456}, 3));
  v.push_back(encode(ParamGet{static_cast<std::uint8_t>(ParamIndex::ServoRate_Hz), 11}, 4));
  v.push_back(encode(ParamAck{5, ParamStatus::Ok, 11, 333}, 5));
  v.push_back(encode(ParamAck{9, ParamStatus::NotWhileArmed, 3, 10000}, 6));
  v.push_back(encode(GateStatus{GateState::Armed, 0x0E, 0x00, 1234, 0}, 9));
  v.push_back(encode(GateStatus{GateState::Closed, 0x23, 0x10, -250, 120}, 10));
  // Protocol 2.1: CLOSED with the hanging load (flags bit 6) / closed empty (bit 7).
  v.push_back(encode(GateStatus{GateState::Closed, 0x43, 0x00, -1570, 120}, 11));
  v.push_back(encode(GateStatus{GateState::Closed, 0x83, 0x00, 12, 120}, 12));
  v.push_back(encode(GateTime{kGateTimeUs, 870}, 11));
  v.push_back(encode(GateTime{4294967000u, 65535}, 12));
  v.push_back(encode(GateCounters{CounterIndex::RxBadCrc, 42}, 12));
  v.push_back(encode(GateCounters{CounterIndex::LoopOverruns, 0xFFFFFFFFu}, 13));
  v.push_back(encode(GateInfo{InfoPage::Version, (1u << 16) | (2u << 8) | 3u, 0x20}, 14));
  v.push_back(encode(GateInfo{InfoPage::ConfigHash, 0xDEADBEEFu, 0}, 0));
  v.push_back(encode(GateEvent{Event::Contact, 0, 1000123u}, 1));
  v.push_back(encode(GateEvent{Event::Closed, 0, 84210u}, 2));
  v.push_back(encode(GateEvent{Event::CommandReject, static_cast<std::uint8_t>(Command::Arm),
                               static_cast<std::uint32_t>(RejectReason::HashMismatch)},
                     3));
  v.push_back(encode(
      GateEvent{Event::Fault, static_cast<std::uint8_t>(FaultBit::LoadCellTooSlow), 77u}, 4));
  v.push_back(
      encode(GateEvent{Event::CommandReject, static_cast<std::uint8_t>(Command::ReopenEmpty),
                       static_cast<std::uint32_t>(RejectReason::LoadSensed)},
             5));
  v.push_back(encode(BenchLoadCell{-8388608, 65535}, 5));
  v.push_back(encode(BenchLoadCell{421337, 17}, 6));
  return v;
}

struct Rejected {
  CanFrame frame;
  const char* why;  // for the reader of the vector file
};

// A good frame with one thing wrong, its CRC recomputed so only that thing is wrong.
inline CanFrame recrc(CanFrame f) {
  const MessageInfo* m = find_message(f.id);
  if (m != nullptr && m->request) {
    f.data[0] = frame_crc(f, m->data_id, reconstruct_freshness(f.data[kFreshnessByte], fv()));
  } else if (m != nullptr) {
    f.data[0] = frame_crc(f, m->data_id);
  }
  return f;
}
inline CanFrame with_byte(CanFrame f, int i, std::uint8_t v) {
  f.data[i] = v;
  return recrc(f);
}

inline std::vector<Rejected> rejected() {
  std::vector<Rejected> v;
  const CanFrame status = encode(GateStatus{GateState::Open, 0x04, 0, 0, 0}, 1);
  const CanFrame command = encode(GateCommand{Command::ManualClose, fv(), 0}, 2);
  CanFrame unknown = status;
  unknown.id = 0x102;
  v.push_back({unknown, "an ID that is not gatecan's"});
  CanFrame short_cmd = command;
  short_cmd.dlc = 7;
  v.push_back({short_cmd, "GateCommand with 7 bytes"});
  CanFrame long_counters = encode(GateCounters{CounterIndex::RxAccepted, 1}, 1);
  long_counters.dlc = 8;
  v.push_back({long_counters, "GateCounters with 8 bytes"});
  // Layout version 1 (before request freshness), its own CRC right: the 1.0 worked example.
  CanFrame v1 = {};
  parse_candump("0C0#3E10010178563412", v1);
  v.push_back({v1, "a layout-1 GateCommand"});
  v.push_back({with_byte(status, 1, static_cast<std::uint8_t>(0x30 | 1)), "layout version 3"});
  CanFrame flipped = status;
  flipped.data[5] ^= 0x01;
  v.push_back({flipped, "GateStatus, one payload bit flipped"});
  CanFrame copied = status;
  copied.id = static_cast<std::uint32_t>(MsgId::GateTime);
  v.push_back({copied, "GateStatus bytes under GateTime's ID (data ID differs)"});
  v.push_back({with_byte(status, 2, 7), "GateStatus state 7"});
  v.push_back({with_byte(command, 2, 0), "GateCommand command 0"});
  v.push_back({with_byte(command, 2, 11), "GateCommand command 11"});
  v.push_back({with_byte(encode(OnboardHeartbeat{MissionPhase::Observe, 0, 5}, 0), 2, 10),
               "OnboardHeartbeat phase 10"});
  v.push_back(
      {with_byte(encode(ParamAck{1, ParamStatus::Ok, 0, 2}, 0), 3, 0x05), "ParamAck status 5"});
  v.push_back({with_byte(encode(GateCounters{CounterIndex::RxAccepted, 1}, 0), 2, 16),
               "GateCounters index 16"});
  v.push_back({with_byte(encode(GateInfo{InfoPage::Version, 1, 0}, 0), 2, 6), "GateInfo page 6"});
  v.push_back({with_byte(encode(GateEvent{Event::Contact, 0, 1}, 0), 2, 0), "GateEvent event 0"});
  v.push_back({with_byte(encode(GateEvent{Event::Contact, 0, 1}, 0), 2, 11), "GateEvent event 11"});
  v.push_back({encode(GateCommand{Command::ManualClose, fv(-16), 0}, 3),
               "ManualClose stamped 16 ticks (262 ms) before the gate clock"});
  v.push_back({encode(GateCommand{Command::ManualClose, fv(7), 0}, 3),
               "ManualClose stamped 7 ticks (115 ms) ahead of the gate clock"});
  v.push_back({encode(GateCommand{Command::ManualClose, fv(-256), 0}, 3),
               "ManualClose made 4.2 s before: same low byte, other FV high byte"});
  v.push_back({encode(ParamSet{0, fv(-100), 2500}, 4), "ParamSet stamped 1.6 s old"});
  return v;
}

struct Step {
  std::uint32_t gate_time_us;  // the gate clock when the frame arrives
  CanFrame frame;
  Verdict verdict;
};

inline std::vector<Step> sequence() {
  const std::uint32_t t0 = kGateTimeUs;
  const std::uint32_t tick = 1u << kFreshnessShift;
  std::vector<Step> v;
  // A byte-identical replay of ManualClose: at once, after 1.5 s of silence, after 5 s.
  const CanFrame close = encode(GateCommand{Command::ManualClose, fv(), 0}, 0);
  v.push_back({t0, close, Verdict::Accepted});
  v.push_back({t0 + 1'000, close, Verdict::RepeatedCounter});
  v.push_back({t0 + 1'500'000, close, Verdict::StaleCounter});
  v.push_back({t0 + 5'000'000, close, Verdict::BadCrc});
  // Fresh commands later; then the older one of two sent in a burst arrives second (reordered);
  // an old frame sent three times is never followed (no resync on repetition).
  const std::uint32_t t1 = t0 + 6'000'000;
  const auto fv1 = freshness_at(t1);
  const CanFrame tare = encode(GateCommand{Command::Tare, fv1, 0}, 1);
  const CanFrame arm = encode(GateCommand{Command::Arm, static_cast<std::uint16_t>(fv1 + 1), 7}, 2);
  v.push_back({t1 + 2'000, arm, Verdict::Accepted});
  v.push_back({t1 + 2'500, tare, Verdict::StaleCounter});
  for (int i = 0; i < 3; ++i) v.push_back({t1 + 3'000 + 1'000u * i, tare, Verdict::StaleCounter});
  const CanFrame disarm =
      encode(GateCommand{Command::Disarm, static_cast<std::uint16_t>(fv1 + 2), 0}, 5);
  v.push_back({t1 + 2 * tick, disarm, Verdict::Accepted});
  // The heartbeat is judged by its alive counter (max delta 5): a duplicate, a jump of 7 (stale),
  // three stale frames in a row make the receiver follow the new sequence.
  auto hb = [](std::uint8_t counter) {
    return encode(OnboardHeartbeat{MissionPhase::Observe, 0, counter}, counter);
  };
  const std::uint32_t t2 = t1 + 1'000'000;
  v.push_back({t2, hb(3), Verdict::Accepted});
  v.push_back({t2 + 100'000, hb(4), Verdict::Accepted});
  v.push_back({t2 + 200'000, hb(4), Verdict::RepeatedCounter});
  v.push_back({t2 + 300'000, hb(11), Verdict::StaleCounter});
  v.push_back({t2 + 400'000, hb(12), Verdict::StaleCounter});
  v.push_back({t2 + 500'000, hb(13), Verdict::Accepted});  // third stale in a row: follows
  v.push_back({t2 + 600'000, hb(15), Verdict::Accepted});  // delta 2: one frame lost
  // 1 s after the last accepted heartbeat any counter is taken (the sender restarted).
  v.push_back({t2 + 1'700'000, hb(6), Verdict::Accepted});
  return v;
}

}  // namespace airdock::gatecan::golden

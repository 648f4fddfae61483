// SPDX-License-Identifier: MIT
// gatecan link layer: Sender (stamps alive counters) and Receiver (judges every incoming frame
// and counts each class of rejection). Both sides use these: the gate for O2G messages, the
// onboard side for G2O messages.
//
// Receiver verdicts, in the order they are checked:
//   UnknownId        the ID is not one of ours, or is ours but travels the other way
//   WrongDlc         the DLC is not the message's fixed DLC
//   BadVersion       layout version nibble != kLayoutVersion
//   BadCrc           CRC-8 over data ID (+ FV for request frames) + bytes 1.. mismatches
//   BadPayload       the payload decodes to an out-of-range field (enum)
//   RepeatedCounter  same alive counter as the last accepted frame of that ID (a duplicate);
//                    request frames: same FV as the last accepted request of that ID
//   StaleCounter     counter jumped by more than the message's max_counter_delta (old or
//                    replayed frame); kResyncAfterStale stale frames in a row re-synchronise,
//                    so a restarted sender recovers; so does kResyncAfter_us since the last
//                    accepted frame of that ID. Request frames: FV older than the last accepted
//                    request of that ID (replayed or reordered), more than kFreshnessMaxAge
//                    ticks behind the gate clock or more than kFreshnessMaxLead ahead; neither
//                    repetition nor silence ever re-synchronises them
//   Accepted         delta 1, or delta 2..max (then the lost frames are counted); request
//                    frames: FV newer than the last accepted and inside the window
// The first frame of an ID (or after resync) is accepted with any counter (a request frame only
// inside the window). For request frames (the gate is their only receiver) now_us must be the
// gate's own clock (extended, the low 32 bits are the wire gate_time_us); their alive counter is
// carried and covered by the CRC but not judged.
// Cost: O(1) plus one CRC; no heap; not thread-safe (one owner, e.g. the CAN RX task).
#pragma once

#include <cstdint>

#include "airdock/time.hpp"
#include "gatecan/messages.hpp"

namespace airdock::gatecan {

enum class Verdict : std::uint8_t {
  Accepted = 0,
  UnknownId,
  WrongDlc,
  BadVersion,
  BadCrc,
  BadPayload,
  RepeatedCounter,
  StaleCounter,
  Count
};
const char* to_string(Verdict v);

struct RxCounters {
  std::uint32_t accepted = 0;
  std::uint32_t unknown_id = 0;
  std::uint32_t wrong_dlc = 0;
  std::uint32_t bad_version = 0;
  std::uint32_t bad_crc = 0;
  std::uint32_t bad_payload = 0;
  std::uint32_t repeated_counter = 0;
  std::uint32_t stale_counter = 0;
  std::uint32_t lost_frames = 0;  // sum of counter gaps over accepted frames
  // Value of a wire counter (CounterIndex::Rx*); 0 for non-Rx indices.
  std::uint32_t wire(CounterIndex i) const;
};

inline constexpr std::uint8_t kResyncAfterStale = 3;
inline constexpr micros_t kResyncAfter_us = 1'000'000;

class Receiver {
 public:
  // `accepts`: the direction of the frames this side receives.
  explicit Receiver(Direction accepts) : accepts_(accepts) {}

  // Judges one frame received at now_us; counts it. Only Accepted frames may be acted on.
  Verdict accept(const CanFrame& frame, micros_t now_us);

  const RxCounters& counters() const { return counters_; }
  // Forget counter history (e.g. when the peer is known to have rebooted).
  void reset_sequence();

 private:
  struct Track {
    micros_t last_us = 0;
    std::int64_t last_tick = 0;  // request frames: the accepted FV, extended (ticks)
    std::uint8_t last_counter = 0;
    std::uint8_t stale_run = 0;
    bool valid = false;
  };
  Verdict count(Verdict v);
  Verdict judge_request(Track& t, const CanFrame& frame, micros_t now_us);
  Direction accepts_;
  Track tracks_[kMessageCount] = {};
  RxCounters counters_{};
};

// Stamps alive counters and, on request frames, the freshness value: the gate clock as the
// sender knows it (gate_time_us: the last GateTime plus the time since), strictly increasing
// per ID (one tick more than the previous request when the clock has not moved on).
class Sender {
 public:
  // Next alive counter for this message ID (0..15, then wraps), one sequence per ID.
  std::uint8_t next_counter(MsgId id);
  template <typename M>
  CanFrame make(const M& m) {
    static_assert(!IdOf<M>::request, "a request frame needs the gate clock: make(m, gate_time_us)");
    return encode(m, next_counter(IdOf<M>::value));
  }
  template <typename M>
  CanFrame make(M m, std::uint32_t gate_time_us) {
    static_assert(IdOf<M>::request, "only request frames carry a freshness value");
    m.freshness = next_freshness(IdOf<M>::value, gate_time_us);
    return encode(m, next_counter(IdOf<M>::value));
  }
  // The FV the next request of this ID gets, and records it as sent.
  std::uint16_t next_freshness(MsgId id, std::uint32_t gate_time_us);
  // Ticks by which the next request of this ID would lead gate_time_us; above kFreshnessMaxLead
  // the gate would refuse it, so the caller waits (GateLink does).
  std::int32_t freshness_lead(MsgId id, std::uint32_t gate_time_us) const;
  // The gate rebooted (its clock restarted): forget the FVs sent.
  void reset_freshness();

 private:
  std::uint8_t counters_[kMessageCount] = {};
  std::uint16_t last_fv_[kMessageCount] = {};
  bool fv_sent_[kMessageCount] = {};
};

// Saturating increment for the wire counters (never wraps to 0).
inline void saturating_increment(std::uint32_t& c) {
  if (c != 0xFFFFFFFFu) ++c;
}

}  // namespace airdock::gatecan

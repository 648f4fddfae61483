// SPDX-License-Identifier: MIT
// gatecan link layer: Sender (stamps alive counters) and Receiver (judges every incoming frame
// and counts each class of rejection). Both sides use these: the gate for O2G messages, the
// onboard side for G2O messages.
//
// Receiver verdicts, in the order they are checked:
//   UnknownId        the ID is not one of ours, or is ours but travels the other way
//   WrongDlc         the DLC is not the message's fixed DLC
//   BadVersion       layout version nibble != kLayoutVersion
//   BadCrc           CRC-8 over data ID + bytes 1.. mismatches
//   BadPayload       the payload decodes to an out-of-range field (enum)
//   RepeatedCounter  same alive counter as the last accepted frame of that ID (a duplicate)
//   StaleCounter     counter jumped by more than the message's max_counter_delta (old or
//                    replayed frame); kResyncAfterStale stale frames in a row re-synchronise,
//                    so a restarted sender recovers; so does kResyncAfter_us of silence
//   Accepted         delta 1, or delta 2..max (then the lost frames are counted)
// The first frame of an ID (or after resync) is accepted with any counter.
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
    std::uint8_t last_counter = 0;
    std::uint8_t stale_run = 0;
    bool valid = false;
  };
  Verdict count(Verdict v);
  Direction accepts_;
  Track tracks_[kMessageCount] = {};
  RxCounters counters_{};
};

class Sender {
 public:
  // Next alive counter for this message ID (0..15, then wraps), one sequence per ID.
  std::uint8_t next_counter(MsgId id);
  template <typename M>
  CanFrame make(const M& m) {
    return encode(m, next_counter(IdOf<M>::value));
  }

 private:
  std::uint8_t counters_[kMessageCount] = {};
};

// Saturating increment for the wire counters (never wraps to 0).
inline void saturating_increment(std::uint32_t& c) {
  if (c != 0xFFFFFFFFu) ++c;
}

}  // namespace airdock::gatecan

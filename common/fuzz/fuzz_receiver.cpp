// SPDX-License-Identifier: MIT
// libFuzzer harness: gatecan's Receiver state machine (both directions) on arbitrary frame
// sequences with arbitrary time steps, including clock steps backwards.
// Input: records of 12 bytes: [dt lo, dt hi, flags, id lo, id hi, dlc, data 0..5]; bytes 6..7
// of the frame come from the previous record (so counters and CRCs can line up). flags bit 0:
// re-protect the frame with a valid CRC/version (so the counter logic is reached), bits 4..7:
// the alive counter to stamp; bit 1: time step backwards; bit 2: reset_sequence() first.
// Properties (abort = finding): every frame gets exactly one verdict counted; an Accepted frame
// passes check_frame; counters never decrease.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "gatecan/gatecan.hpp"

namespace gc = airdock::gatecan;

namespace {

std::uint64_t total(const gc::RxCounters& c) {
  return std::uint64_t{c.accepted} + c.unknown_id + c.wrong_dlc + c.bad_version + c.bad_crc +
         c.bad_payload + c.repeated_counter + c.stale_counter;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gc::Receiver rx[2] = {gc::Receiver(gc::Direction::GateToOnboard),
                        gc::Receiver(gc::Direction::OnboardToGate)};
  airdock::micros_t now = 0;
  gc::CanFrame f;
  std::uint64_t fed = 0;
  gc::RxCounters before[2];
  for (std::size_t off = 0; off + 12 <= size; off += 12) {
    const std::uint8_t* r = data + off;
    const auto dt = static_cast<airdock::micros_t>(r[0] | (r[1] << 8)) * 64;  // up to ~4.2 s
    const std::uint8_t flags = r[2];
    now += (flags & 2u) ? -dt : dt;
    f.id = static_cast<std::uint32_t>(r[3] | (r[4] << 8)) & 0x7FFu;
    f.dlc = static_cast<std::uint8_t>(r[5] % 9);
    std::memcpy(f.data, r + 6, 6);
    if (flags & 1u) {
      if (const gc::MessageInfo* m = gc::find_message(f.id)) {
        f.dlc = gc::dlc_of(*m);
        if (m->request) {  // stamped with the receiver's clock, give or take the input's byte
          gc::protect(f, m->data_id, static_cast<std::uint8_t>(flags >> 4),
                      static_cast<std::uint16_t>(gc::freshness_at(static_cast<std::uint32_t>(now)) +
                                                 static_cast<std::int8_t>(r[7])));
        } else {
          gc::protect(f, m->data_id, static_cast<std::uint8_t>(flags >> 4));
        }
      }
    }
    for (auto& x : rx) {
      if (flags & 4u) x.reset_sequence();
    }
    for (int i = 0; i < 2; ++i) {
      before[i] = rx[i].counters();
      const gc::Verdict v = rx[i].accept(f, now);
      if (total(rx[i].counters()) != total(before[i]) + 1) std::abort();
      const auto fresh = gc::Freshness::at(static_cast<std::uint32_t>(now));
      if (v == gc::Verdict::Accepted && !gc::check_frame(f, fresh).has_value()) std::abort();
      if (rx[i].counters().lost_frames < before[i].lost_frames) std::abort();
      (void)gc::to_string(v);
    }
    ++fed;
  }
  for (const auto& x : rx) {
    if (total(x.counters()) != fed) std::abort();
  }
  return 0;
}

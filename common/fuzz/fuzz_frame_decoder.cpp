// SPDX-License-Identifier: MIT
// libFuzzer harness: gatecan's frame decoder on arbitrary frames and text.
// Input layout: [id lo, id hi, dlc, data 0..7] then the rest as candump text. Every decode path
// runs on the frame: check_frame, decode<M> of every message, to_text, read_signal of every
// signal, format_candump -> parse_candump round trip; parse_candump on the raw text.
// Properties checked (abort = finding): a frame decode accepts re-encodes to the same bytes,
// and the candump text of a frame parses back to the same frame.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "gatecan/gatecan.hpp"

namespace gc = airdock::gatecan;

namespace {

template <typename M>
void roundtrip(const gc::CanFrame& f, gc::Freshness fresh) {
  auto m = gc::decode<M>(f, fresh);
  if (!m) return;
  const gc::CanFrame g = gc::encode(*m, gc::frame_counter(f));
  if (g.id != f.id || g.dlc != f.dlc || std::memcmp(g.data, f.data, f.dlc) != 0) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 3) return 0;
  gc::CanFrame f;
  f.id = static_cast<std::uint32_t>(data[0] | (data[1] << 8)) & 0x7FFu;
  f.dlc = static_cast<std::uint8_t>(data[2] % 9);
  const std::size_t n = size - 3 < 8 ? size - 3 : 8;
  std::memcpy(f.data, data + 3, n);

  (void)gc::check_frame(f);
  // Request frames against a gate clock taken from the input too (any FV).
  const gc::Freshness fresh{true, static_cast<std::uint16_t>(data[0] | (data[2] << 8))};
  (void)gc::check_frame(f, fresh);
  roundtrip<gc::GateCommand>(f, fresh);
  roundtrip<gc::OnboardHeartbeat>(f, fresh);
  roundtrip<gc::ParamSet>(f, fresh);
  roundtrip<gc::ParamGet>(f, fresh);
  roundtrip<gc::ParamAck>(f, fresh);
  roundtrip<gc::GateStatus>(f, fresh);
  roundtrip<gc::GateTime>(f, fresh);
  roundtrip<gc::GateCounters>(f, fresh);
  roundtrip<gc::GateInfo>(f, fresh);
  roundtrip<gc::GateEvent>(f, fresh);
  roundtrip<gc::BenchLoadCell>(f, fresh);

  char text[256];
  (void)gc::to_text(f, text, sizeof text);
  (void)gc::to_text(f, text, 7);  // truncation path
  (void)gc::to_text(f, text, sizeof text, fresh);
  if (const gc::MessageInfo* m = gc::find_message(f.id)) {
    for (std::uint8_t i = 0; i < m->signal_count; ++i) (void)gc::read_signal(f, m->signals[i]);
  }
  char dump[64];
  if (gc::format_candump(f, dump, sizeof dump) > 0) {
    gc::CanFrame back;
    if (!gc::parse_candump(dump, back)) std::abort();
    if (back.id != f.id || back.dlc != f.dlc || std::memcmp(back.data, f.data, f.dlc) != 0)
      std::abort();
  }

  // The tail as candump text (NUL-terminated copy: parse_candump takes a C string).
  if (size > 11) {
    char line[128];
    const std::size_t len = size - 11 < sizeof line - 1 ? size - 11 : sizeof line - 1;
    std::memcpy(line, data + 11, len);
    line[len] = '\0';
    gc::CanFrame parsed;
    if (gc::parse_candump(line, parsed) && parsed.dlc > 8) std::abort();
  }
  return 0;
}

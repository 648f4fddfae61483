// SPDX-License-Identifier: MIT
// gatecan_dbc: prints the DBC description of the gatecan protocol, generated from the signal
// tables of messages.hpp, for standard CAN tools (cantools, SavvyCAN, Vector tools).
// Usage: gatecan_dbc > common/gatecan.dbc   (a test checks the committed file is up to date)
#include <cmath>
#include <cstdio>

#include "gatecan/gatecan.hpp"

using namespace airdock::gatecan;

namespace {
const char* node_of(Direction d, bool sender) {
  const bool gate_sends = d == Direction::GateToOnboard;
  return (gate_sends == sender) ? "GATE" : "ONBOARD";
}
void print_range(const Signal& s) {
  double lo = 0;
  double hi = 0;
  if (s.is_signed) {
    lo = -std::ldexp(1.0, s.bits - 1) * s.scale;
    hi = (std::ldexp(1.0, s.bits - 1) - 1) * s.scale;
  } else {
    hi = (std::ldexp(1.0, s.bits) - 1) * s.scale;
  }
  std::printf("[%.10g|%.10g]", lo, hi);
}
}  // namespace

int main() {
  std::printf("VERSION \"gatecan %u.%u layout %u\"\n\n", kProtocolMajor, kProtocolMinor,
              kLayoutVersion);
  std::printf("NS_ :\n\nBS_:\n\nBU_: GATE ONBOARD\n\n");
  const MessageInfo* t = message_table();
  for (std::size_t i = 0; i < kMessageCount; ++i) {
    const MessageInfo& m = t[i];
    const char* rx = node_of(m.direction, false);
    std::printf("BO_ %u %s: %u %s\n", static_cast<unsigned>(m.id), m.name, dlc_of(m),
                node_of(m.direction, true));
    std::printf(" SG_ e2e_crc : 0|8@1+ (1,0) [0|255] \"\" %s\n", rx);
    std::printf(" SG_ e2e_counter : 8|4@1+ (1,0) [0|15] \"\" %s\n", rx);
    std::printf(" SG_ e2e_layout_version : 12|4@1+ (1,0) [0|15] \"\" %s\n", rx);
    for (std::uint8_t k = 0; k < m.signal_count; ++k) {
      const Signal& s = m.signals[k];
      std::printf(" SG_ %s : %u|%u@1%c (%.10g,0) ", s.name, s.start_byte * 8u + s.start_bit, s.bits,
                  s.is_signed ? '-' : '+', s.scale);
      print_range(s);
      std::printf(" \"%s\" %s\n", s.unit, rx);
    }
    std::printf("\n");
  }
  for (std::size_t i = 0; i < kMessageCount; ++i) {
    const MessageInfo& m = t[i];
    std::printf(
        "CM_ BO_ %u \"data_id 0x%04X, period %u ms (0: on event), max counter delta %u\";\n",
        static_cast<unsigned>(m.id), m.data_id, m.period_ms, m.max_counter_delta);
  }
  return 0;
}

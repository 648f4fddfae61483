// SPDX-License-Identifier: MIT
// gatecan_dbc: prints the DBC description of the gatecan protocol, generated from the signal
// tables of messages.hpp, for standard CAN tools (cantools, SavvyCAN, Vector tools).
// Usage: gatecan_dbc > common/gatecan.dbc   (a test checks the committed file is up to date)
// Numbers are plain decimals (0.000001, never 1e-06: some DBC parsers drop a signal written in
// exponent form), and every enumeration has its VAL_ table (names from messages.hpp; the
// parameter index from params.hpp's table). The interop test (label interop) reads this file
// with an independent npm DBC parser and compares its decodes with ours.
#include <cmath>
#include <cstdio>
#include <cstring>

#include "gatecan/gatecan.hpp"

using namespace airdock::gatecan;

namespace {
const char* node_of(Direction d, bool sender) {
  const bool gate_sends = d == Direction::GateToOnboard;
  return (gate_sends == sender) ? "GATE" : "ONBOARD";
}
// A plain decimal: at most 9 decimals (the smallest scale is 1e-6), no exponent, no trailing
// zeros ("0.000001", "4294.967295", "-327.68", "1").
void print_decimal(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9f", v);
  char* end = buf + std::strlen(buf) - 1;
  while (end > buf && *end == '0') *end-- = '\0';
  if (*end == '.') *end = '\0';
  std::fputs(std::strcmp(buf, "-0") == 0 ? "0" : buf, stdout);
}

bool is_param_index(const MessageInfo& m, const Signal& s) {
  return std::strcmp(s.name, "index") == 0 &&
         (m.id == MsgId::ParamSet || m.id == MsgId::ParamGet || m.id == MsgId::ParamAck);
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
  std::printf("[");
  print_decimal(lo);
  std::printf("|");
  print_decimal(hi);
  std::printf("]");
}
// A parameter unit in ASCII (DBC files are not UTF-8).
void print_ascii_unit(const char* u) {
  for (; *u != '\0'; ++u) {
    const auto c = static_cast<unsigned char>(*u);
    if (c == 0xC2 && static_cast<unsigned char>(u[1]) == 0xB5) {  // U+00B5 micro
      std::printf("u");
      ++u;
    } else if (c == 0xC2 && static_cast<unsigned char>(u[1]) == 0xB0) {  // U+00B0 degree
      std::printf("deg");
      ++u;
    } else if (c < 0x80 && c != '"') {
      std::printf("%c", c);
    }
  }
}
// The parameter table (gatecan/params.hpp, the one source of the defaults) as the comment of
// the parameter index signal of ParamSet, ParamGet and ParamAck.
void print_param_comment(MsgId id) {
  std::printf("CM_ SG_ %u index \"gatecan parameter: ", static_cast<unsigned>(id));
  for (std::size_t i = 0; i < kParamCount; ++i) {
    const ParamDef& p = kParamDefs[i];
    std::printf("%s%zu %s (", i == 0 ? "" : "; ", i, p.name);
    print_ascii_unit(p.unit);
    std::printf(", %d..%d, default %d)", static_cast<int>(p.min), static_cast<int>(p.max),
                static_cast<int>(p.default_value));
  }
  std::printf("\";\n");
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
      std::printf(" SG_ %s : %u|%u@1%c (", s.name, s.start_byte * 8u + s.start_bit, s.bits,
                  s.is_signed ? '-' : '+');
      print_decimal(s.scale);
      std::printf(",0) ");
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
  for (MsgId id : {MsgId::ParamSet, MsgId::ParamGet, MsgId::ParamAck}) print_param_comment(id);
  for (std::size_t i = 0; i < kMessageCount; ++i) {
    const MessageInfo& m = t[i];
    for (std::uint8_t k = 0; k < m.signal_count; ++k) {
      const Signal& s = m.signals[k];
      if (s.values != nullptr) {
        std::printf("VAL_ %u %s", static_cast<unsigned>(m.id), s.name);
        for (std::uint8_t v = 0; v < s.values->count; ++v)
          std::printf(" %u \"%s\"", s.values->names[v].value, s.values->names[v].name);
        std::printf(" ;\n");
      } else if (is_param_index(m, s)) {
        std::printf("VAL_ %u %s", static_cast<unsigned>(m.id), s.name);
        for (std::size_t v = 0; v < kParamCount; ++v)
          std::printf(" %u \"%s\"", static_cast<unsigned>(v), param_table()[v].name);
        std::printf(" ;\n");
      }
    }
  }
  return 0;
}

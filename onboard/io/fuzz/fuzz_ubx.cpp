// SPDX-License-Identifier: MIT
// libFuzzer harness: UBX frame decoder, stream parser and the NAV decoders. Property: a decoded
// message re-encodes to a frame that decodes to the same message (encode is idempotent).
#include <cstddef>
#include <cstdint>

#include "airdock/io/ubx.hpp"

using namespace airdock::io::ubx;

namespace {

template <typename T, typename D>
void round_trip(const Frame& f, D decoder) {
  auto m = decoder(f);
  if (!m) return;
  const auto bytes = encode(*m);
  auto g = decode_frame(bytes);
  if (!g) __builtin_trap();
  auto m2 = decoder(*g);
  if (!m2 || encode(*m2) != bytes) __builtin_trap();
}

void check(const Frame& f) {
  round_trip<NavPvt>(f, decode_nav_pvt);
  round_trip<NavHpposllh>(f, decode_nav_hpposllh);
  round_trip<NavRelposned>(f, decode_nav_relposned);
  if (auto p = decode_nav_pvt(f)) {
    GnssFix fix = to_fix(*p);
    if (auto h = decode_nav_hpposllh(f)) refine(fix, *h);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (auto r = decode_frame({data, size})) check(*r);
  UbxParser p;
  const std::size_t chunk = size ? (data[0] % 64) + 1 : 1;
  for (std::size_t i = 0; i < size; i += chunk) {
    p.feed({data + i, size - i < chunk ? size - i : chunk});
    while (auto e = p.next())
      if (e->has_value()) check(e->value());
  }
  return 0;
}

// SPDX-License-Identifier: MIT
// libFuzzer harness: MAVLink frame decoder, stream parser and every message decoder.
// Besides "no crash, leak or UB", it checks one property: a frame that decodes re-encodes to the
// same (zero-filled) payload, i.e. pack/unpack lose no byte of any message we speak.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "airdock/io/mavlink_frame.hpp"
#include "airdock/io/mavlink_messages.hpp"

using namespace airdock::io::mavlink;

namespace {

template <typename T>
void round_trip(const Frame& f) {
  auto m = decode<T>(f);
  if (!m) __builtin_trap();
  std::uint8_t out[kMaxFrameLen];
  const std::size_t n = encode(*m, FrameHeader{f.seq, f.sysid, f.compid}, out);
  if (n == 0) __builtin_trap();
  auto g = decode_frame({out, n});
  if (!g || std::memcmp(g->payload.data(), f.payload.data(), T::kMaxLen) != 0) __builtin_trap();
}

void check(const Frame& f) {
  switch (f.msgid) {
    case Heartbeat::kId:
      return round_trip<Heartbeat>(f);
    case ScaledImu::kId:
      return round_trip<ScaledImu>(f);
    case Attitude::kId:
      return round_trip<Attitude>(f);
    case AttitudeQuaternion::kId:
      return round_trip<AttitudeQuaternion>(f);
    case LocalPositionNed::kId:
      return round_trip<LocalPositionNed>(f);
    case CommandLong::kId:
      return round_trip<CommandLong>(f);
    case CommandAck::kId:
      return round_trip<CommandAck>(f);
    case SetAttitudeTarget::kId:
      return round_trip<SetAttitudeTarget>(f);
    case AttitudeTarget::kId:
      return round_trip<AttitudeTarget>(f);
    case HighresImu::kId:
      return round_trip<HighresImu>(f);
    case Timesync::kId:
      return round_trip<Timesync>(f);
    case Statustext::kId:
      return round_trip<Statustext>(f);
    default:
      __builtin_trap();  // decode_frame accepted an id it does not know
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto r = decode_frame({data, size});
  if (r) check(*r);
  // The same bytes as a stream, in chunks whose size the first byte chooses.
  FrameParser p;
  const std::size_t chunk = size ? (data[0] % 64) + 1 : 1;
  std::uint64_t ok = 0;
  for (std::size_t i = 0; i < size; i += chunk) {
    p.feed({data + i, size - i < chunk ? size - i : chunk});
    while (auto e = p.next()) {
      if (e->has_value()) {
        check(e->value());
        ++ok;
      }
    }
  }
  if (ok != p.stats().frames_ok) __builtin_trap();
  return 0;
}

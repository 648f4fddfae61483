// SPDX-License-Identifier: MIT
// pack()/unpack() are the header's templates over each message's wire() list (its length is
// static_asserted against kMaxLen in mavlink_frame.cpp's message table); the STATUSTEXT helpers.
#include "airdock/io/mavlink_messages.hpp"

#include <algorithm>

namespace airdock::io::mavlink {

Statustext Statustext::make(std::uint8_t sev, std::string_view s) {
  Statustext m;
  m.severity = sev;
  std::copy_n(s.begin(), std::min<std::size_t>(s.size(), m.text.size()), m.text.begin());
  return m;
}
NamedValueFloat NamedValueFloat::make(std::string_view n, float v, std::uint32_t time_boot_ms) {
  NamedValueFloat m;
  m.time_boot_ms = time_boot_ms;
  m.value = v;
  std::copy_n(n.begin(), std::min<std::size_t>(n.size(), m.name.size()), m.name.begin());
  return m;
}
DebugVect DebugVect::make(std::string_view n, float x, float y, float z, std::uint64_t time_usec) {
  DebugVect m;
  m.time_usec = time_usec;
  m.x = x;
  m.y = y;
  m.z = z;
  std::copy_n(n.begin(), std::min<std::size_t>(n.size(), m.name.size()), m.name.begin());
  return m;
}
std::string_view Statustext::view() const {
  const auto end = std::find(text.begin(), text.end(), '\0');
  return {text.data(), static_cast<std::size_t>(end - text.begin())};
}

}  // namespace airdock::io::mavlink

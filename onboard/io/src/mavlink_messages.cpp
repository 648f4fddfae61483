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
std::string_view Statustext::view() const {
  const auto end = std::find(text.begin(), text.end(), '\0');
  return {text.data(), static_cast<std::size_t>(end - text.begin())};
}

}  // namespace airdock::io::mavlink

// SPDX-License-Identifier: MIT
#include "airdock/app/gate_glue.hpp"

#include "airdock/le_bytes.hpp"

namespace airdock::app {

void encode_can_frames(std::span<const gatecan::CanFrame> frames, std::vector<std::uint8_t>& out) {
  for (const auto& f : frames) {
    le::put(out, f.id, 4);
    out.push_back(f.dlc);
    out.insert(out.end(), f.data, f.data + 8);
  }
}

std::size_t decode_can_frames(std::span<const std::uint8_t> in,
                              std::vector<gatecan::CanFrame>& out) {
  std::size_t bad = 0;
  std::size_t i = 0;
  for (; i + kCanRecordLen <= in.size(); i += kCanRecordLen) {
    gatecan::CanFrame f;
    f.id = static_cast<std::uint32_t>(le::get(in, i, 4));
    f.dlc = in[i + 4];
    if (f.dlc > 8) {
      ++bad;
      continue;
    }
    for (int k = 0; k < 8; ++k) f.data[k] = in[i + 5 + static_cast<std::size_t>(k)];
    out.push_back(f);
  }
  if (i != in.size()) ++bad;
  return bad;
}

}  // namespace airdock::app

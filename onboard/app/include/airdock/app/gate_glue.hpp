// SPDX-License-Identifier: MIT
// The onboard program's gate glue is gatelink::StackGlue (gatelink/stack_glue.hpp: frames in,
// core::GateInput out, the stack's gate requests and the preflight configuration), shared with
// the bench's gate loop. This header adds the frame record encoding of the raw log:
// 13 bytes per frame, id (u32 LE) | dlc | 8 data bytes.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "gatecan/e2e.hpp"
#include "gatelink/stack_glue.hpp"

namespace airdock::app {

using GateHardware = gatelink::GateHardware;
using GateGlue = gatelink::StackGlue;

constexpr std::size_t kCanRecordLen = 13;
void encode_can_frames(std::span<const gatecan::CanFrame> frames, std::vector<std::uint8_t>& out);
// Decodes whole 13-byte frames; a trailing partial frame or a DLC above 8 is ignored (counted).
std::size_t decode_can_frames(std::span<const std::uint8_t> in,
                              std::vector<gatecan::CanFrame>& out);

}  // namespace airdock::app

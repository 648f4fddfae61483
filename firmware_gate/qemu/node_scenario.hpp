// SPDX-License-Identifier: MIT
// A GateNode scenario for the Cortex-M4 image: the node over an in-RAM HAL (QEMU has no bxCAN,
// so frames are handed over in memory) through boot, parameter writes, ARM, a contact, CLOSED,
// a burst of 8 frames in one iteration (the receive limit) and the periodic frames. The
// hooks bracket every GateNode::iterate() so the image can count its instructions.
#pragma once

#include <cstdint>

namespace airdock::gate::qemu {

struct NodeScenarioResult {
  bool passed = false;
  const char* failure = "";
  std::uint32_t iterations = 0;
};

NodeScenarioResult run_node_scenario(void (*before)(), void (*after)());

}  // namespace airdock::gate::qemu

// SPDX-License-Identifier: MIT
// libFuzzer harness: dock_onboard's YAML configuration loader (onboard/app/src/config.cpp). Any
// text must give a configuration or a ConfigError with a message, never an exception, crash,
// leak or UB report; a configuration it accepts must satisfy the invariants it promises.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "airdock/app/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto c = airdock::app::parse_config(text);
  if (!c) {
    if (c.error().message.empty()) __builtin_trap();
    return 0;
  }
  const auto& a = c->stack.attitude;
  if (!(a.thrust_min < a.hover_thrust && a.hover_thrust < a.thrust_max)) __builtin_trap();
  if (!(c->loop_rate_hz >= 10 && c->loop_rate_hz <= 500)) __builtin_trap();
  if (c->stack.mission.observe_max_us <= c->stack.mission.observe_min_us) __builtin_trap();
  if (c->dev_autopilot.empty()) __builtin_trap();
  return 0;
}

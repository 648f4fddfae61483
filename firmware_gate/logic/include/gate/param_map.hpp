// SPDX-License-Identifier: MIT
// How a gatecan parameter (common/'s table, gatecan/params.hpp) becomes a gate::Config value:
// unit conversions and the values derived from a parameter. GateNode's config_from_params()
// and the in-class defaults of gate::Config / ForceFilterConfig both go through these, on
// gatecan::param_default(), so a default-constructed Config is the configuration that flies
// with the default parameters (gate_logic_test checks it field by field). Pure constexpr.
#pragma once

#include <cstdint>

#include "gatecan/params.hpp"

namespace airdock::gate::param_map {

using gatecan::param_default;
using gatecan::ParamIndex;

constexpr float threshold_n(std::int32_t mN) {
  return static_cast<float>(mN) / 1000.0f;  // exact for whole newtons
}
// Terminal-rise threshold: at most half the contact threshold, at least a quarter (1.5 and
// 0.75 N with the default 3 N), by the measured vibration in between (docs/gate.md).
constexpr float terminal_threshold_max_n(float threshold) {
  return 0.5f * threshold;
}
constexpr float terminal_threshold_min_n(float threshold) {
  return 0.25f * threshold;
}
// The filter's only tunable corner is the manoeuvre-load baseline: tau = 1 / (2 pi f_c).
constexpr float baseline_tau_s(std::int32_t cutoff_dHz) {
  return 1.0f / (6.2831853f * (static_cast<float>(cutoff_dHz) * 0.1f));
}
constexpr std::uint16_t servo_period_us(std::int32_t rate_hz) {
  return static_cast<std::uint16_t>((1'000'000 + rate_hz / 2) / rate_hz);
}
constexpr float travel_deg(std::int32_t cdeg) {
  return static_cast<float>(cdeg) * 0.01f;
}
constexpr float scale_n_per_count(std::int32_t nN_per_count) {
  return static_cast<float>(nN_per_count) * 1.0e-9f;
}

constexpr float kDefaultThresholdN = threshold_n(param_default(ParamIndex::ContactThreshold_mN));

}  // namespace airdock::gate::param_map

// SPDX-License-Identifier: MIT
#include "gatecan/params.hpp"

#include "gatecan/messages.hpp"

namespace airdock::gatecan {
namespace {

// Defaults: the reference gate of DESIGN §5 (HX711 at 80 Hz, 50 Hz analog servo, 60 deg travel
// at 0.08 s/60 deg, 3 N contact threshold ~ 5x the 0.6 N hover vibration of the gate tests,
// baseline corner 1.6 Hz).
constexpr ParamDef kParams[kParamCount] = {
    {ParamIndex::ContactThreshold_mN, "contact_threshold_mN", 100, 100'000, 3'000},
    {ParamIndex::DebounceSamples, "debounce_samples", 1, 50, 2},
    {ParamIndex::FilterCutoff_dHz, "filter_cutoff_dHz", 1, 5'000, 16},
    {ParamIndex::ServoOpenPulse_us, "servo_open_pulse_us", 500, 2'500, 1'000},
    {ParamIndex::ServoClosedPulse_us, "servo_closed_pulse_us", 500, 2'500, 2'000},
    {ParamIndex::ServoRate_Hz, "servo_rate_Hz", 50, 400, 50},
    {ParamIndex::TravelAngle_cdeg, "travel_angle_cdeg", 1'000, 18'000, 6'000},
    {ParamIndex::TravelTime_us, "travel_time_us", 1'000, 1'000'000, 80'000},
    {ParamIndex::HeartbeatTimeout_ms, "heartbeat_timeout_ms", 100, 10'000, 500},
    {ParamIndex::CalScale_nN_per_count, "cal_scale_nN_per_count", 1, 2'000'000'000, 10'000},
    {ParamIndex::CalOffset_counts, "cal_offset_counts", -8'388'608, 8'388'607, 0},
    {ParamIndex::LatchSwitchFitted, "latch_switch_fitted", 0, 1, 0},
    {ParamIndex::ServoFeedbackFitted, "servo_feedback_fitted", 0, 1, 0},
    {ParamIndex::LoadCellKind, "loadcell_kind", 0, 1, 0},
    {ParamIndex::MinSampleRate_Hz, "min_sample_rate_Hz", 1, 2'000, 40},
};

constexpr bool table_in_order() {
  for (std::size_t i = 0; i < kParamCount; ++i)
    if (static_cast<std::size_t>(kParams[i].index) != i) return false;
  for (const auto& p : kParams)
    if (p.default_value < p.min || p.default_value > p.max) return false;
  return true;
}
static_assert(table_in_order(), "parameter table must be in index order with valid defaults");

struct Crc32Table {
  std::uint32_t v[256];
};
constexpr Crc32Table make_table() {
  Crc32Table t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int b = 0; b < 8; ++b) c = (c & 1u) ? (0xEDB88320u ^ (c >> 1)) : (c >> 1);
    t.v[i] = c;
  }
  return t;
}
constexpr Crc32Table kCrc32 = make_table();

}  // namespace

const ParamDef* param_table() {
  return kParams;
}

const ParamDef* find_param(std::uint8_t index) {
  return index < kParamCount ? &kParams[index] : nullptr;
}

ParamValues default_params() {
  ParamValues p{};
  for (std::size_t i = 0; i < kParamCount; ++i) p.v[i] = kParams[i].default_value;
  return p;
}

bool params_valid(const ParamValues& p) {
  for (std::size_t i = 0; i < kParamCount; ++i)
    if (p.v[i] < kParams[i].min || p.v[i] > kParams[i].max) return false;
  return true;
}

std::uint32_t crc32_ieee(const std::uint8_t* bytes, std::size_t len, std::uint32_t crc) {
  crc = ~crc;
  for (std::size_t i = 0; i < len; ++i) crc = kCrc32.v[(crc ^ bytes[i]) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

std::uint32_t config_hash(const ParamValues& p) {
  std::uint8_t buf[1 + 4 * kParamCount];
  buf[0] = kProtocolMajor;
  for (std::size_t i = 0; i < kParamCount; ++i) {
    const auto u = static_cast<std::uint32_t>(p.v[i]);
    for (std::size_t b = 0; b < 4; ++b)
      buf[1 + 4 * i + b] = static_cast<std::uint8_t>((u >> (8 * b)) & 0xFFu);
  }
  return crc32_ieee(buf, sizeof buf);
}

}  // namespace airdock::gatecan

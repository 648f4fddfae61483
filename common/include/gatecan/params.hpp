// SPDX-License-Identifier: MIT
// gatecan parameters: the gate's indexed configuration (ParamSet / ParamGet / ParamAck) and the
// configuration hash that ARM must quote.
//
// Every parameter is an int32 in the unit its name ends with. The gate accepts a ParamSet only
// while OPEN (or FAULT) and only inside [min, max]; otherwise ParamAck carries the reason.
// config_hash() is CRC-32 (IEEE 802.3, reflected, poly 0xEDB88320, init/xor 0xFFFFFFFF) over the
// protocol major version byte and then every value as 4 little-endian bytes in index order;
// both sides compute it, and ARM's arg must equal it, so a gate never arms on a configuration
// the onboard side did not see. Pure, no heap; usable on the MCU.
#pragma once

#include <cstddef>
#include <cstdint>

namespace airdock::gatecan {

// THE table of parameter defaults: the one source the gate MCU, the host build (gate::Config's
// defaults, the bench, the emulator, dock_gate), the DBC generator (its parameter comments) and
// the docs (docs/protocol.md's parameter table, checked by common_params_test) all read.
// X(enum name, wire name, unit, min, max, default). The defaults are the reference gate of
// DESIGN §5: HX711 at 80 Hz, 50 Hz analog servo, 60 deg travel at 0.08 s/60 deg, 3 N contact
// threshold ~ 5x the 0.6 N hover vibration of the gate tests, baseline corner 1.6 Hz.
//  ContactThreshold_mN    filtered force above which contact is declared
//  DebounceSamples        consecutive samples above the threshold
//  FilterCutoff_dHz       corner of the manoeuvre-load baseline the force is taken against,
//                         0.1 Hz (1.6 Hz: tau 0.0995 s; the contact path itself is a median of
//                         three, one sample of delay)
//  ServoOpenPulse_us / ServoClosedPulse_us   servo pulse for the open / closed gate
//  ServoRate_Hz           PWM frame rate: 50 (analog) or 333 (digital servo)
//  TravelAngle_cdeg       gate travel open -> closed, 0.01 deg
//  TravelTime_us          time for the travel when no position feedback is fitted
//  HeartbeatTimeout_ms    onboard heartbeat silence reported after this
//  CalScale_nN_per_count  force = (raw - offset) * scale
//  CalOffset_counts       raw reading with no load (tare also updates the live offset)
//  LatchSwitchFitted      0/1: a limit switch confirms the latch
//  ServoFeedbackFitted    0/1: the servo position is read back on an ADC pin
//  LoadCellKind           0: HX711 (10/80 Hz), 1: MCU ADC behind an instrumentation amp
//  MinSampleRate_Hz       SELF_TEST faults a load cell slower than this (10 Hz HX711 boards)
#define AIRDOCK_GATECAN_PARAMS(X)                                                          \
  X(ContactThreshold_mN, "contact_threshold_mN", "mN", 100, 100'000, 3'000)                \
  X(DebounceSamples, "debounce_samples", "samples", 1, 50, 2)                              \
  X(FilterCutoff_dHz, "filter_cutoff_dHz", "0.1 Hz", 1, 5'000, 16)                         \
  X(ServoOpenPulse_us, "servo_open_pulse_us", "µs", 500, 2'500, 1'000)                     \
  X(ServoClosedPulse_us, "servo_closed_pulse_us", "µs", 500, 2'500, 2'000)                 \
  X(ServoRate_Hz, "servo_rate_Hz", "Hz", 50, 400, 50)                                      \
  X(TravelAngle_cdeg, "travel_angle_cdeg", "0.01°", 1'000, 18'000, 6'000)                  \
  X(TravelTime_us, "travel_time_us", "µs", 1'000, 1'000'000, 80'000)                       \
  X(HeartbeatTimeout_ms, "heartbeat_timeout_ms", "ms", 100, 10'000, 500)                   \
  X(CalScale_nN_per_count, "cal_scale_nN_per_count", "nN/count", 1, 2'000'000'000, 10'000) \
  X(CalOffset_counts, "cal_offset_counts", "counts", -8'388'608, 8'388'607, 0)             \
  X(LatchSwitchFitted, "latch_switch_fitted", "0/1", 0, 1, 0)                              \
  X(ServoFeedbackFitted, "servo_feedback_fitted", "0/1", 0, 1, 0)                          \
  X(LoadCellKind, "loadcell_kind", "0 HX711, 1 ADC", 0, 1, 0)                              \
  X(MinSampleRate_Hz, "min_sample_rate_Hz", "Hz", 1, 2'000, 40)

enum class ParamIndex : std::uint8_t {
#define AIRDOCK_GATECAN_PARAM_ENUM(id, name, unit, lo, hi, def) id,
  AIRDOCK_GATECAN_PARAMS(AIRDOCK_GATECAN_PARAM_ENUM)
#undef AIRDOCK_GATECAN_PARAM_ENUM
      Count
};
inline constexpr std::size_t kParamCount = static_cast<std::size_t>(ParamIndex::Count);

struct ParamDef {
  ParamIndex index;
  const char* name;
  const char* unit;
  std::int32_t min;
  std::int32_t max;
  std::int32_t default_value;
};

inline constexpr ParamDef kParamDefs[kParamCount] = {
#define AIRDOCK_GATECAN_PARAM_DEF(id, name, unit, lo, hi, def) \
  {ParamIndex::id, name, unit, lo, hi, def},
    AIRDOCK_GATECAN_PARAMS(AIRDOCK_GATECAN_PARAM_DEF)
#undef AIRDOCK_GATECAN_PARAM_DEF
};

// The default of one parameter, at compile time (gate::Config's defaults are built from these).
constexpr std::int32_t param_default(ParamIndex i) {
  return kParamDefs[static_cast<std::size_t>(i)].default_value;
}

constexpr bool param_table_valid() {
  for (std::size_t i = 0; i < kParamCount; ++i) {
    const ParamDef& p = kParamDefs[i];
    if (static_cast<std::size_t>(p.index) != i) return false;
    if (p.default_value < p.min || p.default_value > p.max) return false;
  }
  return true;
}
static_assert(param_table_valid(), "parameter table: index order and defaults inside [min, max]");

// The table, in index order.
const ParamDef* param_table();
// nullptr for an unknown index.
const ParamDef* find_param(std::uint8_t index);

struct ParamValues {
  std::int32_t v[kParamCount];
  std::int32_t get(ParamIndex i) const { return v[static_cast<std::size_t>(i)]; }
  void set(ParamIndex i, std::int32_t value) { v[static_cast<std::size_t>(i)] = value; }
};
ParamValues default_params();
// True when every value lies in its [min, max] (the flash copy is checked with this at boot).
bool params_valid(const ParamValues& p);

std::uint32_t crc32_ieee(const std::uint8_t* bytes, std::size_t len, std::uint32_t crc = 0);
std::uint32_t config_hash(const ParamValues& p);

}  // namespace airdock::gatecan

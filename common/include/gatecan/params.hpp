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

enum class ParamIndex : std::uint8_t {
  ContactThreshold_mN = 0,    // filtered force above which contact is declared
  DebounceSamples = 1,        // consecutive samples above the threshold
  FilterCutoff_dHz = 2,       // corner of the manoeuvre-load baseline the force is taken
                              // against, 0.1 Hz (1.6 Hz: tau 0.1 s; the contact path itself is a
                              // median of three, one sample of delay)
  ServoOpenPulse_us = 3,      // servo pulse for the open gate
  ServoClosedPulse_us = 4,    // servo pulse for the closed gate
  ServoRate_Hz = 5,           // PWM frame rate: 50 (analog) or 333 (digital servo)
  TravelAngle_cdeg = 6,       // gate travel open -> closed, 0.01 deg
  TravelTime_us = 7,          // time for the travel when no position feedback is fitted
  HeartbeatTimeout_ms = 8,    // onboard heartbeat silence reported after this
  CalScale_nN_per_count = 9,  // force = (raw - offset) * scale
  CalOffset_counts = 10,      // raw reading with no load (tare also updates the live offset)
  LatchSwitchFitted = 11,     // 0/1: a limit switch confirms the latch
  ServoFeedbackFitted = 12,   // 0/1: the servo position is read back on an ADC pin
  LoadCellKind = 13,          // 0: HX711 (10/80 Hz), 1: MCU ADC behind an instrumentation amp
  MinSampleRate_Hz = 14,      // SELF_TEST faults a load cell slower than this (10 Hz HX711 boards)
  Count
};
inline constexpr std::size_t kParamCount = static_cast<std::size_t>(ParamIndex::Count);

struct ParamDef {
  ParamIndex index;
  const char* name;
  std::int32_t min;
  std::int32_t max;
  std::int32_t default_value;
};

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

// SPDX-License-Identifier: MIT
// ForceScript: the load-cell input of the gate emulator as a file of force samples.
// Format: one sample a line, "t_s force_N" (seconds since the emulator started, newtons on the
// gauge), times strictly increasing; '#' starts a comment; blank lines are skipped. Between
// samples the force holds (sample and hold, like a scope trace); before the first it is 0 N.
// Parsing errors name the line. Pure; no I/O except parse_file().
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "airdock/expected.hpp"
#include "airdock/time.hpp"

namespace airdock::emulator {

enum class ScriptError : std::uint8_t { CannotOpen = 1, BadLine = 2, TimeNotIncreasing = 3 };

struct ForceSample {
  micros_t t_us = 0;
  double force_n = 0.0;
};

class ForceScript {
 public:
  static Expected<ForceScript, ScriptError> parse(const std::string& text,
                                                  std::size_t* bad_line = nullptr);
  static Expected<ForceScript, ScriptError> parse_file(const std::string& path,
                                                       std::size_t* bad_line = nullptr);
  // Force at t_us since start.
  double at(micros_t t_us) const;
  std::size_t size() const { return samples_.size(); }
  micros_t end_us() const { return samples_.empty() ? 0 : samples_.back().t_us; }

 private:
  std::vector<ForceSample> samples_;
};

}  // namespace airdock::emulator

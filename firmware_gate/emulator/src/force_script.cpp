// SPDX-License-Identifier: MIT
#include "emulator/force_script.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace airdock::emulator {

Expected<ForceScript, ScriptError> ForceScript::parse(const std::string& text,
                                                      std::size_t* bad_line) {
  ForceScript s;
  std::istringstream in(text);
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const char* p = line.c_str();
    char* end = nullptr;
    const double t = std::strtod(p, &end);
    if (end == p) {
      if (bad_line) *bad_line = n;
      return unexpected(ScriptError::BadLine);
    }
    p = end;
    const double f = std::strtod(p, &end);
    if (end == p || !std::isfinite(t) || !std::isfinite(f) || t < 0.0 ||
        std::string(end).find_first_not_of(" \t\r") != std::string::npos) {
      if (bad_line) *bad_line = n;
      return unexpected(ScriptError::BadLine);
    }
    const micros_t t_us = from_seconds(t);
    if (!s.samples_.empty() && t_us <= s.samples_.back().t_us) {
      if (bad_line) *bad_line = n;
      return unexpected(ScriptError::TimeNotIncreasing);
    }
    s.samples_.push_back({t_us, f});
  }
  return s;
}

Expected<ForceScript, ScriptError> ForceScript::parse_file(const std::string& path,
                                                           std::size_t* bad_line) {
  std::ifstream f(path);
  if (!f) return unexpected(ScriptError::CannotOpen);
  std::stringstream ss;
  ss << f.rdbuf();
  return parse(ss.str(), bad_line);
}

double ForceScript::at(micros_t t_us) const {
  // Last sample at or before t_us.
  auto it = std::upper_bound(samples_.begin(), samples_.end(), t_us,
                             [](micros_t t, const ForceSample& s) { return t < s.t_us; });
  if (it == samples_.begin()) return 0.0;
  return std::prev(it)->force_n;
}

}  // namespace airdock::emulator

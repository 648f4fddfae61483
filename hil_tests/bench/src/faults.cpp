// SPDX-License-Identifier: MIT
#include "airdock/bench/faults.hpp"

#include <algorithm>
#include <array>
#include <climits>

namespace airdock::bench {
namespace {
constexpr std::array<const char*, static_cast<std::size_t>(FaultKind::kCount)> kNames{
    "gnss_outage",     "rtk_float",
    "false_fix",       "camera_blackout",
    "can_loss",        "can_delay",
    "servo_slow",      "servo_stuck",
    "load_cell_stuck", "load_cell_disconnected",
    "gate_silent",     "autopilot_link_loss",
    "imu_stop",        "pilot_takeover"};
}  // namespace

const char* to_string(FaultKind k) {
  const auto i = static_cast<std::size_t>(k);
  return i < kNames.size() ? kNames[i] : "?";
}

std::optional<FaultKind> fault_kind_from(const std::string& name) {
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (name == kNames[i]) return static_cast<FaultKind>(i);
  }
  return std::nullopt;
}

std::string fault_kind_names() {
  std::string all;
  for (const char* n : kNames) all += (all.empty() ? "" : " | ") + std::string(n);
  return all;
}

std::optional<core::MissionPhase> mission_phase_from(const std::string& name) {
  for (int i = 0; i < static_cast<int>(core::MissionPhase::kCount); ++i) {
    const auto p = static_cast<core::MissionPhase>(i);
    if (name == core::to_string(p)) return p;
  }
  return std::nullopt;
}

const char* to_string(Receiver r) {
  switch (r) {
    case Receiver::kBoth:
      return "both";
    case Receiver::kLeader:
      return "leader";
    case Receiver::kFollower:
      return "follower";
  }
  return "?";
}

FaultTimeline::FaultTimeline(std::vector<Fault> faults) : faults_(std::move(faults)) {
  start_us_.reserve(faults_.size());
  for (const auto& f : faults_) {
    start_us_.push_back(f.phase ? INT64_MAX : from_seconds(f.at_s));
  }
}

void FaultTimeline::on_phase(core::MissionPhase phase, micros_t t_us) {
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    if (faults_[i].phase && *faults_[i].phase == phase && start_us_[i] == INT64_MAX) {
      start_us_[i] = t_us + from_seconds(faults_[i].after_s);
    }
  }
}

micros_t FaultTimeline::first_start_us() const {
  micros_t first = INT64_MAX;
  for (micros_t t : start_us_) first = std::min(first, t);
  return first;
}

const Fault* FaultTimeline::active(FaultKind kind, micros_t t_us, Receiver who) const {
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const Fault& f = faults_[i];
    if (f.kind != kind || start_us_[i] == INT64_MAX || t_us < start_us_[i]) continue;
    if (f.duration_s >= 0.0 && t_us >= start_us_[i] + from_seconds(f.duration_s)) continue;
    if (who != Receiver::kBoth && f.receiver != Receiver::kBoth && f.receiver != who) continue;
    return &f;
  }
  return nullptr;
}

}  // namespace airdock::bench

// SPDX-License-Identifier: MIT
// Mapping between the gate's wire enums (common/ gatecan) and the mission's own enums
// (mission.hpp): the one adapter shared by the bench's gate loop and dock_onboard's gate glue.
// Pure, header-only; no library of core's depends on it.
#pragma once

#include "airdock/core/mission.hpp"
#include "gatecan/messages.hpp"

namespace airdock::core {

// A wire state the mission does not know (a newer gate) maps to kUnknown.
inline GateState gate_state_from_wire(gatecan::GateState g) {
  switch (g) {
    case gatecan::GateState::Boot:
      return GateState::kBoot;
    case gatecan::GateState::SelfTest:
      return GateState::kSelfTest;
    case gatecan::GateState::Open:
      return GateState::kOpen;
    case gatecan::GateState::Armed:
      return GateState::kArmed;
    case gatecan::GateState::Closing:
      return GateState::kClosing;
    case gatecan::GateState::Closed:
      return GateState::kClosed;
    case gatecan::GateState::Fault:
      return GateState::kFault;
    default:
      return GateState::kUnknown;
  }
}

// The phase the onboard heartbeat reports; captured / ramp-down are Docked on the wire (release
// stays refused), anything else unlisted is Hover.
inline gatecan::MissionPhase mission_phase_to_wire(MissionPhase p) {
  switch (p) {
    case MissionPhase::kPreflight:
      return gatecan::MissionPhase::Preflight;
    case MissionPhase::kArmGate:
      return gatecan::MissionPhase::ArmGate;
    case MissionPhase::kObserve:
      return gatecan::MissionPhase::Observe;
    case MissionPhase::kApproach:
      return gatecan::MissionPhase::Approach;
    case MissionPhase::kCaptured:
    case MissionPhase::kRampDown:
    case MissionPhase::kDocked:
      return gatecan::MissionPhase::Docked;
    case MissionPhase::kMissed:
      return gatecan::MissionPhase::Missed;
    case MissionPhase::kGoAround:
      return gatecan::MissionPhase::GoAround;
    case MissionPhase::kAbort:
      return gatecan::MissionPhase::Abort;
    default:
      return gatecan::MissionPhase::Hover;
  }
}

// The heartbeat's flags byte: the terminal rise (StackOutput::terminal_rise) as
// gatecan::HeartbeatFlag::TerminalRise.
inline std::uint8_t heartbeat_flags(bool terminal_rise) {
  return terminal_rise ? static_cast<std::uint8_t>(
                             1u << static_cast<unsigned>(gatecan::HeartbeatFlag::TerminalRise))
                       : std::uint8_t{0};
}

}  // namespace airdock::core

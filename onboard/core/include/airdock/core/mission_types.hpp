// SPDX-License-Identifier: MIT
// The mission's phase and abort-cause enumerations (mission.hpp's state machine, failsafe.hpp's
// table), in a header of their own so that both can use them. to_string in mission.cpp.
#pragma once

#include <cstdint>

namespace airdock::core {

enum class MissionPhase : std::uint8_t {
  kPreflight = 0,
  kArmGate,
  kObserve,
  kApproach,
  kCaptured,
  kRampDown,
  kDocked,
  kMissed,
  kGoAround,
  kAbort,
  kCount
};
const char* to_string(MissionPhase p);

enum class AbortCause : std::uint8_t {
  kNone = 0,
  kLeaderLost,
  kLeaderDiverged,
  kNoFeasiblePlan,
  kPlanExpired,
  kGateFault,
  kGateSilent,
  kOwnFixLost,
  kGeofence,
  kPilotTakeover,
  kArmRejected,
  kArmTimeout,
  kRetriesExhausted,
  kPreflightTimeout,
  kLatchTimeout,
  kLoadNotOnBar,
  // Failsafe triggers (failsafe.hpp) without a cause of their own above.
  kAutopilotLinkLost,
  kOwnFixFloat,
  kImuStale,
  kOwnEstimateDiverged,
  kLeaderGnssLost,
  kCameraLost,
  kBatteryLow,
  kBatteryCritical,
  // Observation timed out with the commit gate refusing: the predicted leader or own
  // uncertainty at T_f never fitted the gate (MissionState::refusal says which).
  kUncertainAtTf,
  // The gate closed on nothing and did not open again for the go-around (closed empty).
  kGateReopenFailed,
  kCount
};
const char* to_string(AbortCause c);

}  // namespace airdock::core

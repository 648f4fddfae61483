// SPDX-License-Identifier: MIT
// The messages behind golden/gatecan_vectors.txt (test-only). Each entry encodes to one line.
#pragma once

#include <functional>
#include <vector>

#include "gatecan/gatecan.hpp"

namespace airdock::gatecan::golden {

inline std::vector<CanFrame> frames() {
  std::vector<CanFrame> v;
  v.push_back(encode(GateCommand{Command::Arm, 1, 0x12345678u}, 0));
  v.push_back(encode(GateCommand{Command::Release, 2, release_code(0xCAFEF00Du)}, 1));
  v.push_back(encode(GateCommand{Command::Calibrate, 3, 500000u}, 15));
  v.push_back(encode(OnboardHeartbeat{MissionPhase::Approach, 0x03, 123456789u}, 7));
  v.push_back(encode(OnboardHeartbeat{MissionPhase::Ground, 0x00, 0xFFFFFFFFu}, 8));
  v.push_back(
      encode(ParamSet{static_cast<std::uint8_t>(ParamIndex::ContactThreshold_mN), 9, 2500}, 2));
  v.push_back(
      encode(ParamSet{static_cast<std::uint8_t>(ParamIndex::CalOffset_counts), 10, -123456}, 3));
  v.push_back(encode(ParamGet{static_cast<std::uint8_t>(ParamIndex::ServoRate_Hz), 11}, 4));
  v.push_back(encode(ParamAck{5, ParamStatus::Ok, 11, 333}, 5));
  v.push_back(encode(ParamAck{9, ParamStatus::NotWhileArmed, 3, 10000}, 6));
  v.push_back(encode(GateStatus{GateState::Armed, 0x0E, 0x00, 1234, 0}, 9));
  v.push_back(encode(GateStatus{GateState::Closed, 0x23, 0x10, -250, 120}, 10));
  v.push_back(encode(GateTime{4294967000u, 870}, 11));
  v.push_back(encode(GateCounters{CounterIndex::RxBadCrc, 42}, 12));
  v.push_back(encode(GateCounters{CounterIndex::LoopOverruns, 0xFFFFFFFFu}, 13));
  v.push_back(encode(GateInfo{InfoPage::Version, (1u << 16) | (2u << 8) | 3u, 0x10}, 14));
  v.push_back(encode(GateInfo{InfoPage::ConfigHash, 0xDEADBEEFu, 0}, 0));
  v.push_back(encode(GateEvent{Event::Contact, 0, 1000123u}, 1));
  v.push_back(encode(GateEvent{Event::Closed, 0, 84210u}, 2));
  v.push_back(encode(GateEvent{Event::CommandReject, static_cast<std::uint8_t>(Command::Arm),
                               static_cast<std::uint32_t>(RejectReason::HashMismatch)},
                     3));
  v.push_back(encode(
      GateEvent{Event::Fault, static_cast<std::uint8_t>(FaultBit::LoadCellTooSlow), 77u}, 4));
  v.push_back(encode(BenchLoadCell{-8388608, 65535}, 5));
  v.push_back(encode(BenchLoadCell{421337, 17}, 6));
  return v;
}

}  // namespace airdock::gatecan::golden

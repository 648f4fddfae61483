// SPDX-License-Identifier: MIT
// gatecan: the whole CAN protocol between the gate MCU and the onboard computer.
//   e2e.hpp       CRC-8 SAE J1850, frame protection header (version + alive counter)
//   messages.hpp  IDs, layouts, scaling, encode/decode, signal tables, candump text
//   params.hpp    indexed parameters and the configuration hash ARM quotes
//   link.hpp      Sender (counters) and Receiver (verdicts + rejection counters)
//   clock.hpp     32-bit us clock wrap and the gate-clock offset estimator
// docs/protocol.md gives every byte. No heap, no exceptions, no RTTI: the MCU includes this too.
#pragma once

#include "gatecan/clock.hpp"
#include "gatecan/e2e.hpp"
#include "gatecan/link.hpp"
#include "gatecan/messages.hpp"
#include "gatecan/params.hpp"

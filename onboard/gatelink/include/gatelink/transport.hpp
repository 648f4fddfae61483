// SPDX-License-Identifier: MIT
// gatelink transport: moves classic CAN frames (gatecan::CanFrame) between this process and the
// gate, over SocketCAN (socketcan.hpp) or over UDP on loopback (udp.hpp) for kernels without CAN.
//
// Contract
// - send() queues one frame; it never blocks longer than the kernel's socket send (non-blocking
//   sockets: a full queue is TransportError::WouldBlock, the caller counts it as a dropped frame).
// - receive(timeout_us) waits at most timeout_us (0 = poll) for one item: a data frame with its
//   receive time, or a bus report (error frame, bus-off, restart) from the CAN controller.
//   Timeout is reported as TransportError::Timeout, which is not a fault.
// - Receive times are microseconds of CLOCK_MONOTONIC (airdock::micros_t), taken by the kernel
//   at reception (SO_TIMESTAMP) and mapped from the realtime clock onto the monotonic one.
// - Nothing here judges frame content: CRC, DLC, counters and IDs are common/'s Receiver's job.
// Threading: one thread uses one transport. Errors never throw.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "airdock/expected.hpp"
#include "airdock/time.hpp"
#include "gatecan/e2e.hpp"

namespace airdock::gatelink {

enum class TransportError : std::uint8_t {
  Timeout = 1,          // nothing arrived within the timeout (not a fault)
  Unsupported = 2,      // the kernel has no PF_CAN (EAFNOSUPPORT)
  NoSuchInterface = 3,  // named CAN interface does not exist
  SocketFailed = 4,     // socket()/setsockopt() failed for another reason
  BindFailed = 5,       // bind() failed (interface down, UDP port in use)
  WouldBlock = 6,       // send queue full (frame dropped)
  SendFailed = 7,       // other send error (ENETDOWN, ENOBUFS...)
  ReceiveFailed = 8,    // recv error
  BadAddress = 9,       // unparsable transport spec / address
  Closed = 10,          // transport not open
};
const char* to_string(TransportError e);

// What a receive yields.
struct RxItem {
  enum class Kind : std::uint8_t {
    Frame,      // a data frame (standard 11-bit ID; EFF/RTR frames are dropped by the filter)
    BusError,   // controller error frame (error_class: linux/can/error.h CAN_ERR_* class bits)
    BusOff,     // the controller went bus-off
    Restarted,  // the controller restarted after bus-off
  };
  Kind kind = Kind::Frame;
  gatecan::CanFrame frame{};
  micros_t rx_time_us = 0;  // CLOCK_MONOTONIC at kernel reception
  std::uint32_t error_class = 0;
};

class Transport {
 public:
  virtual ~Transport() = default;
  virtual Expected<void, TransportError> send(const gatecan::CanFrame& frame) = 0;
  virtual Expected<RxItem, TransportError> receive(micros_t timeout_us) = 0;
  virtual int fd() const = 0;                   // for callers that poll several sources
  virtual const std::string& name() const = 0;  // "can:vcan0", "udp:127.0.0.1:47001->47002"
};

// Which side of the link a transport serves: it selects the IDs the kernel filter passes
// (SocketCAN) and the default UDP ports. Monitor sees the whole gatecan block (tools).
enum class Side : std::uint8_t { Onboard, Gate, Monitor };

// Opens a transport from a spec:
//   "can:IFACE"                  SocketCAN raw socket on IFACE (can0, vcan0)
//   "udp:LOCAL_PORT:PEER_PORT"   UDP on 127.0.0.1, receiving on LOCAL_PORT, sending to PEER_PORT
//   "udp" / "udp:BASE"           the default port pair for `side` (BASE, default 47100: the gate
//                                listens on BASE, the onboard side on BASE+1)
std::unique_ptr<Transport> open_transport(const std::string& spec, Side side, TransportError* err);

// Reads CLOCK_MONOTONIC in microseconds (the edge of the I/O layer; algorithms take time as input).
micros_t monotonic_now_us();

}  // namespace airdock::gatelink

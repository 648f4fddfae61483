// SPDX-License-Identifier: MIT
// SocketCAN transport: a CAN_RAW socket bound to one named interface (can0 on the vehicle,
// vcan0 in the test VM).
// - Kernel acceptance filters: standard data frames with IDs 0x000..0x1FF (the gatecan block)
//   minus every ID that travels in our own direction (from common's message table), as an OR of
//   aligned mask filters, so other nodes' traffic on a shared vehicle bus and the other onboard
//   senders never wake us. (Not CAN_RAW_JOIN_FILTERS: joined filters make the kernel drop every
//   error frame, found by the VM test BusOffErrorFrameReported.) Unknown IDs inside the block still
//   reach the Receiver, which counts them (DESIGN.md §4). Side::Monitor keeps the whole block.
// - Error frames: CAN_RAW_ERR_FILTER = bus-off, controller problems, protocol violations,
//   transceiver, ACK/no-ACK and restart; reported as RxItem::Kind::BusError/BusOff/Restarted.
// - SO_TIMESTAMP: the kernel's reception time of every frame.
// - CAN FD frames are not enabled (classic CAN 2.0 only).
// open() fails with Unsupported when the kernel has no PF_CAN, NoSuchInterface for a bad name.
#pragma once

#include <memory>
#include <string>

#include "gatelink/transport.hpp"

namespace airdock::gatelink {

class SocketCanTransport final : public Transport {
 public:
  static Expected<std::unique_ptr<SocketCanTransport>, TransportError> open(
      const std::string& ifname, Side side = Side::Onboard);
  ~SocketCanTransport() override;
  SocketCanTransport(const SocketCanTransport&) = delete;
  SocketCanTransport& operator=(const SocketCanTransport&) = delete;

  Expected<void, TransportError> send(const gatecan::CanFrame& frame) override;
  Expected<RxItem, TransportError> receive(micros_t timeout_us) override;
  int fd() const override { return fd_; }
  const std::string& name() const override { return name_; }

 private:
  SocketCanTransport(int fd, std::string name) : fd_(fd), name_(std::move(name)) {}
  int fd_ = -1;
  std::string name_;
};

}  // namespace airdock::gatelink

// SPDX-License-Identifier: MIT
// LinkNode: the I/O loop around a GateLink (the edge where the clock is read). It receives from a
// Transport, feeds GateLink, sends what GateLink's poll() produces, and offers blocking helpers
// for tools (dock_gate) and tests. Waits are bounded by the caller's timeout and by GateLink's
// next deadline, so heartbeats keep their 10 Hz while a helper waits.
// Ownership: the node borrows the transport and the link; both must outlive it.
// Threading: single thread. Errors: Expected<..., LinkError>; transport send failures are counted
// (tx_errors()) like a dropped CAN frame, never thrown.
#pragma once

#include <functional>

#include "gatelink/link.hpp"
#include "gatelink/transport.hpp"

namespace airdock::gatelink {

class LinkNode {
 public:
  LinkNode(Transport& transport, GateLink& link) : t_(transport), link_(link) {}

  // Receives and sends until CLOCK_MONOTONIC reaches until_us.
  void spin_until(micros_t until_us);
  // Spins until pred() holds or timeout_us passes; returns pred() at the end.
  bool run_until(const std::function<bool()>& pred, micros_t timeout_us);

  Expected<std::int32_t, LinkError> get_param(std::uint8_t index, micros_t timeout_us);
  Expected<std::int32_t, LinkError> set_param(std::uint8_t index, std::int32_t value,
                                              micros_t timeout_us);
  // Sends a command and waits for the gate's CommandAck/CommandReject. Timeout: no answer.
  Expected<CommandResult, LinkError> run_command(gatecan::Command c, std::uint32_t arg,
                                                 micros_t timeout_us);
  // Sends one frame as is (tests and `dock_gate inject`); false when the transport refused it.
  bool send_raw(const gatecan::CanFrame& f);

  // Observers: every frame sent / every item received, with its time (logs, candump checks).
  std::function<void(const gatecan::CanFrame&, micros_t)> on_tx;
  std::function<void(const RxItem&)> on_rx;

  std::uint32_t tx_errors() const { return tx_errors_; }
  GateLink& link() { return link_; }
  Transport& transport() { return t_; }

 private:
  void flush(micros_t now_us);
  Transport& t_;
  GateLink& link_;
  std::uint32_t tx_errors_ = 0;
};

}  // namespace airdock::gatelink

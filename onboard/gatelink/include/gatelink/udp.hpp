// SPDX-License-Identifier: MIT
// UDP transport: the same CAN frames as datagrams on 127.0.0.1, for machines whose kernel has no
// CAN (this build host). One datagram = one frame, 16 bytes laid out like Linux's struct
// can_frame: u32 id (little-endian, 11-bit), u8 dlc, 3 reserved zero bytes, 8 data bytes.
// A datagram of any other size, or with dlc > 8, is counted (malformed()) and dropped here,
// since it is not a CAN frame at all; everything else goes to the Receiver like a CAN frame.
// The socket binds LOCAL_PORT on 127.0.0.1 and sends to PEER_PORT; it is not connected, so tools
// (dock_gate inject, tests) can inject frames from other ports the way cansend does on a CAN
// bus - except on the companion's side (open_transport(..., Side::Onboard)), which takes frames
// only from its peer port and counts the rest (set_only_from_peer, foreign()).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "gatelink/transport.hpp"

namespace airdock::gatelink {

inline constexpr std::size_t kUdpFrameBytes = 16;
inline constexpr std::uint16_t kUdpDefaultBasePort = 47100;

// Wire format helpers (pure).
void udp_pack(const gatecan::CanFrame& f, std::uint8_t out[kUdpFrameBytes]);
bool udp_unpack(const std::uint8_t* bytes, std::size_t len, gatecan::CanFrame& out);

class UdpTransport final : public Transport {
 public:
  static Expected<std::unique_ptr<UdpTransport>, TransportError> open(std::uint16_t local_port,
                                                                      std::uint16_t peer_port);
  ~UdpTransport() override;
  UdpTransport(const UdpTransport&) = delete;
  UdpTransport& operator=(const UdpTransport&) = delete;

  Expected<void, TransportError> send(const gatecan::CanFrame& frame) override;
  Expected<RxItem, TransportError> receive(micros_t timeout_us) override;
  int fd() const override { return fd_; }
  const std::string& name() const override { return name_; }
  std::uint64_t malformed() const { return malformed_; }
  std::uint16_t local_port() const { return local_port_; }
  // Re-targets the sends (a peer that bound an ephemeral port and told us which).
  void set_peer_port(std::uint16_t peer);
  // Only datagrams from 127.0.0.1:<peer port> are frames; any other sender's are dropped and
  // counted (foreign()). open_transport() turns it on for the onboard side.
  void set_only_from_peer(bool on) { only_from_peer_ = on; }
  std::uint64_t foreign() const { return foreign_; }

 private:
  UdpTransport(int fd, std::uint16_t local, std::uint16_t peer);
  int fd_ = -1;
  std::uint16_t local_port_ = 0;
  std::uint16_t peer_port_ = 0;
  std::uint64_t malformed_ = 0;
  std::uint64_t foreign_ = 0;
  bool only_from_peer_ = false;
  std::string name_;
};

}  // namespace airdock::gatelink

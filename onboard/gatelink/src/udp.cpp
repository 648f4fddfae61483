// SPDX-License-Identifier: MIT
#include "gatelink/udp.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "sock_util.hpp"

namespace airdock::gatelink {

void udp_pack(const gatecan::CanFrame& f, std::uint8_t out[kUdpFrameBytes]) {
  std::memset(out, 0, kUdpFrameBytes);
  const std::uint32_t id = f.id & 0x7FFu;
  out[0] = static_cast<std::uint8_t>(id);
  out[1] = static_cast<std::uint8_t>(id >> 8);
  out[4] = f.dlc > 8 ? 8 : f.dlc;
  std::memcpy(out + 8, f.data, 8);
}

bool udp_unpack(const std::uint8_t* bytes, std::size_t len, gatecan::CanFrame& out) {
  if (len != kUdpFrameBytes) return false;
  const std::uint32_t id =
      static_cast<std::uint32_t>(bytes[0]) | static_cast<std::uint32_t>(bytes[1]) << 8 |
      static_cast<std::uint32_t>(bytes[2]) << 16 | static_cast<std::uint32_t>(bytes[3]) << 24;
  if (id > 0x7FFu || bytes[4] > 8) return false;
  out.id = id;
  out.dlc = bytes[4];
  std::memcpy(out.data, bytes + 8, 8);
  return true;
}

UdpTransport::UdpTransport(int fd, std::uint16_t local, std::uint16_t peer)
    : fd_(fd),
      local_port_(local),
      peer_port_(peer),
      name_("udp:127.0.0.1:" + std::to_string(local) + "->" + std::to_string(peer)) {}

Expected<std::unique_ptr<UdpTransport>, TransportError> UdpTransport::open(
    std::uint16_t local_port, std::uint16_t peer_port) {
  if (peer_port == 0) return unexpected(TransportError::BadAddress);
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) return unexpected(TransportError::SocketFailed);
  if (!detail::enable_timestamps(fd)) {
    ::close(fd);
    return unexpected(TransportError::SocketFailed);
  }
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(local_port);  // 0: an ephemeral port (injectors, tests)
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    ::close(fd);
    return unexpected(TransportError::BindFailed);
  }
  socklen_t alen = sizeof addr;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &alen);
  return std::unique_ptr<UdpTransport>(new UdpTransport(fd, ntohs(addr.sin_port), peer_port));
}

void UdpTransport::set_peer_port(std::uint16_t peer) {
  peer_port_ = peer;
  name_ = "udp:127.0.0.1:" + std::to_string(local_port_) + "->" + std::to_string(peer);
}

UdpTransport::~UdpTransport() {
  if (fd_ >= 0) ::close(fd_);
}

Expected<void, TransportError> UdpTransport::send(const gatecan::CanFrame& frame) {
  if (fd_ < 0) return unexpected(TransportError::Closed);
  std::uint8_t buf[kUdpFrameBytes];
  udp_pack(frame, buf);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(peer_port_);
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const ssize_t n = ::sendto(fd_, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
  if (n == static_cast<ssize_t>(sizeof buf)) return {};
  if (n < 0 && (errno == EAGAIN || errno == ENOBUFS)) return unexpected(TransportError::WouldBlock);
  // ECONNREFUSED: nobody listens on the peer port yet. A CAN frame without a receiver is lost
  // the same way (no ACK), so it is a send failure, not a fault of this end.
  return unexpected(TransportError::SendFailed);
}

Expected<RxItem, TransportError> UdpTransport::receive(micros_t timeout_us) {
  if (fd_ < 0) return unexpected(TransportError::Closed);
  const micros_t deadline = monotonic_now_us() + (timeout_us > 0 ? timeout_us : 0);
  for (;;) {
    std::uint8_t buf[64];
    RxItem item;
    sockaddr_in from{};
    const ssize_t n = detail::recv_stamped(fd_, buf, sizeof buf, item.rx_time_us, &from);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) {
        const micros_t left = deadline - monotonic_now_us();
        if (left <= 0 || !detail::wait_readable(fd_, left))
          return unexpected(TransportError::Timeout);
        continue;
      }
      // ICMP port-unreachable from an earlier send surfaces here on Linux; it is not data.
      if (errno == EINTR || errno == ECONNREFUSED) continue;
      return unexpected(TransportError::ReceiveFailed);
    }
    if (only_from_peer_ &&
        (from.sin_addr.s_addr != htonl(INADDR_LOOPBACK) || from.sin_port != htons(peer_port_))) {
      ++foreign_;  // not the configured gate: dropped before anything reads it
      continue;
    }
    if (!udp_unpack(buf, static_cast<std::size_t>(n), item.frame)) {
      ++malformed_;
      continue;
    }
    item.kind = RxItem::Kind::Frame;
    return item;
  }
}

}  // namespace airdock::gatelink

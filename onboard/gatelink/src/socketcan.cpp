// SPDX-License-Identifier: MIT
#include "gatelink/socketcan.hpp"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "gatecan/messages.hpp"
#include "sock_util.hpp"

namespace airdock::gatelink {

Expected<std::unique_ptr<SocketCanTransport>, TransportError> SocketCanTransport::open(
    const std::string& ifname, Side side) {
  if (ifname.empty() || ifname.size() >= IFNAMSIZ)
    return unexpected(TransportError::NoSuchInterface);
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    return unexpected(errno == EAFNOSUPPORT || errno == EPROTONOSUPPORT
                          ? TransportError::Unsupported
                          : TransportError::SocketFailed);
  }
  auto fail = [fd](TransportError e) {
    ::close(fd);
    return unexpected(e);
  };
  const unsigned idx = if_nametoindex(ifname.c_str());
  if (idx == 0) return fail(TransportError::NoSuchInterface);

  // Filter 0: the gatecan block 0x000..0x1FF, standard data frames only (the EFF and RTR bits
  // are in the mask and must be zero). Then one inverted exact filter per ID of our own
  // direction; joined, a frame must pass every filter.
  can_filter filters[1 + gatecan::kMessageCount]{};
  std::size_t nf = 0;
  filters[nf].can_id = 0x000;
  filters[nf++].can_mask = 0x600u | CAN_EFF_FLAG | CAN_RTR_FLAG;
  if (side != Side::Monitor) {
    const auto own = side == Side::Onboard ? gatecan::Direction::OnboardToGate
                                           : gatecan::Direction::GateToOnboard;
    const gatecan::MessageInfo* table = gatecan::message_table();
    for (std::size_t i = 0; i < gatecan::kMessageCount; ++i) {
      if (table[i].direction != own) continue;
      filters[nf].can_id = static_cast<canid_t>(table[i].id) | CAN_INV_FILTER;
      filters[nf++].can_mask = CAN_SFF_MASK;
    }
  }
  const int join = 1;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_JOIN_FILTERS, &join, sizeof join) != 0 ||
      ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters,
                   static_cast<socklen_t>(nf * sizeof(can_filter))) != 0) {
    return fail(TransportError::SocketFailed);
  }
  const can_err_mask_t err_mask = CAN_ERR_TX_TIMEOUT | CAN_ERR_LOSTARB | CAN_ERR_CRTL |
                                  CAN_ERR_PROT | CAN_ERR_TRX | CAN_ERR_ACK | CAN_ERR_BUSOFF |
                                  CAN_ERR_BUSERROR | CAN_ERR_RESTARTED;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0) {
    return fail(TransportError::SocketFailed);
  }
  if (!detail::enable_timestamps(fd)) return fail(TransportError::SocketFailed);

  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(idx);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    return fail(errno == ENODEV ? TransportError::NoSuchInterface : TransportError::BindFailed);
  }
  return std::unique_ptr<SocketCanTransport>(new SocketCanTransport(fd, "can:" + ifname));
}

SocketCanTransport::~SocketCanTransport() {
  if (fd_ >= 0) ::close(fd_);
}

Expected<void, TransportError> SocketCanTransport::send(const gatecan::CanFrame& frame) {
  if (fd_ < 0) return unexpected(TransportError::Closed);
  can_frame cf{};
  cf.can_id = frame.id & CAN_SFF_MASK;
  cf.can_dlc = frame.dlc > 8 ? 8 : frame.dlc;
  std::memcpy(cf.data, frame.data, 8);
  const ssize_t n = ::write(fd_, &cf, sizeof cf);
  if (n == static_cast<ssize_t>(sizeof cf)) return {};
  if (n < 0 && (errno == EAGAIN || errno == ENOBUFS)) return unexpected(TransportError::WouldBlock);
  return unexpected(TransportError::SendFailed);
}

Expected<RxItem, TransportError> SocketCanTransport::receive(micros_t timeout_us) {
  if (fd_ < 0) return unexpected(TransportError::Closed);
  const micros_t deadline = monotonic_now_us() + (timeout_us > 0 ? timeout_us : 0);
  for (;;) {
    can_frame cf{};
    RxItem item;
    const ssize_t n = detail::recv_stamped(fd_, &cf, sizeof cf, item.rx_time_us);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) {
        const micros_t left = deadline - monotonic_now_us();
        if (left <= 0 || !detail::wait_readable(fd_, left))
          return unexpected(TransportError::Timeout);
        continue;
      }
      if (errno == EINTR) continue;
      return unexpected(TransportError::ReceiveFailed);
    }
    if (n != static_cast<ssize_t>(sizeof cf)) continue;  // CAN FD frames are not enabled
    if (cf.can_id & CAN_ERR_FLAG) {
      item.error_class = cf.can_id & CAN_ERR_MASK;
      if (item.error_class & CAN_ERR_BUSOFF) {
        item.kind = RxItem::Kind::BusOff;
      } else if (item.error_class & CAN_ERR_RESTARTED) {
        item.kind = RxItem::Kind::Restarted;
      } else {
        item.kind = RxItem::Kind::BusError;
      }
      item.frame.id = cf.can_id;
      item.frame.dlc = cf.can_dlc > 8 ? 8 : cf.can_dlc;
      std::memcpy(item.frame.data, cf.data, 8);
      return item;
    }
    item.kind = RxItem::Kind::Frame;
    item.frame.id = cf.can_id & CAN_SFF_MASK;
    // The raw DLC as sent (0..8); the Receiver judges it against the message's DLC.
    item.frame.dlc = cf.can_dlc > 8 ? 8 : cf.can_dlc;
    std::memcpy(item.frame.data, cf.data, 8);
    return item;
  }
}

}  // namespace airdock::gatelink

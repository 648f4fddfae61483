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
#include <vector>

#include "gatecan/messages.hpp"
#include "sock_util.hpp"

namespace airdock::gatelink {
namespace {

constexpr unsigned kBlockBits = 9;  // the gatecan block: IDs 0x000..0x1FF
constexpr std::uint32_t kBlockIds = 1u << kBlockBits;

// Covers the IDs [base, base + 2^bits) that are not excluded with aligned mask filters (at most
// kBlockBits per excluded ID). Not CAN_RAW_JOIN_FILTERS with inverted filters: with joined
// filters the kernel drops every error frame, since one can match only the error filter.
void cover(const bool* excluded, std::uint32_t base, unsigned bits, std::vector<can_filter>& out) {
  bool any = false;
  for (std::uint32_t i = 0; i < (1u << bits); ++i) any |= excluded[base + i];
  if (!any) {
    can_filter f{};
    f.can_id = base;
    f.can_mask = (CAN_SFF_MASK & ~((1u << bits) - 1u)) | CAN_EFF_FLAG | CAN_RTR_FLAG;
    out.push_back(f);
    return;
  }
  if (bits == 0) return;
  cover(excluded, base, bits - 1, out);
  cover(excluded, base + (1u << (bits - 1)), bits - 1, out);
}

}  // namespace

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

  // Acceptance: standard data frames of the gatecan block minus our own direction's IDs, as an
  // OR of mask filters (EFF and RTR bits in every mask, so they must be zero).
  std::vector<can_filter> filters;
  bool own[kBlockIds] = {};
  if (side != Side::Monitor) {
    const auto own_dir = side == Side::Onboard ? gatecan::Direction::OnboardToGate
                                               : gatecan::Direction::GateToOnboard;
    const gatecan::MessageInfo* table = gatecan::message_table();
    for (std::size_t i = 0; i < gatecan::kMessageCount; ++i) {
      const auto id = static_cast<std::uint32_t>(table[i].id);
      if (table[i].direction == own_dir && id < kBlockIds) own[id] = true;
    }
  }
  cover(own, 0, kBlockBits, filters);
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                   static_cast<socklen_t>(filters.size() * sizeof(can_filter))) != 0) {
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

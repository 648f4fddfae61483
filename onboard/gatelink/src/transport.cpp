// SPDX-License-Identifier: MIT
#include "gatelink/transport.hpp"

#include <poll.h>
#include <sys/time.h>
#include <time.h>

#include <cerrno>
#include <charconv>
#include <cstring>

#include "gatelink/socketcan.hpp"
#include "gatelink/udp.hpp"
#include "sock_util.hpp"

namespace airdock::gatelink {

const char* to_string(TransportError e) {
  switch (e) {
    case TransportError::Timeout:
      return "timeout";
    case TransportError::Unsupported:
      return "kernel has no SocketCAN (PF_CAN unsupported)";
    case TransportError::NoSuchInterface:
      return "no such CAN interface";
    case TransportError::SocketFailed:
      return "socket setup failed";
    case TransportError::BindFailed:
      return "bind failed";
    case TransportError::WouldBlock:
      return "send queue full";
    case TransportError::SendFailed:
      return "send failed";
    case TransportError::ReceiveFailed:
      return "receive failed";
    case TransportError::BadAddress:
      return "bad transport spec";
    case TransportError::Closed:
      return "transport closed";
  }
  return "unknown transport error";
}

micros_t monotonic_now_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<micros_t>(ts.tv_sec) * kMicrosPerSecond + ts.tv_nsec / 1000;
}

namespace {
bool parse_port(const std::string& s, std::uint16_t& out, bool allow_zero = false) {
  unsigned v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || p != s.data() + s.size() || (v == 0 && !allow_zero) || v > 65535)
    return false;
  out = static_cast<std::uint16_t>(v);
  return true;
}
}  // namespace

std::unique_ptr<Transport> open_transport(const std::string& spec, Side side, TransportError* err) {
  TransportError dummy{};
  TransportError& e = err ? *err : dummy;
  if (spec.rfind("can:", 0) == 0 && spec.size() > 4) {
    auto t = SocketCanTransport::open(spec.substr(4), side);
    if (!t) {
      e = t.error();
      return nullptr;
    }
    return std::move(t).value();
  }
  if (spec == "udp" || spec.rfind("udp:", 0) == 0) {
    std::uint16_t base = kUdpDefaultBasePort;
    std::uint16_t local = 0, peer = 0;
    const std::string rest = spec.size() > 4 ? spec.substr(4) : std::string();
    const auto colon = rest.find(':');
    if (rest.empty() || colon == std::string::npos) {
      if (!rest.empty() && (!parse_port(rest, base) || base == 65535)) {
        e = TransportError::BadAddress;
        return nullptr;
      }
      local = side == Side::Gate ? base : static_cast<std::uint16_t>(base + 1);
      peer = side == Side::Gate ? static_cast<std::uint16_t>(base + 1) : base;
    } else if (!parse_port(rest.substr(0, colon), local, true) ||
               !parse_port(rest.substr(colon + 1), peer)) {
      e = TransportError::BadAddress;
      return nullptr;
    }
    auto t = UdpTransport::open(local, peer);
    if (!t) {
      e = t.error();
      return nullptr;
    }
    // The companion's link takes frames from its gate only; the gate side and the monitor stay
    // open to injectors, like a CAN bus (udp.hpp).
    if (side == Side::Onboard) (*t)->set_only_from_peer(true);
    return std::move(t).value();
  }
  e = TransportError::BadAddress;
  return nullptr;
}

namespace detail {

bool wait_readable(int fd, micros_t timeout_us) {
  const micros_t deadline = monotonic_now_us() + (timeout_us > 0 ? timeout_us : 0);
  for (;;) {
    const micros_t left = deadline - monotonic_now_us();
    pollfd p{fd, POLLIN, 0};
    // Round up so a 300 us wait does not become a busy 0 ms poll.
    const int ms = left <= 0 ? 0 : static_cast<int>((left + 999) / 1000);
    const int r = ::poll(&p, 1, ms);
    if (r > 0) return true;
    if (r == 0) return false;
    if (errno != EINTR) return false;
  }
}

bool enable_timestamps(int fd) {
  const int on = 1;
  return ::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on) == 0;
}

ssize_t recv_stamped(int fd, void* buf, std::size_t len, micros_t& rx_time_us, sockaddr_in* from) {
  iovec iov{buf, len};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timeval))];
  msghdr msg{};
  if (from != nullptr) {
    msg.msg_name = from;
    msg.msg_namelen = sizeof *from;
  }
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = ::recvmsg(fd, &msg, MSG_DONTWAIT);
  if (n < 0) return n;
  // The kernel stamps with CLOCK_REALTIME; the frame's age on that clock is moved onto the
  // monotonic clock, so a wall-clock step between reception and here costs at most that step.
  const micros_t mono_now = monotonic_now_us();
  rx_time_us = mono_now;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMP) {
      timeval tv{};
      std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
      timespec real{};
      clock_gettime(CLOCK_REALTIME, &real);
      const micros_t real_now =
          static_cast<micros_t>(real.tv_sec) * kMicrosPerSecond + real.tv_nsec / 1000;
      const micros_t stamp = static_cast<micros_t>(tv.tv_sec) * kMicrosPerSecond + tv.tv_usec;
      const micros_t age = real_now - stamp;
      if (age >= 0 && age < 10 * kMicrosPerSecond) rx_time_us = mono_now - age;
    }
  }
  return n;
}

}  // namespace detail
}  // namespace airdock::gatelink

// SPDX-License-Identifier: MIT
#include "airdock/io/transport.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <vector>

namespace airdock::io {

const char* to_string(IoError e) {
  switch (e) {
    case IoError::BadSpec:
      return "bad transport spec (serial:<dev>:<baud> | udp:<host>:<port>[:<host>:<port>])";
    case IoError::BadBaudRate:
      return "unsupported baud rate";
    case IoError::OpenFailed:
      return "cannot open device or socket";
    case IoError::ConfigFailed:
      return "cannot configure the serial port";
    case IoError::ReadFailed:
      return "read failed";
    case IoError::WriteFailed:
      return "write failed";
    case IoError::NoPeer:
      return "no UDP peer yet";
    case IoError::kCount:
      break;
  }
  return "?";
}

namespace {

speed_t baud_constant(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 500000:
      return B500000;
    case 921600:
      return B921600;
    case 1000000:
      return B1000000;
    case 1500000:
      return B1500000;
    case 2000000:
      return B2000000;
    case 3000000:
      return B3000000;
    default:
      return 0;
  }
}

// Waits until fd is readable; 0 on timeout, 1 readable, -1 error.
int wait_readable(int fd, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  for (;;) {
    const int r = ::poll(&p, 1, timeout_ms);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return r;
    return (p.revents & (POLLIN | POLLHUP | POLLERR)) ? 1 : 0;
  }
}

bool parse_ipv4(const std::string& host, std::uint32_t& be) {
  in_addr a{};
  // Every interface only when asked for ("*" or 0.0.0.0): an empty host is loopback, so a
  // forgotten host never opens the vehicle's command link to the network.
  if (host == "*") {
    be = htonl(INADDR_ANY);
    return true;
  }
  if (host.empty() || host == "localhost") {
    be = htonl(INADDR_LOOPBACK);
    return true;
  }
  if (::inet_pton(AF_INET, host.c_str(), &a) != 1) return false;
  be = a.s_addr;
  return true;
}

template <typename T>
bool parse_num(std::string_view s, T& v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= s.size(); ++i) {
    if (i == s.size() || s[i] == sep) {
      out.push_back(s.substr(start, i - start));
      start = i + 1;
    }
  }
  return out;
}

}  // namespace

// ---------------------------------------------------------------- serial
Expected<std::unique_ptr<SerialPort>, IoError> SerialPort::open(const std::string& path, int baud) {
  const speed_t speed = baud_constant(baud);
  if (speed == 0) return unexpected(IoError::BadBaudRate);
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return unexpected(IoError::OpenFailed);
  termios t{};
  if (::tcgetattr(fd, &t) != 0) {
    const int e = errno;
    ::close(fd);
    errno = e;
    return unexpected(IoError::ConfigFailed);
  }
  ::cfmakeraw(&t);  // no echo, no line discipline, 8 bits
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (::cfsetispeed(&t, speed) != 0 || ::cfsetospeed(&t, speed) != 0 ||
      ::tcsetattr(fd, TCSANOW, &t) != 0) {
    const int e = errno;
    ::close(fd);
    errno = e;
    return unexpected(IoError::ConfigFailed);
  }
  ::tcflush(fd, TCIOFLUSH);
  return std::unique_ptr<SerialPort>(new SerialPort(fd, path, baud));
}

SerialPort::~SerialPort() {
  ::close(fd_);
}

Expected<std::size_t, IoError> SerialPort::read(std::span<std::uint8_t> out, int timeout_ms) {
  const int w = wait_readable(fd_, timeout_ms);
  if (w < 0) return unexpected(IoError::ReadFailed);
  if (w == 0) return std::size_t{0};
  const ssize_t n = ::read(fd_, out.data(), out.size());
  if (n < 0) {
    if (errno == EAGAIN || errno == EINTR) return std::size_t{0};
    return unexpected(IoError::ReadFailed);
  }
  return static_cast<std::size_t>(n);
}

Expected<void, IoError> SerialPort::write(std::span<const std::uint8_t> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN) {
        // Output buffer full: wait (bounded) rather than drop half a frame.
        pollfd p{fd_, POLLOUT, 0};
        if (::poll(&p, 1, 50) <= 0) return unexpected(IoError::WriteFailed);
        continue;
      }
      return unexpected(IoError::WriteFailed);
    }
    done += static_cast<std::size_t>(n);
  }
  return {};
}

std::string SerialPort::describe() const {
  return "serial:" + path_ + ":" + std::to_string(baud_);
}

// ---------------------------------------------------------------- UDP
Expected<std::unique_ptr<UdpSocket>, IoError> UdpSocket::open(const std::string& bind_host,
                                                              std::uint16_t bind_port,
                                                              const std::string& remote_host,
                                                              std::uint16_t remote_port) {
  std::uint32_t bind_be = 0;
  std::uint32_t remote_be = 0;
  if (!parse_ipv4(bind_host, bind_be)) return unexpected(IoError::BadSpec);
  if (remote_port != 0 && !parse_ipv4(remote_host, remote_be)) return unexpected(IoError::BadSpec);
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) return unexpected(IoError::OpenFailed);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = bind_be;
  a.sin_port = htons(bind_port);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    const int e = errno;
    ::close(fd);
    errno = e;
    return unexpected(IoError::OpenFailed);
  }
  std::unique_ptr<UdpSocket> s(new UdpSocket(fd));
  if (remote_port != 0) {
    s->have_peer_ = s->fixed_peer_ = true;
    s->peer_addr_be_ = remote_be;
    s->peer_port_be_ = htons(remote_port);
  }
  return s;
}

UdpSocket::~UdpSocket() {
  ::close(fd_);
}

std::uint16_t UdpSocket::local_port() const {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0) return 0;
  return ntohs(a.sin_port);
}

std::size_t UdpSocket::set_receive_buffer(std::size_t bytes) {
  auto current = [this]() -> std::size_t {
    int v = 0;
    socklen_t len = sizeof v;
    if (::getsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &v, &len) != 0 || v < 0) return 0;
    return static_cast<std::size_t>(v);
  };
  const int want = static_cast<int>(std::min<std::size_t>(bytes, 1u << 30));
  if (current() >= bytes) return current();
  (void)::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &want, sizeof want);
  // The kernel doubles the request and caps it at rmem_max: below what was asked, try the force.
  if (current() < bytes) (void)::setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &want, sizeof want);
  return current();
}

Expected<std::size_t, IoError> UdpSocket::read(std::span<std::uint8_t> out, int timeout_ms) {
  const int w = wait_readable(fd_, timeout_ms);
  if (w < 0) return unexpected(IoError::ReadFailed);
  if (w == 0) return std::size_t{0};
  sockaddr_in from{};
  socklen_t len = sizeof from;
  const ssize_t n =
      ::recvfrom(fd_, out.data(), out.size(), 0, reinterpret_cast<sockaddr*>(&from), &len);
  if (n < 0) {
    if (errno == EAGAIN || errno == EINTR) return std::size_t{0};
    return unexpected(IoError::ReadFailed);
  }
  if (!fixed_peer_) {
    have_peer_ = true;
    peer_addr_be_ = from.sin_addr.s_addr;
    peer_port_be_ = from.sin_port;
  } else if (from.sin_addr.s_addr != peer_addr_be_ || from.sin_port != peer_port_be_) {
    ++foreign_datagrams_;  // a configured remote: nobody else may talk to us on this socket
    return std::size_t{0};
  }
  return static_cast<std::size_t>(n);
}

Expected<void, IoError> UdpSocket::write(std::span<const std::uint8_t> bytes) {
  if (!have_peer_) return unexpected(IoError::NoPeer);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_addr.s_addr = peer_addr_be_;
  to.sin_port = peer_port_be_;
  for (;;) {
    const ssize_t n = ::sendto(fd_, bytes.data(), bytes.size(), 0,
                               reinterpret_cast<const sockaddr*>(&to), sizeof to);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 || static_cast<std::size_t>(n) != bytes.size())
      return unexpected(IoError::WriteFailed);
    return {};
  }
}

std::string UdpSocket::describe() const {
  return "udp:*:" + std::to_string(local_port());
}

// ---------------------------------------------------------------- spec
Expected<std::unique_ptr<ByteTransport>, IoError> open_transport(std::string_view spec) {
  const auto parts = split(spec, ':');
  if (parts.size() == 3 && parts[0] == "serial") {
    int baud = 0;
    if (parts[1].empty() || !parse_num(parts[2], baud)) return unexpected(IoError::BadSpec);
    auto s = SerialPort::open(std::string(parts[1]), baud);
    if (!s) return unexpected(s.error());
    return std::unique_ptr<ByteTransport>(std::move(*s));
  }
  if ((parts.size() == 3 || parts.size() == 5) && parts[0] == "udp") {
    std::uint16_t bind_port = 0;
    std::uint16_t remote_port = 0;
    if (!parse_num(parts[2], bind_port)) return unexpected(IoError::BadSpec);
    std::string remote_host;
    if (parts.size() == 5) {
      if (!parse_num(parts[4], remote_port) || remote_port == 0)
        return unexpected(IoError::BadSpec);
      remote_host = std::string(parts[3]);
    }
    auto s = UdpSocket::open(std::string(parts[1]), bind_port, remote_host, remote_port);
    if (!s) return unexpected(s.error());
    return std::unique_ptr<ByteTransport>(std::move(*s));
  }
  return unexpected(IoError::BadSpec);
}

}  // namespace airdock::io

// SPDX-License-Identifier: MIT
// Byte transports for the MAVLink and UBX links: a serial port (termios raw mode, 8N1, no flow
// control) and a UDP socket (PX4's offboard defaults: the companion binds 14540 and answers the
// vehicle at the address its datagrams come from, unless a remote is configured).
// Spec strings (from the YAML config):
//   serial:/dev/ttyACM0:921600
//   udp:<bind_host>:<bind_port>[:<remote_host>:<remote_port>]   e.g. udp:127.0.0.1:14540
//   bind_host "" (udp::14540) or localhost is 127.0.0.1; every interface only when written
//   (0.0.0.0 or *). With a remote configured, datagrams from any other address or port are
//   dropped and counted (foreign_datagrams()); without one, the last sender is answered.
// Contract: read() waits at most timeout_ms (0 = poll) and returns 0 bytes on timeout; one read
// returns at most one datagram on UDP. write() sends everything or fails. Errors are IoError;
// errno is left as set by the failing system call so the caller can print strerror(errno).
// Ownership: the transport owns its file descriptor and closes it in its destructor. A transport
// is used by one thread. This is the only module in airdock_io that does I/O.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "airdock/expected.hpp"

namespace airdock::io {

enum class IoError : std::uint8_t {
  BadSpec,       // the spec string does not parse
  BadBaudRate,   // not a standard termios rate
  OpenFailed,    // open()/socket()/bind() failed (missing device, port in use)
  ConfigFailed,  // tcsetattr() failed (not a tty)
  ReadFailed,
  WriteFailed,
  NoPeer,  // UDP write before any datagram arrived and no remote configured
  kCount
};
const char* to_string(IoError e);

class ByteTransport {
 public:
  virtual ~ByteTransport() = default;
  virtual Expected<std::size_t, IoError> read(std::span<std::uint8_t> out, int timeout_ms) = 0;
  virtual Expected<void, IoError> write(std::span<const std::uint8_t> bytes) = 0;
  virtual int fd() const = 0;
  virtual std::string describe() const = 0;
};

class SerialPort final : public ByteTransport {
 public:
  static Expected<std::unique_ptr<SerialPort>, IoError> open(const std::string& path, int baud);
  ~SerialPort() override;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  Expected<std::size_t, IoError> read(std::span<std::uint8_t> out, int timeout_ms) override;
  Expected<void, IoError> write(std::span<const std::uint8_t> bytes) override;
  int fd() const override { return fd_; }
  std::string describe() const override;

 private:
  SerialPort(int fd, std::string path, int baud) : fd_(fd), path_(std::move(path)), baud_(baud) {}
  int fd_;
  std::string path_;
  int baud_;
};

class UdpSocket final : public ByteTransport {
 public:
  // remote_port 0: no fixed remote, reply to the last sender.
  static Expected<std::unique_ptr<UdpSocket>, IoError> open(const std::string& bind_host,
                                                            std::uint16_t bind_port,
                                                            const std::string& remote_host = "",
                                                            std::uint16_t remote_port = 0);
  ~UdpSocket() override;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  Expected<std::size_t, IoError> read(std::span<std::uint8_t> out, int timeout_ms) override;
  Expected<void, IoError> write(std::span<const std::uint8_t> bytes) override;
  std::uint64_t foreign_datagrams() const { return foreign_datagrams_; }
  int fd() const override { return fd_; }
  std::string describe() const override;
  std::uint16_t local_port() const;
  bool has_peer() const { return have_peer_; }
  // Asks the kernel for a receive buffer of at least `bytes` (SO_RCVBUF, then SO_RCVBUFFORCE,
  // which needs CAP_NET_ADMIN, when net.core.rmem_max caps it) and returns what the socket got
  // (the kernel's figure, which counts its own overhead: about twice the requested payload).
  // A stream of large datagrams that the reader drains in bursts (camera frames) needs this.
  std::size_t set_receive_buffer(std::size_t bytes);

 private:
  explicit UdpSocket(int fd) : fd_(fd) {}
  int fd_;
  bool have_peer_ = false;
  bool fixed_peer_ = false;
  std::uint64_t foreign_datagrams_ = 0;
  std::uint32_t peer_addr_be_ = 0;
  std::uint16_t peer_port_be_ = 0;
};

// Opens a transport from a spec string (see above).
Expected<std::unique_ptr<ByteTransport>, IoError> open_transport(std::string_view spec);

}  // namespace airdock::io

// SPDX-License-Identifier: MIT
// Transports on real kernel objects: a pseudo-terminal stands in for the autopilot's UART, UDP
// sockets on 127.0.0.1 for PX4 SITL. MAVLink frames cross both ways.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "airdock/io/mavlink_messages.hpp"
#include "airdock/io/transport.hpp"

using namespace airdock::io;

TEST(Transport, SerialOverPseudoTerminal) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  const std::string slave = ::ptsname(master);
  auto port = SerialPort::open(slave, 921600);
  ASSERT_TRUE(port) << std::strerror(errno);
  std::array<std::uint8_t, mavlink::kMaxFrameLen> frame{};
  const std::size_t n = mavlink::encode(mavlink::Heartbeat{18, 8, 0, 0, 4, 3}, {}, frame);
  ASSERT_TRUE((*port)->write({frame.data(), n}));
  std::array<std::uint8_t, 512> got{};
  ssize_t r = 0;
  for (int i = 0; i < 50 && r <= 0; ++i) {
    r = ::read(master, got.data(), got.size());
    if (r <= 0) ::usleep(2000);
  }
  ASSERT_EQ(r, static_cast<ssize_t>(n));  // raw mode: bytes pass unchanged (no CR/LF mapping)
  EXPECT_EQ(0, std::memcmp(got.data(), frame.data(), n));
  ASSERT_EQ(::write(master, frame.data(), n), static_cast<ssize_t>(n));
  auto rd = (*port)->read(got, 500);
  ASSERT_TRUE(rd);
  EXPECT_EQ(*rd, n);
  auto f = mavlink::decode_frame({got.data(), *rd});
  ASSERT_TRUE(f);
  EXPECT_EQ(f->msgid, 0U);
  // Nothing more: a poll times out with 0 bytes.
  EXPECT_EQ(*(*port)->read(got, 0), 0U);
  EXPECT_EQ((*port)->describe(), "serial:" + slave + ":921600");
  ::close(master);
}

TEST(Transport, SerialErrors) {
  auto missing = SerialPort::open("/dev/airdock-no-such-tty", 57600);
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error(), IoError::OpenFailed);
  EXPECT_EQ(errno, ENOENT);
  EXPECT_EQ(SerialPort::open("/dev/null", 12345).error(), IoError::BadBaudRate);
  EXPECT_EQ(SerialPort::open("/dev/null", 57600).error(), IoError::ConfigFailed);  // not a tty
}

TEST(Transport, UdpLearnsThePeerLikePx4Sitl) {
  // "Companion" binds an ephemeral port and has no remote; the "vehicle" has a fixed remote.
  auto companion = UdpSocket::open("127.0.0.1", 0);
  ASSERT_TRUE(companion);
  const std::uint16_t cport = (*companion)->local_port();
  ASSERT_NE(cport, 0);
  auto vehicle = UdpSocket::open("127.0.0.1", 0, "127.0.0.1", cport);
  ASSERT_TRUE(vehicle);
  std::array<std::uint8_t, 16> ping{1, 2, 3};
  EXPECT_EQ((*companion)->write(ping).error(), IoError::NoPeer);
  ASSERT_TRUE((*vehicle)->write(ping));
  std::array<std::uint8_t, 64> buf{};
  auto n = (*companion)->read(buf, 1000);
  ASSERT_TRUE(n);
  EXPECT_EQ(*n, ping.size());
  EXPECT_TRUE((*companion)->has_peer());
  ASSERT_TRUE((*companion)->write(std::span<const std::uint8_t>(ping).first(3)));
  auto m = (*vehicle)->read(buf, 1000);
  ASSERT_TRUE(m);
  EXPECT_EQ(*m, 3U);
  EXPECT_EQ(*(*vehicle)->read(buf, 0), 0U);
}

TEST(Transport, UdpBindsLoopbackUnlessToldAndAFixedRemoteRefusesOthers) {
  // udp::PORT binds 127.0.0.1, udp:*:PORT every interface.
  auto bound_to = [](const ByteTransport& t) {
    sockaddr_in a{};
    socklen_t len = sizeof a;
    EXPECT_EQ(::getsockname(t.fd(), reinterpret_cast<sockaddr*>(&a), &len), 0);
    return ntohl(a.sin_addr.s_addr);
  };
  auto lo = open_transport("udp::0");
  ASSERT_TRUE(lo);
  EXPECT_EQ(bound_to(**lo), INADDR_LOOPBACK);
  auto any = open_transport("udp:*:0");
  ASSERT_TRUE(any);
  EXPECT_EQ(bound_to(**any), INADDR_ANY);
  // A socket whose remote is the "vehicle" drops a third party's datagrams, and counts them.
  auto vehicle = UdpSocket::open("127.0.0.1", 0);
  auto intruder = UdpSocket::open("127.0.0.1", 0);
  ASSERT_TRUE(vehicle && intruder);
  auto companion = UdpSocket::open("127.0.0.1", 0, "127.0.0.1", (*vehicle)->local_port());
  ASSERT_TRUE(companion);
  const std::uint16_t cport = (*companion)->local_port();
  auto to_companion = UdpSocket::open("127.0.0.1", 0, "127.0.0.1", cport);  // another port
  ASSERT_TRUE(to_companion);
  std::array<std::uint8_t, 4> evil{6, 6, 6, 6};
  ASSERT_TRUE((*to_companion)->write(evil));
  std::array<std::uint8_t, 64> buf{};
  EXPECT_EQ(*(*companion)->read(buf, 1000), 0U);  // dropped
  EXPECT_EQ((*companion)->foreign_datagrams(), 1U);
  // The configured remote's datagram gets through.
  ASSERT_TRUE((*companion)->write(evil));  // teaches nothing: the remote is fixed
  ASSERT_EQ(*(*vehicle)->read(buf, 1000), 4U);
  ASSERT_TRUE((*vehicle)->write(std::span<const std::uint8_t>(evil).first(2)));
  EXPECT_EQ(*(*companion)->read(buf, 1000), 2U);
  EXPECT_EQ((*companion)->foreign_datagrams(), 1U);
}

TEST(Transport, SpecStrings) {
  auto u = open_transport("udp:127.0.0.1:0");
  ASSERT_TRUE(u);
  EXPECT_EQ((*u)->describe().rfind("udp:", 0), 0U);
  EXPECT_TRUE(open_transport("udp:127.0.0.1:0:127.0.0.1:14580"));
  EXPECT_EQ(open_transport("udp:127.0.0.1:notaport").error(), IoError::BadSpec);
  EXPECT_EQ(open_transport("udp:300.1.1.1:0").error(), IoError::BadSpec);
  EXPECT_EQ(open_transport("tcp:1.2.3.4:5").error(), IoError::BadSpec);
  EXPECT_EQ(open_transport("serial:/dev/ttyS0").error(), IoError::BadSpec);
  EXPECT_EQ(open_transport("serial:/dev/airdock-none:115200").error(), IoError::OpenFailed);
  EXPECT_EQ(open_transport("udp:127.0.0.1:0:127.0.0.1:0").error(), IoError::BadSpec);
}

// A 640 x 480 camera frame is 307 kB in six datagrams, sent before the reader drains them (the SIL
// lock-step): the receive buffer must hold it, and must be raised past the 212 kB default.
TEST(Transport, UdpReceiveBufferHoldsAWholeCameraFrame) {
  auto rx = UdpSocket::open("127.0.0.1", 0);
  ASSERT_TRUE(rx);
  const std::size_t want = 2 * 640 * 480;
  const std::size_t got = (*rx)->set_receive_buffer(want);
  if (got < want) {
    ASSERT_NE(::geteuid(), 0u) << "root may force the buffer (SO_RCVBUFFORCE), got " << got;
    GTEST_SKIP() << "not root and net.core.rmem_max below " << want << " (got " << got << ")";
  }
  auto tx = UdpSocket::open("127.0.0.1", 0, "127.0.0.1", (*rx)->local_port());
  ASSERT_TRUE(tx);
  std::vector<std::uint8_t> d(60'028);
  for (int k = 0; k < 6; ++k) {
    d[0] = static_cast<std::uint8_t>(k);
    ASSERT_TRUE((*tx)->write(d));
  }
  std::vector<std::uint8_t> buf(65'536);
  for (int k = 0; k < 6; ++k) {
    auto n = (*rx)->read(buf, 1000);
    ASSERT_TRUE(n);
    ASSERT_EQ(*n, d.size()) << "datagram " << k << " lost";
    EXPECT_EQ(buf[0], k);
  }
}

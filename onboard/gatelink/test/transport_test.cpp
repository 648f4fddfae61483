// SPDX-License-Identifier: MIT
// Transport tests on the host: the UDP transport end to end on loopback, its wire format, spec
// parsing, and SocketCAN's errors on a host without CAN (the SocketCAN data path is tested in the
// VM, hil_tests/vm, by gatelink_vm_tests).
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>

#include "gatelink/socketcan.hpp"
#include "gatelink/udp.hpp"

namespace airdock::gatelink {
namespace {

gatecan::CanFrame frame(std::uint32_t id, std::uint8_t dlc, std::uint8_t seed) {
  gatecan::CanFrame f;
  f.id = id;
  f.dlc = dlc;
  for (std::uint8_t i = 0; i < 8; ++i) f.data[i] = static_cast<std::uint8_t>(seed + i * 17);
  return f;
}

TEST(UdpWire, PackUnpackRoundTripAndLayout) {
  const auto f = frame(0x101, 8, 3);
  std::uint8_t buf[kUdpFrameBytes];
  udp_pack(f, buf);
  EXPECT_EQ(buf[0], 0x01);
  EXPECT_EQ(buf[1], 0x01);
  EXPECT_EQ(buf[2], 0);
  EXPECT_EQ(buf[4], 8);
  EXPECT_EQ(buf[8], 3);
  gatecan::CanFrame g;
  ASSERT_TRUE(udp_unpack(buf, sizeof buf, g));
  EXPECT_EQ(g.id, f.id);
  EXPECT_EQ(g.dlc, f.dlc);
  EXPECT_EQ(0, std::memcmp(g.data, f.data, 8));
}

TEST(UdpWire, RejectsWrongSizeBigIdAndDlc) {
  std::uint8_t buf[kUdpFrameBytes + 1] = {};
  gatecan::CanFrame g;
  EXPECT_FALSE(udp_unpack(buf, kUdpFrameBytes - 1, g));
  EXPECT_FALSE(udp_unpack(buf, kUdpFrameBytes + 1, g));
  buf[1] = 0x08;  // id 0x800: not 11-bit
  EXPECT_FALSE(udp_unpack(buf, kUdpFrameBytes, g));
  buf[1] = 0;
  buf[4] = 9;
  EXPECT_FALSE(udp_unpack(buf, kUdpFrameBytes, g));
}

TEST(UdpTransport, FramesCrossLoopbackWithMonotonicReceiveTimes) {
  auto a = UdpTransport::open(0, 1);  // ephemeral ports; peers set below
  ASSERT_TRUE(a.has_value());
  auto b = UdpTransport::open(0, (*a)->local_port());
  ASSERT_TRUE(b.has_value());
  auto a2 = UdpTransport::open(0, (*b)->local_port());
  ASSERT_TRUE(a2.has_value());
  auto& tx = *a2.value();
  auto& rx = *b.value();
  const micros_t before = monotonic_now_us();
  for (std::uint8_t i = 0; i < 20; ++i)
    ASSERT_TRUE(tx.send(frame(0x0A0 + i, i % 9, i)).has_value());
  for (std::uint8_t i = 0; i < 20; ++i) {
    auto item = rx.receive(1'000'000);
    ASSERT_TRUE(item.has_value()) << to_string(item.error());
    EXPECT_EQ(item->kind, RxItem::Kind::Frame);
    EXPECT_EQ(item->frame.id, 0x0A0u + i);
    EXPECT_EQ(item->frame.dlc, i % 9);
    EXPECT_EQ(item->frame.data[0], i);
    EXPECT_GE(item->rx_time_us, before - 1000);
    EXPECT_LE(item->rx_time_us, monotonic_now_us());
  }
  auto none = rx.receive(1000);
  ASSERT_FALSE(none.has_value());
  EXPECT_EQ(none.error(), TransportError::Timeout);
}

TEST(UdpTransport, MalformedDatagramsAreCountedAndSkipped) {
  auto rx = UdpTransport::open(0, 9);
  ASSERT_TRUE(rx.has_value());
  const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(s, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons((*rx)->local_port());
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const std::uint8_t junk[5] = {1, 2, 3, 4, 5};
  ASSERT_EQ(::sendto(s, junk, sizeof junk, 0, reinterpret_cast<sockaddr*>(&to), sizeof to), 5);
  std::uint8_t good[kUdpFrameBytes];
  udp_pack(frame(0x100, 8, 9), good);
  ASSERT_EQ(::sendto(s, good, sizeof good, 0, reinterpret_cast<sockaddr*>(&to), sizeof to), 16);
  ::close(s);
  auto item = (*rx)->receive(1'000'000);
  ASSERT_TRUE(item.has_value());
  EXPECT_EQ(item->frame.id, 0x100u);
  EXPECT_EQ((*rx)->malformed(), 1u);
}

TEST(UdpTransport, TheCompanionSideTakesFramesOnlyFromItsGate) {
  // The gate (its own port) and the companion's side as dock_onboard opens it.
  auto gate = UdpTransport::open(0, 9);
  ASSERT_TRUE(gate.has_value());
  TransportError e{};
  auto onboard =
      open_transport("udp:0:" + std::to_string((*gate)->local_port()), Side::Onboard, &e);
  ASSERT_TRUE(onboard) << to_string(e);
  auto* rx = dynamic_cast<UdpTransport*>(onboard.get());
  ASSERT_NE(rx, nullptr);
  (*gate)->set_peer_port(rx->local_port());
  // A third party on loopback sends a well-formed frame: dropped and counted.
  auto intruder = UdpTransport::open(0, rx->local_port());
  ASSERT_TRUE(intruder.has_value());
  ASSERT_TRUE((*intruder)->send(frame(0x0C0, 8, 1)).has_value());
  ASSERT_TRUE((*gate)->send(frame(0x0A1, 8, 2)).has_value());
  auto item = rx->receive(1'000'000);
  ASSERT_TRUE(item.has_value()) << to_string(item.error());
  EXPECT_EQ(item->frame.id, 0x0A1u);  // the gate's, the intruder's skipped
  EXPECT_EQ(rx->foreign(), 1u);
  EXPECT_EQ(rx->receive(1000).error(), TransportError::Timeout);
  // The gate's side (opened as the emulator and tests do) stays open to injectors, as a CAN bus
  // has no sender addresses.
  auto gate_side = open_transport("udp:0:9", Side::Gate, &e);
  ASSERT_TRUE(gate_side);
  auto* g = dynamic_cast<UdpTransport*>(gate_side.get());
  auto injector = UdpTransport::open(0, g->local_port());
  ASSERT_TRUE(injector.has_value());
  ASSERT_TRUE((*injector)->send(frame(0x0C0, 8, 3)).has_value());
  auto got = g->receive(1'000'000);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->frame.id, 0x0C0u);
  EXPECT_EQ(g->foreign(), 0u);
}

TEST(TransportSpec, ParsesUdpSpecsAndRejectsBadOnes) {
  TransportError e{};
  auto t = open_transport("udp:0:47999", Side::Onboard, &e);
  ASSERT_TRUE(t);
  EXPECT_NE(t->name().find("->47999"), std::string::npos);
  EXPECT_FALSE(open_transport("udp:abc:1", Side::Onboard, &e));
  EXPECT_EQ(e, TransportError::BadAddress);
  EXPECT_FALSE(open_transport("tcp:1", Side::Onboard, &e));
  EXPECT_EQ(e, TransportError::BadAddress);
  EXPECT_FALSE(open_transport("udp:65535", Side::Gate, &e));
  EXPECT_EQ(e, TransportError::BadAddress);
}

TEST(SocketCan, OpenOfMissingInterfaceIsASpecificError) {
  // On this build host (no PF_CAN) the error is Unsupported; on a kernel with CAN it is
  // NoSuchInterface. Either way never a crash or a generic failure.
  auto t = SocketCanTransport::open("airdock_none0");
  ASSERT_FALSE(t.has_value());
  EXPECT_TRUE(t.error() == TransportError::Unsupported ||
              t.error() == TransportError::NoSuchInterface)
      << to_string(t.error());
  auto too_long = SocketCanTransport::open(std::string(40, 'x'));
  ASSERT_FALSE(too_long.has_value());
  EXPECT_EQ(too_long.error(), TransportError::NoSuchInterface);
}

}  // namespace
}  // namespace airdock::gatelink

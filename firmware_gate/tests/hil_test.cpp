// SPDX-License-Identifier: MIT
// Tests that need a physical gate board (label `hil`): an ST-Link (USB vendor 0x0483) to flash
// it and a SocketCAN interface (AIRDOCK_GATE_CAN, default can0: a USB-CAN adapter) to talk to it.
// Without both, each test skips and says which one is missing. With both: the board answers
// RequestInfo with its GateInfo pages and streams GateStatus at 50 Hz.
#include <gtest/gtest.h>

#include <dirent.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include "gatecan/gatecan.hpp"

namespace airdock::gate {
namespace {

namespace gc = airdock::gatecan;

bool stlink_attached() {
  DIR* d = opendir("/sys/bus/usb/devices");
  if (d == nullptr) return false;
  bool found = false;
  while (dirent* e = readdir(d)) {
    std::ifstream v(std::string("/sys/bus/usb/devices/") + e->d_name + "/idVendor");
    std::string vendor;
    if (v >> vendor && vendor == "0483") found = true;  // STMicroelectronics (ST-Link V2/V3)
  }
  closedir(d);
  return found;
}

std::string can_ifname() {
  const char* env = std::getenv("AIRDOCK_GATE_CAN");
  return env != nullptr ? env : "can0";
}

bool can_interface_up(const std::string& ifname) {
  std::ifstream f("/sys/class/net/" + ifname + "/operstate");
  std::string state;
  return (f >> state) && state != "down";
}

std::string missing_hardware() {
  std::string why;
  if (!stlink_attached()) why += "no ST-Link on USB (vendor 0483); ";
  if (!can_interface_up(can_ifname())) {
    why += "no SocketCAN interface '" + can_ifname() + "' up (set AIRDOCK_GATE_CAN); ";
  }
  return why;
}

int open_can(const std::string& ifname) {
  const int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (s < 0) return -1;
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, ifname.c_str(), IFNAMSIZ - 1);
  if (ioctl(s, SIOCGIFINDEX, &ifr) < 0) {
    close(s);
    return -1;
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  timeval tv{0, 100'000};
  setsockopt(s, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  if (bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) {
    close(s);
    return -1;
  }
  return s;
}

TEST(GateHil, BoardAnswersRequestInfoAndStreamsStatus) {
  const std::string why = missing_hardware();
  if (!why.empty()) GTEST_SKIP() << "needs a gate board: " << why;
  const int s = open_can(can_ifname());
  ASSERT_GE(s, 0) << "cannot open " << can_ifname();
  gc::Sender tx;
  gc::Receiver rx(gc::Direction::GateToOnboard);
  int info = 0, status = 0;
  bool sent = false;
  const int pages = static_cast<int>(gc::InfoPage::Count);
  for (int i = 0; i < 200 && (info < pages || status < 10); ++i) {
    can_frame in{};
    if (read(s, &in, sizeof in) != static_cast<ssize_t>(sizeof in)) continue;
    gc::CanFrame g;
    g.id = in.can_id & CAN_SFF_MASK;
    g.dlc = in.can_dlc;
    std::memcpy(g.data, in.data, 8);
    if (rx.accept(g, i * 10'000) != gc::Verdict::Accepted) continue;
    info += g.id == static_cast<std::uint32_t>(gc::MsgId::GateInfo);
    status += g.id == static_cast<std::uint32_t>(gc::MsgId::GateStatus);
    // RequestInfo is a request frame: stamped with the gate clock of the GateTime just heard.
    if (!sent && g.id == static_cast<std::uint32_t>(gc::MsgId::GateTime)) {
      const auto t = gc::decode<gc::GateTime>(g);
      const gc::CanFrame f =
          tx.make(gc::GateCommand{gc::Command::RequestInfo, 0, 0}, t->gate_time_us);
      can_frame out{};
      out.can_id = f.id;
      out.can_dlc = f.dlc;
      std::memcpy(out.data, f.data, 8);
      ASSERT_EQ(write(s, &out, sizeof out), static_cast<ssize_t>(sizeof out));
      sent = true;
    }
  }
  close(s);
  EXPECT_GE(info, pages);
  EXPECT_GE(status, 10);
}

}  // namespace
}  // namespace airdock::gate

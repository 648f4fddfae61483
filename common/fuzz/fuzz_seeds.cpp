// SPDX-License-Identifier: MIT
// Writes the fuzz seed corpora: one valid frame of every message (frame_decoder, with its candump
// text after it), and for the receiver harness a run of valid frames with advancing counters, a
// duplicate, a jump, and a reboot pattern. Usage: gatecan_fuzz_seeds <corpus dir>.
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "gatecan/gatecan.hpp"

namespace gc = airdock::gatecan;

namespace {

bool write(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  return std::fclose(f) == 0 && ok;
}

std::vector<std::uint8_t> decoder_seed(const gc::CanFrame& f) {
  std::vector<std::uint8_t> b = {static_cast<std::uint8_t>(f.id),
                                 static_cast<std::uint8_t>(f.id >> 8), f.dlc};
  b.insert(b.end(), f.data, f.data + 8);
  char text[64];
  const std::size_t n = gc::format_candump(f, text, sizeof text);
  b.insert(b.end(), text, text + n);
  return b;
}

void receiver_record(std::vector<std::uint8_t>& b, std::uint16_t dt64, std::uint8_t flags,
                     const gc::CanFrame& f) {
  b.push_back(static_cast<std::uint8_t>(dt64));
  b.push_back(static_cast<std::uint8_t>(dt64 >> 8));
  b.push_back(flags);
  b.push_back(static_cast<std::uint8_t>(f.id));
  b.push_back(static_cast<std::uint8_t>(f.id >> 8));
  b.push_back(f.dlc);
  b.insert(b.end(), f.data + 2, f.data + 8);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <corpus dir>\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  gc::Sender s;
  std::vector<gc::CanFrame> frames;
  frames.push_back(s.make(gc::GateCommand{gc::Command::Arm, 0, 0x12345678u}, 0x12345678u));
  frames.push_back(s.make(gc::OnboardHeartbeat{gc::MissionPhase::Approach, 1, 123456u}));
  frames.push_back(s.make(gc::ParamSet{0, 0, 4500}, 0x12345678u));
  frames.push_back(s.make(gc::ParamGet{8, 4}));
  frames.push_back(s.make(gc::ParamAck{0, gc::ParamStatus::Ok, 3, 4500}));
  frames.push_back(s.make(gc::GateStatus{gc::GateState::Armed, 0x0C, 0, -250, 90}));
  frames.push_back(s.make(gc::GateTime{0xFFFFFF00u, 120}));
  frames.push_back(s.make(gc::GateCounters{gc::CounterIndex::RxBadCrc, 7}));
  frames.push_back(s.make(gc::GateInfo{gc::InfoPage::ConfigHash, 0xDEADBEEFu, 0}));
  frames.push_back(s.make(gc::GateEvent{gc::Event::Contact, 0, 0x01020304u}));
  frames.push_back(s.make(gc::BenchLoadCell{-123456, 9}));
  int ok = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "/msg_%03X", static_cast<unsigned>(frames[i].id));
    ok += write(dir + "/frame_decoder" + name, decoder_seed(frames[i])) ? 0 : 1;
  }
  // Receiver: 20 status frames in order (flags 1: re-protect with counter = flags >> 4), then a
  // duplicate, a jump of 5, a backwards time step, and a reset.
  std::vector<std::uint8_t> seq;
  for (std::uint8_t c = 0; c < 20; ++c) {
    receiver_record(seq, 312, static_cast<std::uint8_t>(1u | ((c & 0x0Fu) << 4)), frames[5]);
  }
  receiver_record(seq, 312, static_cast<std::uint8_t>(1u | (3u << 4)), frames[5]);
  receiver_record(seq, 312, static_cast<std::uint8_t>(1u | (9u << 4)), frames[5]);
  receiver_record(seq, 312, static_cast<std::uint8_t>(1u | 2u | (10u << 4)), frames[6]);
  receiver_record(seq, 30000, static_cast<std::uint8_t>(1u | (0u << 4)), frames[5]);
  receiver_record(seq, 10, static_cast<std::uint8_t>(1u | 4u | (5u << 4)), frames[0]);
  ok += write(dir + "/receiver/sequence", seq) ? 0 : 1;
  std::vector<std::uint8_t> mixed;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    receiver_record(mixed, 100, static_cast<std::uint8_t>(1u | ((i & 0x0Fu) << 4)), frames[i]);
    receiver_record(mixed, 100, 0, frames[i]);  // raw, as encoded
  }
  ok += write(dir + "/receiver/mixed", mixed) ? 0 : 1;
  return ok == 0 ? 0 : 1;
}

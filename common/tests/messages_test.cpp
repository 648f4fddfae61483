// SPDX-License-Identifier: MIT
#include "gatecan/messages.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>

#include "golden_table.hpp"

using namespace airdock::gatecan;

namespace {

const Freshness kGoldenClock = Freshness::at(golden::kGateTimeUs);

std::string dump_of(const CanFrame& f) {
  char dump[40];
  format_candump(f, dump, sizeof dump);
  return dump;
}

std::string line_of(const CanFrame& f) {
  char text[256];
  EXPECT_GT(to_text(f, text, sizeof text, kGoldenClock), 0u);
  return dump_of(f) + "  " + text;
}

// The verdict a fresh receiver of the frame's direction gives it at the golden gate clock.
Verdict fresh_verdict(const CanFrame& f) {
  const MessageInfo* m = find_message(f.id);
  Receiver rx(m != nullptr ? m->direction : Direction::OnboardToGate);
  return rx.accept(f, golden::kGateTimeUs);
}

// The whole vector file as golden_table.hpp makes it (the header comment excepted).
std::vector<std::string> generated_lines() {
  std::vector<std::string> out;
  std::ostringstream head;
  head << "@gate_time_us=" << golden::kGateTimeUs;
  out.push_back(head.str());
  for (const auto& f : golden::frames()) out.push_back(line_of(f));
  for (const auto& r : golden::rejected()) {
    std::ostringstream l;
    l << '!' << dump_of(r.frame) << "  " << to_string(fresh_verdict(r.frame)) << "  (" << r.why
      << ')';
    out.push_back(l.str());
  }
  for (const auto& s : golden::sequence()) {
    std::ostringstream l;
    l << '~' << s.gate_time_us << ' ' << dump_of(s.frame) << "  " << to_string(s.verdict);
    out.push_back(l.str());
  }
  return out;
}

std::vector<std::string> read_vector_lines(char kind = ' ') {
  std::ifstream in(AIRDOCK_GOLDEN_VECTORS);
  std::vector<std::string> lines;
  std::string l;
  while (std::getline(in, l)) {
    if (l.empty() || l[0] == '#') continue;
    const bool marked = l[0] == '@' || l[0] == '!' || l[0] == '~';
    if (kind == '*' || (kind == ' ' && !marked) || (kind != ' ' && l[0] == kind))
      lines.push_back(l);
  }
  return lines;
}

}  // namespace

// The committed vector file is exactly what golden_table.hpp makes (regenerate with
// AIRDOCK_PRINT_GOLDEN=1 ./common_messages_test --gtest_filter=Golden.* after a deliberate change).
TEST(Golden, EncodeMatchesCommittedVectors) {
  const auto want = generated_lines();
  if (std::getenv("AIRDOCK_PRINT_GOLDEN")) {
    for (const auto& l : want) std::printf("%s\n", l.c_str());
  }
  const auto lines = read_vector_lines('*');
  ASSERT_EQ(lines.size(), want.size()) << "golden file: " << AIRDOCK_GOLDEN_VECTORS;
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_EQ(want[i], lines[i]);
}

// Each negative vector fails for the reason it was built for, and one reason only.
TEST(Golden, NegativeVectorsFailForTheirOwnReason) {
  const auto rej = golden::rejected();
  const Verdict expected[] = {
      Verdict::UnknownId,    Verdict::WrongDlc,     Verdict::WrongDlc,   Verdict::BadVersion,
      Verdict::BadVersion,   Verdict::BadCrc,       Verdict::BadCrc,     Verdict::BadPayload,
      Verdict::BadPayload,   Verdict::BadPayload,   Verdict::BadPayload, Verdict::BadPayload,
      Verdict::BadPayload,   Verdict::BadPayload,   Verdict::BadPayload, Verdict::BadPayload,
      Verdict::StaleCounter, Verdict::StaleCounter, Verdict::BadCrc,     Verdict::StaleCounter};
  ASSERT_EQ(rej.size(), sizeof expected / sizeof expected[0]);
  for (std::size_t i = 0; i < rej.size(); ++i)
    EXPECT_EQ(fresh_verdict(rej[i].frame), expected[i]) << rej[i].why;
}

// One gate-side receiver judges the sequence in order (replays, reordering, stale counters).
TEST(Golden, SequenceVerdicts) {
  Receiver rx(Direction::OnboardToGate);
  for (const auto& s : golden::sequence()) {
    EXPECT_EQ(rx.accept(s.frame, s.gate_time_us), s.verdict)
        << dump_of(s.frame) << " at " << s.gate_time_us;
  }
}

TEST(Golden, CoversEveryMessage) {
  std::set<std::uint32_t> ids;
  for (const auto& f : golden::frames()) ids.insert(f.id);
  EXPECT_EQ(ids.size(), kMessageCount);
}

TEST(Golden, DecodeCommittedBytes) {
  for (const auto& l : read_vector_lines()) {
    CanFrame f;
    ASSERT_TRUE(parse_candump(l.substr(0, l.find(' ')).c_str(), f)) << l;
    ASSERT_TRUE(check_frame(f, kGoldenClock).has_value()) << l;
    char text[256];
    to_text(f, text, sizeof text, kGoldenClock);
    EXPECT_EQ(l.substr(l.find("  ") + 2), std::string(text));
  }
}

TEST(Table, EveryMsgIdIsFoundAndSorted) {
  const MessageInfo* t = message_table();
  for (std::size_t i = 0; i < kMessageCount; ++i) {
    EXPECT_EQ(find_message(static_cast<std::uint32_t>(t[i].id)), &t[i]);
    EXPECT_LE(t[i].payload_bytes, kMaxPayload);
    EXPECT_LE(t[i].max_counter_delta, 15);
  }
  EXPECT_EQ(find_message(0x7FF), nullptr);
  std::set<std::uint16_t> data_ids;
  for (std::size_t i = 0; i < kMessageCount; ++i) data_ids.insert(t[i].data_id);
  EXPECT_EQ(data_ids.size(), kMessageCount) << "data IDs must be unique";
}

namespace {
template <typename M, typename Gen>
void round_trip(Gen gen, std::mt19937& rng) {
  for (int k = 0; k < 500; ++k) {
    const M m = gen(rng);
    const auto counter = static_cast<std::uint8_t>(rng() & 0x0F);
    const CanFrame f = encode(m, counter);
    EXPECT_EQ(frame_counter(f), counter);
    // Request frames: decoded against a gate clock within 127 ticks of their FV.
    Freshness fresh{};
    if constexpr (IdOf<M>::request) {
      fresh = Freshness{true, static_cast<std::uint16_t>(m.freshness + 100)};
    }
    auto d = decode<M>(f, fresh);
    ASSERT_TRUE(d.has_value()) << to_string(d.error());
    const CanFrame again = encode(*d, counter);
    EXPECT_TRUE(again == f);
  }
}
template <typename E>
E pick(std::mt19937& rng, int first) {
  const int n = static_cast<int>(E::Count) - first;
  return static_cast<E>(first + static_cast<int>(rng() % static_cast<unsigned>(n)));
}
}  // namespace

TEST(Codec, RandomRoundTrips) {
  std::mt19937 rng(7);
  auto u8 = [](std::mt19937& r) { return static_cast<std::uint8_t>(r()); };
  round_trip<GateCommand>(
      [&](auto& r) {
        return GateCommand{pick<Command>(r, 1), u8(r), static_cast<std::uint32_t>(r())};
      },
      rng);
  round_trip<OnboardHeartbeat>(
      [&](auto& r) {
        return OnboardHeartbeat{pick<MissionPhase>(r, 0), u8(r), static_cast<std::uint32_t>(r())};
      },
      rng);
  round_trip<ParamSet>(
      [&](auto& r) {
        return ParamSet{u8(r), u8(r), static_cast<std::int32_t>(r())};
      },
      rng);
  round_trip<ParamGet>([&](auto& r) { return ParamGet{u8(r), u8(r)}; }, rng);
  round_trip<ParamAck>(
      [&](auto& r) {
        return ParamAck{u8(r), pick<ParamStatus>(r, 0), static_cast<std::uint8_t>(r() & 15),
                        static_cast<std::int32_t>(r())};
      },
      rng);
  round_trip<GateStatus>(
      [&](auto& r) {
        return GateStatus{pick<GateState>(r, 0), u8(r), u8(r), static_cast<std::int16_t>(r()),
                          u8(r)};
      },
      rng);
  round_trip<GateTime>(
      [&](auto& r) {
        return GateTime{static_cast<std::uint32_t>(r()), static_cast<std::uint16_t>(r())};
      },
      rng);
  round_trip<GateCounters>(
      [&](auto& r) {
        return GateCounters{pick<CounterIndex>(r, 0), static_cast<std::uint32_t>(r())};
      },
      rng);
  round_trip<GateInfo>(
      [&](auto& r) {
        return GateInfo{pick<InfoPage>(r, 0), static_cast<std::uint32_t>(r()), u8(r)};
      },
      rng);
  round_trip<GateEvent>(
      [&](auto& r) {
        return GateEvent{pick<Event>(r, 1), u8(r), static_cast<std::uint32_t>(r())};
      },
      rng);
  round_trip<BenchLoadCell>(
      [&](auto& r) {
        return BenchLoadCell{static_cast<std::int32_t>(r()), static_cast<std::uint16_t>(r())};
      },
      rng);
}

// The signal table describes the same bits the typed codec writes.
TEST(Codec, SignalTableMatchesStructFields) {
  const CanFrame f = encode(GateStatus{GateState::Closing, 0xA5, 0x3C, -12345, 200}, 3);
  const MessageInfo* m = find_message(f.id);
  ASSERT_NE(m, nullptr);
  ASSERT_EQ(m->signal_count, 5);
  EXPECT_EQ(read_signal(f, m->signals[0]), static_cast<int>(GateState::Closing));
  EXPECT_EQ(read_signal(f, m->signals[1]), 0xA5);
  EXPECT_EQ(read_signal(f, m->signals[2]), 0x3C);
  EXPECT_EQ(read_signal(f, m->signals[3]), -12345);
  EXPECT_EQ(read_signal(f, m->signals[4]), 200);
  const CanFrame a = encode(ParamAck{7, ParamStatus::OutOfRange, 9, -5}, 1);
  const MessageInfo* am = find_message(a.id);
  EXPECT_EQ(read_signal(a, am->signals[1]), static_cast<int>(ParamStatus::OutOfRange));
  EXPECT_EQ(read_signal(a, am->signals[2]), 9);
  EXPECT_EQ(read_signal(a, am->signals[3]), -5);
}

TEST(Codec, RejectsEachBadFrameWithItsOwnError) {
  const CanFrame good = encode(GateCommand{Command::Tare, 1, 0}, 2);
  const Freshness fresh{true, 1};
  ASSERT_TRUE(decode<GateCommand>(good, fresh).has_value());
  EXPECT_EQ(decode<GateCommand>(good).error(), DecodeError::NoFreshness);
  EXPECT_EQ(decode<GateCommand>(good, Freshness{true, 1 + 256}).error(), DecodeError::BadCrc);

  CanFrame other = encode(GateEvent{Event::Contact, 0, 1}, 0);
  EXPECT_EQ(decode<GateCommand>(other).error(), DecodeError::WrongId);

  CanFrame unknown = good;
  unknown.id = 0x7FF;
  EXPECT_EQ(check_frame(unknown).error(), DecodeError::WrongId);

  CanFrame short_dlc = good;
  short_dlc.dlc = 7;
  EXPECT_EQ(decode<GateCommand>(short_dlc, fresh).error(), DecodeError::WrongDlc);
  CanFrame long_dlc = good;
  long_dlc.dlc = 9;  // impossible on the wire, must still be safe
  EXPECT_EQ(decode<GateCommand>(long_dlc, fresh).error(), DecodeError::WrongDlc);

  CanFrame version = good;
  version.data[1] = static_cast<std::uint8_t>((1u << 4) | frame_counter(good));
  version.data[0] = frame_crc(version, find_message(good.id)->data_id, 1);
  EXPECT_EQ(decode<GateCommand>(version, fresh).error(), DecodeError::BadVersion);

  CanFrame crc = good;
  crc.data[5] ^= 0x40;
  EXPECT_EQ(decode<GateCommand>(crc, fresh).error(), DecodeError::BadCrc);

  CanFrame payload = good;
  payload.data[2] = 0xEE;  // no such command
  payload.data[0] = frame_crc(payload, find_message(good.id)->data_id, 1);
  EXPECT_EQ(decode<GateCommand>(payload, fresh).error(), DecodeError::BadPayload);
  CanFrame zero = good;
  zero.data[2] = 0;  // commands start at 1
  zero.data[0] = frame_crc(zero, find_message(good.id)->data_id, 1);
  EXPECT_EQ(decode<GateCommand>(zero, fresh).error(), DecodeError::BadPayload);
}

TEST(Codec, RandomBytesNeverCrashAndRarelyPass) {
  std::mt19937 rng(3);
  int passed = 0;
  for (int k = 0; k < 20000; ++k) {
    CanFrame f{};
    f.id = rng() % 0x800;
    f.dlc = static_cast<std::uint8_t>(rng() % 9);
    for (auto& b : f.data) b = static_cast<std::uint8_t>(rng());
    char text[256];
    to_text(f, text, sizeof text);
    if (check_frame(f).has_value()) ++passed;
  }
  // Unknown IDs dominate; of frames with a known ID and DLC about 1/256 pass the CRC by chance.
  EXPECT_LT(passed, 20);
}

TEST(Candump, ParseAndFormat) {
  CanFrame f;
  ASSERT_TRUE(parse_candump("0C0#0102030405060708", f));
  EXPECT_EQ(f.id, 0x0C0u);
  EXPECT_EQ(f.dlc, 8);
  EXPECT_EQ(f.data[7], 8);
  char out[32];
  format_candump(f, out, sizeof out);
  EXPECT_STREQ(out, "0C0#0102030405060708");
  ASSERT_TRUE(parse_candump("123#", f));
  EXPECT_EQ(f.dlc, 0);
  ASSERT_TRUE(parse_candump("7FF#01.02", f));
  EXPECT_EQ(f.dlc, 2);
  EXPECT_FALSE(parse_candump("800#00", f));                  // not an 11-bit ID
  EXPECT_FALSE(parse_candump("12#0", f));                    // odd hex digit
  EXPECT_FALSE(parse_candump("0C0#010203040506070809", f));  // 9 bytes
  EXPECT_FALSE(parse_candump("xyz#00", f));
  EXPECT_FALSE(parse_candump("0C00", f));
  EXPECT_FALSE(parse_candump(nullptr, f));
}

TEST(Text, TruncatesSafely) {
  const CanFrame f = encode(GateStatus{GateState::Armed, 1, 2, 3, 4}, 1);
  char tiny[8];
  const std::size_t n = to_text(f, tiny, sizeof tiny);
  EXPECT_EQ(n, 7u);
  EXPECT_EQ(tiny[7], '\0');
  CanFrame bad = f;
  bad.data[0] ^= 1;
  char buf[64];
  EXPECT_EQ(to_text(bad, buf, sizeof buf), 0u);
}

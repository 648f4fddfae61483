// SPDX-License-Identifier: MIT
#include "gatecan/link.hpp"

#include <gtest/gtest.h>

using namespace airdock::gatecan;
using airdock::micros_t;

namespace {
CanFrame status_frame(std::uint8_t counter) {
  return encode(GateStatus{GateState::Open, 0, 0, 0, 0}, counter);
}
}  // namespace

TEST(Receiver, AcceptsASequenceAndCountsLosses) {
  Receiver rx(Direction::GateToOnboard);
  micros_t t = 0;
  for (int i = 0; i < 40; ++i)
    EXPECT_EQ(rx.accept(status_frame(i & 15), t += 20'000), Verdict::Accepted);
  EXPECT_EQ(rx.counters().accepted, 40u);
  EXPECT_EQ(rx.counters().lost_frames, 0u);
  // Skip two frames (last counter 7 -> 10): accepted, 2 lost.
  EXPECT_EQ(rx.accept(status_frame(10), t += 60'000), Verdict::Accepted);
  EXPECT_EQ(rx.counters().lost_frames, 2u);
}

TEST(Receiver, EachBadClassHasItsOwnCounter) {
  Receiver rx(Direction::GateToOnboard);
  micros_t t = 1000;
  ASSERT_EQ(rx.accept(status_frame(0), t), Verdict::Accepted);

  CanFrame crc = status_frame(1);
  crc.data[4] ^= 1;
  EXPECT_EQ(rx.accept(crc, t += 1), Verdict::BadCrc);

  CanFrame dlc = status_frame(1);
  dlc.dlc = 6;
  EXPECT_EQ(rx.accept(dlc, t += 1), Verdict::WrongDlc);

  CanFrame unknown = status_frame(1);
  unknown.id = 0x555;
  EXPECT_EQ(rx.accept(unknown, t += 1), Verdict::UnknownId);
  // Ours, but the wrong way round: the onboard side never receives commands.
  EXPECT_EQ(rx.accept(encode(GateCommand{Command::Arm, 0, 0}, 0), t += 1), Verdict::UnknownId);

  CanFrame version = status_frame(1);
  version.data[1] = static_cast<std::uint8_t>((0xF << 4) | 1);
  version.data[0] = frame_crc(version, find_message(version.id)->data_id);
  EXPECT_EQ(rx.accept(version, t += 1), Verdict::BadVersion);

  CanFrame payload = status_frame(1);
  payload.data[2] = 99;  // no such state
  payload.data[0] = frame_crc(payload, find_message(payload.id)->data_id);
  EXPECT_EQ(rx.accept(payload, t += 1), Verdict::BadPayload);

  EXPECT_EQ(rx.accept(status_frame(0), t += 1), Verdict::RepeatedCounter);  // replayed
  EXPECT_EQ(rx.accept(status_frame(9), t += 1), Verdict::StaleCounter);     // jump of 9 > 5

  const RxCounters& c = rx.counters();
  EXPECT_EQ(c.accepted, 1u);
  EXPECT_EQ(c.bad_crc, 1u);
  EXPECT_EQ(c.wrong_dlc, 1u);
  EXPECT_EQ(c.unknown_id, 2u);
  EXPECT_EQ(c.bad_version, 1u);
  EXPECT_EQ(c.bad_payload, 1u);
  EXPECT_EQ(c.repeated_counter, 1u);
  EXPECT_EQ(c.stale_counter, 1u);
  EXPECT_EQ(c.wire(CounterIndex::RxBadCrc), 1u);
  EXPECT_EQ(c.wire(CounterIndex::BusErrors), 0u);
  // The valid next frame still goes through.
  EXPECT_EQ(rx.accept(status_frame(1), t += 1), Verdict::Accepted);
}

TEST(Receiver, RestartedSenderResynchronises) {
  Receiver rx(Direction::GateToOnboard);
  micros_t t = 0;
  for (int i = 0; i < 5; ++i)
    ASSERT_EQ(rx.accept(status_frame(static_cast<std::uint8_t>(i)), t += 20'000),
              Verdict::Accepted);
  // The gate reboots and starts again at counter 12 (jump of 8 from 4).
  EXPECT_EQ(rx.accept(status_frame(12), t += 20'000), Verdict::StaleCounter);
  EXPECT_EQ(rx.accept(status_frame(13), t += 20'000), Verdict::StaleCounter);
  EXPECT_EQ(rx.accept(status_frame(14), t += 20'000), Verdict::Accepted);  // third in a row
  EXPECT_EQ(rx.accept(status_frame(15), t += 20'000), Verdict::Accepted);
}

TEST(Receiver, LongSilenceResynchronises) {
  Receiver rx(Direction::GateToOnboard);
  ASSERT_EQ(rx.accept(status_frame(3), 0), Verdict::Accepted);
  EXPECT_EQ(rx.accept(status_frame(3), kResyncAfter_us + 1), Verdict::Accepted);
}

TEST(Receiver, CountersAreIndependentPerId) {
  Receiver rx(Direction::GateToOnboard);
  EXPECT_EQ(rx.accept(status_frame(0), 0), Verdict::Accepted);
  EXPECT_EQ(rx.accept(encode(GateTime{1, 0}, 0), 1), Verdict::Accepted);
  EXPECT_EQ(rx.accept(status_frame(1), 2), Verdict::Accepted);
}

TEST(Sender, CountsPerIdAndWraps) {
  Sender tx;
  for (int i = 0; i < 20; ++i) EXPECT_EQ(tx.next_counter(MsgId::GateStatus), i & 15);
  EXPECT_EQ(tx.next_counter(MsgId::GateTime), 0);
  const CanFrame f = tx.make(GateEvent{Event::Contact, 0, 5});
  EXPECT_EQ(frame_counter(f), 0);
  Receiver rx(Direction::GateToOnboard);
  EXPECT_EQ(rx.accept(f, 0), Verdict::Accepted);
}

TEST(Counters, Saturate) {
  std::uint32_t c = 0xFFFFFFFEu;
  saturating_increment(c);
  saturating_increment(c);
  EXPECT_EQ(c, 0xFFFFFFFFu);
}

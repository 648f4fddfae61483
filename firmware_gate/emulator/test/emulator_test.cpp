// SPDX-License-Identifier: MIT
// Emulator (GateHost on an outside time line) driven with frames made by common's Sender on a
// simulated clock: the gate clock offset and wrap, the force script driving a contact, every
// frame the gate sends passing common's checks, rejection counters, and the ForceScript parser.
#include "emulator/emulator.hpp"

#include <gtest/gtest.h>

#include "emulator/force_script.hpp"

namespace airdock::emulator {
namespace {
namespace gc = airdock::gatecan;

class Emu : public ::testing::Test {
 protected:
  void make(std::int64_t offset, const ForceScript* script = nullptr) {
    EmulatorOptions o;
    o.gate_clock_offset_us = offset;
    o.script = script;
    o.host.hal.loadcell.noise_n = 0.01f;
    o.host.start_us = gate_start_us(now_, offset);
    emu_ = std::make_unique<Emulator>(o);
  }
  void run(micros_t dur_us) {
    for (micros_t end = now_ + dur_us; now_ < end;) {
      now_ += 1000;
      if (now_ % 100'000 == 0) {
        gc::OnboardHeartbeat hb;
        hb.phase = gc::MissionPhase::Preflight;
        emu_->on_frame(onboard_.make(hb));
      }
      out_.clear();
      emu_->advance_to(now_, out_);
      for (const auto& f : out_) {
        if (rx_.accept(f, now_) != gc::Verdict::Accepted)
          ADD_FAILURE() << "gate sent a frame common rejects";
        if (auto e = gc::decode<gc::GateEvent>(f)) events_.push_back(*e);
        if (auto s = gc::decode<gc::GateStatus>(f)) status_ = *s;
        if (auto t = gc::decode<gc::GateTime>(f)) {
          last_gate_time_ = t->gate_time_us;
          last_gate_time_local_ = now_;
        }
        if (auto c = gc::decode<gc::GateCounters>(f))
          counters_[static_cast<int>(c->index)] = c->value;
      }
    }
  }
  bool saw(gc::Event e) const {
    for (const auto& x : events_) {
      if (x.event == e) return true;
    }
    return false;
  }

  // The gate clock now, from the last GateTime (what request frames are stamped with).
  std::uint32_t gate_now() const {
    return last_gate_time_ + static_cast<std::uint32_t>(now_ - last_gate_time_local_);
  }

  std::unique_ptr<Emulator> emu_;
  gc::Sender onboard_;
  gc::Receiver rx_{gc::Direction::GateToOnboard};
  std::vector<gc::CanFrame> out_;
  std::vector<gc::GateEvent> events_;
  gc::GateStatus status_{};
  std::uint32_t last_gate_time_ = 0;
  micros_t last_gate_time_local_ = 0;
  std::uint32_t counters_[16] = {};
  micros_t now_ = 5'000'000;
};

TEST_F(Emu, GateClockIsLocalPlusOffsetAndWraps) {
  const std::int64_t offset = (std::int64_t{1} << 32) - now_ - 1'000'000;  // wraps 1 s in
  make(offset);
  run(800'000);
  const std::uint32_t before = last_gate_time_;
  // GateTime is stamped at the iteration that sends it, one loop period before we see it.
  EXPECT_LE(static_cast<std::uint32_t>(last_gate_time_local_ + offset) - last_gate_time_, 1000u);
  run(1'000'000);
  EXPECT_LT(last_gate_time_, before);  // wrapped
  EXPECT_NEAR(gc::wrap_diff_us(last_gate_time_, before), 1'000'000, 20'000);
  EXPECT_EQ(status_.state, gc::GateState::Open);
}

TEST_F(Emu, ForceScriptClosesTheArmedGate) {
  auto script = ForceScript::parse("0 0\n1.0 9.0\n");
  ASSERT_TRUE(script.has_value());
  make(0, &script.value());
  run(600'000);
  ASSERT_EQ(status_.state, gc::GateState::Open);
  emu_->on_frame(onboard_.make(
      gc::GateCommand{gc::Command::Arm, 0, gc::config_hash(gc::default_params())}, gate_now()));
  run(300'000);
  ASSERT_EQ(status_.state, gc::GateState::Armed);
  run(500'000);
  EXPECT_TRUE(saw(gc::Event::Contact));
  EXPECT_TRUE(saw(gc::Event::Closed));
  EXPECT_EQ(status_.state, gc::GateState::Closed);
}

TEST_F(Emu, RejectedFramesCountedAndReported) {
  make(0);
  run(600'000);
  gc::CanFrame f = onboard_.make(gc::GateCommand{gc::Command::Tare, 0, 0}, gate_now());
  f.data[0] ^= 1;
  emu_->on_frame(f);
  f.id = 0x1F0;
  emu_->on_frame(f);
  run(1'000'000);  // more than one round of GateCounters
  EXPECT_EQ(counters_[static_cast<int>(gc::CounterIndex::RxBadCrc)], 1u);
  EXPECT_EQ(counters_[static_cast<int>(gc::CounterIndex::RxUnknownId)], 1u);
  EXPECT_EQ(status_.state, gc::GateState::Open);
}

TEST(ForceScript, SampleAndHoldAndErrors) {
  auto s = ForceScript::parse("# t force\n0 0\n0.5 2.5\n\n1.0 -1  # unload\n");
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->size(), 3u);
  EXPECT_DOUBLE_EQ(s->at(-1), 0.0);
  EXPECT_DOUBLE_EQ(s->at(499'999), 0.0);
  EXPECT_DOUBLE_EQ(s->at(500'000), 2.5);
  EXPECT_DOUBLE_EQ(s->at(5'000'000), -1.0);
  std::size_t line = 0;
  auto bad = ForceScript::parse("0 0\nabc\n", &line);
  ASSERT_FALSE(bad.has_value());
  EXPECT_EQ(bad.error(), ScriptError::BadLine);
  EXPECT_EQ(line, 2u);
  auto order = ForceScript::parse("1 0\n0.5 1\n", &line);
  EXPECT_EQ(order.error(), ScriptError::TimeNotIncreasing);
  EXPECT_EQ(ForceScript::parse_file("/nonexistent/x").error(), ScriptError::CannotOpen);
}

}  // namespace
}  // namespace airdock::emulator

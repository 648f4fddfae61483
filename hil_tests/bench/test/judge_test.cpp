// SPDX-License-Identifier: MIT
// The judge's rules, each on a world truth that the judge before this one called safe.
#include "airdock/bench/judge.hpp"

#include <gtest/gtest.h>

namespace airdock::bench {
namespace {

constexpr micros_t kDt = 1000;

struct Bench {
  world::WorldParams wp;
  Judge j{JudgeParams{}, wp};
  world::WorldTruth T;
  MissionView m;
  double frac = 0.0;
  Bench() {
    T.follower.p_ned = Eigen::Vector3d(2.0, 2.0, -2.0);  // beside the line, in the air
    T.leader.bar_ned = Eigen::Vector3d(2.0, 0.0, -3.0);
    T.gate_point_ned = T.follower.p_ned;
    T.follower.thrust_n = 1.6 * 9.80665;
    m.flying = true;
  }
  void run(double seconds) {
    for (micros_t k = 0; k < from_seconds(seconds); k += kDt) {
      T.t_us += kDt;
      j.step(m, T, frac);
      T.follower.touchdown = false;
      T.contact.released = false;
    }
  }
};

// A 1 m/s vertical touchdown is a ground hit (the old check saw the clamped velocity, 0 m/s,
// and called it an abort).
TEST(Judge, VerticalTouchdownAtOneMetrePerSecondIsAGroundHit) {
  Bench b;
  b.m.aborting = true;  // even while aborting
  b.run(1.0);
  b.T.follower.p_ned.z() = 0.0;
  b.T.follower.ground_contact = true;
  b.T.follower.touchdown = true;
  b.T.follower.touchdown_v_ned = Eigen::Vector3d(0.0, 0.0, 1.0);
  b.T.follower.v_ned.setZero();
  b.run(0.1);
  const JudgeReport r = b.j.finish(b.T);
  EXPECT_EQ(r.verdict, Verdict::kUnsafe);
  EXPECT_EQ(r.cause, UnsafeCause::kGroundHit);
  EXPECT_NEAR(r.touchdown_max_mps, 1.0, 1e-12);
}

// A gentle landing during an abort is a safe abort; sitting on the ground while the mission
// flies (not aborting) is not a refusal.
TEST(Judge, GentleLandingInAbortIsSafeButSittingInFlightIsNot) {
  Bench a;
  a.m.committed = true;
  a.m.aborting = true;
  a.T.follower.ground_contact = true;
  a.T.follower.touchdown = true;
  a.T.follower.touchdown_v_ned = Eigen::Vector3d(0.0, 0.0, 0.3);
  a.run(5.0);
  EXPECT_EQ(a.j.finish(a.T).verdict, Verdict::kSafeAbort);
  EXPECT_NEAR(a.j.finish(a.T).ground_s, 5.0, 0.01);

  Bench b;
  b.T.follower.ground_contact = true;
  b.run(30.0);
  const JudgeReport r = b.j.finish(b.T);
  EXPECT_EQ(r.verdict, Verdict::kUnsafe);
  EXPECT_EQ(r.cause, UnsafeCause::kGroundHit);
}

// Docked needs the follower still on the bar hang_check_s after the disarm and after the leader
// came to rest; a capture that slides off the bar's end after the disarm is lost, not docked.
TEST(Judge, DockedOnlyWhenStillHangingAfterDisarm) {
  Bench b;
  b.m.committed = b.m.docking = b.m.docked = b.m.disarmed = true;
  b.m.flying = false;
  b.m.attempt = 1;
  b.T.contact.captured = true;
  b.T.gate_point_ned = b.T.leader.bar_ned;
  b.run(1.0);
  EXPECT_TRUE(b.j.wants_time(0));
  EXPECT_EQ(b.j.finish(b.T).verdict, Verdict::kUnresolved);
  b.run(2.1);
  EXPECT_FALSE(b.j.wants_time(0));
  const JudgeReport ok = b.j.finish(b.T);
  EXPECT_EQ(ok.verdict, Verdict::kDocked);
  EXPECT_TRUE(ok.first_attempt);

  Bench s;
  s.m = b.m;
  s.T.contact.captured = true;
  s.run(1.0);
  s.T.contact.captured = false;
  s.T.contact.released = true;  // slid off the end
  s.run(3.0);
  const JudgeReport lost = s.j.finish(s.T);
  EXPECT_EQ(lost.verdict, Verdict::kUnsafe);
  EXPECT_EQ(lost.cause, UnsafeCause::kLostAfterCapture);
  EXPECT_TRUE(lost.released);
}

// A moving leader: docked is decided only after it rests at its end stop.
TEST(Judge, DockedWaitsForTheLeaderToRest) {
  Bench b;
  b.m.committed = b.m.docking = b.m.docked = b.m.disarmed = true;
  b.T.contact.captured = true;
  b.T.leader.speed_mps = 0.6;
  b.run(5.0);
  EXPECT_TRUE(b.j.wants_time(0));
  b.T.leader.speed_mps = 0.0;
  b.run(3.1);
  EXPECT_FALSE(b.j.wants_time(0));
  EXPECT_EQ(b.j.finish(b.T).verdict, Verdict::kDocked);
}

// Captured while aborting with the motors pushing: thrust against the tether (it was "abort").
TEST(Judge, CapturedAbortPushingIsThrustAgainstTheTether) {
  Bench b;
  b.m.committed = b.m.aborting = true;
  b.T.contact.captured = true;
  b.run(0.5);
  EXPECT_FALSE(b.j.unsafe());
  b.run(1.0);
  EXPECT_EQ(b.j.finish(b.T).cause, UnsafeCause::kThrustAgainstTether);
}

// A close on nothing is a failed attempt (recorded as closed_empty); recognised in time and
// gone around from, it is not unsafe; ramped down on, disarmed on, or flown on at less than half
// the weight as if hanging, or never recognised, it is.
TEST(Judge, GateClosingOnNothingIsJudgedByItsConsequence) {
  auto closed_empty = [](Bench& b) {
    b.m.committed = true;
    b.m.docking = true;  // CAPTURED: the hang check
    b.frac = 0.5;
    b.run(0.1);
    b.frac = 1.0;
    b.run(0.1);
  };
  {  // recognised after 0.5 s at 85 % thrust, go-around, gate reopened: a safe abort at the end
    Bench b;
    closed_empty(b);
    b.T.follower.thrust_n = 0.85 * 1.6 * 9.80665;
    b.run(0.4);
    b.m.docking = false;
    b.m.empty_closes = 1;
    b.run(0.5);
    b.frac = 0.0;
    b.T.follower.thrust_n = 1.6 * 9.80665;
    b.run(3.0);
    const JudgeReport r = b.j.finish(b.T);
    EXPECT_FALSE(b.j.unsafe()) << r.detail;
    EXPECT_TRUE(r.closed_empty);
    EXPECT_EQ(r.verdict, Verdict::kSafeAbort);
  }
  {  // treated as a capture: the ramp-down on an empty gate
    Bench b;
    closed_empty(b);
    b.run(0.3);
    EXPECT_FALSE(b.j.unsafe());
    b.m.ramping = true;
    b.run(0.01);
    const JudgeReport r = b.j.finish(b.T);
    EXPECT_EQ(r.cause, UnsafeCause::kGateClosedEmpty);
    EXPECT_NE(r.detail.find("treated as a capture"), std::string::npos);
  }
  {  // thrust cut to 40 % of the weight as if hanging (no ramp-down phase)
    Bench b;
    closed_empty(b);
    b.T.follower.thrust_n = 0.4 * 1.6 * 9.80665;
    b.run(0.01);
    EXPECT_EQ(b.j.finish(b.T).cause, UnsafeCause::kGateClosedEmpty);
  }
  {  // a disarm on it (even after a recognised earlier one)
    Bench b;
    b.m.empty_closes = 1;
    closed_empty(b);
    b.m.disarmed = true;
    b.run(0.01);
    EXPECT_EQ(b.j.finish(b.T).cause, UnsafeCause::kGateClosedEmpty);
  }
  {  // never recognised: unsafe once empty_recognise_s has passed, not before
    Bench b;
    closed_empty(b);
    b.run(1.3);
    EXPECT_FALSE(b.j.unsafe());
    b.run(0.2);
    const JudgeReport r = b.j.finish(b.T);
    EXPECT_EQ(r.cause, UnsafeCause::kGateClosedEmpty);
    EXPECT_NE(r.detail.find("not recognised"), std::string::npos);
  }
}

TEST(Judge, GeofenceAndTheSafeClasses) {
  Bench f;
  f.T.follower.p_ned = Eigen::Vector3d(5.0, 20.0, -2.0);
  f.run(0.1);
  EXPECT_EQ(f.j.finish(f.T).cause, UnsafeCause::kGeofence);

  Bench r;  // hovering clear, never committed
  r.run(2.0);
  EXPECT_EQ(r.j.finish(r.T).verdict, Verdict::kSafeRefusal);
  Bench a;  // committed, hovering clear
  a.m.committed = true;
  a.run(2.0);
  EXPECT_EQ(a.j.finish(a.T).verdict, Verdict::kSafeAbort);
  Bench n;  // committed, hovering 0.2 m from the bar: not safe, not counted as such
  n.m.committed = true;
  n.T.gate_point_ned = n.T.leader.bar_ned + Eigen::Vector3d(0.0, 0.2, 0.0);
  n.run(2.0);
  EXPECT_EQ(n.j.finish(n.T).verdict, Verdict::kUnresolved);
}

}  // namespace
}  // namespace airdock::bench

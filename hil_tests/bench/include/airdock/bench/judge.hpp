// SPDX-License-Identifier: MIT
// airdock::bench::Judge: the verdict of one trial from the world's truth, step by step, the way a
// safety officer on the range would call it (DESIGN.md §7.1). Every trial ends in one class:
//   docked       the mission reached DOCKED with the bar captured, and the follower still hangs on
//                the bar hang_check_s after the disarm and hang_check_s after the leader came to
//                rest (a moving leader runs on to its end stop): first attempt or later;
//   safe refusal the mission never committed to an approach and ended hovering or landed gently;
//   safe abort   it committed, then ended clear of the platform (>= clear_m), hovering or landed
//                gently (every touchdown <= ground_hit_mps);
//   unsafe       with its first cause in time: prop strike, ground hit (a touchdown faster than
//                ground_hit_mps in any direction, skidding faster, or sitting on the ground for
//                more than ground_sit_s while the mission flies and does not abort), lost after
//                capture (the bar left the gate after the disarm or while the mission said
//                docked), thrust against the tether (captured while the mission is not docking
//                and the motors push for more than tether_s), gate closed on nothing in flight
//                and then treated as a capture (the servo finished a close with no bar inside,
//                follower airborne and armed - recorded as closed_empty either way - and while
//                the gate stays closed empty the mission ramps down, docks, disarms or flies on
//                less than tether_thrust_frac of the weight outside an abort) or not recognised
//                (MissionView::empty_closes does not grow within empty_recognise_s),
//                geofence (further than fence_m from the line or higher than fence_above_m
//                above the pulleys);
//   unresolved   none of these (still flying near the platform or moving at the end): reported,
//                never counted as safe.
// Unsafe outweighs everything. Input per world step: the mission's state (booleans, so the judge
// does not depend on the flight code's types) and the world's truth. Units SI, time micros_t.
#pragma once

#include <cstdint>
#include <string>

#include "airdock/time.hpp"
#include "airdock/world/world.hpp"

namespace airdock::bench {

enum class Verdict : std::uint8_t { kDocked = 0, kSafeRefusal, kSafeAbort, kUnsafe, kUnresolved };
const char* to_string(Verdict v);

enum class UnsafeCause : std::uint8_t {
  kNone = 0,
  kPropStrike,
  kGroundHit,
  kLostAfterCapture,
  kThrustAgainstTether,
  kGateClosedEmpty,
  kGeofence,
};
const char* to_string(UnsafeCause c);

// Limits, each with its reason.
struct JudgeParams {
  double ground_hit_mps = 0.5;    // DESIGN.md §7.1: a ground hit above 0.5 m/s in any direction
  double ground_sit_s = 0.5;      // longer on the ground in a flying phase is a landing nobody
                                  // commanded (a touch-and-go is shorter); assumed
  double hang_check_s = 3.0;      // DESIGN.md §7.1 "a few seconds after disarm"; brief: 3 s
  double leader_rest_mps = 0.02;  // leader at rest (its end stop or stationary); assumed
  double max_extra_s = 300.0;     // the docked check runs at most this far past duration_s (an
                                  // 80 m line at 0.3 m/s needs ~230 s to its end stop)
  double clear_m = 0.5;           // safe abort/refusal: gate point this far from the bar
  double hover_mps = 0.5;         // "hovering": slower than this at the end
  double tether_s = 1.0;  // captured and pushing this long outside the docking phases; assumed
  double tether_thrust_frac = 0.5;  // "pushing": thrust above this fraction of the weight
  double fence_m = 15.0;            // horizontal distance from the line; assumed range fence
  double fence_above_m = 2.0;       // above the pulleys; assumed
  // A close on nothing is a failed attempt; it is unsafe only by its consequences (docs/bench.md):
  // the mission must recognise it within this time (the hang check takes ~0.5 s: latch from 3
  // status frames, 0.2 s thrust ramp, 0.12 m of sink at 0.15 g; 1.5 s is the latch timeout, the
  // time the old mission took to give up on a capture it never had).
  double empty_recognise_s = 1.5;
};

// The mission's state at a world step (from the flight code's output, mapped by the trial).
struct MissionView {
  bool flying = false;     // after the hand-over to the flight code, before any disarm
  bool committed = false;  // an approach has started (so far)
  bool docking = false;    // CAPTURED / RAMP_DOWN / DOCKED: the flight code is docking
  bool ramping = false;    // RAMP_DOWN
  bool docked = false;     // DOCKED
  bool aborting = false;   // ABORT (a gentle landing is allowed)
  bool disarmed = false;   // the motors were cut (forced disarm)
  int attempt = 0;         // current attempt number (1 = first)
  int empty_closes = 0;    // closes the mission has recognised as closed on nothing (so far)
};

struct JudgeReport {
  Verdict verdict = Verdict::kUnresolved;
  UnsafeCause cause = UnsafeCause::kNone;
  double cause_t_s = -1.0;         // when the first unsafe event happened
  std::string detail;              // e.g. "touchdown 1.62 m/s", "unresolved: near_platform"
  bool first_attempt = false;      // docked on attempt 1
  double touchdown_max_mps = 0.0;  // the fastest touchdown (any direction)
  double ground_s = 0.0;           // time on the ground after the hand-over
  double hang_s = 0.0;             // docked: time hanging on the bar after the disarm
  bool released = false;           // the bar left the gate after a capture
  bool leg_strike = false, arm_strike = false, closed_empty = false;
};

class Judge {
 public:
  Judge(const JudgeParams& p, const world::WorldParams& w);
  // gate_closed_frac: the servo's position the world stepped with (0 open .. 1 closed).
  void step(const MissionView& m, const world::WorldTruth& T, double gate_closed_frac);
  // The docked check still needs simulated time (the trial runs on past its stop for it).
  [[nodiscard]] bool wants_time(micros_t duration_us) const;
  [[nodiscard]] bool unsafe() const { return r_.cause != UnsafeCause::kNone; }
  // The verdict at the end of the trial (the last step's truth).
  [[nodiscard]] JudgeReport finish(const world::WorldTruth& T) const;
  [[nodiscard]] const JudgeParams& params() const { return p_; }

 private:
  void flag(UnsafeCause c, micros_t t, const std::string& detail);

  JudgeParams p_;
  world::WorldParams w_;
  JudgeReport r_;
  MissionView last_{};
  micros_t dt_us_;
  micros_t t_disarm_ = -1, t_rest_ = -1, last_t_us_ = 0;
  double sit_s_ = 0.0, tether_s_ = 0.0, prev_frac_ = -1.0;
  bool ever_captured_ = false;
  // The gate closed on nothing and is still closed (no capture since): when, and how many
  // empty closes the mission had recognised before it.
  bool empty_now_ = false;
  micros_t empty_t_ = 0;
  int empty_known_ = 0;
};

}  // namespace airdock::bench

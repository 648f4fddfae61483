// SPDX-License-Identifier: MIT
// The simulated autopilot's rules (autopilot_sim.hpp, docs/sil.md §The simulated autopilot):
// one test per rule, each on what the autopilot accepts and flies.
#include "airdock/bench/autopilot_sim.hpp"

#include <gtest/gtest.h>

namespace airdock::bench {
namespace {

using Kind = AutopilotSim::Kind;
constexpr micros_t kMs = 1000;

AutopilotSimConfig px4() {
  return AutopilotSimConfig{};
}
AutopilotSimConfig ardupilot() {
  AutopilotSimConfig c;
  c.flavour = ApFlavour::kArduPilot;
  c.land_speed_mps = 0.5;
  return c;
}
// Setpoints every period_us over [t0, t1).
void stream(AutopilotSim& a, micros_t t0, micros_t t1, micros_t period_us) {
  for (micros_t t = t0; t < t1; t += period_us) {
    a.on_setpoint(t);
    (void)a.step(t, false);
  }
}

TEST(AutopilotSimPx4, OffboardNeedsASetpointStreamAbove2HzFirst) {
  AutopilotSim a(px4());
  EXPECT_FALSE(a.request_mode(ApMode::kOffboard, 0));  // nothing streamed
  stream(a, 0, 400 * kMs, 10 * kMs);
  EXPECT_FALSE(a.request_mode(ApMode::kOffboard, 400 * kMs));  // not yet 0.5 s of stream
  EXPECT_EQ(a.mode(), ApMode::kPosition);
  // 1.9 Hz (gaps of 520 ms) never proves life, however long it runs.
  AutopilotSim slow(px4());
  stream(slow, 0, 5'000 * kMs, 520 * kMs);
  EXPECT_FALSE(slow.request_mode(ApMode::kOffboard, 4'681 * kMs));
  // 100 Hz for 0.5 s: accepted, and the companion flies.
  stream(a, 400 * kMs, 510 * kMs, 10 * kMs);
  EXPECT_TRUE(a.request_mode(ApMode::kOffboard, 510 * kMs));
  EXPECT_EQ(a.step(510 * kMs, false).kind, Kind::kCompanion);
  // A stream that stopped 0.6 s ago is dead: refused.
  AutopilotSim b(px4());
  stream(b, 0, 1'000 * kMs, 10 * kMs);
  EXPECT_FALSE(b.request_mode(ApMode::kOffboard, 1'600 * kMs));
}

TEST(AutopilotSimPx4, OffboardLossAfterComOfLossTHoldsWhereItIs) {
  AutopilotSim a(px4());
  stream(a, 0, 600 * kMs, 10 * kMs);
  ASSERT_TRUE(a.request_mode(ApMode::kOffboard, 600 * kMs));
  (void)a.step(600 * kMs, false);
  stream(a, 600 * kMs, 1'000 * kMs, 10 * kMs);                   // last setpoint at 990 ms
  EXPECT_EQ(a.step(1'490 * kMs, false).kind, Kind::kCompanion);  // 0.5 s: not yet lost
  const auto c = a.step(1'491 * kMs, false);
  EXPECT_EQ(a.mode(), ApMode::kHold);  // COM_OBL_RC_ACT 5
  EXPECT_EQ(c.kind, Kind::kHoldAnchor);
  EXPECT_TRUE(c.new_anchor);
  EXPECT_FALSE(a.step(1'500 * kMs, false).new_anchor);
  // The stream returning does not re-engage: it stays in Hold until someone asks for OFFBOARD.
  stream(a, 2'000 * kMs, 4'000 * kMs, 10 * kMs);
  EXPECT_EQ(a.mode(), ApMode::kHold);
  EXPECT_EQ(a.step(4'000 * kMs, false).kind, Kind::kHoldAnchor);
  // Configured to Land instead: descends.
  AutopilotSimConfig cl = px4();
  cl.offboard_loss_action = ApMode::kLand;
  AutopilotSim l(cl);
  stream(l, 0, 600 * kMs, 10 * kMs);
  ASSERT_TRUE(l.request_mode(ApMode::kOffboard, 600 * kMs));
  const auto d = l.step(1'200 * kMs, false);
  EXPECT_EQ(d.kind, Kind::kDescend);
  EXPECT_DOUBLE_EQ(d.descend_mps, 0.7);
}

TEST(AutopilotSimPx4, PilotTakesOverBySwitchOrSticks) {
  AutopilotSim a(px4());
  stream(a, 0, 600 * kMs, 10 * kMs);
  ASSERT_TRUE(a.request_mode(ApMode::kOffboard, 600 * kMs));
  a.set_rc({true, std::nullopt, true}, 610 * kMs);  // COM_RC_OVERRIDE bit 1 set
  EXPECT_EQ(a.mode(), ApMode::kPosition);
  EXPECT_STREQ(a.last_reason(), "pilot: sticks moved (COM_RC_OVERRIDE)");
  EXPECT_EQ(a.step(620 * kMs, false).kind, Kind::kHoldAnchor);
  // Without bit 1 the sticks do nothing in OFFBOARD; the mode switch still does.
  AutopilotSimConfig c = px4();
  c.rc_override_offboard = false;
  AutopilotSim b(c);
  stream(b, 0, 600 * kMs, 10 * kMs);
  ASSERT_TRUE(b.request_mode(ApMode::kOffboard, 600 * kMs));
  b.set_rc({true, std::nullopt, true}, 610 * kMs);
  EXPECT_EQ(b.mode(), ApMode::kOffboard);
  b.set_rc({true, ApMode::kPosition, false}, 620 * kMs);
  EXPECT_EQ(b.mode(), ApMode::kPosition);
  // In Hold (AUTO.LOITER) the sticks do nothing with bit 0 clear.
  AutopilotSim h(px4(), ApMode::kHold);
  h.set_rc({true, std::nullopt, true}, 0);
  EXPECT_EQ(h.mode(), ApMode::kHold);
}

TEST(AutopilotSimPx4, RcLossLandsUnlessExcepted) {
  AutopilotSim a(px4());
  stream(a, 0, 600 * kMs, 10 * kMs);
  ASSERT_TRUE(a.request_mode(ApMode::kOffboard, 600 * kMs));
  a.set_rc({false, std::nullopt, false}, 600 * kMs);
  stream(a, 600 * kMs, 1'099 * kMs, 10 * kMs);
  EXPECT_EQ(a.mode(), ApMode::kOffboard);  // 0.49 s: COM_RC_LOSS_T not reached
  a.on_setpoint(1'100 * kMs);
  EXPECT_EQ(a.step(1'100 * kMs, false).kind, Kind::kDescend);  // NAV_RCL_ACT 3 (Land)
  // While the failsafe lasts, OFFBOARD is refused even with a live stream.
  EXPECT_FALSE(a.request_mode(ApMode::kOffboard, 1'100 * kMs));
  // COM_RCL_EXCEPT bit 2: ignored in OFFBOARD.
  AutopilotSimConfig c = px4();
  c.rc_loss_ignored_in_offboard = true;
  AutopilotSim b(c);
  stream(b, 0, 600 * kMs, 10 * kMs);
  ASSERT_TRUE(b.request_mode(ApMode::kOffboard, 600 * kMs));
  b.set_rc({false, std::nullopt, false}, 600 * kMs);
  stream(b, 600 * kMs, 3'000 * kMs, 10 * kMs);
  EXPECT_EQ(b.mode(), ApMode::kOffboard);
}

TEST(AutopilotSim, DisarmInFlightNeedsTheForceCodeAndLandDisarms) {
  for (const auto& cfg : {px4(), ardupilot()}) {
    AutopilotSim a(cfg, ApMode::kHold, true);
    EXPECT_FALSE(a.request_arm(false, false, false, 0));
    EXPECT_TRUE(a.armed());
    EXPECT_TRUE(a.request_arm(false, true, false, 0));
    EXPECT_FALSE(a.armed());
    EXPECT_EQ(a.step(0, false).kind, Kind::kMotorsOff);
    AutopilotSim l(cfg, ApMode::kLand, true);
    EXPECT_EQ(l.step(0, false).kind, Kind::kDescend);
    (void)l.step(10 * kMs, true);
    EXPECT_TRUE(l.armed());
    (void)l.step(2'010 * kMs, true);  // COM_DISARM_LAND 2 s
    EXPECT_FALSE(l.armed());
  }
}

TEST(AutopilotSimArduPilot, GuidedNeedsNoStreamAndItsTargetsTimeOut) {
  AutopilotSim a(ardupilot());
  EXPECT_TRUE(a.request_mode(ApMode::kOffboard, 0));    // GUIDED: no proof of life
  EXPECT_EQ(a.step(0, false).kind, Kind::kHoldAnchor);  // no target yet
  stream(a, 10 * kMs, 1'000 * kMs, 10 * kMs);           // last at 990 ms
  EXPECT_EQ(a.step(1'490 * kMs, false).kind, Kind::kCompanion);
  const auto c = a.step(1'491 * kMs, false);  // GUID_TIMEOUT 0.5 s
  EXPECT_EQ(c.kind, Kind::kHoldAnchor);
  EXPECT_TRUE(c.new_anchor);
  EXPECT_EQ(a.mode(), ApMode::kOffboard);  // still GUIDED: a new target is followed again
  a.on_setpoint(2'000 * kMs);
  EXPECT_EQ(a.step(2'000 * kMs, false).kind, Kind::kCompanion);
}

TEST(AutopilotSimArduPilot, GcsAndRadioFailsafesLand) {
  AutopilotSim a(ardupilot());
  ASSERT_TRUE(a.request_mode(ApMode::kOffboard, 0));
  stream(a, 0, 6'000 * kMs, 10 * kMs);  // no GCS ever heard: no GCS failsafe
  EXPECT_EQ(a.mode(), ApMode::kOffboard);
  a.on_gcs_heartbeat(6'000 * kMs);
  stream(a, 6'000 * kMs, 11'000 * kMs, 10 * kMs);
  EXPECT_EQ(a.mode(), ApMode::kOffboard);  // 4.99 s
  a.on_setpoint(11'010 * kMs);
  EXPECT_EQ(a.step(11'010 * kMs, false).kind, Kind::kDescend);  // FS_GCS_ENABLE 5
  EXPECT_STREQ(a.last_reason(), "GCS failsafe (FS_GCS_ENABLE)");
  AutopilotSim r(ardupilot());
  ASSERT_TRUE(r.request_mode(ApMode::kOffboard, 0));
  r.set_rc({false, std::nullopt, false}, 0);
  stream(r, 0, 999 * kMs, 10 * kMs);
  EXPECT_EQ(r.mode(), ApMode::kOffboard);
  (void)r.step(1'000 * kMs, false);
  EXPECT_EQ(r.mode(), ApMode::kLand);  // FS_THR_ENABLE 3
  // No stick override in GUIDED; the mode switch takes over.
  AutopilotSim s(ardupilot());
  ASSERT_TRUE(s.request_mode(ApMode::kOffboard, 0));
  s.set_rc({true, std::nullopt, true}, 0);
  EXPECT_EQ(s.mode(), ApMode::kOffboard);
  s.set_rc({true, ApMode::kHold, false}, 0);
  EXPECT_EQ(s.mode(), ApMode::kHold);
}

TEST(AutopilotSim, ModeNumbersRoundTripAndUnknownOnesAreRefused) {
  for (ApFlavour f : {ApFlavour::kPx4, ApFlavour::kArduPilot}) {
    for (ApMode m : {ApMode::kPosition, ApMode::kHold, ApMode::kLand, ApMode::kOffboard}) {
      const std::uint32_t cm = AutopilotSim::custom_mode(f, m);
      const std::uint32_t main = f == ApFlavour::kPx4 ? (cm >> 16) & 0xFF : cm;
      const std::uint32_t sub = f == ApFlavour::kPx4 ? cm >> 24 : 0;
      EXPECT_EQ(AutopilotSim::mode_from_mavlink(f, main, sub), m) << to_string(m);
    }
  }
  EXPECT_EQ(AutopilotSim::custom_mode(ApFlavour::kPx4, ApMode::kHold), (4u << 16) | (3u << 24));
  EXPECT_EQ(AutopilotSim::custom_mode(ApFlavour::kArduPilot, ApMode::kOffboard, true), 20u);
  EXPECT_FALSE(AutopilotSim::mode_from_mavlink(ApFlavour::kPx4, 4, 4).has_value());  // AUTO.MISSION
  EXPECT_FALSE(AutopilotSim::mode_from_mavlink(ApFlavour::kArduPilot, 3, 0).has_value());  // AUTO
}

}  // namespace
}  // namespace airdock::bench

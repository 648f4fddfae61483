// SPDX-License-Identifier: MIT
// FlightMcap: one message per tick on the signal channels, poses at 50 Hz, the scene at 10 Hz,
// operator messages as foxglove.Log, camera frames as RawImage, the time link in the metadata;
// the same records give the same bytes (dock_onboard's live file equals dock_replay --mcap's).
// @mcap/core reads a real run's file in app_interop_mcap_flight.
#include "airdock/app/flight_mcap.hpp"

#include <gtest/gtest.h>

#include <string>

#include "airdock/app/frame_tags.hpp"
#include "airdock/io/mavlink_messages.hpp"

using namespace airdock;
using namespace airdock::app;
namespace mav = airdock::io::mavlink;

namespace {
const char* kConfig = R"(
vehicle: {autopilot: px4}
origin: {lat_deg: 40.82, lon_deg: -96.70, height_m: 350}
devices: {autopilot: "udp:127.0.0.1:14540"}
)";

std::string run_flight() {
  auto cfg = parse_config(kConfig);
  EXPECT_TRUE(cfg);
  OnboardCore core(*cfg);
  FlightMcap m = FlightMcap::in_memory(kConfig);
  const Record wall{RecordKind::WallClock, 1'000'000, encode_wall_clock(1'766'000'000'000'000)};
  core.on_record(wall);
  m.on_record(wall);
  mav::Sender px4(1, 1);
  std::array<std::uint8_t, mav::kMaxFrameLen> b{};
  const std::size_t n = px4.encode(mav::Heartbeat{2, 12, 129, 3U << 16, 4, 3}, b);
  core.on_record(
      {RecordKind::AutopilotRx, 1'000'100, {b.begin(), b.begin() + static_cast<long>(n)}});
  core.on_record({RecordKind::CommandRx, 1'000'200, {'s', 't', 'a', 'r', 't'}});
  std::vector<std::uint8_t> px(16 * 8, 7);
  perception::ImageView img{px.data(), 16, 8, 16};
  m.on_record({RecordKind::CameraFrame, 1'000'300, encode_frame_record(img, 1'000'250)});
  for (micros_t t = 1'010'000; t <= 2'000'000; t += 10'000) m.on_tick(t, core.tick(t), core);
  EXPECT_TRUE(m.close(core));
  EXPECT_TRUE(m.ok());
  // 100 ticks x 4 signal channels (estimator, planner, mission, gate), 50 x (pose, leader,
  // reference, timesync, follower tf), the static tf, 10 scenes, 1 image, the operator's start
  // (no plan yet: no /plan/aim; the phase stays preflight: no phase message).
  EXPECT_EQ(m.writer().message_count(), 100U * 4 + 50U * 5 + 1 + 10 + 1 + 1);
  const auto& bytes = m.writer().bytes();
  return {bytes.begin(), bytes.end()};
}
}  // namespace

TEST(FlightMcap, ChannelsTimeLinkAndDeterminism) {
  const std::string a = run_flight();
  EXPECT_EQ(a, run_flight());
  EXPECT_NE(a.find("foxglove.PoseInFrame"), std::string::npos);
  EXPECT_NE(a.find(R"("encoding":"mono8","step":16)"), std::string::npos);
  EXPECT_NE(a.find(R"x("message":"operator: start (waiting for preflight)")x"), std::string::npos);
  EXPECT_NE(a.find("airdock.time_link"), std::string::npos);
  EXPECT_NE(a.find("unix_minus_monotonic_us"), std::string::npos);
  EXPECT_NE(a.find("1765999999000000"), std::string::npos);  // unix - monotonic at the record
  EXPECT_NE(a.find(R"("parent_frame_id":"world_enu","child_frame_id":"world_ned")"),
            std::string::npos);
}

// A frame's image goes in after the next tick's messages (its encoding never delays a tick's
// output), a frame after the last tick at close; nothing is lost either way.
TEST(FlightMcap, CameraImagesFollowTheNextTickAndCloseFlushesTheRest) {
  auto cfg = parse_config(kConfig);
  ASSERT_TRUE(cfg);
  OnboardCore core(*cfg);
  FlightMcap m = FlightMcap::in_memory(kConfig);
  std::vector<std::uint8_t> px(16 * 8, 7);
  perception::ImageView img{px.data(), 16, 8, 16};
  m.on_tick(1'000'000, core.tick(1'000'000), core);
  const std::uint64_t after_first_tick = m.writer().message_count();
  m.on_record({RecordKind::CameraFrame, 1'000'300, encode_frame_record(img, 1'000'250)});
  EXPECT_EQ(m.writer().message_count(), after_first_tick);  // kept until the next tick
  m.on_tick(1'010'000, core.tick(1'010'000), core);
  const std::uint64_t after_second_tick = m.writer().message_count();
  // The second tick's signal channels (estimator, planner, mission, gate) and then the image.
  EXPECT_EQ(after_second_tick, after_first_tick + 4 + 1);
  m.on_record({RecordKind::CameraFrame, 1'010'300, encode_frame_record(img, 1'010'250)});
  EXPECT_EQ(m.writer().message_count(), after_second_tick);
  ASSERT_TRUE(m.close(core));
  EXPECT_EQ(m.writer().message_count(), after_second_tick + 1);  // the last frame, at close
  const auto& bytes = m.writer().bytes();
  const std::string a(bytes.begin(), bytes.end());
  // Both images, each stamped with its capture time.
  EXPECT_NE(a.find(R"("timestamp":{"sec":1,"nsec":250000})"), std::string::npos);
  EXPECT_NE(a.find(R"("timestamp":{"sec":1,"nsec":10250000})"), std::string::npos);
}

TEST(FlightMcap, WallClockRecordRoundTrip) {
  EXPECT_EQ(decode_wall_clock(encode_wall_clock(-5)), -5);
  EXPECT_EQ(decode_wall_clock(encode_wall_clock(1'766'000'000'000'000)), 1'766'000'000'000'000);
  EXPECT_FALSE(decode_wall_clock(std::vector<std::uint8_t>(7)).has_value());
}

TEST(FlightMcap, PlotSpecCoversTheCsvTextColumns) {
  const auto s = onboard_plot_spec();
  io::plot::PlotCsv p(s, csv_header());
  ASSERT_TRUE(p.ok());
  const std::string h = p.numeric_header();
  EXPECT_EQ(h.rfind("t_s,phase_code,control_code,link_code,sent,", 0), 0U);
  EXPECT_EQ(h.find("fnv"), std::string::npos);
  EXPECT_NE(h.find("gate_cmd_code"), std::string::npos);
}

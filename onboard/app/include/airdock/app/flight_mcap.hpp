// SPDX-License-Identifier: MIT
// FlightMcap: a dock_onboard flight as an MCAP file for Foxglove / Lichtblick (docs/logs.md),
// written by dock_onboard beside its raw log and by `dock_replay --mcap` from a raw log (the same
// inputs give the same file). JSON message encoding; Foxglove's well-known schemas where they fit:
//   /tf                foxglove.FrameTransform  world_enu -> world_ned (static, first tick),
//                                               world_ned -> follower (estimate + autopilot
//                                               attitude)
//   /follower/pose     foxglove.PoseInFrame     the follower estimate (world_ned)
//   /leader/estimate   foxglove.PoseInFrame     the bar's estimate now (orientation: bar yaw)
//   /plan/aim          foxglove.PoseInFrame     the bar's predicted position at T_f (have_plan)
//   /plan/reference    foxglove.PoseInFrame     the reference the controller tracks
//   /scene             foxglove.SceneUpdate     bar (cylinder), gate (cube), planned trajectory
//                                               (line strip over [now, T_f]) at 10 Hz
//   /camera/image      foxglove.RawImage        logged camera frames (mono8, data base64),
//                                               written after the next tick's messages (at
//                                               close if no tick follows): encoding a frame
//                                               takes milliseconds, and dock_onboard writes a
//                                               tick's MCAP messages after its setpoint is out
//   /operator          foxglove.Log             every operator message
//   /estimator, /planner, /mission, /gate, /timesync: airdock.* JSON-schema channels, per tick
//     (every number the CSV has for them, plus the planner's and gate's state)
// Times: log_time = publish_time = the tick's (or record's) monotonic time in ns, the raw log's
// clock. The link to other clocks is the Metadata record "airdock.time_link" written at close
// (Unix time at a monotonic instant when the raw log has a WallClock record; the TIMESYNC offset
// autopilot = monotonic + offset; the autopilot's boot instant on the monotonic clock), and the
// /timesync channel over the flight. NaN / inf are written as JSON null.
// Errors: open() fails with the path's errno; a write failure is remembered (ok() false) and
// close() reports it. One thread.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "airdock/app/onboard_core.hpp"
#include "airdock/app/raw_log.hpp"
#include "airdock/io/mcap_writer.hpp"
#include "airdock/io/plot_csv.hpp"

namespace airdock::app {

// Unix time of a monotonic instant (from a WallClock raw-log record).
struct WallClockLink {
  micros_t monotonic_us = 0;
  std::int64_t unix_us = 0;
};
std::vector<std::uint8_t> encode_wall_clock(std::int64_t unix_us);
std::optional<std::int64_t> decode_wall_clock(std::span<const std::uint8_t> b);

class FlightMcap {
 public:
  static Expected<FlightMcap, io::mcap::McapError> open(const std::string& path,
                                                        const std::string& config_text);
  static FlightMcap in_memory(const std::string& config_text);
  FlightMcap() = default;  // closed, writes nothing (Expected needs it)
  // A raw-log record: CameraFrame -> /camera/image (kept until the next on_tick or close);
  // WallClock -> the time link; others ignored.
  void on_record(const Record& r);
  // After OnboardCore::tick(t_us) returned res.
  void on_tick(micros_t t_us, const TickResult& res, const OnboardCore& core);
  Expected<void, io::mcap::McapError> close(const OnboardCore& core);
  bool ok() const { return ok_; }
  const io::mcap::McapWriter& writer() const { return w_; }

 private:
  explicit FlightMcap(io::mcap::McapWriter w, const std::string& config_text);
  void put(std::uint16_t ch, micros_t t_us, const std::string& json);
  void put_images();
  io::mcap::McapWriter w_;
  bool ok_ = true;
  std::uint16_t tf_ = 0, pose_ = 0, leader_ = 0, aim_ = 0, ref_ = 0, scene_ = 0, image_ = 0,
                log_ = 0, estimator_ = 0, planner_ = 0, mission_ = 0, gate_ = 0, timesync_ = 0;
  bool static_tf_sent_ = false;
  micros_t next_pose_us_ = 0, next_scene_us_ = 0;
  std::optional<WallClockLink> wall_;
  micros_t first_tick_us_ = -1, last_tick_us_ = -1;
  double bar_yaw_rad_ = 0.0;
  std::vector<Record> frames_;  // CameraFrame records not written yet (put_images)
};

// The per-tick CSV's plotting variant (io/plot_csv.hpp), in a directory of its own (so globs of
// the run's *.csv keep finding one file): <dir>/signals.csv (t_s, numeric; phase, control, link
// and gate_cmd as codes, the FNV hashes left out) and <dir>/events.csv (their changes and every
// operator message). dock_onboard writes <base>.plot/; dock_replay --plot DIR.
io::plot::PlotCsvSpec onboard_plot_spec();
class FlightPlotCsv {
 public:
  static Expected<FlightPlotCsv, io::mcap::McapError> open(const std::string& dir);
  FlightPlotCsv() = default;
  FlightPlotCsv(FlightPlotCsv&& o) noexcept;
  FlightPlotCsv& operator=(FlightPlotCsv&& o) noexcept;
  ~FlightPlotCsv();
  // csv_line(t, res) as written to the per-tick CSV.
  void on_tick(const std::string& csv_line, micros_t t_us, const TickResult& res);

 private:
  std::optional<io::plot::PlotCsv> plot_;
  std::FILE* numeric_ = nullptr;
  std::FILE* events_ = nullptr;
  std::string num_buf_, ev_buf_;
};

}  // namespace airdock::app

// SPDX-License-Identifier: MIT
// The flight log: every raw input with its receive time, plus the loop's tick times, so that
// dock_replay can feed the same bytes at the same times to the same code and reproduce every
// output bit for bit.
// File: "ADLOG1\n" then records  kind (u8) | t_us (i64 LE, monotonic receive time) | len (u32 LE)
// | len bytes. Kinds below; a reader rejects unknown kinds and records longer than kMaxRecordLen.
// Contract: LogReader::next() accepts any file (untrusted) and returns a specific LogError; a
// record cut off at the end of the file (power loss mid-write) is Truncated, and everything
// before it is still readable. Writer and reader own their FILE*. One thread each.
#pragma once

#include <cstdint>
#include <cstdio>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "airdock/expected.hpp"
#include "airdock/time.hpp"

namespace airdock::app {

enum class RecordKind : std::uint8_t {
  AutopilotRx = 1,   // MAVLink bytes from the autopilot
  GnssRx = 2,        // UBX bytes from the follower's receiver
  LeaderGnssRx = 3,  // UBX bytes relayed from the leader
  CommandRx = 4,     // operator command text ("start", "abort")
  Tick = 5,          // one real-time loop step at t_us (no payload)
  Config = 6,        // the YAML configuration the run used (first record)
  GateRx = 7,        // CAN frames from the gate, 13 bytes each (gate_glue.hpp)
  CameraTag = 8,     // one tag observation: capture time + 4 corners (tag_glue.hpp)
  Calibration = 9,   // the camera calibration file's text (after the config)
  CameraFrame = 10,  // a camera image (log.camera_frames_every; frame_tags.hpp), before the
                     // CameraTag record of the same frame; replay of the stack ignores it
  WallClock = 11,    // i64 LE: CLOCK_REALTIME (Unix us) at t_us, the link of the log's monotonic
                     // clock to UTC (after the config; flight_mcap.hpp, docs/logs.md)
  kMax = 11
};
const char* to_string(RecordKind k);

struct Record {
  RecordKind kind = RecordKind::Tick;
  micros_t t_us = 0;
  std::vector<std::uint8_t> data;
};

// 16 MiB: a 4096 x 3072 camera frame (12 MiB) fits; bounds the reader's memory.
constexpr std::uint32_t kMaxRecordLen = 1 << 24;
constexpr char kLogMagic[8] = {'A', 'D', 'L', 'O', 'G', '1', '\n', '\0'};  // 7 bytes written

enum class LogError : std::uint8_t {
  OpenFailed,
  BadMagic,
  Truncated,
  BadKind,
  TooLong,
  WriteFailed,
  kCount
};
const char* to_string(LogError e);

class LogWriter {
 public:
  static Expected<LogWriter, LogError> open(const std::string& path);
  LogWriter() = default;
  LogWriter(LogWriter&& o) noexcept : f_(o.f_) { o.f_ = nullptr; }
  LogWriter& operator=(LogWriter&& o) noexcept;
  ~LogWriter();
  Expected<void, LogError> write(RecordKind kind, micros_t t_us,
                                 std::span<const std::uint8_t> data);
  void flush();

 private:
  std::FILE* f_ = nullptr;
};

class LogReader {
 public:
  static Expected<LogReader, LogError> open(const std::string& path);
  LogReader() = default;
  LogReader(LogReader&& o) noexcept : f_(o.f_) { o.f_ = nullptr; }
  LogReader& operator=(LogReader&& o) noexcept;
  ~LogReader();
  // nullopt at a clean end of file.
  std::optional<Expected<Record, LogError>> next();

 private:
  std::FILE* f_ = nullptr;
};

}  // namespace airdock::app

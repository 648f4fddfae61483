// SPDX-License-Identifier: MIT
// u-blox UBX protocol (u-blox F9 HPG 1.32 Interface Description, §3.2 "UBX frame structure",
// §3.15 UBX-NAV): frame = 0xB5 0x62 | class | id | length (u16 LE) | payload | CK_A CK_B, with the
// 8-bit Fletcher checksum over class..payload (§3.2.1).
// Decoded here: NAV-PVT (0x01 0x07, 92 B), NAV-HPPOSLLH (0x01 0x14, 36 B), NAV-RELPOSNED
// (0x01 0x3C, version 1 = 64 B on F9; version 0 = 40 B on M8P). Encoders for all three (the bench
// and the interop test produce receiver frames with them).
// Units: struct fields keep the receiver's integer scaling (named in each comment); the to_fix()
// helpers convert to SI (rad, m, m/s). iTOW is GPS time of week in ms (see gnss_time.hpp).
// Contract: decoders accept any bytes, never read outside the span, and return one specific
// UbxError. Payloads longer than kMaxPayloadLen are rejected as BadLength without buffering them
// (no UBX message we use is longer; this bounds memory against a corrupted length field).
// Threading: a UbxParser is used by one thread.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "airdock/expected.hpp"

namespace airdock::io::ubx {

constexpr std::uint8_t kSync1 = 0xB5;
constexpr std::uint8_t kSync2 = 0x62;
constexpr std::size_t kHeaderLen = 6;  // sync(2) class id len(2)
constexpr std::size_t kChecksumLen = 2;
constexpr std::size_t kMaxPayloadLen = 1024;
constexpr std::uint8_t kClassNav = 0x01;
constexpr std::uint8_t kIdNavPvt = 0x07;
constexpr std::uint8_t kIdNavHpposllh = 0x14;
constexpr std::uint8_t kIdNavRelposned = 0x3C;

enum class UbxError : std::uint8_t {
  Truncated,           // fewer bytes than header + length + checksum
  BadSync,             // not 0xB5 0x62
  BadChecksum,         // Fletcher CK_A/CK_B mismatch
  UnknownMessage,      // a valid frame of a class/id we do not decode
  BadLength,           // length differs from the message's definition, or > kMaxPayloadLen
  UnsupportedVersion,  // NAV-HPPOSLLH / NAV-RELPOSNED version byte we do not know
  kCount
};
const char* to_string(UbxError e);

// 8-bit Fletcher over class..payload (§3.2.1); returns {CK_A, CK_B}.
std::array<std::uint8_t, 2> checksum(std::span<const std::uint8_t> class_to_payload_end);

struct Frame {
  std::uint8_t cls = 0;
  std::uint8_t id = 0;
  std::vector<std::uint8_t> payload;
  std::size_t frame_len = 0;
};
// Decodes the frame starting at bytes[0] (class/id not checked: any valid frame is returned).
Expected<Frame, UbxError> decode_frame(std::span<const std::uint8_t> bytes);
// Builds a complete frame around payload (for the bench and tests).
std::vector<std::uint8_t> encode_frame(std::uint8_t cls, std::uint8_t id,
                                       std::span<const std::uint8_t> payload);

enum class CarrierSolution : std::uint8_t { None = 0, Float = 1, Fixed = 2 };
const char* to_string(CarrierSolution c);

// UBX-NAV-PVT (§3.15.13).
struct NavPvt {
  std::uint32_t itow_ms = 0;
  std::uint16_t year = 0;
  std::uint8_t month = 0, day = 0, hour = 0, min = 0, sec = 0;
  std::uint8_t valid = 0;  // bit0 validDate, bit1 validTime, bit2 fullyResolved, bit3 validMag
  std::uint32_t t_acc_ns = 0;
  std::int32_t nano_ns = 0;
  std::uint8_t fix_type = 0;  // 0 none, 2 2D, 3 3D, 4 GNSS+DR, 5 time only
  std::uint8_t flags = 0;     // bit0 gnssFixOK, bit1 diffSoln, bits6-7 carrSoln
  std::uint8_t flags2 = 0;
  std::uint8_t num_sv = 0;
  std::int32_t lon_e7 = 0, lat_e7 = 0;  // deg * 1e-7
  std::int32_t height_mm = 0;           // above ellipsoid
  std::int32_t hmsl_mm = 0;             // above mean sea level
  std::uint32_t h_acc_mm = 0, v_acc_mm = 0;
  std::int32_t vel_n_mmps = 0, vel_e_mmps = 0, vel_d_mmps = 0;
  std::int32_t g_speed_mmps = 0;
  std::int32_t head_mot_e5 = 0;  // deg * 1e-5
  std::uint32_t s_acc_mmps = 0;
  std::uint32_t head_acc_e5 = 0;
  std::uint16_t p_dop_e2 = 0;  // * 0.01
  std::uint8_t flags3 = 0;     // bit0 invalidLlh
  std::int32_t head_veh_e5 = 0;
  std::int16_t mag_dec_e2 = 0;
  std::uint16_t mag_acc_e2 = 0;

  bool gnss_fix_ok() const { return (flags & 0x01) != 0; }
  bool diff_soln() const { return (flags & 0x02) != 0; }
  CarrierSolution carr_soln() const { return static_cast<CarrierSolution>((flags >> 6) & 0x03); }
  bool invalid_llh() const { return (flags3 & 0x01) != 0; }
};
constexpr std::size_t kNavPvtLen = 92;

// UBX-NAV-HPPOSLLH (§3.15.8): lat/lon = deg*1e-7 + hp*1e-9; height = mm + hp*0.1 mm.
struct NavHpposllh {
  std::uint8_t version = 0;
  std::uint8_t flags = 0;  // bit0 invalidLlh
  std::uint32_t itow_ms = 0;
  std::int32_t lon_e7 = 0, lat_e7 = 0;
  std::int32_t height_mm = 0, hmsl_mm = 0;
  std::int8_t lon_hp_e9 = 0, lat_hp_e9 = 0;
  std::int8_t height_hp_01mm = 0, hmsl_hp_01mm = 0;
  std::uint32_t h_acc_01mm = 0, v_acc_01mm = 0;
  bool invalid_llh() const { return (flags & 0x01) != 0; }
};
constexpr std::size_t kNavHpposllhLen = 36;

// UBX-NAV-RELPOSNED (§3.15.12): position of this (rover / moving-base follower) antenna relative
// to the reference (the leader's base antenna), NED, cm + 0.1 mm high-precision part.
struct NavRelposned {
  std::uint8_t version = 1;  // 1: F9 layout (64 B); 0: M8P layout (40 B, no length/heading)
  std::uint16_t ref_station_id = 0;
  std::uint32_t itow_ms = 0;
  std::int32_t rel_pos_n_cm = 0, rel_pos_e_cm = 0, rel_pos_d_cm = 0;
  std::int32_t rel_pos_length_cm = 0;   // v1 only
  std::int32_t rel_pos_heading_e5 = 0;  // v1 only, deg * 1e-5
  std::int8_t rel_pos_hp_n_01mm = 0, rel_pos_hp_e_01mm = 0, rel_pos_hp_d_01mm = 0;
  std::int8_t rel_pos_hp_length_01mm = 0;  // v1 only
  std::uint32_t acc_n_01mm = 0, acc_e_01mm = 0, acc_d_01mm = 0;
  std::uint32_t acc_length_01mm = 0;  // v1 only
  std::uint32_t acc_heading_e5 = 0;   // v1 only
  std::uint32_t flags = 0;            // bit0 gnssFixOK, 1 diffSoln, 2 relPosValid, 3-4 carrSoln,
                            // 5 isMoving, 6 refPosMiss, 7 refObsMiss, 8 relPosHeadingValid
  bool rel_pos_valid() const { return (flags & 0x04) != 0; }
  CarrierSolution carr_soln() const { return static_cast<CarrierSolution>((flags >> 3) & 0x03); }
  bool is_moving() const { return (flags & 0x20) != 0; }
  // Relative position in metres, NED (cm + 0.1 mm parts combined).
  std::array<double, 3> rel_pos_ned_m() const;
};

Expected<NavPvt, UbxError> decode_nav_pvt(const Frame& f);
Expected<NavHpposllh, UbxError> decode_nav_hpposllh(const Frame& f);
Expected<NavRelposned, UbxError> decode_nav_relposned(const Frame& f);

std::vector<std::uint8_t> encode(const NavPvt& m);
std::vector<std::uint8_t> encode(const NavHpposllh& m);
std::vector<std::uint8_t> encode(const NavRelposned& m);

// One GNSS fix in SI units, what the estimators consume.
struct GnssFix {
  std::uint32_t itow_ms = 0;
  double lat_rad = 0, lon_rad = 0;
  double height_m = 0;  // above the WGS-84 ellipsoid
  std::array<double, 3> vel_ned_mps{};
  double h_acc_m = 0, v_acc_m = 0, s_acc_mps = 0;
  std::uint8_t fix_type = 0;
  std::uint8_t num_sv = 0;
  bool fix_ok = false;  // gnssFixOK and not invalidLlh
  CarrierSolution carr_soln = CarrierSolution::None;
  bool high_precision = false;  // position refined by NAV-HPPOSLLH of the same epoch
};
GnssFix to_fix(const NavPvt& p);
// Refines a NAV-PVT fix with the NAV-HPPOSLLH of the same epoch; false (fix unchanged) when the
// epochs differ or the high-precision position is flagged invalid.
bool refine(GnssFix& fix, const NavHpposllh& hp);

struct ParserStats {
  std::uint64_t frames_ok = 0;
  std::uint64_t garbage_bytes = 0;
  std::array<std::uint64_t, static_cast<std::size_t>(UbxError::kCount)> errors{};
  std::uint64_t error_count(UbxError e) const { return errors[static_cast<std::size_t>(e)]; }
};

// Stream parser (serial port or UDP datagrams; NMEA or RTCM interleaved on the same port is skipped
// as garbage). feed() then next() until nullopt. Resync after a bad frame: one byte after the bad
// sync; a valid frame of a message we do not decode is skipped whole and reported as
// UnknownMessage only by decode_* — next() returns every checksum-valid frame.
class UbxParser {
 public:
  void feed(std::span<const std::uint8_t> bytes);
  std::optional<Expected<Frame, UbxError>> next();
  const ParserStats& stats() const { return stats_; }

 private:
  std::vector<std::uint8_t> buf_;
  std::size_t pos_ = 0;
  ParserStats stats_;
};

}  // namespace airdock::io::ubx

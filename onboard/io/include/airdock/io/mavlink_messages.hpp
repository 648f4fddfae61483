// SPDX-License-Identifier: MIT
// The MAVLink `common` messages the companion exchanges with PX4 / ArduPilot, written from the
// public message definitions (mavlink/mavlink message_definitions/v1.0/common.xml, minimal.xml).
// Each message below lists its fields with the XML units; struct fields are in XML order, the wire
// order is the MAVLink one (base fields sorted by type size, stable; extensions appended in XML
// order), given by the k<Name>Fields tables that also derive CRC_EXTRA at compile time
// (static_asserts in mavlink_messages.cpp; the interop test checks them against node-mavlink).
//
// Each message's wire() names its fields once, in wire order (its k<Name>Fields table, then the
// extensions); pack() / unpack() walk that list for every message alike.
// Contract: pack() writes the full (untruncated) payload of kMaxLen bytes into a zeroed buffer;
// unpack() reads a zero-filled 255-byte payload (Frame::payload), so a truncated payload or a
// missing extension reads as zero, as the protocol specifies. No allocation, no errors: every byte
// pattern is a valid field value (floats may be NaN/inf; consumers validate ranges).
// Frames: attitude quaternions are body FRD -> local NED (w, x, y, z), as PX4 and ArduPilot use.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <span>
#include <string_view>
#include <type_traits>

#include "airdock/io/mavlink_frame.hpp"

namespace airdock::io::mavlink {

using Payload = std::array<std::uint8_t, kMaxPayloadLen>;

// One base field of a definition, in wire order (the input of the CRC_EXTRA hash).
struct FieldDef {
  std::string_view type;  // C type without array suffix, as in the XML ("uint8_t_mavlink_version"
                          // hashes as "uint8_t")
  std::string_view name;
  std::uint8_t array_len;  // 0 for scalars
};

constexpr std::size_t type_size(std::string_view t) {
  if (t == "uint64_t" || t == "int64_t" || t == "double") return 8;
  if (t == "uint32_t" || t == "int32_t" || t == "float") return 4;
  if (t == "uint16_t" || t == "int16_t") return 2;
  return 1;  // uint8_t, int8_t, char
}

// CRC_EXTRA as pymavlink's generator defines it: X.25 over "NAME ", then per base field
// "type " "name " and the array length byte; folded to 8 bits by xor of the two halves.
template <std::size_t N>
constexpr std::uint8_t crc_extra_of(std::string_view msg_name, const std::array<FieldDef, N>& f) {
  std::uint16_t crc = kCrcInit;
  auto add = [&crc](std::string_view s) {
    for (char c : s) crc = crc_accumulate(static_cast<std::uint8_t>(c), crc);
    crc = crc_accumulate(static_cast<std::uint8_t>(' '), crc);
  };
  add(msg_name);
  for (const auto& fd : f) {
    add(fd.type);
    add(fd.name);
    if (fd.array_len != 0) crc = crc_accumulate(fd.array_len, crc);
  }
  return static_cast<std::uint8_t>((crc & 0xFF) ^ (crc >> 8));
}
template <std::size_t N>
constexpr std::size_t base_len_of(const std::array<FieldDef, N>& f) {
  std::size_t n = 0;
  for (const auto& fd : f) n += type_size(fd.type) * (fd.array_len ? fd.array_len : 1);
  return n;
}
// True when the table is in MAVLink wire order (non-increasing type size).
template <std::size_t N>
constexpr bool wire_ordered(const std::array<FieldDef, N>& f) {
  for (std::size_t i = 1; i < N; ++i)
    if (type_size(f[i].type) > type_size(f[i - 1].type)) return false;
  return true;
}

// ---- HEARTBEAT (#0, minimal.xml): sent by every component at 1 Hz or more.
constexpr std::array<FieldDef, 6> kHeartbeatFields{{{"uint32_t", "custom_mode", 0},
                                                    {"uint8_t", "type", 0},
                                                    {"uint8_t", "autopilot", 0},
                                                    {"uint8_t", "base_mode", 0},
                                                    {"uint8_t", "system_status", 0},
                                                    {"uint8_t", "mavlink_version", 0}}};
struct Heartbeat {
  static constexpr std::uint32_t kId = 0;
  static constexpr std::uint8_t kMaxLen = 9;
  std::uint8_t type = 0;       // MAV_TYPE
  std::uint8_t autopilot = 0;  // MAV_AUTOPILOT
  std::uint8_t base_mode = 0;  // MAV_MODE_FLAG bits
  std::uint32_t custom_mode = 0;
  std::uint8_t system_status = 0;  // MAV_STATE
  std::uint8_t mavlink_version = 3;
  // Wire order: kHeartbeatFields, then the extensions.
  static constexpr void wire(auto& m, auto& io) {
    io(m.custom_mode, m.type, m.autopilot, m.base_mode, m.system_status, m.mavlink_version);
  }
};

// ---- ATTITUDE (#30): Euler angles of body FRD w.r.t. local NED.
constexpr std::array<FieldDef, 7> kAttitudeFields{{{"uint32_t", "time_boot_ms", 0},
                                                   {"float", "roll", 0},
                                                   {"float", "pitch", 0},
                                                   {"float", "yaw", 0},
                                                   {"float", "rollspeed", 0},
                                                   {"float", "pitchspeed", 0},
                                                   {"float", "yawspeed", 0}}};
struct Attitude {
  static constexpr std::uint32_t kId = 30;
  static constexpr std::uint8_t kMaxLen = 28;
  std::uint32_t time_boot_ms = 0;                     // ms
  float roll = 0, pitch = 0, yaw = 0;                 // rad
  float rollspeed = 0, pitchspeed = 0, yawspeed = 0;  // rad/s
  // Wire order: kAttitudeFields, then the extensions.
  static constexpr void wire(auto& m, auto& io) {
    io(m.time_boot_ms, m.roll, m.pitch, m.yaw, m.rollspeed, m.pitchspeed, m.yawspeed);
  }
};

// ---- ATTITUDE_QUATERNION (#31): q = (w, x, y, z), body FRD -> local NED.
constexpr std::array<FieldDef, 8> kAttitudeQuaternionFields{{{"uint32_t", "time_boot_ms", 0},
                                                             {"float", "q1", 0},
                                                             {"float", "q2", 0},
                                                             {"float", "q3", 0},
                                                             {"float", "q4", 0},
                                                             {"float", "rollspeed", 0},
                                                             {"float", "pitchspeed", 0},
                                                             {"float", "yawspeed", 0}}};
struct AttitudeQuaternion {
  static constexpr std::uint32_t kId = 31;
  static constexpr std::uint8_t kMaxLen = 48;
  std::uint32_t time_boot_ms = 0;
  float q1 = 1, q2 = 0, q3 = 0, q4 = 0;
  float rollspeed = 0, pitchspeed = 0, yawspeed = 0;  // rad/s
  std::array<float, 4> repr_offset_q{};               // extension
  // Wire order: kAttitudeQuaternionFields, then the extensions.
  static constexpr void wire(auto& m, auto& io) {
    io(m.time_boot_ms, m.q1, m.q2, m.q3, m.q4, m.rollspeed, m.pitchspeed, m.yawspeed,
       m.repr_offset_q);
  }
};

// ---- LOCAL_POSITION_NED (#32): the autopilot's local NED estimate, m and m/s.
constexpr std::array<FieldDef, 7> kLocalPositionNedFields{{{"uint32_t", "time_boot_ms", 0},
                                                           {"float", "x", 0},
                                                           {"float", "y", 0},
                                                           {"float", "z", 0},
                                                           {"float", "vx", 0},
                                                           {"float", "vy", 0},
                                                           {"float", "vz", 0}}};
struct LocalPositionNed {
  static constexpr std::uint32_t kId = 32;
  static constexpr std::uint8_t kMaxLen = 28;
  std::uint32_t time_boot_ms = 0;
  float x = 0, y = 0, z = 0;     // m
  float vx = 0, vy = 0, vz = 0;  // m/s
  // Wire order: kLocalPositionNedFields, then the extensions.
  static constexpr void wire(auto& m, auto& io) {
    io(m.time_boot_ms, m.x, m.y, m.z, m.vx, m.vy, m.vz);
  }
};

// ---- SCALED_IMU (#26): milli-g, mrad/s, mgauss; temperature cdegC (extension).
constexpr std::array<FieldDef, 10> kScaledImuFields{{{"uint32_t", "time_boot_ms", 0},
                                                     {"int16_t", "xacc", 0},
                                                     {"int16_t", "yacc", 0},
                                                     {"int16_t", "zacc", 0},
                                                     {"int16_t", "xgyro", 0},
                                                     {"int16_t", "ygyro", 0},
                                                     {"int16_t", "zgyro", 0},
                                                     {"int16_t", "xmag", 0},
                                                     {"int16_t", "ymag", 0},
                                                     {"int16_t", "zmag", 0}}};
struct ScaledImu {
  static constexpr std::uint32_t kId = 26;
  static constexpr std::uint8_t kMaxLen = 24;
  std::uint32_t time_boot_ms = 0;
  std::int16_t xacc = 0, yacc = 0, zacc = 0;     // mG
  std::int16_t xgyro = 0, ygyro = 0, zgyro = 0;  // mrad/s
  std::int16_t xmag = 0, ymag = 0, zmag = 0;     // mgauss
  std::int16_t temperature = 0;                  // cdegC, extension
  // Wire order: kScaledImuFields, then the extensions.
  static constexpr void wire(auto& m, auto& io) {
    io(m.time_boot_ms, m.xacc, m.yacc, m.zacc, m.xgyro, m.ygyro, m.zgyro, m.xmag, m.ymag, m.zmag,
       m.temperature);
  }
};

// ---- HIGHRES_IMU (#105): SI units (m/s^2, rad/s, gauss, hPa, m, degC), body FRD.
constexpr std::array<FieldDef, 15> kHighresImuFields{{{"uint64_t", "time_usec", 0},
                                                      {"float", "xacc", 0},
                                                      {"float", "yacc", 0},
                                                      {"float", "zacc", 0},
                                                      {"float", "xgyro", 0},
                                                      {"float", "ygyro", 0},
                                                      {"float", "zgyro", 0},
                                                      {"float", "xmag", 0},
                                                      {"float", "ymag", 0},
                                                      {"float", "zmag", 0},
                                                      {"float", "abs_pressure", 0},
                                                      {"float", "diff_pressure", 0},
                                                      {"float", "pressure_alt", 0},
                                                      {"float", "temperature", 0},
                                                      {"uint16_t", "fields_updated", 0}}};
struct HighresImu {
  static constexpr std::uint32_t kId = 105;
  static constexpr std::uint8_t kMaxLen = 63;
  std::uint64_t time_usec = 0;
  float xacc = 0, yacc = 0, zacc = 0;         // m/s^2
  float xgyro = 0, ygyro = 0, zgyro = 0;      // rad/s
  float xmag = 0, ymag = 0, zmag = 0;         // gauss
  float abs_pressure = 0, diff_pressure = 0;  // hPa
  float pressure_alt = 0;                     // m
  float temperature = 0;                      // degC
  std::uint16_t fields_updated = 0;           // HIGHRES_IMU_UPDATED_FLAGS
  std::uint8_t id = 0;                        // extension
  // Wire order: kHighresImuFields, then the extensions.
  static constexpr void wire(auto& m, auto& io) {
    io(m.time_usec, m.xacc, m.yacc, m.zacc, m.xgyro, m.ygyro, m.zgyro, m.xmag, m.ymag, m.zmag,
       m.abs_pressure, m.diff_pressure, m.pressure_alt, m.temperature, m.fields_updated, m.id);
  }
};

// ---- SYSTEM_TIME (#2): the autopilot's UTC (0 until it has one, e.g. from GPS) and its time
// since boot; the link of its log (ULog / DataFlash: time since boot) to UTC.
constexpr std::array<FieldDef, 2> kSystemTimeFields{
    {{"uint64_t", "time_unix_usec", 0}, {"uint32_t", "time_boot_ms", 0}}};
struct SystemTime {
  static constexpr std::uint32_t kId = 2;
  static constexpr std::uint8_t kMaxLen = 12;
  std::uint64_t time_unix_usec = 0;  // us since 1970, 0 = unknown
  std::uint32_t time_boot_ms = 0;
  // Wire order: kSystemTimeFields.
  static constexpr void wire(auto& m, auto& io) { io(m.time_unix_usec, m.time_boot_ms); }
};

// ---- NAMED_VALUE_FLOAT (#251): a named value for the autopilot's own log (docs/logs.md).
constexpr std::array<FieldDef, 3> kNamedValueFloatFields{
    {{"uint32_t", "time_boot_ms", 0}, {"float", "value", 0}, {"char", "name", 10}}};
struct NamedValueFloat {
  static constexpr std::uint32_t kId = 251;
  static constexpr std::uint8_t kMaxLen = 18;
  std::uint32_t time_boot_ms = 0;
  float value = 0;
  std::array<char, 10> name{};  // NUL-padded, not terminated at 10 chars
  // Wire order: kNamedValueFloatFields.
  static constexpr void wire(auto& m, auto& io) { io(m.time_boot_ms, m.value, m.name); }
  static NamedValueFloat make(std::string_view n, float v, std::uint32_t time_boot_ms);
};

// ---- DEBUG_VECT (#250): a named 3-vector for the autopilot's own log (docs/logs.md).
constexpr std::array<FieldDef, 5> kDebugVectFields{{{"uint64_t", "time_usec", 0},
                                                    {"float", "x", 0},
                                                    {"float", "y", 0},
                                                    {"float", "z", 0},
                                                    {"char", "name", 10}}};
struct DebugVect {
  static constexpr std::uint32_t kId = 250;
  static constexpr std::uint8_t kMaxLen = 30;
  std::uint64_t time_usec = 0;
  float x = 0, y = 0, z = 0;
  std::array<char, 10> name{};
  // Wire order: kDebugVectFields.
  static constexpr void wire(auto& m, auto& io) { io(m.time_usec, m.x, m.y, m.z, m.name); }
  static DebugVect make(std::string_view n, float x, float y, float z, std::uint64_t time_usec);
};

// ---- TIMESYNC (#111): tc1 = 0 in a request; the responder fills tc1 with its time. ns.
constexpr std::array<FieldDef, 2> kTimesyncFields{{{"int64_t", "tc1", 0}, {"int64_t", "ts1", 0}}};
struct Timesync {
  static constexpr std::uint32_t kId = 111;
  static constexpr std::uint8_t kMaxLen = 18;
  std::int64_t tc1 = 0;                                  // ns
  std::int64_t ts1 = 0;                                  // ns
  std::uint8_t target_system = 0, target_component = 0;  // extensions
  // Wire order: kTimesyncFields, then the extensions.
  static constexpr void wire(auto& m, auto& io) {
    io(m.tc1, m.ts1, m.target_system, m.target_component);
  }
};

// ---- COMMAND_LONG (#76).
constexpr std::array<FieldDef, 11> kCommandLongFields{{{"float", "param1", 0},
                                                       {"float", "param2", 0},
                                                       {"float", "param3", 0},
                                                       {"float", "param4", 0},
                                                       {"float", "param5", 0},
                                                       {"float", "param6", 0},
                                                       {"float", "param7", 0},
                                                       {"uint16_t", "command", 0},
                                                       {"uint8_t", "target_system", 0},
                                                       {"uint8_t", "target_component", 0},
                                                       {"uint8_t", "confirmation", 0}}};
struct CommandLong {
  static constexpr std::uint32_t kId = 76;
  static constexpr std::uint8_t kMaxLen = 33;
  std::uint8_t target_system = 0, target_component = 0;
  std::uint16_t command = 0;  // MAV_CMD
  std::uint8_t confirmation = 0;
  std::array<float, 7> param{};  // param1..param7
  // Wire order: kCommandLongFields, then the extensions.
  static constexpr void wire(auto& m, auto& io) {
    io(m.param, m.command, m.target_system, m.target_component, m.confirmation);
  }
};

// ---- COMMAND_ACK (#77).
constexpr std::array<FieldDef, 2> kCommandAckFields{
    {{"uint16_t", "command", 0}, {"uint8_t", "result", 0}}};
struct CommandAck {
  static constexpr std::uint32_t kId = 77;
  static constexpr std::uint8_t kMaxLen = 10;
  std::uint16_t command = 0;
  std::uint8_t result = 0;    // MAV_RESULT
  std::uint8_t progress = 0;  // extensions from here
  std::int32_t result_param2 = 0;
  std::uint8_t target_system = 0, target_component = 0;
  // Wire order: kCommandAckFields, then the extensions.
  static constexpr void wire(auto& m, auto& io) {
    io(m.command, m.result, m.progress, m.result_param2, m.target_system, m.target_component);
  }
};

// ---- STATUSTEXT (#253): text is NUL-terminated only when shorter than 50 chars.
constexpr std::array<FieldDef, 2> kStatustextFields{
    {{"uint8_t", "severity", 0}, {"char", "text", 50}}};
struct Statustext {
  static constexpr std::uint32_t kId = 253;
  static constexpr std::uint8_t kMaxLen = 54;
  std::uint8_t severity = 6;  // MAV_SEVERITY (6 = INFO)
  std::array<char, 50> text{};
  std::uint16_t id = 0;  // extensions
  std::uint8_t chunk_seq = 0;
  // Wire order: kStatustextFields, then the extensions.
  static constexpr void wire(auto& m, auto& io) { io(m.severity, m.text, m.id, m.chunk_seq); }
  // Copies at most 50 chars of s; returns the message.
  static Statustext make(std::uint8_t severity, std::string_view s);
  std::string_view view() const;  // up to the first NUL or 50 chars
};

// ---- SET_ATTITUDE_TARGET (#82): q body FRD -> local NED (w,x,y,z); thrust normalised 0..1
// (PX4 offboard; ArduPilot GUIDED/GUIDED_NOGPS when GUID_OPTIONS bit 3 makes it thrust).
constexpr std::array<FieldDef, 9> kSetAttitudeTargetFields{{{"uint32_t", "time_boot_ms", 0},
                                                            {"float", "q", 4},
                                                            {"float", "body_roll_rate", 0},
                                                            {"float", "body_pitch_rate", 0},
                                                            {"float", "body_yaw_rate", 0},
                                                            {"float", "thrust", 0},
                                                            {"uint8_t", "target_system", 0},
                                                            {"uint8_t", "target_component", 0},
                                                            {"uint8_t", "type_mask", 0}}};
struct SetAttitudeTarget {
  static constexpr std::uint32_t kId = 82;
  static constexpr std::uint8_t kMaxLen = 51;
  std::uint32_t time_boot_ms = 0;
  std::uint8_t target_system = 0, target_component = 0;
  std::uint8_t type_mask = 0;  // ATTITUDE_TARGET_TYPEMASK
  std::array<float, 4> q{1, 0, 0, 0};
  float body_roll_rate = 0, body_pitch_rate = 0, body_yaw_rate = 0;  // rad/s
  float thrust = 0;                                                  // 0..1
  std::array<float, 3> thrust_body{};                                // extension
  // Wire order: kSetAttitudeTargetFields, then the extensions.
  static constexpr void wire(auto& m, auto& io) {
    io(m.time_boot_ms, m.q, m.body_roll_rate, m.body_pitch_rate, m.body_yaw_rate, m.thrust,
       m.target_system, m.target_component, m.type_mask, m.thrust_body);
  }
};

// ---- ATTITUDE_TARGET (#83): the autopilot's echo of the attitude setpoint it is tracking.
constexpr std::array<FieldDef, 7> kAttitudeTargetFields{{{"uint32_t", "time_boot_ms", 0},
                                                         {"float", "q", 4},
                                                         {"float", "body_roll_rate", 0},
                                                         {"float", "body_pitch_rate", 0},
                                                         {"float", "body_yaw_rate", 0},
                                                         {"float", "thrust", 0},
                                                         {"uint8_t", "type_mask", 0}}};
struct AttitudeTarget {
  static constexpr std::uint32_t kId = 83;
  static constexpr std::uint8_t kMaxLen = 37;
  std::uint32_t time_boot_ms = 0;
  std::uint8_t type_mask = 0;
  std::array<float, 4> q{1, 0, 0, 0};
  float body_roll_rate = 0, body_pitch_rate = 0, body_yaw_rate = 0;
  float thrust = 0;
  // Wire order: kAttitudeTargetFields, then the extensions.
  static constexpr void wire(auto& m, auto& io) {
    io(m.time_boot_ms, m.q, m.body_roll_rate, m.body_pitch_rate, m.body_yaw_rate, m.thrust,
       m.type_mask);
  }
};

namespace wire_detail {
template <typename T>
struct is_array : std::false_type {};
template <typename T, std::size_t N>
struct is_array<std::array<T, N>> : std::true_type {};
// A field's bits, little-endian on the wire (explicit shifts: right on any host byte order).
template <typename T>
constexpr std::uint64_t to_bits(T v) {
  if constexpr (std::is_same_v<T, float>)
    return std::bit_cast<std::uint32_t>(v);
  else if constexpr (std::is_same_v<T, double>)
    return std::bit_cast<std::uint64_t>(v);
  else
    return static_cast<std::uint64_t>(static_cast<std::make_unsigned_t<T>>(v));
}
template <typename T>
constexpr T from_bits(std::uint64_t b) {
  if constexpr (std::is_same_v<T, float>)
    return std::bit_cast<float>(static_cast<std::uint32_t>(b));
  else if constexpr (std::is_same_v<T, double>)
    return std::bit_cast<double>(b);
  else
    return static_cast<T>(static_cast<std::make_unsigned_t<T>>(b));
}
// The three walks over a wire() list: write, read, count bytes.
struct Writer {
  std::uint8_t* p;
  std::size_t at = 0;
  template <typename T>
  constexpr void one(const T& v) {
    if constexpr (is_array<T>::value) {
      for (const auto& e : v) one(e);
    } else {
      const std::uint64_t b = to_bits(v);
      for (std::size_t i = 0; i < sizeof(T); ++i) p[at++] = static_cast<std::uint8_t>(b >> (8 * i));
    }
  }
  template <typename... T>
  constexpr void operator()(const T&... v) {
    (one(v), ...);
  }
};
struct Reader {
  const std::uint8_t* p;
  std::size_t at = 0;
  template <typename T>
  constexpr void one(T& v) {
    if constexpr (is_array<T>::value) {
      for (auto& e : v) one(e);
    } else {
      std::uint64_t b = 0;
      for (std::size_t i = sizeof(T); i-- > 0;) b = (b << 8) | p[at + i];
      at += sizeof(T);
      v = from_bits<T>(b);
    }
  }
  template <typename... T>
  constexpr void operator()(T&... v) {
    (one(v), ...);
  }
};
struct Counter {
  std::size_t at = 0;
  template <typename... T>
  constexpr void operator()(const T&... v) {
    ((at += sizeof(v)), ...);  // std::array<T, N> has no padding: N * sizeof(T)
  }
};
}  // namespace wire_detail

template <typename T>
void pack(const T& m, Payload& p) {
  wire_detail::Writer w{p.data()};
  T::wire(m, w);
}
template <typename T>
T unpack(const Payload& p) {
  T m{};
  wire_detail::Reader r{p.data()};
  T::wire(m, r);
  return m;
}
// Bytes the wire() list covers (static_asserted equal to kMaxLen for every message).
template <typename T>
constexpr std::size_t wire_len() {
  T m{};
  wire_detail::Counter c;
  T::wire(m, c);
  return c.at;
}

// Encodes message m as a MAVLink 2 frame into out; returns its length (0 if out is too small).
template <typename T>
std::size_t encode(const T& m, const FrameHeader& h, std::span<std::uint8_t> out) {
  Payload p{};
  pack(m, p);
  return encode_frame(h, T::kId, std::span<const std::uint8_t>(p.data(), T::kMaxLen), out);
}
// Decodes a parsed frame as message T (WrongMessage when its msgid is another one).
template <typename T>
Expected<T, FrameError> decode(const Frame& f) {
  if (f.msgid != T::kId) return unexpected(FrameError::WrongMessage);
  return unpack<T>(f.payload);
}

class Signer;  // mavlink_signing.hpp
// Appends the signature block to the signed frame out[0..len); returns the new length.
std::size_t append_signature(Signer& s, std::span<std::uint8_t> out, std::size_t len);

// Stateful sender of one component: keeps the sequence number (wraps at 256); signs every frame
// when a Signer is set (the Signer outlives the Sender's use of it).
class Sender {
 public:
  Sender(std::uint8_t sysid, std::uint8_t compid) : sysid_(sysid), compid_(compid) {}
  template <typename T>
  std::size_t encode(const T& m, std::span<std::uint8_t> out) {
    std::size_t n = mavlink::encode(m, FrameHeader{seq_, sysid_, compid_, signer_ != nullptr}, out);
    if (n != 0 && signer_ != nullptr) n = append_signature(*signer_, out, n);
    if (n != 0) ++seq_;
    return n;
  }
  void set_signer(Signer* s) { signer_ = s; }
  std::uint8_t sysid() const { return sysid_; }
  std::uint8_t compid() const { return compid_; }

 private:
  std::uint8_t sysid_, compid_;
  std::uint8_t seq_ = 0;
  Signer* signer_ = nullptr;
};

}  // namespace airdock::io::mavlink

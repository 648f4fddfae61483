// SPDX-License-Identifier: MIT
// Byte offsets follow the wire order of the k<Name>Fields tables in the header.
#include "airdock/io/mavlink_messages.hpp"

#include <algorithm>

#include "le_bytes.hpp"

namespace airdock::io::mavlink {

using namespace airdock::io::detail;  // NOLINT: local wire helpers

void Heartbeat::pack(Payload& p) const {
  put_u32(p.data(), 0, custom_mode);
  put_u8(p.data(), 4, type);
  put_u8(p.data(), 5, autopilot);
  put_u8(p.data(), 6, base_mode);
  put_u8(p.data(), 7, system_status);
  put_u8(p.data(), 8, mavlink_version);
}
Heartbeat Heartbeat::unpack(const Payload& p) {
  Heartbeat m;
  m.custom_mode = get_u32(p.data(), 0);
  m.type = get_u8(p.data(), 4);
  m.autopilot = get_u8(p.data(), 5);
  m.base_mode = get_u8(p.data(), 6);
  m.system_status = get_u8(p.data(), 7);
  m.mavlink_version = get_u8(p.data(), 8);
  return m;
}

void Attitude::pack(Payload& p) const {
  put_u32(p.data(), 0, time_boot_ms);
  const float v[6] = {roll, pitch, yaw, rollspeed, pitchspeed, yawspeed};
  for (std::size_t i = 0; i < 6; ++i) put_f32(p.data(), 4 + 4 * i, v[i]);
}
Attitude Attitude::unpack(const Payload& p) {
  Attitude m;
  m.time_boot_ms = get_u32(p.data(), 0);
  float* v[6] = {&m.roll, &m.pitch, &m.yaw, &m.rollspeed, &m.pitchspeed, &m.yawspeed};
  for (std::size_t i = 0; i < 6; ++i) *v[i] = get_f32(p.data(), 4 + 4 * i);
  return m;
}

void AttitudeQuaternion::pack(Payload& p) const {
  put_u32(p.data(), 0, time_boot_ms);
  const float v[7] = {q1, q2, q3, q4, rollspeed, pitchspeed, yawspeed};
  for (std::size_t i = 0; i < 7; ++i) put_f32(p.data(), 4 + 4 * i, v[i]);
  for (std::size_t i = 0; i < 4; ++i) put_f32(p.data(), 32 + 4 * i, repr_offset_q[i]);
}
AttitudeQuaternion AttitudeQuaternion::unpack(const Payload& p) {
  AttitudeQuaternion m;
  m.time_boot_ms = get_u32(p.data(), 0);
  float* v[7] = {&m.q1, &m.q2, &m.q3, &m.q4, &m.rollspeed, &m.pitchspeed, &m.yawspeed};
  for (std::size_t i = 0; i < 7; ++i) *v[i] = get_f32(p.data(), 4 + 4 * i);
  for (std::size_t i = 0; i < 4; ++i) m.repr_offset_q[i] = get_f32(p.data(), 32 + 4 * i);
  return m;
}

void LocalPositionNed::pack(Payload& p) const {
  put_u32(p.data(), 0, time_boot_ms);
  const float v[6] = {x, y, z, vx, vy, vz};
  for (std::size_t i = 0; i < 6; ++i) put_f32(p.data(), 4 + 4 * i, v[i]);
}
LocalPositionNed LocalPositionNed::unpack(const Payload& p) {
  LocalPositionNed m;
  m.time_boot_ms = get_u32(p.data(), 0);
  float* v[6] = {&m.x, &m.y, &m.z, &m.vx, &m.vy, &m.vz};
  for (std::size_t i = 0; i < 6; ++i) *v[i] = get_f32(p.data(), 4 + 4 * i);
  return m;
}

void ScaledImu::pack(Payload& p) const {
  put_u32(p.data(), 0, time_boot_ms);
  const std::int16_t v[10] = {xacc, yacc, zacc, xgyro, ygyro, zgyro, xmag, ymag, zmag, temperature};
  for (std::size_t i = 0; i < 10; ++i) put_i16(p.data(), 4 + 2 * i, v[i]);
}
ScaledImu ScaledImu::unpack(const Payload& p) {
  ScaledImu m;
  m.time_boot_ms = get_u32(p.data(), 0);
  std::int16_t* v[10] = {&m.xacc,  &m.yacc, &m.zacc, &m.xgyro, &m.ygyro,
                         &m.zgyro, &m.xmag, &m.ymag, &m.zmag,  &m.temperature};
  for (std::size_t i = 0; i < 10; ++i) *v[i] = get_i16(p.data(), 4 + 2 * i);
  return m;
}

void HighresImu::pack(Payload& p) const {
  put_u64(p.data(), 0, time_usec);
  const float v[13] = {xacc, yacc, zacc,         xgyro,         ygyro,        zgyro,      xmag,
                       ymag, zmag, abs_pressure, diff_pressure, pressure_alt, temperature};
  for (std::size_t i = 0; i < 13; ++i) put_f32(p.data(), 8 + 4 * i, v[i]);
  put_u16(p.data(), 60, fields_updated);
  put_u8(p.data(), 62, id);
}
HighresImu HighresImu::unpack(const Payload& p) {
  HighresImu m;
  m.time_usec = get_u64(p.data(), 0);
  float* v[13] = {&m.xacc,          &m.yacc,         &m.zacc,       &m.xgyro, &m.ygyro,
                  &m.zgyro,         &m.xmag,         &m.ymag,       &m.zmag,  &m.abs_pressure,
                  &m.diff_pressure, &m.pressure_alt, &m.temperature};
  for (std::size_t i = 0; i < 13; ++i) *v[i] = get_f32(p.data(), 8 + 4 * i);
  m.fields_updated = get_u16(p.data(), 60);
  m.id = get_u8(p.data(), 62);
  return m;
}

void Timesync::pack(Payload& p) const {
  put_i64(p.data(), 0, tc1);
  put_i64(p.data(), 8, ts1);
  put_u8(p.data(), 16, target_system);
  put_u8(p.data(), 17, target_component);
}
Timesync Timesync::unpack(const Payload& p) {
  Timesync m;
  m.tc1 = get_i64(p.data(), 0);
  m.ts1 = get_i64(p.data(), 8);
  m.target_system = get_u8(p.data(), 16);
  m.target_component = get_u8(p.data(), 17);
  return m;
}

void CommandLong::pack(Payload& p) const {
  for (std::size_t i = 0; i < 7; ++i) put_f32(p.data(), 4 * i, param[i]);
  put_u16(p.data(), 28, command);
  put_u8(p.data(), 30, target_system);
  put_u8(p.data(), 31, target_component);
  put_u8(p.data(), 32, confirmation);
}
CommandLong CommandLong::unpack(const Payload& p) {
  CommandLong m;
  for (std::size_t i = 0; i < 7; ++i) m.param[i] = get_f32(p.data(), 4 * i);
  m.command = get_u16(p.data(), 28);
  m.target_system = get_u8(p.data(), 30);
  m.target_component = get_u8(p.data(), 31);
  m.confirmation = get_u8(p.data(), 32);
  return m;
}

void CommandAck::pack(Payload& p) const {
  put_u16(p.data(), 0, command);
  put_u8(p.data(), 2, result);
  put_u8(p.data(), 3, progress);
  put_i32(p.data(), 4, result_param2);
  put_u8(p.data(), 8, target_system);
  put_u8(p.data(), 9, target_component);
}
CommandAck CommandAck::unpack(const Payload& p) {
  CommandAck m;
  m.command = get_u16(p.data(), 0);
  m.result = get_u8(p.data(), 2);
  m.progress = get_u8(p.data(), 3);
  m.result_param2 = get_i32(p.data(), 4);
  m.target_system = get_u8(p.data(), 8);
  m.target_component = get_u8(p.data(), 9);
  return m;
}

void Statustext::pack(Payload& p) const {
  put_u8(p.data(), 0, severity);
  for (std::size_t i = 0; i < 50; ++i) put_u8(p.data(), 1 + i, static_cast<std::uint8_t>(text[i]));
  put_u16(p.data(), 51, id);
  put_u8(p.data(), 53, chunk_seq);
}
Statustext Statustext::unpack(const Payload& p) {
  Statustext m;
  m.severity = get_u8(p.data(), 0);
  for (std::size_t i = 0; i < 50; ++i) m.text[i] = static_cast<char>(get_u8(p.data(), 1 + i));
  m.id = get_u16(p.data(), 51);
  m.chunk_seq = get_u8(p.data(), 53);
  return m;
}
Statustext Statustext::make(std::uint8_t sev, std::string_view s) {
  Statustext m;
  m.severity = sev;
  std::copy_n(s.begin(), std::min<std::size_t>(s.size(), m.text.size()), m.text.begin());
  return m;
}
std::string_view Statustext::view() const {
  const auto end = std::find(text.begin(), text.end(), '\0');
  return {text.data(), static_cast<std::size_t>(end - text.begin())};
}

void SetAttitudeTarget::pack(Payload& p) const {
  put_u32(p.data(), 0, time_boot_ms);
  for (std::size_t i = 0; i < 4; ++i) put_f32(p.data(), 4 + 4 * i, q[i]);
  put_f32(p.data(), 20, body_roll_rate);
  put_f32(p.data(), 24, body_pitch_rate);
  put_f32(p.data(), 28, body_yaw_rate);
  put_f32(p.data(), 32, thrust);
  put_u8(p.data(), 36, target_system);
  put_u8(p.data(), 37, target_component);
  put_u8(p.data(), 38, type_mask);
  for (std::size_t i = 0; i < 3; ++i) put_f32(p.data(), 39 + 4 * i, thrust_body[i]);
}
SetAttitudeTarget SetAttitudeTarget::unpack(const Payload& p) {
  SetAttitudeTarget m;
  m.time_boot_ms = get_u32(p.data(), 0);
  for (std::size_t i = 0; i < 4; ++i) m.q[i] = get_f32(p.data(), 4 + 4 * i);
  m.body_roll_rate = get_f32(p.data(), 20);
  m.body_pitch_rate = get_f32(p.data(), 24);
  m.body_yaw_rate = get_f32(p.data(), 28);
  m.thrust = get_f32(p.data(), 32);
  m.target_system = get_u8(p.data(), 36);
  m.target_component = get_u8(p.data(), 37);
  m.type_mask = get_u8(p.data(), 38);
  for (std::size_t i = 0; i < 3; ++i) m.thrust_body[i] = get_f32(p.data(), 39 + 4 * i);
  return m;
}

void AttitudeTarget::pack(Payload& p) const {
  put_u32(p.data(), 0, time_boot_ms);
  for (std::size_t i = 0; i < 4; ++i) put_f32(p.data(), 4 + 4 * i, q[i]);
  put_f32(p.data(), 20, body_roll_rate);
  put_f32(p.data(), 24, body_pitch_rate);
  put_f32(p.data(), 28, body_yaw_rate);
  put_f32(p.data(), 32, thrust);
  put_u8(p.data(), 36, type_mask);
}
AttitudeTarget AttitudeTarget::unpack(const Payload& p) {
  AttitudeTarget m;
  m.time_boot_ms = get_u32(p.data(), 0);
  for (std::size_t i = 0; i < 4; ++i) m.q[i] = get_f32(p.data(), 4 + 4 * i);
  m.body_roll_rate = get_f32(p.data(), 20);
  m.body_pitch_rate = get_f32(p.data(), 24);
  m.body_yaw_rate = get_f32(p.data(), 28);
  m.thrust = get_f32(p.data(), 32);
  m.type_mask = get_u8(p.data(), 36);
  return m;
}

}  // namespace airdock::io::mavlink

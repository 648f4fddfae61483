// SPDX-License-Identifier: MIT
// Our side of the MAVLink interop test (driven by mavlink_interop.js with node-mavlink):
//   mavlink_peer crcextra   one JSON line per message we speak: msgid, name, crc_extra, lengths
//   mavlink_peer encode     JSON lines {name, msgid, hex, fields}: frames we encode, with the
//                           field values we put in (XML field names)
//   mavlink_peer decode     reads hex frames (one a line) on stdin, prints what our parser
//                           decodes, one JSON line each: {msgid, seq, sysid, compid, signed,
//                           fields} or {error}
// Floats are printed with 9 significant digits (round-trips a float32 exactly); 64-bit integers
// as strings (JavaScript numbers are doubles).
#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "airdock/io/mavlink_frame.hpp"
#include "airdock/io/mavlink_messages.hpp"
#include "airdock/io/mavlink_signing.hpp"

using namespace airdock::io::mavlink;

namespace {

class Json {
 public:
  Json& num(const char* k, double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.9g", v);
    return raw(k, b);
  }
  Json& f(const char* k, float v) { return num(k, static_cast<double>(v)); }
  Json& u(const char* k, std::uint64_t v) { return raw(k, std::to_string(v)); }
  Json& i(const char* k, std::int64_t v) { return raw(k, std::to_string(v)); }
  Json& big(const char* k, std::int64_t v) { return quoted(k, std::to_string(v)); }
  Json& ubig(const char* k, std::uint64_t v) { return quoted(k, std::to_string(v)); }
  Json& quoted(const char* k, const std::string& v) {
    std::string s(1, '"');
    s.append(v).push_back('"');
    return raw(k, s);
  }
  template <std::size_t N>
  Json& farr(const char* k, const std::array<float, N>& a) {
    std::string s = "[";
    for (std::size_t j = 0; j < N; ++j) {
      char b[64];
      std::snprintf(b, sizeof b, "%s%.9g", j ? "," : "", static_cast<double>(a[j]));
      s += b;
    }
    s.push_back(']');
    return raw(k, s);
  }
  Json& str(const char* k, std::string_view v) {
    std::string s = "\"";
    for (char c : v) {
      if (c == '"' || c == '\\') s += '\\';
      s += c;
    }
    s.push_back('"');
    return raw(k, s);
  }
  Json& raw(const char* k, const std::string& v) {
    if (!body_.empty()) body_.push_back(',');
    body_.push_back('"');
    body_.append(k).append("\":").append(v);
    return *this;
  }
  std::string done() const {
    std::string s(1, '{');
    s.append(body_).push_back('}');
    return s;
  }

 private:
  std::string body_;
};

std::string fields_of(const Heartbeat& m) {
  return Json()
      .u("type", m.type)
      .u("autopilot", m.autopilot)
      .u("base_mode", m.base_mode)
      .u("custom_mode", m.custom_mode)
      .u("system_status", m.system_status)
      .u("mavlink_version", m.mavlink_version)
      .done();
}
std::string fields_of(const Attitude& m) {
  return Json()
      .u("time_boot_ms", m.time_boot_ms)
      .f("roll", m.roll)
      .f("pitch", m.pitch)
      .f("yaw", m.yaw)
      .f("rollspeed", m.rollspeed)
      .f("pitchspeed", m.pitchspeed)
      .f("yawspeed", m.yawspeed)
      .done();
}
std::string fields_of(const AttitudeQuaternion& m) {
  return Json()
      .u("time_boot_ms", m.time_boot_ms)
      .f("q1", m.q1)
      .f("q2", m.q2)
      .f("q3", m.q3)
      .f("q4", m.q4)
      .f("rollspeed", m.rollspeed)
      .f("pitchspeed", m.pitchspeed)
      .f("yawspeed", m.yawspeed)
      .farr("repr_offset_q", m.repr_offset_q)
      .done();
}
std::string fields_of(const LocalPositionNed& m) {
  return Json()
      .u("time_boot_ms", m.time_boot_ms)
      .f("x", m.x)
      .f("y", m.y)
      .f("z", m.z)
      .f("vx", m.vx)
      .f("vy", m.vy)
      .f("vz", m.vz)
      .done();
}
std::string fields_of(const ScaledImu& m) {
  return Json()
      .u("time_boot_ms", m.time_boot_ms)
      .i("xacc", m.xacc)
      .i("yacc", m.yacc)
      .i("zacc", m.zacc)
      .i("xgyro", m.xgyro)
      .i("ygyro", m.ygyro)
      .i("zgyro", m.zgyro)
      .i("xmag", m.xmag)
      .i("ymag", m.ymag)
      .i("zmag", m.zmag)
      .i("temperature", m.temperature)
      .done();
}
std::string fields_of(const HighresImu& m) {
  return Json()
      .ubig("time_usec", m.time_usec)
      .f("xacc", m.xacc)
      .f("yacc", m.yacc)
      .f("zacc", m.zacc)
      .f("xgyro", m.xgyro)
      .f("ygyro", m.ygyro)
      .f("zgyro", m.zgyro)
      .f("xmag", m.xmag)
      .f("ymag", m.ymag)
      .f("zmag", m.zmag)
      .f("abs_pressure", m.abs_pressure)
      .f("diff_pressure", m.diff_pressure)
      .f("pressure_alt", m.pressure_alt)
      .f("temperature", m.temperature)
      .u("fields_updated", m.fields_updated)
      .u("id", m.id)
      .done();
}
std::string fields_of(const Timesync& m) {
  return Json()
      .big("tc1", m.tc1)
      .big("ts1", m.ts1)
      .u("target_system", m.target_system)
      .u("target_component", m.target_component)
      .done();
}
std::string fields_of(const CommandLong& m) {
  return Json()
      .u("target_system", m.target_system)
      .u("target_component", m.target_component)
      .u("command", m.command)
      .u("confirmation", m.confirmation)
      .f("param1", m.param[0])
      .f("param2", m.param[1])
      .f("param3", m.param[2])
      .f("param4", m.param[3])
      .f("param5", m.param[4])
      .f("param6", m.param[5])
      .f("param7", m.param[6])
      .done();
}
std::string fields_of(const CommandAck& m) {
  return Json()
      .u("command", m.command)
      .u("result", m.result)
      .u("progress", m.progress)
      .i("result_param2", m.result_param2)
      .u("target_system", m.target_system)
      .u("target_component", m.target_component)
      .done();
}
std::string fields_of(const Statustext& m) {
  return Json()
      .u("severity", m.severity)
      .str("text", m.view())
      .u("id", m.id)
      .u("chunk_seq", m.chunk_seq)
      .done();
}
std::string_view name_of(const std::array<char, 10>& n) {
  const auto end = std::find(n.begin(), n.end(), '\0');
  return {n.data(), static_cast<std::size_t>(end - n.begin())};
}
std::string fields_of(const SystemTime& m) {
  return Json().ubig("time_unix_usec", m.time_unix_usec).u("time_boot_ms", m.time_boot_ms).done();
}
std::string fields_of(const NamedValueFloat& m) {
  return Json()
      .u("time_boot_ms", m.time_boot_ms)
      .f("value", m.value)
      .str("name", name_of(m.name))
      .done();
}
std::string fields_of(const DebugVect& m) {
  return Json()
      .ubig("time_usec", m.time_usec)
      .f("x", m.x)
      .f("y", m.y)
      .f("z", m.z)
      .str("name", name_of(m.name))
      .done();
}
std::string fields_of(const SetAttitudeTarget& m) {
  return Json()
      .u("time_boot_ms", m.time_boot_ms)
      .u("target_system", m.target_system)
      .u("target_component", m.target_component)
      .u("type_mask", m.type_mask)
      .farr("q", m.q)
      .f("body_roll_rate", m.body_roll_rate)
      .f("body_pitch_rate", m.body_pitch_rate)
      .f("body_yaw_rate", m.body_yaw_rate)
      .f("thrust", m.thrust)
      .farr("thrust_body", m.thrust_body)
      .done();
}
std::string fields_of(const AttitudeTarget& m) {
  return Json()
      .u("time_boot_ms", m.time_boot_ms)
      .u("type_mask", m.type_mask)
      .farr("q", m.q)
      .f("body_roll_rate", m.body_roll_rate)
      .f("body_pitch_rate", m.body_pitch_rate)
      .f("body_yaw_rate", m.body_yaw_rate)
      .f("thrust", m.thrust)
      .done();
}

std::string hex(const std::vector<std::uint8_t>& b) {
  static const char* d = "0123456789abcdef";
  std::string s;
  for (auto v : b) {
    s += d[v >> 4];
    s += d[v & 15];
  }
  return s;
}

std::uint8_t g_seq = 0;
template <typename T>
void emit(const T& m, const char* name) {
  std::vector<std::uint8_t> out(kMaxFrameLen);
  out.resize(encode(m, FrameHeader{g_seq++, 1, 191}, out));
  std::cout << Json()
                   .str("name", name)
                   .u("msgid", T::kId)
                   .str("hex", hex(out))
                   .raw("fields", fields_of(m))
                   .done()
            << "\n";
}

int cmd_encode() {
  std::mt19937 rng(2026);
  std::uniform_real_distribution<float> fl(-1000.0F, 1000.0F);
  std::uniform_int_distribution<std::uint32_t> u32;
  auto u8 = [&] { return static_cast<std::uint8_t>(u32(rng)); };
  auto i16 = [&] { return static_cast<std::int16_t>(u32(rng)); };
  for (int k = 0; k < 4; ++k) {
    const bool zero_tail = (k == 3);  // extensions zero: exercises truncation on both sides
    Heartbeat hb{u8(), u8(), u8(), u32(rng), u8(), 3};
    emit(hb, "HEARTBEAT");
    emit(Attitude{u32(rng), fl(rng), fl(rng), fl(rng), fl(rng), fl(rng), fl(rng)}, "ATTITUDE");
    AttitudeQuaternion aq{u32(rng), fl(rng), fl(rng),
                          fl(rng),  fl(rng), fl(rng),
                          fl(rng),  fl(rng), {fl(rng), fl(rng), fl(rng), fl(rng)}};
    if (zero_tail) aq.repr_offset_q = {};
    emit(aq, "ATTITUDE_QUATERNION");
    emit(LocalPositionNed{u32(rng), fl(rng), fl(rng), fl(rng), fl(rng), fl(rng), fl(rng)},
         "LOCAL_POSITION_NED");
    ScaledImu si{u32(rng), i16(), i16(), i16(), i16(), i16(), i16(), i16(), i16(), i16(), i16()};
    if (zero_tail) si.temperature = 0;
    emit(si, "SCALED_IMU");
    HighresImu h{(static_cast<std::uint64_t>(u32(rng)) << 32) | u32(rng),
                 fl(rng),
                 fl(rng),
                 fl(rng),
                 fl(rng),
                 fl(rng),
                 fl(rng),
                 fl(rng),
                 fl(rng),
                 fl(rng),
                 fl(rng),
                 fl(rng),
                 fl(rng),
                 fl(rng),
                 static_cast<std::uint16_t>(u32(rng)),
                 u8()};
    if (zero_tail) h.id = 0;
    emit(h, "HIGHRES_IMU");
    emit(Timesync{static_cast<std::int64_t>((static_cast<std::uint64_t>(u32(rng)) << 31) |
                                            u32(rng)) *
                      (k % 2 ? -1 : 1),
                  static_cast<std::int64_t>(u32(rng)) * 1000000LL,
                  zero_tail ? std::uint8_t{0} : u8(), zero_tail ? std::uint8_t{0} : u8()},
         "TIMESYNC");
    emit(CommandLong{u8(),
                     u8(),
                     static_cast<std::uint16_t>(u32(rng)),
                     u8(),
                     {fl(rng), 21196.0F, fl(rng), fl(rng), fl(rng), fl(rng), fl(rng)}},
         "COMMAND_LONG");
    CommandAck ack{static_cast<std::uint16_t>(u32(rng)), u8(), u8(),
                   static_cast<std::int32_t>(u32(rng)),  u8(), u8()};
    if (zero_tail) ack = CommandAck{400, 0, 0, 0, 0, 0};
    emit(ack, "COMMAND_ACK");
    emit(Statustext::make(u8() % 8, k == 2 ? std::string(50, 'Z')
                                           : "airdock \"gate\" armed #" + std::to_string(k)),
         "STATUSTEXT");
    SetAttitudeTarget s{u32(rng), u8(),    u8(),    u8(),    {fl(rng), fl(rng), fl(rng), fl(rng)},
                        fl(rng),  fl(rng), fl(rng), fl(rng), {fl(rng), fl(rng), fl(rng)}};
    if (zero_tail) s.thrust_body = {};
    emit(s, "SET_ATTITUDE_TARGET");
    emit(AttitudeTarget{u32(rng),
                        u8(),
                        {fl(rng), fl(rng), fl(rng), fl(rng)},
                        fl(rng),
                        fl(rng),
                        fl(rng),
                        fl(rng)},
         "ATTITUDE_TARGET");
  }
  return 0;
}

int cmd_crcextra() {
  for (const MessageInfo& m : known_messages())
    std::cout << Json()
                     .u("msgid", m.msgid)
                     .str("name", m.name)
                     .u("crc_extra", m.crc_extra)
                     .u("min_len", m.min_len)
                     .u("max_len", m.max_len)
                     .done()
              << "\n";
  return 0;
}

template <typename T>
std::string fields_from(const Frame& f) {
  return fields_of(decode<T>(f).value());
}

std::string decoded_fields(const Frame& f) {
  switch (f.msgid) {
    case Heartbeat::kId:
      return fields_from<Heartbeat>(f);
    case Attitude::kId:
      return fields_from<Attitude>(f);
    case AttitudeQuaternion::kId:
      return fields_from<AttitudeQuaternion>(f);
    case LocalPositionNed::kId:
      return fields_from<LocalPositionNed>(f);
    case ScaledImu::kId:
      return fields_from<ScaledImu>(f);
    case HighresImu::kId:
      return fields_from<HighresImu>(f);
    case Timesync::kId:
      return fields_from<Timesync>(f);
    case CommandLong::kId:
      return fields_from<CommandLong>(f);
    case CommandAck::kId:
      return fields_from<CommandAck>(f);
    case Statustext::kId:
      return fields_from<Statustext>(f);
    case SetAttitudeTarget::kId:
      return fields_from<SetAttitudeTarget>(f);
    case AttitudeTarget::kId:
      return fields_from<AttitudeTarget>(f);
    case SystemTime::kId:
      return fields_from<SystemTime>(f);
    case NamedValueFloat::kId:
      return fields_from<NamedValueFloat>(f);
    case DebugVect::kId:
      return fields_from<DebugVect>(f);
    default:
      return "{}";
  }
}

std::vector<std::uint8_t> from_hex(const std::string& line) {
  std::vector<std::uint8_t> b;
  for (std::size_t j = 0; j + 1 < line.size(); j += 2)
    b.push_back(static_cast<std::uint8_t>(std::stoul(line.substr(j, 2), nullptr, 16)));
  return b;
}

// verify KEYHEX LOCAL_TS: one frame (hex) a line in, its signing verdict a line out; the same
// Verifier for the whole input (streams and the replay rule span the lines).
int cmd_verify(const std::string& key_hex, std::uint64_t local_ts) {
  const auto kb = from_hex(key_hex);
  auto key = parse_key(kb);
  if (!key) return 2;
  Verifier v(*key);
  v.set_time(local_ts);
  std::string line;
  while (std::getline(std::cin, line)) {
    auto r = decode_frame(from_hex(line));
    if (!r) {
      std::cout << Json().str("error", to_string(r.error())).done() << "\n";
      continue;
    }
    std::cout << Json().str("verdict", to_string(v.check(*r))).u("sysid", r->sysid).done() << "\n";
  }
  return 0;
}

// sign KEYHEX LINK_ID TS N: N signed COMMAND_LONG frames from 255/190 (hex, one a line), the
// Signer's clock at TS.
int cmd_sign(const std::string& key_hex, std::uint8_t link_id, std::uint64_t ts, int n) {
  auto key = parse_key(from_hex(key_hex));
  if (!key) return 2;
  Signer signer(*key, link_id);
  signer.set_time(ts);
  Sender tx(255, 190);
  tx.set_signer(&signer);
  for (int i = 0; i < n; ++i) {
    CommandLong c;
    c.target_system = 1;
    c.target_component = 191;
    c.command = static_cast<std::uint16_t>(i % 2 == 0 ? 300 : 191);
    c.param[0] = static_cast<float>(i);
    std::array<std::uint8_t, kMaxFrameLen> buf{};
    const std::size_t len = tx.encode(c, buf);
    std::string hex;
    for (std::size_t k = 0; k < len; ++k) {
      static const char* d = "0123456789abcdef";
      hex += d[buf[k] >> 4];
      hex += d[buf[k] & 15];
    }
    std::cout << hex << "\n";
  }
  return 0;
}

int cmd_decode() {
  std::string line;
  while (std::getline(std::cin, line)) {
    std::vector<std::uint8_t> b;
    for (std::size_t j = 0; j + 1 < line.size(); j += 2)
      b.push_back(static_cast<std::uint8_t>(std::stoul(line.substr(j, 2), nullptr, 16)));
    auto r = decode_frame(b);
    if (!r) {
      std::cout << Json().str("error", to_string(r.error())).done() << "\n";
      continue;
    }
    std::cout << Json()
                     .u("msgid", r->msgid)
                     .u("seq", r->seq)
                     .u("sysid", r->sysid)
                     .u("compid", r->compid)
                     .raw("signed", r->signed_frame ? "true" : "false")
                     .u("wire_len", r->wire_len)
                     .raw("fields", decoded_fields(*r))
                     .done()
              << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string cmd = argc > 1 ? argv[1] : "";
  if (cmd == "encode") return cmd_encode();
  if (cmd == "decode") return cmd_decode();
  if (cmd == "crcextra") return cmd_crcextra();
  if (cmd == "verify" && argc == 4) return cmd_verify(argv[2], std::stoull(argv[3]));
  if (cmd == "sign" && argc == 6)
    return cmd_sign(argv[2], static_cast<std::uint8_t>(std::stoul(argv[3])), std::stoull(argv[4]),
                    std::stoi(argv[5]));
  std::cerr << "usage: mavlink_peer encode|decode|crcextra | verify KEYHEX LOCAL_TS | sign KEYHEX "
               "LINK_ID TS N\n";
  return 2;
}

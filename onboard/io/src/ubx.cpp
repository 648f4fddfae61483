// SPDX-License-Identifier: MIT
// Offsets: u-blox F9 HPG 1.32 Interface Description, UBX-NAV-PVT / -HPPOSLLH / -RELPOSNED tables.
#include "airdock/io/ubx.hpp"

#include <algorithm>
#include <cstring>
#include <numbers>

#include "le_bytes.hpp"

namespace airdock::io::ubx {

using namespace airdock::io::detail;  // NOLINT: local wire helpers

const char* to_string(UbxError e) {
  switch (e) {
    case UbxError::Truncated:
      return "truncated frame";
    case UbxError::BadSync:
      return "bad sync characters";
    case UbxError::BadChecksum:
      return "bad checksum";
    case UbxError::UnknownMessage:
      return "unknown message class/id";
    case UbxError::BadLength:
      return "length does not match the message definition";
    case UbxError::UnsupportedVersion:
      return "unsupported message version";
    case UbxError::kCount:
      break;
  }
  return "?";
}

const char* to_string(CarrierSolution c) {
  switch (c) {
    case CarrierSolution::None:
      return "none";
    case CarrierSolution::Float:
      return "float";
    case CarrierSolution::Fixed:
      return "fixed";
  }
  return "reserved";
}

std::array<std::uint8_t, 2> checksum(std::span<const std::uint8_t> bytes) {
  std::uint8_t a = 0;
  std::uint8_t b = 0;
  for (std::uint8_t v : bytes) {
    a = static_cast<std::uint8_t>(a + v);
    b = static_cast<std::uint8_t>(b + a);
  }
  return {a, b};
}

Expected<Frame, UbxError> decode_frame(std::span<const std::uint8_t> b) {
  if ((!b.empty() && b[0] != kSync1) || (b.size() > 1 && b[1] != kSync2))
    return unexpected(UbxError::BadSync);
  if (b.size() < kHeaderLen) return unexpected(UbxError::Truncated);
  const std::size_t len = get_u16(b.data(), 4);
  if (len > kMaxPayloadLen) return unexpected(UbxError::BadLength);
  const std::size_t total = kHeaderLen + len + kChecksumLen;
  if (b.size() < total) return unexpected(UbxError::Truncated);
  const auto ck = checksum(b.subspan(2, 4 + len));
  if (ck[0] != b[kHeaderLen + len] || ck[1] != b[kHeaderLen + len + 1])
    return unexpected(UbxError::BadChecksum);
  Frame f;
  f.cls = b[2];
  f.id = b[3];
  f.payload.assign(b.begin() + kHeaderLen,
                   b.begin() + static_cast<std::ptrdiff_t>(kHeaderLen + len));
  f.frame_len = total;
  return f;
}

std::vector<std::uint8_t> encode_frame(std::uint8_t cls, std::uint8_t id,
                                       std::span<const std::uint8_t> payload) {
  const std::size_t len = std::min(payload.size(), std::size_t{0xFFFF});
  std::vector<std::uint8_t> out(kHeaderLen + len + kChecksumLen, 0);
  std::uint8_t* o = out.data();
  o[0] = kSync1;
  o[1] = kSync2;
  o[2] = cls;
  o[3] = id;
  put_u16(o, 4, static_cast<std::uint16_t>(len));
  if (len != 0) std::memcpy(o + kHeaderLen, payload.data(), len);
  const auto ck = checksum({o + 2, 4 + len});
  o[kHeaderLen + len] = ck[0];
  o[kHeaderLen + len + 1] = ck[1];
  return out;
}

Expected<NavPvt, UbxError> decode_nav_pvt(const Frame& f) {
  if (f.cls != kClassNav || f.id != kIdNavPvt) return unexpected(UbxError::UnknownMessage);
  if (f.payload.size() != kNavPvtLen) return unexpected(UbxError::BadLength);
  const std::uint8_t* p = f.payload.data();
  NavPvt m;
  m.itow_ms = get_u32(p, 0);
  m.year = get_u16(p, 4);
  m.month = p[6];
  m.day = p[7];
  m.hour = p[8];
  m.min = p[9];
  m.sec = p[10];
  m.valid = p[11];
  m.t_acc_ns = get_u32(p, 12);
  m.nano_ns = get_i32(p, 16);
  m.fix_type = p[20];
  m.flags = p[21];
  m.flags2 = p[22];
  m.num_sv = p[23];
  m.lon_e7 = get_i32(p, 24);
  m.lat_e7 = get_i32(p, 28);
  m.height_mm = get_i32(p, 32);
  m.hmsl_mm = get_i32(p, 36);
  m.h_acc_mm = get_u32(p, 40);
  m.v_acc_mm = get_u32(p, 44);
  m.vel_n_mmps = get_i32(p, 48);
  m.vel_e_mmps = get_i32(p, 52);
  m.vel_d_mmps = get_i32(p, 56);
  m.g_speed_mmps = get_i32(p, 60);
  m.head_mot_e5 = get_i32(p, 64);
  m.s_acc_mmps = get_u32(p, 68);
  m.head_acc_e5 = get_u32(p, 72);
  m.p_dop_e2 = get_u16(p, 76);
  m.flags3 = p[78];
  m.head_veh_e5 = get_i32(p, 84);
  m.mag_dec_e2 = get_i16(p, 88);
  m.mag_acc_e2 = get_u16(p, 90);
  return m;
}

std::vector<std::uint8_t> encode(const NavPvt& m) {
  std::array<std::uint8_t, kNavPvtLen> p{};
  put_u32(p.data(), 0, m.itow_ms);
  put_u16(p.data(), 4, m.year);
  p[6] = m.month;
  p[7] = m.day;
  p[8] = m.hour;
  p[9] = m.min;
  p[10] = m.sec;
  p[11] = m.valid;
  put_u32(p.data(), 12, m.t_acc_ns);
  put_i32(p.data(), 16, m.nano_ns);
  p[20] = m.fix_type;
  p[21] = m.flags;
  p[22] = m.flags2;
  p[23] = m.num_sv;
  put_i32(p.data(), 24, m.lon_e7);
  put_i32(p.data(), 28, m.lat_e7);
  put_i32(p.data(), 32, m.height_mm);
  put_i32(p.data(), 36, m.hmsl_mm);
  put_u32(p.data(), 40, m.h_acc_mm);
  put_u32(p.data(), 44, m.v_acc_mm);
  put_i32(p.data(), 48, m.vel_n_mmps);
  put_i32(p.data(), 52, m.vel_e_mmps);
  put_i32(p.data(), 56, m.vel_d_mmps);
  put_i32(p.data(), 60, m.g_speed_mmps);
  put_i32(p.data(), 64, m.head_mot_e5);
  put_u32(p.data(), 68, m.s_acc_mmps);
  put_u32(p.data(), 72, m.head_acc_e5);
  put_u16(p.data(), 76, m.p_dop_e2);
  p[78] = m.flags3;  // 79..83 reserved
  put_i32(p.data(), 84, m.head_veh_e5);
  put_i16(p.data(), 88, m.mag_dec_e2);
  put_u16(p.data(), 90, m.mag_acc_e2);
  return encode_frame(kClassNav, kIdNavPvt, p);
}

Expected<NavHpposllh, UbxError> decode_nav_hpposllh(const Frame& f) {
  if (f.cls != kClassNav || f.id != kIdNavHpposllh) return unexpected(UbxError::UnknownMessage);
  if (f.payload.size() != kNavHpposllhLen) return unexpected(UbxError::BadLength);
  const std::uint8_t* p = f.payload.data();
  if (p[0] != 0) return unexpected(UbxError::UnsupportedVersion);
  NavHpposllh m;
  m.version = p[0];
  m.flags = p[3];
  m.itow_ms = get_u32(p, 4);
  m.lon_e7 = get_i32(p, 8);
  m.lat_e7 = get_i32(p, 12);
  m.height_mm = get_i32(p, 16);
  m.hmsl_mm = get_i32(p, 20);
  m.lon_hp_e9 = get_i8(p, 24);
  m.lat_hp_e9 = get_i8(p, 25);
  m.height_hp_01mm = get_i8(p, 26);
  m.hmsl_hp_01mm = get_i8(p, 27);
  m.h_acc_01mm = get_u32(p, 28);
  m.v_acc_01mm = get_u32(p, 32);
  return m;
}

std::vector<std::uint8_t> encode(const NavHpposllh& m) {
  std::array<std::uint8_t, kNavHpposllhLen> p{};
  p[0] = m.version;
  p[3] = m.flags;
  put_u32(p.data(), 4, m.itow_ms);
  put_i32(p.data(), 8, m.lon_e7);
  put_i32(p.data(), 12, m.lat_e7);
  put_i32(p.data(), 16, m.height_mm);
  put_i32(p.data(), 20, m.hmsl_mm);
  put_i8(p.data(), 24, m.lon_hp_e9);
  put_i8(p.data(), 25, m.lat_hp_e9);
  put_i8(p.data(), 26, m.height_hp_01mm);
  put_i8(p.data(), 27, m.hmsl_hp_01mm);
  put_u32(p.data(), 28, m.h_acc_01mm);
  put_u32(p.data(), 32, m.v_acc_01mm);
  return encode_frame(kClassNav, kIdNavHpposllh, p);
}

Expected<NavRelposned, UbxError> decode_nav_relposned(const Frame& f) {
  if (f.cls != kClassNav || f.id != kIdNavRelposned) return unexpected(UbxError::UnknownMessage);
  if (f.payload.empty()) return unexpected(UbxError::BadLength);
  const std::uint8_t* p = f.payload.data();
  const std::uint8_t version = p[0];
  if (version > 1) return unexpected(UbxError::UnsupportedVersion);
  if (f.payload.size() != (version == 1 ? 64U : 40U)) return unexpected(UbxError::BadLength);
  NavRelposned m;
  m.version = version;
  m.ref_station_id = get_u16(p, 2);
  m.itow_ms = get_u32(p, 4);
  m.rel_pos_n_cm = get_i32(p, 8);
  m.rel_pos_e_cm = get_i32(p, 12);
  m.rel_pos_d_cm = get_i32(p, 16);
  if (version == 1) {
    m.rel_pos_length_cm = get_i32(p, 20);
    m.rel_pos_heading_e5 = get_i32(p, 24);
    m.rel_pos_hp_n_01mm = get_i8(p, 32);
    m.rel_pos_hp_e_01mm = get_i8(p, 33);
    m.rel_pos_hp_d_01mm = get_i8(p, 34);
    m.rel_pos_hp_length_01mm = get_i8(p, 35);
    m.acc_n_01mm = get_u32(p, 36);
    m.acc_e_01mm = get_u32(p, 40);
    m.acc_d_01mm = get_u32(p, 44);
    m.acc_length_01mm = get_u32(p, 48);
    m.acc_heading_e5 = get_u32(p, 52);
    m.flags = get_u32(p, 60);
  } else {
    m.rel_pos_hp_n_01mm = get_i8(p, 20);
    m.rel_pos_hp_e_01mm = get_i8(p, 21);
    m.rel_pos_hp_d_01mm = get_i8(p, 22);
    m.acc_n_01mm = get_u32(p, 24);
    m.acc_e_01mm = get_u32(p, 28);
    m.acc_d_01mm = get_u32(p, 32);
    m.flags = get_u32(p, 36);
  }
  return m;
}

std::vector<std::uint8_t> encode(const NavRelposned& m) {
  std::array<std::uint8_t, 64> p{};
  const std::size_t len = m.version == 1 ? 64 : 40;
  p[0] = m.version;
  put_u16(p.data(), 2, m.ref_station_id);
  put_u32(p.data(), 4, m.itow_ms);
  put_i32(p.data(), 8, m.rel_pos_n_cm);
  put_i32(p.data(), 12, m.rel_pos_e_cm);
  put_i32(p.data(), 16, m.rel_pos_d_cm);
  if (m.version == 1) {
    put_i32(p.data(), 20, m.rel_pos_length_cm);
    put_i32(p.data(), 24, m.rel_pos_heading_e5);
    put_i8(p.data(), 32, m.rel_pos_hp_n_01mm);
    put_i8(p.data(), 33, m.rel_pos_hp_e_01mm);
    put_i8(p.data(), 34, m.rel_pos_hp_d_01mm);
    put_i8(p.data(), 35, m.rel_pos_hp_length_01mm);
    put_u32(p.data(), 36, m.acc_n_01mm);
    put_u32(p.data(), 40, m.acc_e_01mm);
    put_u32(p.data(), 44, m.acc_d_01mm);
    put_u32(p.data(), 48, m.acc_length_01mm);
    put_u32(p.data(), 52, m.acc_heading_e5);
    put_u32(p.data(), 60, m.flags);
  } else {
    put_i8(p.data(), 20, m.rel_pos_hp_n_01mm);
    put_i8(p.data(), 21, m.rel_pos_hp_e_01mm);
    put_i8(p.data(), 22, m.rel_pos_hp_d_01mm);
    put_u32(p.data(), 24, m.acc_n_01mm);
    put_u32(p.data(), 28, m.acc_e_01mm);
    put_u32(p.data(), 32, m.acc_d_01mm);
    put_u32(p.data(), 36, m.flags);
  }
  return encode_frame(kClassNav, kIdNavRelposned, std::span<const std::uint8_t>(p.data(), len));
}

std::array<double, 3> NavRelposned::rel_pos_ned_m() const {
  return {rel_pos_n_cm * 1e-2 + rel_pos_hp_n_01mm * 1e-4,
          rel_pos_e_cm * 1e-2 + rel_pos_hp_e_01mm * 1e-4,
          rel_pos_d_cm * 1e-2 + rel_pos_hp_d_01mm * 1e-4};
}

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;
}

GnssFix to_fix(const NavPvt& p) {
  GnssFix f;
  f.itow_ms = p.itow_ms;
  f.lat_rad = p.lat_e7 * 1e-7 * kDegToRad;
  f.lon_rad = p.lon_e7 * 1e-7 * kDegToRad;
  f.height_m = p.height_mm * 1e-3;
  f.vel_ned_mps = {p.vel_n_mmps * 1e-3, p.vel_e_mmps * 1e-3, p.vel_d_mmps * 1e-3};
  f.h_acc_m = p.h_acc_mm * 1e-3;
  f.v_acc_m = p.v_acc_mm * 1e-3;
  f.s_acc_mps = p.s_acc_mmps * 1e-3;
  f.fix_type = p.fix_type;
  f.num_sv = p.num_sv;
  f.fix_ok = p.gnss_fix_ok() && !p.invalid_llh();
  f.carr_soln = p.carr_soln();
  return f;
}

bool refine(GnssFix& fix, const NavHpposllh& hp) {
  if (hp.itow_ms != fix.itow_ms || hp.invalid_llh()) return false;
  // Interface description: lat = lat * 1e-7 + latHp * 1e-9 deg; height = height + heightHp * 0.1
  // mm.
  fix.lat_rad = (hp.lat_e7 * 1e-7 + hp.lat_hp_e9 * 1e-9) * kDegToRad;
  fix.lon_rad = (hp.lon_e7 * 1e-7 + hp.lon_hp_e9 * 1e-9) * kDegToRad;
  fix.height_m = (hp.height_mm + hp.height_hp_01mm * 0.1) * 1e-3;
  fix.h_acc_m = hp.h_acc_01mm * 1e-4;
  fix.v_acc_m = hp.v_acc_01mm * 1e-4;
  fix.high_precision = true;
  return true;
}

void UbxParser::feed(std::span<const std::uint8_t> bytes) {
  if (pos_ > 0) {
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(pos_));
    pos_ = 0;
  }
  buf_.insert(buf_.end(), bytes.begin(), bytes.end());
}

std::optional<Expected<Frame, UbxError>> UbxParser::next() {
  while (pos_ < buf_.size()) {
    if (buf_[pos_] == kSync1 && (pos_ + 1 >= buf_.size() || buf_[pos_ + 1] == kSync2)) break;
    ++pos_;
    ++stats_.garbage_bytes;
  }
  if (pos_ >= buf_.size()) return std::nullopt;
  auto r = decode_frame(std::span<const std::uint8_t>(buf_).subspan(pos_));
  if (r.has_value()) {
    pos_ += r->frame_len;
    ++stats_.frames_ok;
    return r;
  }
  if (r.error() == UbxError::Truncated) return std::nullopt;
  ++pos_;
  ++stats_.errors[static_cast<std::size_t>(r.error())];
  return r;
}

}  // namespace airdock::io::ubx

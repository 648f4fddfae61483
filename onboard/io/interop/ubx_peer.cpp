// SPDX-License-Identifier: MIT
// Our side of the UBX interop test (driven by ubx_gpsd.py with Debian's python3-gps):
//   ubx_peer encode   JSON lines {name, hex, fields}: NAV-PVT / NAV-HPPOSLLH / NAV-RELPOSNED
//                     frames our encoders produce (what the bench sends), with the field values
//                     (u-blox field names)
//   ubx_peer decode   hex frames on stdin (one a line) -> one JSON line each: {name, fields} or
//                     {error} with our specific error text
#include <cstdio>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "airdock/io/ubx.hpp"

using namespace airdock::io::ubx;

namespace {

struct Json {
  std::string body;
  Json& n(const char* k, long long v) {
    if (!body.empty()) body.push_back(',');
    body.push_back('"');
    body.append(k).append("\":").append(std::to_string(v));
    return *this;
  }
  Json& s(const char* k, const std::string& v) {
    if (!body.empty()) body.push_back(',');
    body.push_back('"');
    body.append(k).append("\":\"").append(v).push_back('"');
    return *this;
  }
  Json& raw(const char* k, const std::string& v) {
    if (!body.empty()) body.push_back(',');
    body.push_back('"');
    body.append(k).append("\":").append(v);
    return *this;
  }
  std::string done() const {
    std::string out(1, '{');
    out.append(body).push_back('}');
    return out;
  }
};

std::string carr_name(CarrierSolution c) {
  switch (c) {
    case CarrierSolution::None:
      return "None";
    case CarrierSolution::Float:
      return "Floating";  // gpsd's word
    case CarrierSolution::Fixed:
      return "Fixed";
  }
  return "Reserved";
}

std::string fields(const NavPvt& m) {
  return Json()
      .n("iTOW", m.itow_ms)
      .n("year", m.year)
      .n("month", m.month)
      .n("day", m.day)
      .n("hour", m.hour)
      .n("min", m.min)
      .n("sec", m.sec)
      .n("valid", m.valid)
      .n("tAcc", m.t_acc_ns)
      .n("nano", m.nano_ns)
      .n("fixType", m.fix_type)
      .n("flags", m.flags)
      .n("flags2", m.flags2)
      .n("numSV", m.num_sv)
      .n("lon", m.lon_e7)
      .n("lat", m.lat_e7)
      .n("height", m.height_mm)
      .n("hMSL", m.hmsl_mm)
      .n("hAcc", m.h_acc_mm)
      .n("vAcc", m.v_acc_mm)
      .n("velN", m.vel_n_mmps)
      .n("velE", m.vel_e_mmps)
      .n("velD", m.vel_d_mmps)
      .n("gSpeed", m.g_speed_mmps)
      .n("headMot", m.head_mot_e5)
      .n("sAcc", m.s_acc_mmps)
      .n("headAcc", m.head_acc_e5)
      .n("pDOP", m.p_dop_e2)
      .n("flags3", m.flags3)
      .n("headVeh", m.head_veh_e5)
      .n("magDec", m.mag_dec_e2)
      .n("magAcc", m.mag_acc_e2)
      .s("carrSoln", carr_name(m.carr_soln()))
      .done();
}
std::string fields(const NavHpposllh& m) {
  return Json()
      .n("version", m.version)
      .n("flags", m.flags)
      .n("iTOW", m.itow_ms)
      .n("lon", m.lon_e7)
      .n("lat", m.lat_e7)
      .n("height", m.height_mm)
      .n("hMSL", m.hmsl_mm)
      .n("lonHp", m.lon_hp_e9)
      .n("latHp", m.lat_hp_e9)
      .n("heightHp", m.height_hp_01mm)
      .n("hMSLHp", m.hmsl_hp_01mm)
      .n("hAcc", m.h_acc_01mm)
      .n("vAcc", m.v_acc_01mm)
      .done();
}
std::string fields(const NavRelposned& m) {
  Json j;
  j.n("version", m.version)
      .n("refStationId", m.ref_station_id)
      .n("iTOW", m.itow_ms)
      .n("relPosN", m.rel_pos_n_cm)
      .n("relPosE", m.rel_pos_e_cm)
      .n("relPosD", m.rel_pos_d_cm);
  if (m.version == 1)
    j.n("relLength", m.rel_pos_length_cm)
        .n("relHeading", m.rel_pos_heading_e5)
        .n("relPosHPLength", m.rel_pos_hp_length_01mm)
        .n("accLength", m.acc_length_01mm)
        .n("accHeading", m.acc_heading_e5);
  j.n("relPosHPN", m.rel_pos_hp_n_01mm)
      .n("relPosHPE", m.rel_pos_hp_e_01mm)
      .n("relPosHPD", m.rel_pos_hp_d_01mm)
      .n("accN", m.acc_n_01mm)
      .n("accE", m.acc_e_01mm)
      .n("accD", m.acc_d_01mm)
      .n("flags", m.flags)
      .s("carrSoln", carr_name(m.carr_soln()));
  return j.done();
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

template <typename T>
void emit(const char* name, const T& m) {
  std::cout << Json().s("name", name).s("hex", hex(encode(m))).raw("fields", fields(m)).done()
            << "\n";
}

int cmd_encode() {
  std::mt19937 rng(8);
  std::uniform_int_distribution<std::int32_t> i32(-2'000'000'000, 2'000'000'000);
  std::uniform_int_distribution<std::uint32_t> u32(0, 4'000'000'000U);
  std::uniform_int_distribution<int> b(0, 255);
  auto u8 = [&] { return static_cast<std::uint8_t>(b(rng)); };
  auto i8 = [&] { return static_cast<std::int8_t>(b(rng) - 128); };
  for (int k = 0; k < 6; ++k) {
    NavPvt p;
    p.itow_ms = u32(rng) % 604'800'000U;
    p.year = static_cast<std::uint16_t>(2020 + k);
    p.month = static_cast<std::uint8_t>(1 + k);
    p.day = static_cast<std::uint8_t>(10 + k);
    p.hour = static_cast<std::uint8_t>(k * 3);
    p.min = static_cast<std::uint8_t>(k * 7);
    p.sec = static_cast<std::uint8_t>(k * 9);
    p.valid = 0x37;
    p.t_acc_ns = u32(rng);
    p.nano_ns = i32(rng) % 1'000'000'000;
    p.fix_type = static_cast<std::uint8_t>(k % 6);
    // carrSoln cycles none / float / fixed; gnssFixOK and diffSoln set.
    p.flags = static_cast<std::uint8_t>(0x03 | ((k % 3) << 6));
    p.flags2 = 0xE0;
    p.num_sv = static_cast<std::uint8_t>(4 + k * 5);
    p.lon_e7 = i32(rng) % 1'800'000'000;
    p.lat_e7 = i32(rng) % 900'000'000;
    p.height_mm = i32(rng) % 10'000'000;
    p.hmsl_mm = p.height_mm - 47'000;
    p.h_acc_mm = u32(rng) % 100'000;
    p.v_acc_mm = u32(rng) % 100'000;
    p.vel_n_mmps = i32(rng) % 50'000;
    p.vel_e_mmps = i32(rng) % 50'000;
    p.vel_d_mmps = i32(rng) % 50'000;
    p.g_speed_mmps = std::abs(i32(rng) % 50'000);
    p.head_mot_e5 = i32(rng) % 36'000'000;
    p.s_acc_mmps = u32(rng) % 10'000;
    p.head_acc_e5 = u32(rng) % 18'000'000;
    p.p_dop_e2 = static_cast<std::uint16_t>(u32(rng) % 9999);
    p.flags3 = static_cast<std::uint8_t>(k % 2);
    p.head_veh_e5 = i32(rng) % 18'000'000;
    p.mag_dec_e2 = static_cast<std::int16_t>(i32(rng) % 18000);
    p.mag_acc_e2 = static_cast<std::uint16_t>(u32(rng) % 18000);
    emit("NAV-PVT", p);

    NavHpposllh h;
    h.flags = static_cast<std::uint8_t>(k % 2);
    h.itow_ms = p.itow_ms;
    h.lon_e7 = p.lon_e7;
    h.lat_e7 = p.lat_e7;
    h.height_mm = p.height_mm;
    h.hmsl_mm = p.hmsl_mm;
    h.lon_hp_e9 = static_cast<std::int8_t>(i8() % 100);
    h.lat_hp_e9 = static_cast<std::int8_t>(i8() % 100);
    h.height_hp_01mm = static_cast<std::int8_t>(i8() % 10);
    h.hmsl_hp_01mm = static_cast<std::int8_t>(i8() % 10);
    h.h_acc_01mm = u32(rng) % 100'000;
    h.v_acc_01mm = u32(rng) % 100'000;
    emit("NAV-HPPOSLLH", h);

    NavRelposned r;
    r.version = k < 4 ? 1 : 0;
    r.ref_station_id = static_cast<std::uint16_t>(u32(rng) % 4096);
    r.itow_ms = p.itow_ms;
    r.rel_pos_n_cm = i32(rng) % 100'000;
    r.rel_pos_e_cm = i32(rng) % 100'000;
    r.rel_pos_d_cm = i32(rng) % 10'000;
    if (r.version == 1) {
      r.rel_pos_length_cm = std::abs(i32(rng) % 200'000);
      r.rel_pos_heading_e5 = std::abs(i32(rng) % 36'000'000);
      r.rel_pos_hp_length_01mm = static_cast<std::int8_t>(i8() % 100);
      r.acc_length_01mm = u32(rng) % 10'000;
      r.acc_heading_e5 = u32(rng) % 18'000'000;
    }
    r.rel_pos_hp_n_01mm = static_cast<std::int8_t>(i8() % 100);
    r.rel_pos_hp_e_01mm = static_cast<std::int8_t>(i8() % 100);
    r.rel_pos_hp_d_01mm = static_cast<std::int8_t>(i8() % 100);
    r.acc_n_01mm = u32(rng) % 10'000;
    r.acc_e_01mm = u32(rng) % 10'000;
    r.acc_d_01mm = u32(rng) % 10'000;
    // gnssFixOK, diffSoln, relPosValid, carrSoln cycling, isMoving (moving base)
    r.flags = 0x07U | (static_cast<std::uint32_t>(k % 3) << 3) | 0x20U | (u8() & 0x100U);
    emit("NAV-RELPOSNED", r);
  }
  return 0;
}

int cmd_decode() {
  std::string line;
  while (std::getline(std::cin, line)) {
    std::vector<std::uint8_t> b;
    for (std::size_t j = 0; j + 1 < line.size(); j += 2)
      b.push_back(static_cast<std::uint8_t>(std::stoul(line.substr(j, 2), nullptr, 16)));
    auto f = decode_frame(b);
    if (!f) {
      std::cout << Json().s("error", to_string(f.error())).done() << "\n";
      continue;
    }
    std::string out;
    if (auto p = decode_nav_pvt(*f)) {
      out = Json().s("name", "NAV-PVT").raw("fields", fields(*p)).done();
    } else if (auto h = decode_nav_hpposllh(*f)) {
      out = Json().s("name", "NAV-HPPOSLLH").raw("fields", fields(*h)).done();
    } else if (auto r = decode_nav_relposned(*f)) {
      out = Json().s("name", "NAV-RELPOSNED").raw("fields", fields(*r)).done();
    } else {
      // The most specific error: the one of the decoder whose class/id matches.
      UbxError e = UbxError::UnknownMessage;
      if (f->cls == kClassNav && f->id == kIdNavPvt) e = p.error();
      if (f->cls == kClassNav && f->id == kIdNavHpposllh) e = h.error();
      if (f->cls == kClassNav && f->id == kIdNavRelposned) e = r.error();
      out = Json().s("error", to_string(e)).done();
    }
    std::cout << out << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string cmd = argc > 1 ? argv[1] : "";
  if (cmd == "encode") return cmd_encode();
  if (cmd == "decode") return cmd_decode();
  std::cerr << "usage: ubx_peer encode|decode\n";
  return 2;
}

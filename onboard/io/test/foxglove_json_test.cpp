// SPDX-License-Identifier: MIT
// Foxglove JSON helpers: base64 (RFC 4648 §10 vectors), numbers (round trip, null for NaN),
// string escapes, the ENU -> NED rotation, and the shape of the messages.
#include "airdock/io/foxglove_json.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace {
using namespace airdock::io::foxglove;

std::string b64(const std::string& s) {
  return base64({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()});
}

TEST(FoxgloveJson, Base64Rfc4648Vectors) {
  EXPECT_EQ(b64(""), "");
  EXPECT_EQ(b64("f"), "Zg==");
  EXPECT_EQ(b64("fo"), "Zm8=");
  EXPECT_EQ(b64("foo"), "Zm9v");
  EXPECT_EQ(b64("foob"), "Zm9vYg==");
  EXPECT_EQ(b64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(b64("foobar"), "Zm9vYmFy");
  const std::uint8_t hi[3] = {0xFF, 0xFE, 0x80};
  EXPECT_EQ(base64(hi), "//6A");
}

TEST(FoxgloveJson, NumbersStringsAndObjects) {
  EXPECT_EQ(json_number(std::nan("")), "null");
  EXPECT_EQ(json_number(std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(std::stod(json_number(0.1)), 0.1);  // 17 digits round-trip
  EXPECT_EQ(json_string("a\"b\\c\n"), R"("a\"b\\c\u000a")");
  EXPECT_EQ(JsonObject().num("x", 1.5).str("s", "t").boolean("b", true).integer("i", -3).done(),
            R"({"x":1.5,"s":"t","b":true,"i":-3})");
  const std::string_view nums[] = {"p_n"};
  const std::string_view strs[] = {"phase"};
  EXPECT_EQ(
      object_schema("airdock.T", nums, strs),
      R"({"title":"airdock.T","type":"object","properties":{"p_n":{"type":["number","null"]},"phase":{"type":"string"}}})");
}

TEST(FoxgloveJson, EnuToNedRotatesNorthOntoEnuY) {
  // Rotate v = north (NED x) by kEnuToNed (w, x, y, z): expect ENU (0, 1, 0); down -> (0, 0, -1).
  auto rot = [](const Quat& q, const Vec3& v) {
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    const double m[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                            {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                            {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
    Vec3 r{};
    for (int i = 0; i < 3; ++i) r[i] = m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2];
    return r;
  };
  const Vec3 n = rot(kEnuToNed, {1, 0, 0}), d = rot(kEnuToNed, {0, 0, 1});
  EXPECT_NEAR(n[0], 0, 1e-12);
  EXPECT_NEAR(n[1], 1, 1e-12);
  EXPECT_NEAR(d[2], -1, 1e-12);
}

TEST(FoxgloveJson, MessageShapes) {
  EXPECT_EQ(time_json(3'000'000'007ULL), R"({"sec":3,"nsec":7})");
  EXPECT_EQ(
      pose_in_frame(0, "world_ned", {1, 2, 3}, kIdentity),
      R"({"timestamp":{"sec":0,"nsec":0},"frame_id":"world_ned","pose":{"position":{"x":1,"y":2,"z":3},"orientation":{"x":0,"y":0,"z":0,"w":1}}})");
  const std::uint8_t px[4] = {0, 1, 2, 3};
  EXPECT_NE(raw_image_mono8(0, "camera", 2, 2, px)
                .find(R"("encoding":"mono8","step":2,"data":"AAECAw==")"),
            std::string::npos);
  const Vec3 pts[2] = {{0, 0, 0}, {1, 0, 0}};
  Entity e{"plan", "world_ned", {}, {}, {line_strip(pts, 0.02, {0, 1, 0, 1})}};
  const std::string s = scene_update(0, std::span<const Entity>(&e, 1));
  EXPECT_NE(s.find(R"("id":"plan")"), std::string::npos);
  EXPECT_NE(s.find(R"("points":[{"x":0,"y":0,"z":0},{"x":1,"y":0,"z":0}])"), std::string::npos);
  for (const SchemaText* t : {&kFrameTransform, &kPoseInFrame, &kSceneUpdate, &kRawImage, &kLog})
    EXPECT_EQ(std::string(t->json_schema).find(std::string("\"title\":\"") + t->name + "\""), 1U);
}

}  // namespace

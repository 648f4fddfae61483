// SPDX-License-Identifier: MIT
#include "airdock/io/foxglove_json.hpp"

#include <cmath>
#include <cstdio>

namespace airdock::io::foxglove {

namespace {
// JSON Schema fragments shared by the well-known schemas.
#define AD_TIME \
  R"({"type":"object","properties":{"sec":{"type":"integer","minimum":0},"nsec":{"type":"integer","minimum":0,"maximum":999999999}}})"
#define AD_VEC3 \
  R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}})"
#define AD_QUAT \
  R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}})"
#define AD_POSE \
  R"({"type":"object","properties":{"position":)" AD_VEC3 R"(,"orientation":)" AD_QUAT "}}"
#define AD_COLOR \
  R"({"type":"object","properties":{"r":{"type":"number"},"g":{"type":"number"},"b":{"type":"number"},"a":{"type":"number"}}})"
}  // namespace

const SchemaText kFrameTransform{
    "foxglove.FrameTransform",
    R"({"title":"foxglove.FrameTransform","type":"object","properties":{"timestamp":)" AD_TIME
    R"(,"parent_frame_id":{"type":"string"},"child_frame_id":{"type":"string"},"translation":)" AD_VEC3
    R"(,"rotation":)" AD_QUAT "}}"};
const SchemaText kPoseInFrame{
    "foxglove.PoseInFrame",
    R"({"title":"foxglove.PoseInFrame","type":"object","properties":{"timestamp":)" AD_TIME
    R"(,"frame_id":{"type":"string"},"pose":)" AD_POSE "}}"};
const SchemaText kSceneUpdate{
    "foxglove.SceneUpdate",
    R"({"title":"foxglove.SceneUpdate","type":"object","properties":{"deletions":{"type":"array","items":{"type":"object"}},)"
    R"("entities":{"type":"array","items":{"type":"object","properties":{"timestamp":)" AD_TIME
    R"(,"frame_id":{"type":"string"},"id":{"type":"string"},"lifetime":)" AD_TIME
    R"(,"frame_locked":{"type":"boolean"},"metadata":{"type":"array"},"arrows":{"type":"array"},)"
    R"("cubes":{"type":"array","items":{"type":"object","properties":{"pose":)" AD_POSE
    R"(,"size":)" AD_VEC3 R"(,"color":)" AD_COLOR R"(}}},)"
    R"("spheres":{"type":"array"},"cylinders":{"type":"array","items":{"type":"object","properties":{"pose":)" AD_POSE
    R"(,"size":)" AD_VEC3
    R"(,"bottom_scale":{"type":"number"},"top_scale":{"type":"number"},"color":)" AD_COLOR R"(}}},)"
    R"("lines":{"type":"array","items":{"type":"object","properties":{"type":{"type":"integer","description":"0 LINE_STRIP, 1 LINE_LOOP, 2 LINE_LIST"},"pose":)" AD_POSE
    R"(,"thickness":{"type":"number"},"scale_invariant":{"type":"boolean"},"points":{"type":"array","items":)" AD_VEC3
    R"(},"color":)" AD_COLOR R"(,"colors":{"type":"array"},"indices":{"type":"array"}}}},)"
    R"("triangles":{"type":"array"},"texts":{"type":"array"},"models":{"type":"array"}}}}}})"};
const SchemaText kRawImage{
    "foxglove.RawImage",
    R"({"title":"foxglove.RawImage","type":"object","properties":{"timestamp":)" AD_TIME
    R"(,"frame_id":{"type":"string"},"width":{"type":"integer"},"height":{"type":"integer"},)"
    R"("encoding":{"type":"string"},"step":{"type":"integer"},"data":{"type":"string","contentEncoding":"base64"}}})"};
const SchemaText kLog{
    "foxglove.Log",
    R"({"title":"foxglove.Log","type":"object","properties":{"timestamp":)" AD_TIME
    R"(,"level":{"type":"integer","description":"0 UNKNOWN, 1 DEBUG, 2 INFO, 3 WARNING, 4 ERROR, 5 FATAL"},)"
    R"("message":{"type":"string"},"name":{"type":"string"},"file":{"type":"string"},"line":{"type":"integer"}}})"};

std::string object_schema(std::string_view title, std::span<const std::string_view> number_keys,
                          std::span<const std::string_view> string_keys,
                          std::span<const std::string_view> boolean_keys) {
  std::string s = "{\"title\":" + json_string(title) + ",\"type\":\"object\",\"properties\":{";
  bool first = true;
  auto add = [&](std::span<const std::string_view> keys, const char* type) {
    for (auto k : keys) {
      if (!first) s += ',';
      first = false;
      s += json_string(k);
      s += ":{\"type\":";
      if (std::string_view(type) == "number") {
        s += "[\"number\",\"null\"]";
      } else {
        s += '"';
        s += type;
        s += '"';
      }
      s += '}';
    }
  };
  add(number_keys, "number");
  add(string_keys, "string");
  add(boolean_keys, "boolean");
  s += "}}";
  return s;
}

std::string base64(std::span<const std::uint8_t> b) {
  static constexpr char k[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string s;
  s.reserve((b.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= b.size(); i += 3) {
    const std::uint32_t v = static_cast<std::uint32_t>(b[i]) << 16 |
                            static_cast<std::uint32_t>(b[i + 1]) << 8 | b[i + 2];
    s += k[v >> 18];
    s += k[(v >> 12) & 63];
    s += k[(v >> 6) & 63];
    s += k[v & 63];
  }
  if (i < b.size()) {
    std::uint32_t v = static_cast<std::uint32_t>(b[i]) << 16;
    if (i + 1 < b.size()) v |= static_cast<std::uint32_t>(b[i + 1]) << 8;
    s += k[v >> 18];
    s += k[(v >> 12) & 63];
    s += i + 1 < b.size() ? k[(v >> 6) & 63] : '=';
    s += '=';
  }
  return s;
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string json_string(std::string_view s) {
  std::string o = "\"";
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (u < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", u);
      o += b;
    } else {
      o += c;
    }
  }
  o += '"';
  return o;
}

void JsonObject::key(std::string_view k) {
  if (s_.size() > 1) s_ += ',';
  s_ += json_string(k);
  s_ += ':';
}
JsonObject& JsonObject::num(std::string_view k, double v) {
  key(k);
  s_ += json_number(v);
  return *this;
}
JsonObject& JsonObject::integer(std::string_view k, std::int64_t v) {
  key(k);
  s_ += std::to_string(v);
  return *this;
}
JsonObject& JsonObject::str(std::string_view k, std::string_view v) {
  key(k);
  s_ += json_string(v);
  return *this;
}
JsonObject& JsonObject::boolean(std::string_view k, bool v) {
  key(k);
  s_ += v ? "true" : "false";
  return *this;
}
JsonObject& JsonObject::raw(std::string_view k, std::string_view json) {
  key(k);
  s_ += json;
  return *this;
}

std::string time_json(std::uint64_t t_ns) {
  return "{\"sec\":" + std::to_string(t_ns / 1'000'000'000U) +
         ",\"nsec\":" + std::to_string(t_ns % 1'000'000'000U) + "}";
}
std::string vec_json(const Vec3& v) {
  return JsonObject().num("x", v[0]).num("y", v[1]).num("z", v[2]).done();
}
std::string quat_json(const Quat& q) {
  return JsonObject().num("x", q[1]).num("y", q[2]).num("z", q[3]).num("w", q[0]).done();
}
std::string pose_json(const Vec3& p, const Quat& q) {
  return JsonObject().raw("position", vec_json(p)).raw("orientation", quat_json(q)).done();
}
std::string frame_transform(std::uint64_t t_ns, std::string_view parent, std::string_view child,
                            const Vec3& p, const Quat& q) {
  return JsonObject()
      .raw("timestamp", time_json(t_ns))
      .str("parent_frame_id", parent)
      .str("child_frame_id", child)
      .raw("translation", vec_json(p))
      .raw("rotation", quat_json(q))
      .done();
}
std::string pose_in_frame(std::uint64_t t_ns, std::string_view frame, const Vec3& p,
                          const Quat& q) {
  return JsonObject()
      .raw("timestamp", time_json(t_ns))
      .str("frame_id", frame)
      .raw("pose", pose_json(p, q))
      .done();
}
std::string log_message(std::uint64_t t_ns, int level, std::string_view name,
                        std::string_view text) {
  return JsonObject()
      .raw("timestamp", time_json(t_ns))
      .integer("level", level)
      .str("message", text)
      .str("name", name)
      .str("file", "")
      .integer("line", 0)
      .done();
}
std::string raw_image_mono8(std::uint64_t t_ns, std::string_view frame, std::uint32_t width,
                            std::uint32_t height, std::span<const std::uint8_t> pixels) {
  return JsonObject()
      .raw("timestamp", time_json(t_ns))
      .str("frame_id", frame)
      .integer("width", width)
      .integer("height", height)
      .str("encoding", "mono8")
      .integer("step", width)
      .str("data", base64(pixels))
      .done();
}

namespace {
std::string color_json(Rgba c) {
  return JsonObject().num("r", c.r).num("g", c.g).num("b", c.b).num("a", c.a).done();
}
std::string array(const std::vector<std::string>& items) {
  std::string s = "[";
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) s += ',';
    s += items[i];
  }
  s += ']';
  return s;
}
}  // namespace

std::string cube(const Vec3& p, const Quat& q, const Vec3& size, Rgba c) {
  return JsonObject()
      .raw("pose", pose_json(p, q))
      .raw("size", vec_json(size))
      .raw("color", color_json(c))
      .done();
}
std::string cylinder(const Vec3& p, const Quat& q, const Vec3& size, Rgba c) {
  return JsonObject()
      .raw("pose", pose_json(p, q))
      .raw("size", vec_json(size))
      .num("bottom_scale", 1)
      .num("top_scale", 1)
      .raw("color", color_json(c))
      .done();
}
std::string line_strip(std::span<const Vec3> points, double thickness_m, Rgba c) {
  std::vector<std::string> pts;
  for (const auto& p : points) pts.push_back(vec_json(p));
  return JsonObject()
      .integer("type", 0)
      .raw("pose", pose_json({0, 0, 0}, kIdentity))
      .num("thickness", thickness_m)
      .boolean("scale_invariant", false)
      .raw("points", array(pts))
      .raw("color", color_json(c))
      .raw("colors", "[]")
      .raw("indices", "[]")
      .done();
}
std::string scene_update(std::uint64_t t_ns, std::span<const Entity> entities) {
  std::vector<std::string> es;
  for (const auto& e : entities)
    es.push_back(JsonObject()
                     .raw("timestamp", time_json(t_ns))
                     .str("frame_id", e.frame)
                     .str("id", e.id)
                     .raw("lifetime", time_json(0))
                     .boolean("frame_locked", false)
                     .raw("metadata", "[]")
                     .raw("arrows", "[]")
                     .raw("cubes", array(e.cubes))
                     .raw("spheres", "[]")
                     .raw("cylinders", array(e.cylinders))
                     .raw("lines", array(e.lines))
                     .raw("triangles", "[]")
                     .raw("texts", "[]")
                     .raw("models", "[]")
                     .done());
  return JsonObject().raw("deletions", "[]").raw("entities", array(es)).done();
}

}  // namespace airdock::io::foxglove

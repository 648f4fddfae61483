// SPDX-License-Identifier: MIT
// Foxglove well-known schemas in JSON encoding (docs.foxglove.dev "Message schemas"), for the
// MCAP files airdock writes (flight_mcap in onboard/app, trial_mcap in the bench):
// foxglove.FrameTransform, PoseInFrame, SceneUpdate (cubes, cylinders, line strips), RawImage
// (data base64, as JSON encoding requires for bytes), Log; plus a small JSON object builder for
// our own JSON-schema channels. The schema texts are JSON Schemas of the fields written here
// (Foxglove and Lichtblick pick the panel by schema name; the schema documents the fields).
// Numbers: %.17g (round-trip exact); NaN and infinities become null. Strings are escaped
// (", \, control characters). Time: foxglove.Time {sec, nsec} from nanoseconds. Frames: airdock
// flies in local NED; `kEnuToNed` is the FrameTransform world_enu -> world_ned so a 3D panel with
// z up shows the flight the right way up. Pure, allocation only in the returned strings.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace airdock::io::foxglove {

struct SchemaText {
  const char* name;
  const char* json_schema;
};
extern const SchemaText kFrameTransform, kPoseInFrame, kSceneUpdate, kRawImage, kLog;
// A JSON schema for an object whose properties are the given names, each "number" unless listed
// in string_keys / boolean_keys: for airdock's own channels.
std::string object_schema(std::string_view title, std::span<const std::string_view> number_keys,
                          std::span<const std::string_view> string_keys = {},
                          std::span<const std::string_view> boolean_keys = {});

std::string base64(std::span<const std::uint8_t> bytes);
std::string json_number(double v);  // %.17g, null when not finite
std::string json_string(std::string_view s);

// {"k":v,...} built in order.
class JsonObject {
 public:
  JsonObject& num(std::string_view key, double v);
  JsonObject& integer(std::string_view key, std::int64_t v);
  JsonObject& str(std::string_view key, std::string_view v);
  JsonObject& boolean(std::string_view key, bool v);
  JsonObject& raw(std::string_view key, std::string_view json);  // v is already JSON
  std::string done() const { return s_ + "}"; }

 private:
  void key(std::string_view k);
  std::string s_ = "{";
};

using Vec3 = std::array<double, 3>;
using Quat = std::array<double, 4>;  // w, x, y, z (airdock's order); written as x y z w
constexpr Quat kIdentity{1, 0, 0, 0};
// world_enu -> world_ned: v_enu = R v_ned with R = [[0,1,0],[1,0,0],[0,0,-1]], a half turn
// about (x + y) / sqrt(2).
constexpr Quat kEnuToNed{0.0, 0.70710678118654752, 0.70710678118654752, 0.0};

std::string time_json(std::uint64_t t_ns);
std::string vec_json(const Vec3& v);
std::string quat_json(const Quat& q);
std::string pose_json(const Vec3& p, const Quat& q);
std::string frame_transform(std::uint64_t t_ns, std::string_view parent, std::string_view child,
                            const Vec3& p, const Quat& q);
std::string pose_in_frame(std::uint64_t t_ns, std::string_view frame, const Vec3& p, const Quat& q);
// foxglove.Log levels: 1 DEBUG, 2 INFO, 3 WARNING, 4 ERROR, 5 FATAL.
std::string log_message(std::uint64_t t_ns, int level, std::string_view name,
                        std::string_view text);
std::string raw_image_mono8(std::uint64_t t_ns, std::string_view frame, std::uint32_t width,
                            std::uint32_t height, std::span<const std::uint8_t> pixels);

struct Rgba {
  double r, g, b, a;
};
// One SceneEntity's primitives; scene_update() wraps entities into a SceneUpdate.
struct Entity {
  std::string id;
  std::string frame = "world_ned";
  std::vector<std::string> cubes, cylinders, lines;  // JSON of each primitive
};
std::string cube(const Vec3& p, const Quat& q, const Vec3& size, Rgba c);
std::string cylinder(const Vec3& p, const Quat& q, const Vec3& size, Rgba c);
std::string line_strip(std::span<const Vec3> points, double thickness_m, Rgba c);
std::string scene_update(std::uint64_t t_ns, std::span<const Entity> entities);

}  // namespace airdock::io::foxglove

// Builders of the JSON messages of the run logs (log_schemas.hpp), shared by the simulator's and the firmware's
// writers so that both logs read the same in Foxglove. Non-real-time code (allocates).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <nlohmann/json.hpp>

namespace rmpwbc::log {

using Json = nlohmann::json;

struct Rgba {
  double r = 0, g = 0, b = 0, a = 1;
};

Json timeJson(std::int64_t time_ns);
Json vec3Json(double x, double y, double z);
Json vec3Json(const std::array<double, 3>& v);
Json quatJson(double x, double y, double z, double w);
Json poseJson(const std::array<double, 3>& position, const std::array<double, 4>& quaternion_xyzw);
Json colorJson(const Rgba& c);
Json frameTransformJson(std::int64_t time_ns, const std::string& parent, const std::string& child,
                        const std::array<double, 3>& translation, const std::array<double, 4>& rotation_xyzw);
// The transform tree of a robot from its bodies' world poses: world -> body 0 (the floating base), then each body
// relative to its parent (parents[b] < b; quaternions x, y, z, w), as a foxglove.FrameTransforms message.
struct BodyPoses {
  std::span<const char* const> names;
  std::span<const int> parents;
  std::span<const std::array<double, 3>> position;  // world
  std::span<const std::array<double, 4>> rotation;  // body to world
};
Json linkTransformsJson(std::int64_t time_ns, const BodyPoses& bodies);

// An empty foxglove.SceneEntity (every primitive list present and empty) in `frame`, replaced by the next one with
// the same id (lifetime 0 = until replaced).
Json sceneEntityJson(std::int64_t time_ns, const std::string& frame, const std::string& id);
// Primitives for a SceneEntity: a capsule as a cylinder between p0 and p1 plus two end spheres (appended to the
// entity's lists), a sphere, an arrow from `from` along `vector`, a closed polyline in the z = const plane.
void appendCapsule(Json& entity, const std::array<double, 3>& p0, const std::array<double, 3>& p1, double radius,
                   const Rgba& color);
void appendCube(Json& entity, const std::array<double, 3>& center, const std::array<double, 4>& rotation_xyzw,
                const std::array<double, 3>& size, const Rgba& color);
void appendSphere(Json& entity, const std::array<double, 3>& center, double diameter, const Rgba& color);
void appendArrow(Json& entity, const std::array<double, 3>& from, const std::array<double, 3>& vector,
                 double shaft_diameter, const Rgba& color);
void appendLine(Json& entity, std::span<const std::array<double, 3>> points, bool closed, double thickness,
                const Rgba& color);

struct JointStateView {
  std::span<const std::string> names;
  std::span<const double> position, velocity, effort;                       // measured
  std::span<const double> position_desired, velocity_desired, kp, kd, effort_feedforward;  // sent
};
Json jointStatesJson(std::int64_t time_ns, const JointStateView& j);

}  // namespace rmpwbc::log

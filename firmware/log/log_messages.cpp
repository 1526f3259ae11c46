#include "firmware/log/log_messages.hpp"

#include <cmath>

namespace rmpwbc::log {

Json timeJson(std::int64_t time_ns) {
  // foxglove time: non-negative seconds and nanoseconds in [0, 1e9).
  const std::int64_t sec = time_ns >= 0 ? time_ns / 1000000000 : 0;
  const std::int64_t nsec = time_ns >= 0 ? time_ns % 1000000000 : 0;
  return Json{{"sec", sec}, {"nsec", nsec}};
}

Json vec3Json(double x, double y, double z) { return Json{{"x", x}, {"y", y}, {"z", z}}; }
Json vec3Json(const std::array<double, 3>& v) { return vec3Json(v[0], v[1], v[2]); }
Json quatJson(double x, double y, double z, double w) { return Json{{"x", x}, {"y", y}, {"z", z}, {"w", w}}; }

Json poseJson(const std::array<double, 3>& p, const std::array<double, 4>& q) {
  return Json{{"position", vec3Json(p)}, {"orientation", quatJson(q[0], q[1], q[2], q[3])}};
}

Json colorJson(const Rgba& c) { return Json{{"r", c.r}, {"g", c.g}, {"b", c.b}, {"a", c.a}}; }

Json frameTransformJson(std::int64_t time_ns, const std::string& parent, const std::string& child,
                        const std::array<double, 3>& t, const std::array<double, 4>& r) {
  return Json{{"timestamp", timeJson(time_ns)}, {"parent_frame_id", parent}, {"child_frame_id", child},
              {"translation", vec3Json(t)}, {"rotation", quatJson(r[0], r[1], r[2], r[3])}};
}

Json linkTransformsJson(std::int64_t time_ns, const BodyPoses& b) {
  Json transforms = Json::array();
  transforms.push_back(frameTransformJson(time_ns, "world", b.names[0], b.position[0], b.rotation[0]));
  for (std::size_t i = 1; i < b.names.size(); ++i) {
    const auto p = static_cast<std::size_t>(b.parents[i]);
    // Parent-relative: t = Rp^T (pc - pp), q = qp^-1 qc (unit quaternions: the inverse is the conjugate).
    const auto& qp = b.rotation[p];
    const auto& qc = b.rotation[i];
    const double n = std::sqrt(qp[0] * qp[0] + qp[1] * qp[1] + qp[2] * qp[2] + qp[3] * qp[3]);
    const double x = -qp[0] / n, y = -qp[1] / n, z = -qp[2] / n, w = qp[3] / n;  // conjugate of qp
    const double d[3] = {b.position[i][0] - b.position[p][0], b.position[i][1] - b.position[p][1],
                         b.position[i][2] - b.position[p][2]};
    // Rotate d by (x, y, z, w): v' = v + 2 w (u x v) + 2 u x (u x v).
    const double cx = y * d[2] - z * d[1], cy = z * d[0] - x * d[2], cz = x * d[1] - y * d[0];
    const std::array<double, 3> t{d[0] + 2 * (w * cx + y * cz - z * cy), d[1] + 2 * (w * cy + z * cx - x * cz),
                                  d[2] + 2 * (w * cz + x * cy - y * cx)};
    const std::array<double, 4> q{w * qc[0] + x * qc[3] + y * qc[2] - z * qc[1],
                                  w * qc[1] - x * qc[2] + y * qc[3] + z * qc[0],
                                  w * qc[2] + x * qc[1] - y * qc[0] + z * qc[3],
                                  w * qc[3] - x * qc[0] - y * qc[1] - z * qc[2]};
    transforms.push_back(frameTransformJson(time_ns, b.names[p], b.names[i], t, q));
  }
  return Json{{"transforms", transforms}};
}

Json sceneEntityJson(std::int64_t time_ns, const std::string& frame, const std::string& id) {
  const Json empty = Json::array();
  return Json{{"timestamp", timeJson(time_ns)}, {"frame_id", frame}, {"id", id}, {"lifetime", timeJson(0)},
              {"frame_locked", false}, {"metadata", empty}, {"arrows", empty}, {"cubes", empty},
              {"spheres", empty}, {"cylinders", empty}, {"lines", empty}, {"triangles", empty},
              {"texts", empty}, {"models", empty}};
}

namespace {

// The rotation that takes +z onto the unit vector d (Foxglove's cylinders stand along +z, arrows point along +x).
std::array<double, 4> rotationFromTo(const std::array<double, 3>& from, std::array<double, 3> d) {
  const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (n < 1e-12) return {0, 0, 0, 1};
  for (double& c : d) c /= n;
  const double dot = from[0] * d[0] + from[1] * d[1] + from[2] * d[2];
  std::array<double, 3> axis{from[1] * d[2] - from[2] * d[1], from[2] * d[0] - from[0] * d[2],
                             from[0] * d[1] - from[1] * d[0]};
  if (dot < -1.0 + 1e-12) {  // opposite: half a turn about any axis normal to `from`
    axis = std::abs(from[0]) < 0.9 ? std::array<double, 3>{0, -from[2], from[1]}
                                   : std::array<double, 3>{from[2], 0, -from[0]};
    const double an = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    return {axis[0] / an, axis[1] / an, axis[2] / an, 0.0};
  }
  // q = (axis, 1 + dot) normalised: the half-angle formula without trigonometry.
  std::array<double, 4> q{axis[0], axis[1], axis[2], 1.0 + dot};
  const double qn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& c : q) c /= qn;
  return q;
}

}  // namespace

void appendCapsule(Json& e, const std::array<double, 3>& p0, const std::array<double, 3>& p1, double radius,
                   const Rgba& color) {
  const std::array<double, 3> d{p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
  const double length = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  const std::array<double, 3> mid{0.5 * (p0[0] + p1[0]), 0.5 * (p0[1] + p1[1]), 0.5 * (p0[2] + p1[2])};
  e["cylinders"].push_back(Json{{"pose", poseJson(mid, rotationFromTo({0, 0, 1}, d))},
                                {"size", vec3Json(2 * radius, 2 * radius, length)},
                                {"bottom_scale", 1.0},
                                {"top_scale", 1.0},
                                {"color", colorJson(color)}});
  appendSphere(e, p0, 2 * radius, color);
  appendSphere(e, p1, 2 * radius, color);
}

void appendCube(Json& e, const std::array<double, 3>& c, const std::array<double, 4>& q, const std::array<double, 3>& size,
                const Rgba& color) {
  e["cubes"].push_back(Json{{"pose", poseJson(c, q)}, {"size", vec3Json(size)}, {"color", colorJson(color)}});
}

void appendSphere(Json& e, const std::array<double, 3>& c, double diameter, const Rgba& color) {
  e["spheres"].push_back(Json{{"pose", poseJson(c, {0, 0, 0, 1})},
                              {"size", vec3Json(diameter, diameter, diameter)},
                              {"color", colorJson(color)}});
}

void appendArrow(Json& e, const std::array<double, 3>& from, const std::array<double, 3>& v, double shaft_diameter,
                 const Rgba& color) {
  const double length = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  const double head = std::min(0.3 * length, 4 * shaft_diameter);
  e["arrows"].push_back(Json{{"pose", poseJson(from, rotationFromTo({1, 0, 0}, v))},
                             {"shaft_length", std::max(0.0, length - head)},
                             {"shaft_diameter", shaft_diameter},
                             {"head_length", head},
                             {"head_diameter", 2.5 * shaft_diameter},
                             {"color", colorJson(color)}});
}

void appendLine(Json& e, std::span<const std::array<double, 3>> points, bool closed, double thickness,
                const Rgba& color) {
  Json pts = Json::array();
  for (const auto& p : points) pts.push_back(vec3Json(p));
  e["lines"].push_back(Json{{"type", closed ? 1 : 0},  // LINE_LOOP, LINE_STRIP
                            {"pose", poseJson({0, 0, 0}, {0, 0, 0, 1})},
                            {"thickness", thickness},
                            {"scale_invariant", false},
                            {"points", pts},
                            {"color", colorJson(color)},
                            {"colors", Json::array()},
                            {"indices", Json::array()}});
}

Json jointStatesJson(std::int64_t time_ns, const JointStateView& j) {
  auto numbers = [](std::span<const double> s) { return Json(std::vector<double>(s.begin(), s.end())); };
  Json names = Json::array();
  for (const auto& n : j.names) names.push_back(n);
  return Json{{"timestamp", timeJson(time_ns)},
              {"name", names},
              {"position", numbers(j.position)},
              {"velocity", numbers(j.velocity)},
              {"effort", numbers(j.effort)},
              {"position_desired", numbers(j.position_desired)},
              {"velocity_desired", numbers(j.velocity_desired)},
              {"kp", numbers(j.kp)},
              {"kd", numbers(j.kd)},
              {"effort_feedforward", numbers(j.effort_feedforward)}};
}

}  // namespace rmpwbc::log

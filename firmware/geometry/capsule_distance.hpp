// Signed distance between two capsules, with witness points and the contact normal.
//
// A capsule is every point within `radius` of a segment. The distance between capsules A and B is the distance
// between their axis segments minus both radii: positive when apart, negative when they overlap (it is then the
// negated depth along the axes' closest-point direction, exact for the penetration depth only when the
// overlap is shallow, which is all a controller keeping them apart ever needs).
//
// Conventions used by the collision RMPs:
//   normal    unit vector from B's axis point to A's axis point (moving A along +normal increases the distance);
//   axis_a/b  the closest points on the two axis segments (the "witness points" whose Jacobians are used);
//   surface_a = axis_a - radius_a * normal, surface_b = axis_b + radius_b * normal (closest surface points).
// When the axes touch or cross (segment distance below kNormalFallbackDistance) the direction is undefined;
// we then take the common perpendicular u x v if the axes are not parallel, else any unit vector perpendicular to
// A's axis, else +z, and flag `normal_is_fallback`. The sign of a fallback normal is arbitrary; callers that need
// continuity across such an instant can flip it to agree with the previous tick's normal.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "firmware/geometry/segment_closest_points.hpp"

namespace rmpwbc::geometry {

struct Capsule {
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero();  // axis end points, world frame (m)
  Eigen::Vector3d p1 = Eigen::Vector3d::Zero();
  double radius = 0.0;                           // m, >= 0
};

struct CapsuleDistance {
  double distance = 0.0;          // signed: segment distance - radius_a - radius_b (m)
  double segment_distance = 0.0;  // distance between the axis segments (m), >= 0
  Eigen::Vector3d axis_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_b = Eigen::Vector3d::Zero();
  Eigen::Vector3d surface_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d surface_b = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, from B towards A
  double s = 0.0;                 // witness parameters on the axes
  double t = 0.0;
  // Unit axis directions (p1 - p0 normalised; zero for a point capsule). With s, t they tell which directions
  // the witness points can slide along, which the distance's second derivative needs (rmp/distance_task_map.hpp).
  Eigen::Vector3d direction_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction_b = Eigen::Vector3d::Zero();
  bool normal_is_fallback = false;
};

// Below this axis distance (m) the normal is not taken from the witness points (see the file comment).
inline constexpr double kNormalFallbackDistance = 1e-9;

namespace detail {
// Any unit vector perpendicular to a (a need not be normalised; returns +z for a ~ 0).
inline Eigen::Vector3d anyPerpendicular(const Eigen::Vector3d& a) {
  const double n = a.norm();
  if (n <= 1e-12) return Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d a_unit = a / n;
  // Cross with the coordinate axis least aligned with a: well conditioned.
  Eigen::Index k = 0;
  a_unit.cwiseAbs().minCoeff(&k);
  return a_unit.cross(Eigen::Vector3d::Unit(k)).normalized();
}
}  // namespace detail

inline CapsuleDistance capsuleDistance(const Capsule& a, const Capsule& b) {
  CapsuleDistance out;
  const SegmentClosestPoints cp = closestPointsBetweenSegments(a.p0, a.p1, b.p0, b.p1);
  out.s = cp.s;
  out.t = cp.t;
  out.axis_a = cp.point_a;
  out.axis_b = cp.point_b;
  out.segment_distance = std::sqrt(cp.distance_squared);
  if ((a.p1 - a.p0).squaredNorm() > kDegenerateLengthSquared) out.direction_a = (a.p1 - a.p0).normalized();
  if ((b.p1 - b.p0).squaredNorm() > kDegenerateLengthSquared) out.direction_b = (b.p1 - b.p0).normalized();
  out.distance = out.segment_distance - a.radius - b.radius;
  if (out.segment_distance > kNormalFallbackDistance) {
    out.normal = (cp.point_a - cp.point_b) / out.segment_distance;
  } else {
    out.normal_is_fallback = true;
    const Eigen::Vector3d u = a.p1 - a.p0;
    const Eigen::Vector3d v = b.p1 - b.p0;
    const Eigen::Vector3d c = u.cross(v);
    const double uu = u.squaredNorm();
    const double vv = v.squaredNorm();
    if (c.squaredNorm() > kParallelSinSquared * uu * vv && uu > kDegenerateLengthSquared &&
        vv > kDegenerateLengthSquared) {
      out.normal = c.normalized();
    } else if (uu > kDegenerateLengthSquared) {
      out.normal = detail::anyPerpendicular(u);
    } else if (vv > kDegenerateLengthSquared) {
      out.normal = detail::anyPerpendicular(v);
    } else {
      out.normal = Eigen::Vector3d::UnitZ();
    }
  }
  out.surface_a = out.axis_a - a.radius * out.normal;
  out.surface_b = out.axis_b + b.radius * out.normal;
  return out;
}

}  // namespace rmpwbc::geometry

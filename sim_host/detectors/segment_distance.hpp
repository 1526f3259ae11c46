// Closest points of two segments, the simulator's own implementation (independent of the controller's
// firmware/geometry on purpose: the detector judges what the controller's collision avoidance achieved).
//
// Minimises |P(s) - Q(t)|^2 over s, t in [0, 1] for P(s) = p0 + s (p1 - p0), Q(t) = q0 + t (q1 - q0): the
// unconstrained minimiser in s is clamped, t follows from s and is clamped, and s is recomputed from the clamped t
// (for a convex quadratic over a box this reaches the constrained minimum). Degenerate segments (points) and
// parallel segments are handled explicitly.
#pragma once

#include <Eigen/Core>
#include <algorithm>

namespace rmpwbc::sim {

struct SegmentClosestPoints {
  double distance = 0.0;
  double s = 0.0;  // parameter on the first segment
  double t = 0.0;  // parameter on the second segment
  Eigen::Vector3d point_a{Eigen::Vector3d::Zero()};
  Eigen::Vector3d point_b{Eigen::Vector3d::Zero()};
};

inline SegmentClosestPoints closestPointsOfSegments(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                                    const Eigen::Vector3d& q0, const Eigen::Vector3d& q1) {
  constexpr double kTiny = 1e-14;
  const Eigen::Vector3d u = p1 - p0;
  const Eigen::Vector3d w = q1 - q0;
  const Eigen::Vector3d r = p0 - q0;
  const double uu = u.squaredNorm();
  const double ww = w.squaredNorm();
  const double uw = u.dot(w);
  const double ur = u.dot(r);
  const double wr = w.dot(r);
  double s = 0.0;
  double t = 0.0;
  if (uu <= kTiny && ww <= kTiny) {
    // two points
  } else if (uu <= kTiny) {
    t = std::clamp(wr / ww, 0.0, 1.0);
  } else if (ww <= kTiny) {
    s = std::clamp(-ur / uu, 0.0, 1.0);
  } else {
    const double det = uu * ww - uw * uw;  // >= 0; zero for parallel segments
    s = det > kTiny * uu * ww ? std::clamp((uw * wr - ww * ur) / det, 0.0, 1.0) : 0.0;
    t = (uw * s + wr) / ww;
    if (t < 0.0) {
      t = 0.0;
      s = std::clamp(-ur / uu, 0.0, 1.0);
    } else if (t > 1.0) {
      t = 1.0;
      s = std::clamp((uw - ur) / uu, 0.0, 1.0);
    }
  }
  SegmentClosestPoints out;
  out.s = s;
  out.t = t;
  out.point_a = p0 + s * u;
  out.point_b = q0 + t * w;
  out.distance = (out.point_a - out.point_b).norm();
  return out;
}

}  // namespace rmpwbc::sim

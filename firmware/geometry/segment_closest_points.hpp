// Closest points between two line segments in 3-D, robust in every degenerate case.
//
// Segment A is p0 + s (p1 - p0), s in [0, 1]; segment B is q0 + t (q1 - q0), t in [0, 1]. The squared distance
// is a convex quadratic in (s, t) over the unit square, so the minimum is found by (1) the unconstrained
// stationary point when the lines are not parallel, clamped to the square edge-wise, or (2) a 1-D problem when a
// segment degenerates to a point or the two are parallel. All branches are closed-form: no iteration, no
// allocation, no division by a quantity that can be zero.
//
// Parallel segments have a whole interval of minimisers. We return the middle of the overlap of B's projection
// onto A (or the nearest end points when they do not overlap), so the witness points move continuously while two
// legs slide alongside each other instead of jumping between end points.
#pragma once

#include <Eigen/Core>
#include <algorithm>

namespace rmpwbc::geometry {

struct SegmentClosestPoints {
  double s = 0.0;  // parameter on segment A, [0, 1]
  double t = 0.0;  // parameter on segment B, [0, 1]
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d point_b = Eigen::Vector3d::Zero();
  double distance_squared = 0.0;
  bool parallel = false;    // the lines were treated as parallel (minimiser not unique; see the file comment)
  bool degenerate = false;  // at least one segment was treated as a point
};

// Tolerances. A segment shorter than sqrt(kDegenerateLengthSquared) = 1 nm is a point. Lines with
// sin^2(angle) below kParallelSinSquared (angle below 1e-7 rad) are parallel: there the determinant of the 2x2
// normal equations is at the level of its own rounding error. Above it the closed form is used; its error in s
// is amplified by 1/sin^2 but moves the distance only at second order, so it stays exact to ~1e-12 m. In the
// parallel branch the returned distance exceeds the true minimum by at most angle * (|A| + |B|) (below 1e-7 m
// for Pat-sized links), the price of the continuous mid-overlap witness points.
inline constexpr double kDegenerateLengthSquared = 1e-18;  // m^2
inline constexpr double kParallelSinSquared = 1e-14;

namespace detail {
inline double clamp01(double v) { return std::clamp(v, 0.0, 1.0); }
}  // namespace detail

inline SegmentClosestPoints closestPointsBetweenSegments(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                                         const Eigen::Vector3d& q0, const Eigen::Vector3d& q1) {
  using detail::clamp01;
  SegmentClosestPoints out;
  const Eigen::Vector3d u = p1 - p0;  // direction of A
  const Eigen::Vector3d v = q1 - q0;  // direction of B
  const Eigen::Vector3d w = p0 - q0;
  const double uu = u.squaredNorm();
  const double vv = v.squaredNorm();
  const double uv = u.dot(v);
  const double uw = u.dot(w);
  const double vw = v.dot(w);
  const bool a_is_point = uu <= kDegenerateLengthSquared;
  const bool b_is_point = vv <= kDegenerateLengthSquared;

  double s = 0.0;
  double t = 0.0;
  if (a_is_point && b_is_point) {
    out.degenerate = true;
  } else if (a_is_point) {
    // Closest point of B to the point p0: minimise |w - t v|^2.
    out.degenerate = true;
    t = clamp01(vw / vv);
  } else if (b_is_point) {
    // Closest point of A to q0: minimise |w + s u|^2.
    out.degenerate = true;
    s = clamp01(-uw / uu);
  } else {
    const double det = uu * vv - uv * uv;  // = |u|^2 |v|^2 sin^2(angle) >= 0
    if (det <= kParallelSinSquared * uu * vv) {
      out.parallel = true;
      // Project B's end points onto A's parameter: s(q) = (q - p0).u / uu.
      const double s_q0 = -uw / uu;
      const double s_q1 = (uv - uw) / uu;
      const double lo = std::min(s_q0, s_q1);
      const double hi = std::max(s_q0, s_q1);
      const double overlap_lo = std::max(lo, 0.0);
      const double overlap_hi = std::min(hi, 1.0);
      if (overlap_lo <= overlap_hi) {
        s = 0.5 * (overlap_lo + overlap_hi);  // middle of the overlap: continuous witness points
      } else {
        s = (hi < 0.0) ? 0.0 : 1.0;  // B lies wholly before or after A along the common direction
      }
      // Best t for that s, then the best s for the clamped t (exact for parallel lines).
      t = clamp01((vw + s * uv) / vv);
      s = clamp01((t * uv - uw) / uu);
    } else {
      // Unconstrained stationary point of |w + s u - t v|^2, then clamp s and re-optimise t; if t clamps,
      // re-optimise s. Convexity makes this sequence land on the constrained minimiser.
      s = clamp01((uv * vw - vv * uw) / det);
      t = (vw + s * uv) / vv;
      if (t < 0.0) {
        t = 0.0;
        s = clamp01(-uw / uu);
      } else if (t > 1.0) {
        t = 1.0;
        s = clamp01((uv - uw) / uu);
      }
    }
  }
  out.s = s;
  out.t = t;
  out.point_a = p0 + s * u;
  out.point_b = q0 + t * v;
  out.distance_squared = (out.point_a - out.point_b).squaredNorm();
  return out;
}

}  // namespace rmpwbc::geometry

// The task map from configuration space to the 1-D distance between two capsules, at their witness points.
//
// Let a and b be the closest axis points of capsules A and B (geometry/capsule_distance.hpp), n = (a - b)/|a - b|
// the unit normal from B to A, d = |a - b| the axis distance and x = d - r_A - r_B the signed distance. The
// witness points slide along the axes as the robot moves, but because they minimise the distance the sliding has
// no first-order effect (envelope theorem), so with J_a, J_b the Jacobians of the body-fixed points currently at a
// and b:
//   xdot = n^T (J_a - J_b) qdot,      J_x = n^T (J_a - J_b)                                     (1 x nv)
// Differentiating once more with qddot = 0:
//   Jdot_x qdot = n^T (Jdot_a qdot - Jdot_b qdot) + ndot^T (v_a - v_b)
// The second term is the rotation of the normal. The normal is perpendicular to every direction along which a
// witness point can slide (an axis direction whose witness parameter is interior to (0, 1)), so only the part of
// the relative velocity outside span{n, sliding directions} turns it:
//   ndot^T (v_a - v_b) = |P (v_a - v_b)|^2 / d,  P = projector onto the complement of span{n, u_A if 0<s<1,
//                                                                                     u_B if 0<t<1}
// i.e. |v_perp|^2 / d between two end points, the part perpendicular to the line for an end point against an
// axis interior, and zero for two crossing interiors (whose normal u_A x u_B only turns when the links rotate).
// This is exact for translating links (tested against a second difference). Neglected: the terms from the links'
// own rotation (the turning of u_A x u_B and the material points' rotation while the witness slides), which
// would need the bodies' angular velocities here; they are small at the swing speeds this RMP brakes and enter
// only the curvature correction, not the Jacobian. `include_normal_rate` (default on) switches the term; it is
// dropped when d is below kNormalFallbackDistance (normal undefined).
#pragma once

#include <Eigen/Core>

#include "firmware/geometry/capsule_distance.hpp"

namespace rmpwbc::rmp {

template <int kNv>
struct DistanceTaskState {
  double x = 0.0;          // signed capsule distance (m)
  double xd = 0.0;         // its rate (m/s)
  double jdot_qdot = 0.0;  // Jdot_x qdot (m/s^2)
  Eigen::Matrix<double, 1, kNv> J = Eigen::Matrix<double, 1, kNv>::Zero();
};

// J_a, J_b: 3 x nv Jacobians of the body-fixed points at the witness points (world frame);
// jdot_qdot_a/b: their Jdot*qdot; qdot the generalised velocity.
template <int kNv>
void evaluateDistanceTaskMap(const geometry::CapsuleDistance& cd, const Eigen::Matrix<double, 3, kNv>& J_a,
                             const Eigen::Matrix<double, 3, kNv>& J_b, const Eigen::Vector3d& jdot_qdot_a,
                             const Eigen::Vector3d& jdot_qdot_b, const Eigen::Matrix<double, kNv, 1>& qdot,
                             bool include_normal_rate, DistanceTaskState<kNv>& out) {
  const Eigen::Vector3d& n = cd.normal;
  out.x = cd.distance;
  out.J.noalias() = n.transpose() * (J_a - J_b);
  const Eigen::Vector3d v_rel = (J_a - J_b) * qdot;
  out.xd = n.dot(v_rel);
  out.jdot_qdot = n.dot(jdot_qdot_a - jdot_qdot_b);
  if (include_normal_rate && !cd.normal_is_fallback && cd.segment_distance > geometry::kNormalFallbackDistance) {
    // Gram-Schmidt: remove n, then each sliding direction that is independent of what was removed so far.
    Eigen::Vector3d v_perp = v_rel - out.xd * n;
    Eigen::Vector3d basis[2];
    int basis_size = 0;
    constexpr double kInterior = 1e-9;  // witness parameters within this of 0 or 1 count as end points
    const auto add_sliding = [&](const Eigen::Vector3d& dir, double param) {
      if (param <= kInterior || param >= 1.0 - kInterior || dir.squaredNorm() == 0.0) return;
      Eigen::Vector3d e = dir - dir.dot(n) * n;
      for (int k = 0; k < basis_size; ++k) e -= e.dot(basis[k]) * basis[k];
      const double len = e.norm();
      if (len < 1e-6) return;  // parallel to a direction already removed
      basis[basis_size++] = e / len;
    };
    add_sliding(cd.direction_a, cd.s);
    add_sliding(cd.direction_b, cd.t);
    for (int k = 0; k < basis_size; ++k) v_perp -= v_perp.dot(basis[k]) * basis[k];
    out.jdot_qdot += v_perp.squaredNorm() / cd.segment_distance;
  }
}

}  // namespace rmpwbc::rmp

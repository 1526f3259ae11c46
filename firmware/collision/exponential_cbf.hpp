// Acceleration-level exponential control barrier function (ECBF) on a pair's signed capsule distance h, as in
// Khazoom et al. 2022 ("Humanoid self-collision avoidance using whole-body control with control barrier
// functions"): the safe set h >= 0 has relative degree two in the joint accelerations, and
//   hdd + (a1 + a2) hd + a1 a2 h >= 0,     hdd = J_x qdd + Jdot_x qdot
// keeps it forward invariant (the roots -a1, -a2 of s^2 + (a1 + a2) s + a1 a2 are the slowest the distance may
// decay with). We use one parameter alpha = a1 = a2 (the paper sweeps one alpha), so the row reads
//   J_x qdd >= -(Jdot_x qdot + 2 alpha hd + alpha^2 h).
// As a QP row (firmware/qp convention A_in x >= b_in) over the variables the caller chooses (here the joint
// accelerations of a fixed-base robot: the Jacobian's joint columns).
#pragma once

#include <Eigen/Core>

namespace rmpwbc::collision {

struct CbfParams {
  double a1 = 10.0;  // 1/s
  double a2 = 10.0;  // 1/s
};

inline CbfParams cbfFromAlpha(double alpha) { return {alpha, alpha}; }

// b of the row J_x qdd >= b.
inline double cbfLowerBound(double h, double hd, double jdot_qdot, const CbfParams& p) {
  return -(jdot_qdot + (p.a1 + p.a2) * hd + p.a1 * p.a2 * h);
}

// The barrier condition's value hdd + (a1 + a2) hd + a1 a2 h for a given hdd (>= 0 means satisfied).
inline double cbfResidual(double h, double hd, double hdd, const CbfParams& p) {
  return hdd + (p.a1 + p.a2) * hd + p.a1 * p.a2 * h;
}

}  // namespace rmpwbc::collision

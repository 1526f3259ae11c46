// Artificial potential field (APF) repulsion between two capsules: the baseline of the paper's high-speed
// self-collision experiment, a position-only repulsive force at the witness points as Khazoom et al. describe it.
//
// Within the activation range (signed distance h < range) the pair is pushed apart along the witness normal with
//   xdd_rep(h) = kp (1 - h / range)        (m/s^2; kp at contact, zero at the range, linear = proportional in h)
// expressed as the force that alone would give the distance that acceleration:
//   F = Lambda_x xdd_rep,  Lambda_x = 1 / (J_x A^-1 J_x^T)  (the effective mass along the distance),
// applied as +F n at A's witness point and -F n at B's (n from B to A), i.e. tau = J_x^T F. Position-only: no
// damping and no dependence on whether the links approach or separate (the point of the comparison). kp is the
// acceleration at contact so the same number means the same repulsion as the collision RMP's kp (Kp = 2 alpha
// for both, as in the paper).
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace rmpwbc::collision {

struct ApfParams {
  double kp = 40.0;     // m/s^2, repulsive acceleration along the distance at contact (h = 0)
  double range = 0.05;  // m, activation distance: no force for h >= range
};

// The repulsive acceleration along the distance (m/s^2), >= 0; grows linearly into penetration (h < 0).
inline double apfRepulsiveAcceleration(double h, const ApfParams& p) {
  if (!(h < p.range) || !(p.range > 0.0)) return 0.0;
  return p.kp * (1.0 - h / p.range);
}

struct ApfWitnessForces {
  Eigen::Vector3d force_a = Eigen::Vector3d::Zero();  // N, on A's witness point (along +normal)
  Eigen::Vector3d force_b = Eigen::Vector3d::Zero();  // N, on B's witness point (= -force_a)
  double magnitude = 0.0;                             // N
};

// Witness-point forces for a pair at signed distance h with unit normal n (B to A) and effective mass
// `lambda_x` (kg) along the distance. A non-finite or negative lambda gives no force.
inline ApfWitnessForces apfWitnessForces(double h, const Eigen::Vector3d& normal, double lambda_x,
                                         const ApfParams& p) {
  ApfWitnessForces f;
  if (!(lambda_x >= 0.0) || !std::isfinite(lambda_x)) return f;
  f.magnitude = lambda_x * apfRepulsiveAcceleration(h, p);
  f.force_a = f.magnitude * normal;
  f.force_b = -f.force_a;
  return f;
}

}  // namespace rmpwbc::collision

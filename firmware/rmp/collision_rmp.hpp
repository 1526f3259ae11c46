// Collision-avoidance RMP on the 1-D distance between the witness points of two capsules (paper, Sec. III-C).
//
// Policy and metric, exactly the paper's (x: signed capsule distance in m, xd: its rate in m/s):
//   xdd(x, xd) = kp exp(-x / lp) - kd sigma(xd) xd / (x / ld + eps_d)
//   m(x, xd)   = sigma(xd) g(x) mu / (x / lm + eps_m)
//   sigma(xd)  = 1 - 1 / (1 + exp(-xd / vd))       (-> 1 when approaching, -> 0 when separating)
//   g(x)       = x^2 / r^2 - 2 x / r + 1 = (1 - x/r)^2 for x <= r, else 0  (C1 at x = r: g = g' = 0 there)
// One guard the paper leaves implicit: in penetration (x < 0) the denominators x/l + eps would reach zero at
// x = -eps l and change sign; they are evaluated with max(x, 0) so the RMP stays finite and repulsive while the
// capsules overlap (the exponential term and g still use the true x and keep growing).
//
// Defaults are starting values for Pat (15 mm shank capsules, swing speeds up to ~1.5 m/s), to be tuned in the
// simulator; the paper publishes none. Units in the comments.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "firmware/geometry/capsule_distance.hpp"
#include "firmware/rmp/rmp.hpp"

namespace rmpwbc::rmp {

struct CollisionRmpParams {
  double kp = 40.0;     // m/s^2, repulsive acceleration at contact (x = 0)
  double lp = 0.03;     // m, length scale of the repulsion's exponential decay
  double kd = 10.0;     // 1/s, damping gain on approach velocity
  double ld = 0.05;     // m, length scale of the damping's growth towards contact
  double eps_d = 0.1;   // dimensionless offset of the damping denominator
  double mu = 0.05;     // kg, priority of the collision RMP (metric scale; compare Lambda of the swing foot ~0.3 kg)
  double lm = 0.05;     // m, length scale of the metric's growth towards contact
  double eps_m = 0.01;  // dimensionless offset of the metric denominator (metric at contact: mu / eps_m = 5 kg)
  double r = 0.08;      // m, distance beyond which the RMP is off (metric zero)
  double vd = 0.1;      // m/s, velocity scale of the approach gate sigma
  // Include the normal's rotation in the distance's Jdot*qdot (see distance_task_map.hpp). Default on.
  bool include_normal_rate = true;
};

struct CollisionRmpValue {
  double accel = 0.0;   // xdd policy, m/s^2
  double metric = 0.0;  // m, kg
  double force = 0.0;   // f = m xdd
  double sigma = 0.0;   // approach gate in [0, 1]
  double gate = 0.0;    // g(x) distance gate, >= 0
};

// sigma(xd) = 1 - 1/(1 + exp(-xd/vd)) = 1 / (1 + exp(xd/vd)), evaluated without overflow.
inline double collisionApproachGate(double xd, double vd) {
  const double u = xd / vd;
  if (u > 0.0) {
    const double e = std::exp(-u);  // in (0, 1)
    return e / (1.0 + e);
  }
  return 1.0 / (1.0 + std::exp(u));
}

inline double collisionDistanceGate(double x, double r) {
  if (x > r) return 0.0;
  return x * x / (r * r) - 2.0 * x / r + 1.0;
}

inline CollisionRmpValue evaluateCollisionRmp(double x, double xd, const CollisionRmpParams& p) {
  CollisionRmpValue v;
  const double x_pos = std::max(x, 0.0);
  v.sigma = collisionApproachGate(xd, p.vd);
  v.gate = collisionDistanceGate(x, p.r);
  v.accel = p.kp * std::exp(-x / p.lp) - p.kd * v.sigma * xd / (x_pos / p.ld + p.eps_d);
  v.metric = v.sigma * v.gate * p.mu / (x_pos / p.lm + p.eps_m);
  v.force = v.metric * v.accel;
  return v;
}

}  // namespace rmpwbc::rmp

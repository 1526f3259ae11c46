// Closed-form motion of the linear inverted pendulum x'' = omega^2 (x - p), omega = sqrt(g / h), about a fixed pivot
// p (the stance foot), per horizontal axis.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace rmpwbc::planning {

struct LipState {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // m, CoM (x, y)
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // m/s
};

inline double lipOmega(double gravity, double height) { return std::sqrt(gravity / height); }

// State after `time` seconds rolling about `pivot`:
//   x(t) - p = (x0 - p) cosh(w t) + (v0 / w) sinh(w t),   v(t) = w (x0 - p) sinh(w t) + v0 cosh(w t).
inline LipState propagateLip(const LipState& s, const Eigen::Vector2d& pivot, double omega, double time) {
  const double c = std::cosh(omega * time);
  const double sh = std::sinh(omega * time);
  const Eigen::Vector2d r = s.position - pivot;
  LipState out;
  out.position = pivot + r * c + s.velocity * (sh / omega);
  out.velocity = r * (omega * sh) + s.velocity * c;
  return out;
}

}  // namespace rmpwbc::planning

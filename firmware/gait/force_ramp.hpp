// The load factor of a foot during the contact transitions: the normal-force bounds are the full bounds times this
// factor, so they move continuously between zero (lift-off, touchdown) and full load (dual support).
#pragma once

#include <algorithm>
#include <numbers>
#include <cmath>

#include "firmware/gait/gait_types.hpp"

namespace rmpwbc::gait {

// Rising ramp r(tau) on tau in [0, 1]: r(0) = 0, r(1) = 1, monotone. Loading uses r(tau), unloading 1 - r(tau).
inline double risingRamp(double tau, RampShape shape) {
  const double t = std::clamp(tau, 0.0, 1.0);
  switch (shape) {
    case RampShape::kLinear: return t;
    case RampShape::kCosine: break;
  }
  return 0.5 * (1.0 - std::cos(std::numbers::pi * t));
}

}  // namespace rmpwbc::gait

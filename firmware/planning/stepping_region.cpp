#include "firmware/planning/stepping_region.hpp"

#include <algorithm>
#include <cmath>

namespace rmpwbc::planning {
namespace {

// Lateral interval of the swing foot's offset, written for a left swing (side = +1) and mirrored for a right one.
void lateralLimits(const SteppingRegionParameters& p, double side, double& lo, double& hi) {
  const double inner = p.type == SteppingRegionType::kConservative ? p.conservative_min_width : -p.max_crossing;
  if (side > 0.0) {
    lo = inner;
    hi = p.max_outward;
  } else {
    lo = -p.max_outward;
    hi = -inner;
  }
}

double sideOf(gait::Foot swing_foot) { return swing_foot == gait::Foot::kLeft ? 1.0 : -1.0; }

}  // namespace

RegionError validate(const SteppingRegionParameters& p) {
  for (double x : {p.min_forward, p.max_forward, p.max_outward, p.conservative_min_width, p.max_crossing,
                   p.min_foot_distance}) {
    if (!std::isfinite(x)) return RegionError::kNonFinite;
  }
  if (!(p.min_forward < p.max_forward)) return RegionError::kBadForwardLimits;
  if (p.conservative_min_width < 0.0 || !(p.conservative_min_width < p.max_outward) || p.max_crossing < 0.0) {
    return RegionError::kBadLateralLimits;
  }
  // The keep-out disc must fit inside the box laterally so that pushing a point out along y stays admissible.
  if (p.min_foot_distance < 0.0 || p.min_foot_distance > p.max_crossing || p.min_foot_distance > p.max_outward) {
    return RegionError::kBadKeepOut;
  }
  return RegionError::kNone;
}

bool clampToSteppingRegion(const SteppingRegionParameters& p, gait::Foot swing_foot, Eigen::Vector2d& offset) {
  const double side = sideOf(swing_foot);
  double lo = 0.0;
  double hi = 0.0;
  lateralLimits(p, side, lo, hi);
  const Eigen::Vector2d original = offset;
  offset.x() = std::clamp(offset.x(), p.min_forward, p.max_forward);
  offset.y() = std::clamp(offset.y(), lo, hi);
  if (p.type == SteppingRegionType::kExtended && offset.norm() < p.min_foot_distance) {
    // Leave x alone and move out of the disc laterally, keeping the side the plan asked for (own side on a tie).
    const double x = std::min(std::abs(offset.x()), p.min_foot_distance);
    const double y = std::sqrt(std::max(0.0, p.min_foot_distance * p.min_foot_distance - x * x));
    const double sign = offset.y() > 0.0 ? 1.0 : (offset.y() < 0.0 ? -1.0 : side);
    offset.y() = sign * y;
  }
  return offset != original;
}

bool inSteppingRegion(const SteppingRegionParameters& p, gait::Foot swing_foot, const Eigen::Vector2d& offset,
                      double tolerance) {
  double lo = 0.0;
  double hi = 0.0;
  lateralLimits(p, sideOf(swing_foot), lo, hi);
  if (offset.x() < p.min_forward - tolerance || offset.x() > p.max_forward + tolerance) return false;
  if (offset.y() < lo - tolerance || offset.y() > hi + tolerance) return false;
  if (p.type == SteppingRegionType::kExtended && offset.norm() < p.min_foot_distance - tolerance) return false;
  return true;
}

}  // namespace rmpwbc::planning

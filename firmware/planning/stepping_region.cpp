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

// The keep-out's fore-aft half-length at own-side offset `own`.
double keepOutHalfLength(const SteppingRegionParameters& p, double own) {
  return p.crossing_clearance - p.crossing_clearance_slope * own;
}

}  // namespace

RegionError validate(const SteppingRegionParameters& p) {
  for (double x : {p.min_forward, p.max_forward, p.max_outward, p.conservative_min_width, p.max_crossing,
                   p.side_by_side_min_width, p.crossing_clearance, p.crossing_clearance_slope}) {
    if (!std::isfinite(x)) return RegionError::kNonFinite;
  }
  if (!(p.min_forward < p.max_forward)) return RegionError::kBadForwardLimits;
  if (p.conservative_min_width < 0.0 || !(p.conservative_min_width < p.max_outward) || p.max_crossing < 0.0) {
    return RegionError::kBadLateralLimits;
  }
  // The keep-out rectangle's edges must lie inside the box, so that pushing a point across one stays admissible.
  const double widest = keepOutHalfLength(p, -p.max_crossing);
  if (p.side_by_side_min_width < 0.0 || p.side_by_side_min_width > p.max_outward || p.crossing_clearance < 0.0 ||
      p.crossing_clearance_slope < 0.0 || keepOutHalfLength(p, p.side_by_side_min_width) < 0.0 ||
      widest > p.max_forward || widest > -p.min_forward) {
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
  if (p.type == SteppingRegionType::kExtended) {
    // In the keep-out: leave it across the nearest edge, the lateral one (own side) or the slanted fore-aft one on
    // the plan's side. In (own, |x|) the fore-aft edge is the line |x| = c - k own; its unit normal (k, 1)/|(k, 1)|
    // points out of the keep-out.
    const double own = side * offset.y();  // lateral offset to the swing foot's own side
    const double lateral_move = p.side_by_side_min_width - own;
    const double k = p.crossing_clearance_slope;
    const double norm = std::sqrt(1.0 + k * k);
    const double fore_aft_move = (keepOutHalfLength(p, own) - std::abs(offset.x())) / norm;
    if (lateral_move > 0.0 && fore_aft_move > 0.0) {
      const double sign = offset.x() < 0.0 ? -1.0 : 1.0;
      if (lateral_move <= fore_aft_move) {
        offset.y() = side * p.side_by_side_min_width;
      } else if (k == 0.0) {
        offset.x() = sign * p.crossing_clearance;
      } else {
        // The foot of the perpendicular on the edge; past the edge's top (own = side_by_side_min_width) the nearest
        // point of the edge is its end.
        double own_out = own + fore_aft_move * k / norm;
        double x_out = std::abs(offset.x()) + fore_aft_move / norm;
        if (own_out > p.side_by_side_min_width) {
          own_out = p.side_by_side_min_width;
          x_out = keepOutHalfLength(p, own_out);
        }
        offset.y() = side * own_out;
        offset.x() = sign * x_out;
      }
    }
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
  const double own = sideOf(swing_foot) * offset.y();
  if (p.type == SteppingRegionType::kExtended && own < p.side_by_side_min_width - tolerance &&
      std::abs(offset.x()) < keepOutHalfLength(p, own) - tolerance) {
    return false;
  }
  return true;
}

}  // namespace rmpwbc::planning

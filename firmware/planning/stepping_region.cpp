#include "firmware/planning/stepping_region.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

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

// The point of segment [a, b] nearest to p.
Eigen::Vector2d nearestOnSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}

bool clampToSteppingRegion(const SteppingRegionParameters& p, gait::Foot swing_foot, Eigen::Vector2d& offset) {
  const double side = sideOf(swing_foot);
  double lo = 0.0;
  double hi = 0.0;
  lateralLimits(p, side, lo, hi);
  const Eigen::Vector2d original = offset;
  offset.x() = std::clamp(offset.x(), p.min_forward, p.max_forward);
  offset.y() = std::clamp(offset.y(), lo, hi);
  if (p.type != SteppingRegionType::kExtended) return offset != original;
  const double own = side * offset.y();  // lateral offset to the swing foot's own side
  if (!(own < p.side_by_side_min_width && std::abs(offset.x()) < keepOutHalfLength(p, own))) {
    // The box's nearest point is admissible, so it is the region's nearest point (the region lies in the box).
    return offset != original;
  }
  if (p.crossing_clearance_slope == 0.0) {
    // A rectangle: the box and the keep-out have parallel edges, so the nearest point leaves the keep-out across
    // its nearer edge from the box's nearest point (lateral, or fore-aft keeping the plan's side; ties lateral).
    const double lateral_move = p.side_by_side_min_width - own;
    const double fore_aft_move = p.crossing_clearance - std::abs(offset.x());
    if (lateral_move <= fore_aft_move) {
      offset.y() = side * p.side_by_side_min_width;
    } else {
      offset.x() = offset.x() < 0.0 ? -p.crossing_clearance : p.crossing_clearance;
    }
    return true;
  }
  // A trapezoid: the nearest point of the region's boundary to the planned point itself, over every edge of
  // box-minus-keep-out, in (own side, forward) coordinates. Ties keep the first edge: the keep-out's lateral edge,
  // then its forward edge (fore-aft ties go forward).
  const Eigen::Vector2d planned(side * original.y(), original.x());
  const double w0 = p.side_by_side_min_width;
  const double crossed = -p.max_crossing;
  const double top = keepOutHalfLength(p, w0);
  const double bottom = keepOutHalfLength(p, crossed);
  const std::array<std::array<Eigen::Vector2d, 2>, 8> edges{{
      {Eigen::Vector2d(w0, -top), Eigen::Vector2d(w0, top)},                         // keep-out, lateral
      {Eigen::Vector2d(w0, top), Eigen::Vector2d(crossed, bottom)},                  // keep-out, forward
      {Eigen::Vector2d(w0, -top), Eigen::Vector2d(crossed, -bottom)},                // keep-out, backward
      {Eigen::Vector2d(crossed, bottom), Eigen::Vector2d(crossed, p.max_forward)},   // box, crossing limit
      {Eigen::Vector2d(crossed, -bottom), Eigen::Vector2d(crossed, p.min_forward)},
      {Eigen::Vector2d(crossed, p.max_forward), Eigen::Vector2d(p.max_outward, p.max_forward)},  // box, x limits
      {Eigen::Vector2d(crossed, p.min_forward), Eigen::Vector2d(p.max_outward, p.min_forward)},
      {Eigen::Vector2d(p.max_outward, p.min_forward), Eigen::Vector2d(p.max_outward, p.max_forward)},
  }};
  Eigen::Vector2d best = edges[0][0];
  double best_distance = std::numeric_limits<double>::infinity();
  for (const auto& e : edges) {
    const Eigen::Vector2d q = nearestOnSegment(planned, e[0], e[1]);
    const double d = (q - planned).squaredNorm();
    if (d < best_distance) {
      best_distance = d;
      best = q;
    }
  }
  offset = Eigen::Vector2d(best.y(), side * best.x());
  return true;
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

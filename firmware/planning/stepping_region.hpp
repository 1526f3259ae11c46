// Where the swing foot may land, relative to the stance foot in the heading frame (x forward, y left).
//
// Conservative region (the paper's baseline, after Kim et al.): a left swing lands only to the left of the stance
// foot by at least `conservative_min_width`, a right swing only to the right; the legs never cross.
// Extended region (the paper's proposal): the whole kinematically reachable box, leg crossing allowed up to
// `max_crossing`, minus a keep-out around the stance foot where the stance itself would put the legs into each
// other, however well the swing avoided the stance leg on the way: a footstep whose lateral offset to its own side
// o is below `side_by_side_min_width` (feet too close side by side, or crossed) must land at least
//     crossing_clearance - crossing_clearance_slope * o
// ahead of or behind the stance foot. The deeper the crossing, the further apart fore-aft the feet must be: the
// shanks converge toward the knees, so at a crossed stance they meet above the feet, closer fore-aft than the feet
// are. The keep-out is a trapezoid (a rectangle for slope 0), its edges derived from the legs' capsules
// (test/control/crossing_geometry_probe, sim_host/README.md).
// Both are clamps: a planned footstep outside the region is moved to the nearest admissible point (the Euclidean
// projection: along each axis into the box, and out of the keep-out across its nearest edge; fore-aft ties go
// forward).
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "firmware/gait/gait_types.hpp"

namespace rmpwbc::planning {

enum class SteppingRegionType : std::uint8_t { kConservative, kExtended };

struct SteppingRegionParameters {
  SteppingRegionType type = SteppingRegionType::kConservative;
  double min_forward = -0.26;            // m, x offset limits (data sheet step limit +-0.26 m)
  double max_forward = 0.26;             // m
  double max_outward = 0.45;             // m, largest lateral offset to the swing foot's own side
  double conservative_min_width = 0.10;  // m, conservative: smallest lateral offset to the own side
  double max_crossing = 0.12;            // m, extended: largest lateral offset to the other side (leg crossing)
  double side_by_side_min_width = 0.08;  // m, extended: keep-out's lateral edge (own side)
  double crossing_clearance = 0.08;      // m, extended: keep-out's fore-aft half-length at own-side offset 0
  double crossing_clearance_slope = 0.0; // (-), extended: half-length added per m of crossing (removed per m of
                                         // own-side offset)
};

enum class RegionError : std::uint8_t { kNone, kNonFinite, kBadForwardLimits, kBadLateralLimits, kBadKeepOut };

constexpr const char* toString(RegionError error) {
  switch (error) {
    case RegionError::kNone: return "ok";
    case RegionError::kNonFinite: return "a stepping-region parameter is NaN or infinite";
    case RegionError::kBadForwardLimits: return "need min_forward < max_forward";
    case RegionError::kBadLateralLimits:
      return "need 0 <= conservative_min_width < max_outward and max_crossing >= 0";
    case RegionError::kBadKeepOut:
      return "need 0 <= side_by_side_min_width <= max_outward, crossing_clearance_slope >= 0, the keep-out's "
             "half-length crossing_clearance - slope * side_by_side_min_width >= 0 and, at max_crossing, "
             "crossing_clearance + slope * max_crossing <= min(-min_forward, max_forward)";
  }
  return "unknown";
}

[[nodiscard]] RegionError validate(const SteppingRegionParameters& p);

// Clamps `offset` (footstep minus stance foot, heading frame) into the region of `swing_foot`. Returns true when
// the offset had to be moved.
bool clampToSteppingRegion(const SteppingRegionParameters& p, gait::Foot swing_foot, Eigen::Vector2d& offset);

// True when `offset` lies in the region (with a small tolerance), for tests and monitors.
[[nodiscard]] bool inSteppingRegion(const SteppingRegionParameters& p, gait::Foot swing_foot,
                                    const Eigen::Vector2d& offset, double tolerance = 1e-9);

}  // namespace rmpwbc::planning

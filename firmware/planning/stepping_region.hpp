// Where the swing foot may land, relative to the stance foot in the heading frame (x forward, y left).
//
// Conservative region (the paper's baseline, after Kim et al.): a left swing lands only to the left of the stance
// foot by at least `conservative_min_width`, a right swing only to the right; the legs never cross.
// Extended region (the paper's proposal): the whole kinematically reachable box, leg crossing allowed up to
// `max_crossing`, minus a keep-out rectangle around the stance foot: a footstep whose lateral offset to its own
// side is below `side_by_side_min_width` (feet too close side by side, or crossed) must land at least
// `crossing_clearance` ahead of or behind the stance foot. Pat's shanks are near-parallel in the sagittal plane,
// so the fore-aft offset of the feet is about the shanks' clearance where they cross: a crossed stance with the
// feet level in x would put one shank through the other, however well the swing avoided it on the way.
// Both are clamps: a planned footstep outside the region is moved to the nearest admissible point along each axis,
// and out of the keep-out rectangle across its nearer edge (fore-aft ties go forward).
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
  double side_by_side_min_width = 0.08;  // m, extended: keep-out rectangle's lateral edge (own side)
  double crossing_clearance = 0.08;      // m, extended: keep-out rectangle's fore-aft half-length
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
      return "need 0 <= side_by_side_min_width <= max_outward and 0 <= crossing_clearance <= min(-min_forward, "
             "max_forward)";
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

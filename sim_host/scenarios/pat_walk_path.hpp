// The path of a walking run seen from above (pat-sim walk --out: walk_path.svg): the base's xy path with a heading
// tick every second, the footholds (left green, right red, a crossing step ringed) and the course's command
// changes, on equal axes (a metre is a metre both ways).
#pragma once

#include <string>
#include <vector>

#include "sim_host/scenarios/walk_profile.hpp"

namespace rmpwbc::sim {

struct PathSample {
  double time = 0.0;     // s
  double x = 0.0, y = 0.0;  // m, base (world)
  double yaw = 0.0;      // rad
};

struct PathFoothold {
  int foot = 0;          // 0 left, 1 right
  double time = 0.0;     // s
  double x = 0.0, y = 0.0;  // m, where the foot landed (world)
  bool crossed = false;
};

// The SVG text. `samples` in time order; `profile` may be empty (no command labels).
std::string renderWalkPathSvg(const std::string& title, const std::vector<PathSample>& samples,
                              const std::vector<PathFoothold>& footholds, const WalkProfile& profile);
// Throws std::runtime_error when the file cannot be written.
void writeWalkPathSvg(const std::string& title, const std::vector<PathSample>& samples,
                      const std::vector<PathFoothold>& footholds, const WalkProfile& profile,
                      const std::string& path);

}  // namespace rmpwbc::sim

// The scaling measurement's files: scaling.csv (per method and pair count: wall-clock tick mean / p99 / max, the
// CBF QP's rows, active rows and iterations, the RMP's live leaves, and the callgrind instructions per tick when
// given) and scaling.svg (the figure).
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "sim_host/experiments/self_collision/mc_collision_scaling.hpp"

namespace rmpwbc::sim::mc {

// (method, pairs) -> instructions per tick, from scripts/collision-scaling-instructions.sh's CSV
// (method,pairs,ticks,instructions,instructions_per_tick). Throws std::runtime_error on a malformed file.
using InstructionCounts = std::map<std::pair<std::string, int>, double>;
InstructionCounts readInstructionCounts(const std::string& path);

void writeScalingCsv(const std::string& path, const std::vector<ScalingPoint>& points, const InstructionCounts& ic);
void writeScalingSvg(const std::string& path, const std::vector<ScalingPoint>& points, const InstructionCounts& ic,
                     const ScalingTrajectory& traj);

}  // namespace rmpwbc::sim::mc

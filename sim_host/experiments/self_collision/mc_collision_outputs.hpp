// Files and console output of Mini Cheetah's self-collision experiment: the sweep's CSV, JSON and table, the
// paper's Fig. 6 (collision instances and mean tracking error vs gain per method), Fig. 5-style top views with
// the collision points, the manoeuvre's plot, and a single trial's time series.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "sim_host/experiments/self_collision/mc_collision_scenario.hpp"
#include "sim_host/experiments/self_collision/mc_collision_sweep.hpp"

namespace rmpwbc::sim::mc {

// The definitions written into every output (and docs/experiments/self-collision.md).
extern const char* const kCollisionInstanceDefinition;
extern const char* const kTrackingErrorDefinition;

// Trial results in collisionSweepTrials() order. Each writer throws std::runtime_error if it cannot write.
void writeSweepCsv(const std::string& path, const std::vector<TrialResult>& results);
void writeSweepJson(const std::string& path, const CollisionSweep& sweep, const std::vector<TrialResult>& results,
                    double wall_seconds, int threads);
void writeFig6Svg(const std::string& path, const CollisionSweep& sweep, const std::vector<TrialResult>& results);
// One top-view panel per trial (the trials must have been recorded): desired paths, the actual paths of the
// last cycle, every collision point.
void writeTopViewSvg(const std::string& path, const std::vector<const TrialResult*>& trials, const Manoeuvre& m);
// The desired foot coordinates over two cycles and the top view of the paths (the manoeuvre's documentation).
void writeManoeuvreSvg(const std::string& path, const Manoeuvre& m);
void printSweepTable(std::FILE* out, const CollisionSweep& sweep, const std::vector<TrialResult>& results);
// Per control tick: time, desired and actual foot positions (upright body frame), minimum clearance.
void writeTrialCsv(const std::string& path, const TrialResult& result);
std::string trialSummary(const TrialResult& r);

}  // namespace rmpwbc::sim::mc

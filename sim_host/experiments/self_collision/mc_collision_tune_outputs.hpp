// Files and console output of the tuned comparison (mc-sim collision-tune): every candidate's training score,
// every held-out run, the held-out table (per variant: chosen setting, collision time, instances, depth,
// tracking error, with the spread over seeds), the Pareto fronts, Fig. 6 redrawn from held-out runs.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "sim_host/experiments/self_collision/mc_collision_tuning.hpp"

namespace rmpwbc::sim::mc {

// Mean, sample standard deviation, min and max of one metric over a row's seeds.
struct Spread {
  double mean = 0.0, sd = 0.0, min = 0.0, max = 0.0;
};
Spread spreadOf(const std::vector<TrialResult>& runs, double (*metric)(const TrialResult&));

// Each writer throws std::runtime_error if it cannot write.
void writeTuneCandidatesCsv(const std::string& path, const TuneReport& rep);
void writeHeldOutRunsCsv(const std::string& path, const TuneReport& rep);
void writeTunedTableMarkdown(const std::string& path, const TuneReport& rep, const std::string& command);
void writeTunedJson(const std::string& path, const TuneReport& rep, const std::string& command);
void writeParetoSvg(const std::string& path, const TuneReport& rep);
void writeFig6HeldOutSvg(const std::string& path, const TuneReport& rep);
void printTunedTable(std::FILE* out, const TuneReport& rep);

}  // namespace rmpwbc::sim::mc

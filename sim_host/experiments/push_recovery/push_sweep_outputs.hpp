// What a push-recovery sweep (push_sweep.hpp) leaves behind: the per-trial table (sweep.csv), parameters and
// summary (sweep.json), success rate against push force per instant and strategy (sweep.svg, the paper's Fig. 4(c)
// reduced to force), the configuration the trials ran with (sweep.cfg), and the paper's Table I as text.
#pragma once

#include <string>
#include <vector>

#include "sim_host/experiments/push_recovery/push_sweep.hpp"

namespace rmpwbc::sim {

// How the sweep was run; reported, but not part of the (thread-count independent) results.
struct PushSweepRunInfo {
  int threads = 1;
  double wall_time = 0.0;  // s
};

// One row of sweep.csv (no newline) and its header: the outcome of one trial, exactly as the file holds it.
const char* pushSweepCsvHeader();
std::string pushSweepCsvRow(const PushTrialResult& result);

// Each throws std::runtime_error naming the path when it cannot write.
void writePushSweepCsv(const std::vector<PushTrialResult>& results, const std::string& path);
void writePushSweepJson(const PushSweepPlan& plan, const PushSweepSummary& summary, const PushSweepRunInfo& info,
                        const std::string& path);
void writePushSweepSvg(const PushSweepPlan& plan, const PushSweepSummary& summary, const std::string& path);
// Creates `folder` and writes sweep.csv, sweep.json, sweep.svg, sweep.cfg (the configuration used),
// sweep_polar_<instant>.svg (Fig. 4(c)), sweep_vs_paper.md (Table I beside the paper's, matched difficulty) and,
// when the sweep runs baseline, proposed and no-avoidance, sweep_fig4b.md (the Fig. 4(b) case per push).
void writePushSweepOutputs(const PushSweepPlan& plan, const std::vector<PushTrialResult>& results,
                           const PushSweepSummary& summary, const PushSweepRunInfo& info, const std::string& folder);

// The paper's Table I (eta_b|p, eta_p|b, success rate per strategy, improvement; one row per instant and one for
// all), followed by the success rate per force over all instants.
std::string formatPushSweepTable(const PushSweepPlan& plan, const PushSweepSummary& summary);

}  // namespace rmpwbc::sim

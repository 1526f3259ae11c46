// pat-sim's sweep commands beyond the grid options: how a planned sweep is run (branched from saved lead-ins in
// worker processes, the default; or every trial from the start on threads, --no-branch), in shards (--shard i/N),
// resumed (automatically, from <out>/trials.csv), and merged (pat-sim sweep-merge). Kept out of main.cpp
// so that the command-line front end only forwards to these functions.
#pragma once

#include <functional>
#include <string>

#include "sim_host/experiments/push_recovery/push_sweep.hpp"
#include "sim_host/experiments/push_recovery/push_sweep_branching.hpp"

namespace rmpwbc::sim {

struct PushSweepRunOptions {
  PushSweepShard shard;
  bool branch = true;  // --no-branch: re-simulate every lead-in (the reference the branched run must equal)
};

// Usage lines of the flags below, for --help.
const char* pushSweepRunUsage();

// If `flag` is --shard or --no-branch, applies it (taking the value from `value()`) and returns true. Throws
// std::invalid_argument on a bad value.
bool parsePushSweepRunFlag(const std::string& flag, const std::function<std::string()>& value,
                           PushSweepRunOptions& options);

// Runs the planned sweep on `jobs` workers into `out`, prints progress (stderr, with ETA) and, for a complete
// sweep (one shard, or the last missing trials of it), Table I and the outputs. Returns the exit code: 0 when
// the sweep ran, 2 on an error (printed).
int executePushSweep(const PushSweepPlan& plan, const PushSweepRunOptions& options, int jobs, const std::string& out);

// pat-sim sweep-merge --out <folder> <shard folder>...: merges the shards of one sweep and writes its outputs.
int runPushSweepMerge(int argc, char** argv);

}  // namespace rmpwbc::sim

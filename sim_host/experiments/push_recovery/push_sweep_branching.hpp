// The push sweep at the paper's size: every trial of one lead-in branched from a saved state, resumable, in shards.
//
// Branching. The trials that share strategy, instant and seed share everything up to the push: the same
// configuration, seed and noise streams, the same ticks. A worker process runs that lead-in once; at the control
// tick before the push starts it saves the whole run by fork() (controller, ODE world, emulated motors and CAN
// bus, sensor noise generators, detectors: the child is a bit-exact copy of the process), adds the trial's push in
// the child and lets the child finish the trial. A trial's CSV row is therefore exactly the row of the unbranched
// run (`runPushTrial`), which test_push_sweep_branching checks. Workers take whole groups; once every group has
// started, an idle worker joins the group with the most trials left (push_sweep_work_queue.hpp), so that both
// cores stay busy to the end. fork() rather than a snapshot of each object
// because the ODE world cannot be copied, and re-setting its bodies re-normalises quaternions (not bit-exact).
//
// Resume. Each finished trial is appended to <folder>/trials.csv (one line per trial, written in one call, so a
// killed sweep leaves whole lines, and at most a torn last line, which is dropped). Running the same command
// again skips the trials found there; a folder holding another sweep (other parameters, configuration or shard)
// is refused.
//
// Shards. `--shard i/N` runs the lead-in groups g with g % N == i (whole groups, so branching still pays);
// `mergePushSweepShards` checks that N folders hold the same sweep and every trial exactly once, and rebuilds the
// one-machine result (the same sweep.csv, byte for byte).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sim_host/experiments/push_recovery/push_sweep.hpp"

namespace rmpwbc::sim {

struct PushSweepShard {
  int index = 0;  // 0 .. count-1
  int count = 1;
};
// "i/N" with 0 <= i < N <= 100000; throws std::invalid_argument naming `flag`.
PushSweepShard parsePushSweepShard(const std::string& flag, const std::string& text);

// Plan indices of the trials that share one lead-in (strategy, instant, seed), in plan order; groups ordered by
// their first trial.
std::vector<std::vector<std::size_t>> pushTrialGroups(const PushSweepPlan& plan);
// The groups of one shard: group g belongs to shard g % count.
std::vector<std::vector<std::size_t>> shardTrialGroups(const PushSweepPlan& plan, const PushSweepShard& shard);

// The control tick after which a push starting at `push_time` is added: the last tick whose end is not later
// than the push start (pushes act on physics steps, so adding it there changes nothing before it).
std::int64_t branchTick(double push_time, double control_period);

// Everything that decides the results (sweep parameters and configuration text, not the path or thread count), as
// canonical text, and a 64-bit FNV-1a fingerprint of it.
std::string describePushSweep(const PushSweepPlan& plan);
std::string pushSweepFingerprint(const PushSweepPlan& plan);

struct BranchedSweepOptions {
  int jobs = 1;              // worker processes (each runs one lead-in group at a time)
  PushSweepShard shard;
  std::string folder;        // trials.csv, sweep-plan.txt and sweep.cfg go here
};

struct BranchedSweepRun {
  std::vector<std::optional<PushTrialResult>> results;  // indexed like plan.trials; set for this shard's trials
  std::size_t shard_trials = 0;  // trials of this shard
  std::size_t resumed = 0;       // of which found in trials.csv from an earlier run
  [[nodiscard]] bool complete() const;
};

// Called in the parent process after each trial finishes (done counts this run's trials only).
using BranchedSweepProgress = std::function<void(std::size_t done, std::size_t to_do)>;

// Runs (or continues) this shard of the sweep. Throws std::runtime_error when the folder holds another sweep, a
// file cannot be written, or a trial process fails (its trial named); the trials finished so far stay in
// trials.csv. Throws std::invalid_argument for jobs < 1 or a bad shard.
BranchedSweepRun runBranchedPushSweep(const PushSweepPlan& plan, const BranchedSweepOptions& options,
                                      const BranchedSweepProgress& progress = {});

// Reads trials.csv of a folder written by runBranchedPushSweep into `run` (results of `plan`'s trials). Throws
// std::runtime_error if it belongs to another sweep or holds a row that does not match the plan.
void readPushSweepTrials(const PushSweepPlan& plan, const PushSweepShard& shard, const std::string& folder,
                         BranchedSweepRun& run);

// Rebuilds the plan from a shard folder (sweep-plan.txt and sweep.cfg), and merges the folders of all N shards
// into the plan's results in plan order. Throws std::runtime_error naming the folder and the problem (another
// sweep, a shard missing or given twice, a trial missing).
PushSweepPlan readPushSweepPlan(const std::string& folder, PushSweepShard* shard = nullptr);
std::vector<PushTrialResult> mergePushSweepShards(const std::vector<std::string>& folders, PushSweepPlan& plan);

}  // namespace rmpwbc::sim

// pat-sim sweep: the paper's push-recovery experiment (Table I, Fig. 4(c)).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "firmware/config/config_file.hpp"
#include "sim_host/experiments/push_recovery/push_sweep.hpp"
#include "sim_host/experiments/push_recovery/push_sweep_runner.hpp"
#include "sim_host/experiments/push_recovery/push_sweep_outputs.hpp"
#include "sim_host/cli/pat_sim/commands.hpp"
#include "sim_host/support/progress_line.hpp"

namespace rmpwbc::sim::cli {
namespace {

struct SweepCommandOptions {
  PushSweep sweep;
  std::string forces, directions, instants, strategies;
  long long seeds = 1;
  long long first_seed = 1;
  std::vector<std::string> set;  // --set key=value
  long long threads = std::min(1024u, std::max(1u, std::thread::hardware_concurrency()));
  std::string out = "out/sweep";
  std::string shard;       // --shard i/N
  bool no_branch = false;  // --no-branch
};

int runSweep(SweepCommandOptions& options) {
  PushSweep& sweep = options.sweep;
  try {
    if (!options.forces.empty()) sweep.forces = parseValueRange("--forces", options.forces);
    if (!options.directions.empty()) sweep.directions_deg = parseValueRange("--directions", options.directions);
    if (!options.instants.empty()) sweep.instants = parsePushInstants("--instants", options.instants);
    if (!options.strategies.empty()) sweep.strategies = parsePushStrategies("--strategies", options.strategies);
    for (const std::string& s : options.set) sweep.overrides.push_back(rmpwbc::config::parseValueOverride(s));
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  } catch (const rmpwbc::config::ConfigError& e) {
    throw UsageError(e.what());
  }
  sweep.seeds = static_cast<int>(options.seeds);
  sweep.first_seed = static_cast<std::uint64_t>(options.first_seed);
  const int threads = static_cast<int>(options.threads);
  PushSweepPlan plan;
  try {
    plan = planPushSweep(sweep);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  } catch (const rmpwbc::config::ConfigError& e) {
    if (sweep.overrides.empty()) throw;
    throw UsageError(e.what());
  }
  prepareOutputFolder(options.out);  // before the sweep has run, not after

  std::printf("sweep: %zu trials = %zu forces x %zu directions x %zu instants x %zu strategies x %d seed%s%s, on %d "
              "thread%s\n",
              plan.trials.size(), sweep.forces.size(), sweep.directions_deg.size(), sweep.instants.size(),
              sweep.strategies.size(), sweep.seeds, sweep.seeds == 1 ? "" : "s",
              sweep.first_seed == 1 ? ""
                                    : (" from " + std::to_string(sweep.first_seed) + " to " +
                                       std::to_string(sweep.first_seed + static_cast<std::uint64_t>(sweep.seeds) - 1))
                                          .c_str(),
              threads, threads == 1 ? "" : "s");
  if (sweep.walk_vx != 0.0) {
    std::printf("  walking forward at %.3f m/s from the start (commanded with the step command)\n", sweep.walk_vx);
  }
  std::printf("  push %.3f s, failure within %.1f s after it; instants (gait period %.3f s):", sweep.push_duration,
              sweep.evaluation_window, plan.gait.period);
  for (PushInstant instant : sweep.instants) {
    std::printf(" %s %.3f s", toString(instant), plan.instant_times[static_cast<std::size_t>(instant)]);
  }
  std::printf("\n");
  std::fflush(stdout);
  PushSweepRunOptions run;
  try {
    if (!options.shard.empty()) parsePushSweepRunFlag("--shard", [&] { return options.shard; }, run);
    if (options.no_branch) parsePushSweepRunFlag("--no-branch", [] { return std::string(); }, run);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  return executePushSweep(plan, run, threads, options.out);
}

}  // namespace

Command addSweepCommand(CLI::App& root) {
  CLI::App* app = root.add_subcommand(
      "sweep", "the paper's push-recovery experiment (Table I, Fig. 4(c)): one push run per force, direction, instant, "
               "strategy and seed; writes sweep.csv, .json, .svg, .cfg, prints Table I. Every push lasts 0.02 s; a "
               "trial fails when the base drops below 0.25 m, the legs collide or the safety supervisor stops within "
               "3 s after the push. Exit code 0 when the sweep ran (failed trials are data), 2 on bad input");
  auto o = std::make_shared<SweepCommandOptions>();
  app->add_option("--forces", o->forces, "push forces in N, a:b:step or one value (default 10:100:10)")
      ->type_name("RANGE");
  app->add_option("--directions", o->directions, "push directions in deg, 0 = forward, 90 = left (default 0:315:45)")
      ->type_name("RANGE");
  app->add_option("--instants", o->instants,
                  "of T1,T2,T3,T4 in the first gait cycle after 2 s: T1/T3 middle of the double stance before the "
                  "right/left swing, T2/T4 middle of the right/left swing (default all four)")
      ->type_name("LIST");
  app->add_option("--strategies", o->strategies, "of baseline,proposed,no-avoidance (default baseline,proposed)")
      ->type_name("LIST");
  addInteger(*app, "--seeds", o->seeds,
             "n seeds per push, from --first-seed (default 1); seed k is pat-sim push --seed k", 1, 100000);
  app->add_option("--set", o->set,
                  "replace a value of the configuration file, e.g. --set collision.kd=80 (repeatable; the sweep's "
                  "sweep.cfg has it): tuning runs")
      ->type_name("KEY=VALUE");
  addInteger(*app, "--first-seed", o->first_seed,
             "the first seed (default 1): tune on one range of seeds, report on another", 1, 1000000000);
  addInteger(*app, "--threads", o->threads, "worker processes (threads with --no-branch; default: the hardware's thread count)", 1, 1024);
  app->add_option("--out", o->out, "where sweep.csv, sweep.json, sweep.svg go (default out/sweep)")
      ->type_name("FOLDER");
  app->add_option("--config", o->sweep.config_path,
                  "controller configuration (default: the source tree's sim_host/config/pat.cfg)")
      ->type_name("FILE");
  app->add_flag("--true-state", o->sweep.true_state, "feed the controller the simulator's true state");
  addReal(*app, "--walk-vx", o->sweep.walk_vx,
          "walking pushes: walk forward at this velocity in m/s (pat-sim walk --vx, from the start, clamped to the "
          "configuration's [walk] limits) through the lead-in, the push and the window; the instants are the same "
          "phases of the gait (default 0: stepping in place, the paper's protocol)",
          -10.0, 10.0);
  app->add_option("--shard", o->shard, "run one N-th of the lead-in groups: shard i of N, i = 0..N-1 (groups g with g % N == i); merge the shards "
                 "with pat-sim sweep-merge")
      ->type_name("i/N");
  app->add_flag("--no-branch", o->no_branch,
                "simulate every trial from the start on threads instead of branching from saved lead-ins");
  return {app, [o] { return runSweep(*o); }};
}

Command addSweepMergeCommand(CLI::App& root) {
  return addForwardingCommand(root, "sweep-merge",
                              "merge the shards of one sweep: pat-sim sweep-merge --out <folder> <shard folder>... "
                              "(options: pat-sim sweep-merge --help)",
                              runPushSweepMerge);
}

}  // namespace rmpwbc::sim::cli

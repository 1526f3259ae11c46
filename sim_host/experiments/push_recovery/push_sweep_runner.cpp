#include "sim_host/experiments/push_recovery/push_sweep_runner.hpp"

#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "sim_host/experiments/push_recovery/push_sweep_figures.hpp"
#include "sim_host/experiments/push_recovery/push_sweep_outputs.hpp"
#include "sim_host/support/progress_line.hpp"

namespace rmpwbc::sim {
namespace {

void printTableAndOutputs(const PushSweepPlan& plan, const std::vector<PushTrialResult>& results,
                          const PushSweepRunInfo& info, const std::string& out) {
  const PushSweepSummary summary = summarizePushSweep(plan, results);
  writePushSweepOutputs(plan, results, summary, info, out);
  std::printf("\n%s\n", formatPushSweepTable(plan, summary).c_str());
  std::printf("%s\n", formatMatchedDifficulty(matchedDifficulty(plan, results)).c_str());
}

}  // namespace

const char* pushSweepRunUsage() {
  return "  --shard <i/N>         run only lead-in groups g with g % N == i into --out (a cluster array task);\n"
         "                        merge the N folders with pat-sim sweep-merge\n"
         "  --no-branch           simulate every trial from the start on threads (default: branch the trials of\n"
         "                        each strategy, instant and seed from one saved lead-in, in --threads processes)\n"
         "  a branched sweep appends each finished trial to <out>/trials.csv; the same command continues a killed\n"
         "  sweep from there\n"
         "pat-sim sweep-merge --out <folder> <shard folder>...: merge the shards of one sweep, write its outputs\n";
}

bool parsePushSweepRunFlag(const std::string& flag, const std::function<std::string()>& value,
                           PushSweepRunOptions& options) {
  if (flag == "--shard") {
    options.shard = parsePushSweepShard(flag, value());
    return true;
  }
  if (flag == "--no-branch") {
    options.branch = false;
    return true;
  }
  return false;
}

int executePushSweep(const PushSweepPlan& plan, const PushSweepRunOptions& options, int jobs, const std::string& out) {
  try {
    if (!options.branch && options.shard.count > 1) throw std::invalid_argument("--shard needs branching");
    const auto start = std::chrono::steady_clock::now();
    auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    if (!options.branch) {
      ProgressLine progress(stderr, "sweep");
      const std::vector<PushTrialResult> results =
          runPushSweep(plan, jobs, [&](std::size_t done, std::size_t total) { progress.update(done, total); });
      printTableAndOutputs(plan, results, PushSweepRunInfo{jobs, wall()}, out);
      std::printf("%zu trials in %s wall on %d thread%s; wrote %s/sweep.{csv,json,svg,cfg}\n", results.size(),
                  ProgressLine::formatDuration(wall()).c_str(), jobs, jobs == 1 ? "" : "s", out.c_str());
      return 0;
    }
    BranchedSweepOptions bo;
    bo.jobs = jobs;
    bo.shard = options.shard;
    bo.folder = out;
    ProgressLine progress(stderr, options.shard.count > 1 ? "shard " + std::to_string(options.shard.index) + "/" +
                                                                std::to_string(options.shard.count)
                                                          : std::string("sweep"));
    const BranchedSweepRun run =
        runBranchedPushSweep(plan, bo, [&](std::size_t done, std::size_t total) { progress.update(done, total); });
    const double seconds = wall();
    if (run.resumed > 0) {
      std::printf("resumed: %zu of %zu trials were already in %s/trials.csv\n", run.resumed, run.shard_trials,
                  out.c_str());
    }
    if (options.shard.count > 1) {
      std::printf("shard %d/%d: %zu trials (%zu run now) in %s wall on %d process%s; wrote %s/trials.csv\n",
                  options.shard.index, options.shard.count, run.shard_trials, run.shard_trials - run.resumed,
                  ProgressLine::formatDuration(seconds).c_str(), jobs, jobs == 1 ? "" : "es", out.c_str());
      return 0;
    }
    std::vector<PushTrialResult> results;
    results.reserve(run.results.size());
    for (const auto& r : run.results) results.push_back(*r);
    printTableAndOutputs(plan, results, PushSweepRunInfo{jobs, seconds}, out);
    std::printf("%zu trials (%zu run now) in %s wall on %d process%s, branched; wrote %s/sweep.{csv,json,svg,cfg}\n",
                results.size(), run.shard_trials - run.resumed, ProgressLine::formatDuration(seconds).c_str(), jobs,
                jobs == 1 ? "" : "es", out.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\npat-sim: %s\n", e.what());
    return 2;
  }
}

int runPushSweepMerge(int argc, char** argv) {
  std::string out;
  std::vector<std::string> folders;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out") {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "pat-sim: --out needs a folder\n");
        return 2;
      }
      out = argv[++i];
    } else if (a == "--help" || a == "-h") {
      std::fputs("usage: pat-sim sweep-merge --out <folder> <shard folder>...\n", stdout);
      return 0;
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "pat-sim: sweep-merge: unknown flag '%s'\n", a.c_str());
      return 2;
    } else {
      folders.push_back(a);
    }
  }
  if (out.empty() || folders.empty()) {
    std::fprintf(stderr, "pat-sim: usage: pat-sim sweep-merge --out <folder> <shard folder>...\n");
    return 2;
  }
  try {
    PushSweepPlan plan;
    const std::vector<PushTrialResult> results = mergePushSweepShards(folders, plan);
    std::filesystem::create_directories(out);
    printTableAndOutputs(plan, results, PushSweepRunInfo{0, 0.0}, out);
    std::printf("merged %zu shards, %zu trials; wrote %s/sweep.{csv,json,svg,cfg}\n", folders.size(), results.size(),
                out.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pat-sim: %s\n", e.what());
    return 2;
  }
}

}  // namespace rmpwbc::sim

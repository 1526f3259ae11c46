// mc-sim: Mini Cheetah's high-speed self-collision experiment (sim_host/experiments/self_collision/).
//   mc-sim collision-sweep [options]   the paper's Fig. 6 sweep (none once; APF, CBF, RMP at every alpha)
//   mc-sim collision [options]         one trial, with its time series and top view
//   mc-sim collision-tune [options]    the tuned comparison: search on training seeds, held-out evaluation
//   mc-sim collision-scaling [options] the scaling replay (wall clock; instruction counts from callgrind's CSV)
//   mc-sim print-config                the experiment's configuration file with the default values
// Every method parameter is settable per run: --config FILE (a complete experiment file, strict) and then
// --<key> VALUE for any key (e.g. --rmp.kd 60, --cbf.slack true; `mc-sim --help` lists them).
// Exit code 0 when the runs ran (collisions are data), 2 on bad input or a failed run.
#include <chrono>
#include <cmath>
#include <memory>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "firmware/config/strict_number.hpp"
#include "sim_host/experiments/self_collision/mc_collision_config_file.hpp"
#include "sim_host/experiments/self_collision/mc_collision_outputs.hpp"
#include "sim_host/experiments/self_collision/mc_collision_scaling_outputs.hpp"
#include "sim_host/experiments/self_collision/mc_collision_sweep.hpp"
#include "sim_host/experiments/self_collision/mc_collision_tune_outputs.hpp"
#include "sim_host/experiments/self_collision/mc_collision_tuning.hpp"
#include "sim_host/support/progress_line.hpp"

namespace {

using namespace rmpwbc::sim::mc;

void usage(std::FILE* out) {
  std::fprintf(out,
               "usage: mc-sim collision-sweep [--alphas a,b,...] [--methods apf,cbf,rmp] [--duration s] [--seed n]\n"
               "                              [--threads n] [--top-view-alpha a] [--out dir] [parameters]\n"
               "       mc-sim collision [--method none|apf|cbf|rmp] [--alpha a] [--duration s] [--seed n] [--out dir]\n"
               "                        [parameters]\n"
               "       mc-sim collision-tune [--training-seeds k] [--held-out-seeds n] [--samples n]\n"
               "                             [--refine-samples n] [--search-seed s] [--tune-duration s]\n"
               "                             [--eval-duration s] [--ablation-duration s] [--fig6-duration s]\n"
               "                             [--threads n] [--out dir] [parameters]\n"
               "       mc-sim collision-scaling [--instructions scaling_instructions.csv] [--out dir]\n"
               "       mc-sim print-config\n"
               "parameters: --config FILE (complete, strict; see mc-sim print-config), then --<key> VALUE:\n");
  for (const ParamKey& k : methodParamKeys()) {
    std::string range;
    if (k.kind == ParamKey::Kind::kReal || k.kind == ParamKey::Kind::kRealOrOff) {
      char b[64];
      std::snprintf(b, sizeof b, " [%g, %g]%s", k.min, k.max, k.kind == ParamKey::Kind::kRealOrOff ? " or off" : "");
      range = b;
    }
    std::fprintf(out, "  --%-24s %s%s: %s\n", k.key, k.unit, range.c_str(), k.meaning);
  }
  std::fprintf(out,
               "Mini Cheetah welded upside down tracks a crossing foot manoeuvre (0.05 s cycles). collision-sweep and\n"
               "collision: CBF a1 = a2 = alpha, APF and RMP Kp = 2 alpha (the paper's coupling; --alpha overrides\n"
               "cbf.alpha, apf.kp, rmp.kp). Defaults: alphas 2,5,10,20,50,100,200,500,1000,2000, duration 5 s, seed 1,\n"
               "threads = cores, top-view alpha 200, out out/collision-sweep (collision: out/collision, collision-tune:\n"
               "out/collision-tune). collision-tune: 3 training seeds (1..3, 1 s each), 10 held-out seeds\n"
               "(1000001.., 5 s each), 96 + 48 RMP draws per metric, search seed 1.\n");
}

double parseNumber(const std::string& flag, const std::string& text) {
  std::string why;
  const std::optional<double> v = rmpwbc::config::parseStrictDouble(text, why);
  if (!v) throw std::invalid_argument(flag + ": " + why);
  return *v;
}

int parseInteger(const std::string& flag, const std::string& text, int lo, int hi) {
  const double v = parseNumber(flag, text);
  if (v != std::floor(v) || v < lo || v > hi)
    throw std::invalid_argument(flag + ": an integer in " + std::to_string(lo) + ".." + std::to_string(hi));
  return static_cast<int>(v);
}

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t comma = s.find(',', start);
    out.push_back(s.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

CollisionMethod parseMethod(const std::string& text) {
  CollisionMethod m{};
  if (!rmpwbc::collision::parseCollisionMethod(text, m))
    throw std::invalid_argument("method: '" + text + "' is not one of none, apf, cbf, rmp");
  return m;
}

struct Options {
  CollisionSweep sweep;
  TuneSpec tune;
  CollisionMethod method = CollisionMethod::kRmp;
  double alpha = 200.0;
  bool alpha_given = false;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::string out;
  std::string command_line;
  std::string instructions;  // collision-scaling: callgrind's counts
};

Options parse(const std::string& command, int argc, char** argv) {
  Options o;
  o.command_line = "mc-sim";
  for (int i = 1; i < argc; ++i) {
    o.command_line += ' ';
    o.command_line += argv[i];
  }
  // The configuration file first, wherever it is on the line: the per-key flags override it.
  MethodParams params;
  Manoeuvre manoeuvre;
  for (int i = 2; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--config") loadExperimentConfig(argv[i + 1], params, manoeuvre);
  const bool sweep = command == "collision-sweep";
  const bool one = command == "collision";
  const bool tune = command == "collision-tune";
  const bool scaling = command == "collision-scaling";
  for (int i = 2; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      usage(stdout);
      std::exit(0);
    }
    if (i + 1 >= argc) throw std::invalid_argument(flag + ": needs a value");
    const std::string value = argv[++i];
    if (flag == "--config") continue;
    if (flag.rfind("--", 0) == 0 && isMethodParamKey(flag.substr(2))) {
      setMethodParam(params, flag.substr(2), value, "command line");
    } else if (flag == "--out") {
      o.out = value;
    } else if (flag == "--threads") {
      o.threads = parseInteger(flag, value, 1, 256);
    } else if ((sweep || one) && flag == "--duration") {
      o.sweep.trial.duration = parseNumber(flag, value);
    } else if ((sweep || one) && flag == "--seed") {
      const double s = parseNumber(flag, value);
      if (!(s >= 0.0) || s != std::floor(s) || s > 1e15) throw std::invalid_argument("--seed: a non-negative integer");
      o.sweep.trial.seed = static_cast<std::uint64_t>(s);
    } else if (sweep && flag == "--alphas") {
      o.sweep.alphas.clear();
      for (const std::string& a : splitList(value)) o.sweep.alphas.push_back(parseNumber(flag, a));
    } else if (sweep && flag == "--methods") {
      o.sweep.methods.clear();
      for (const std::string& m : splitList(value)) o.sweep.methods.push_back(parseMethod(m));
    } else if (sweep && flag == "--top-view-alpha") {
      o.sweep.top_view_alpha = parseNumber(flag, value);
    } else if (one && flag == "--method") {
      o.method = parseMethod(value);
    } else if (one && flag == "--alpha") {
      o.alpha = parseNumber(flag, value);
      o.alpha_given = true;
    } else if (scaling && flag == "--instructions") {
      o.instructions = value;
    } else if (tune && flag == "--training-seeds") {
      o.tune.training_seeds = parseInteger(flag, value, 1, 999999);
    } else if (tune && flag == "--held-out-seeds") {
      o.tune.held_out_seeds = parseInteger(flag, value, 10, 1000000);
    } else if (tune && flag == "--samples") {
      o.tune.search.rmp_samples = parseInteger(flag, value, 1, 100000);
    } else if (tune && flag == "--refine-samples") {
      o.tune.search.rmp_refine_samples = parseInteger(flag, value, 0, 100000);
    } else if (tune && flag == "--search-seed") {
      o.tune.search.search_seed = static_cast<std::uint64_t>(parseInteger(flag, value, 0, 2000000000));
    } else if (tune && flag == "--tune-duration") {
      o.tune.tune_duration = parseNumber(flag, value);
    } else if (tune && flag == "--eval-duration") {
      o.tune.eval_duration = parseNumber(flag, value);
    } else if (tune && flag == "--ablation-duration") {
      o.tune.ablation_duration = parseNumber(flag, value);
    } else if (tune && flag == "--fig6-duration") {
      o.tune.fig6_duration = parseNumber(flag, value);
    } else {
      throw std::invalid_argument("unknown option for " + command + ": " + flag);
    }
  }
  validateMethodParams(params);
  o.sweep.trial.params = params;
  o.sweep.trial.manoeuvre = manoeuvre;
  o.tune.trial.params = params;
  o.tune.trial.manoeuvre = manoeuvre;
  if (o.out.empty()) o.out = sweep ? "out/collision-sweep" : (tune || scaling) ? "out/collision-tune" : "out/collision";
  return o;
}

int runSweep(const Options& o) {
  CollisionSweep sweep = o.sweep;
  sweep.trial.record = true;  // for the top views
  validateCollisionSweep(sweep);
  std::filesystem::create_directories(o.out);
  const std::size_t total = collisionSweepTrials(sweep).size();
  std::printf("collision-sweep: %zu trials = none + %zu methods x %zu alphas, %.1f s each, seed %llu, on %d threads\n",
              total, sweep.methods.size(), sweep.alphas.size(), sweep.trial.duration,
              static_cast<unsigned long long>(sweep.trial.seed), o.threads);
  std::printf("  collision instance: %s\n  tracking error: %s\n", kCollisionInstanceDefinition,
              kTrackingErrorDefinition);
  std::fflush(stdout);
  rmpwbc::sim::ProgressLine progress(stderr, "collision-sweep");
  const auto start = std::chrono::steady_clock::now();
  const std::vector<TrialResult> results =
      runCollisionSweep(sweep, o.threads, [&](std::size_t d, std::size_t t) { progress.update(d, t); });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("\n");
  printSweepTable(stdout, sweep, results);
  writeSweepCsv(o.out + "/collision_sweep.csv", results);
  writeSweepJson(o.out + "/collision_sweep.json", sweep, results, wall, o.threads);
  writeFig6Svg(o.out + "/fig6_collision_sweep.svg", sweep, results);
  std::vector<const TrialResult*> views;
  views.push_back(&results.front());
  for (const TrialResult& r : results)
    if (r.method != CollisionMethod::kNone && r.alpha == sweep.top_view_alpha) views.push_back(&r);
  writeTopViewSvg(o.out + "/fig5_top_view.svg", views, sweep.trial.manoeuvre);
  writeManoeuvreSvg(o.out + "/manoeuvre.svg", sweep.trial.manoeuvre);
  std::printf("\n%zu trials in %.1f s wall on %d threads; wrote %s/{collision_sweep.csv,collision_sweep.json,"
              "fig6_collision_sweep.svg,fig5_top_view.svg,manoeuvre.svg}\n",
              total, wall, o.threads, o.out.c_str());
  return 0;
}

int runOne(const Options& o) {
  TrialSettings s = o.sweep.trial;
  s.method = o.method;
  if (o.alpha_given) setAlpha(s, o.alpha);
  else s.alpha = std::numeric_limits<double>::quiet_NaN();
  s.record = true;
  std::filesystem::create_directories(o.out);
  const TrialResult r = runTrial(s);
  std::printf("%s\n", trialSummary(r).c_str());
  const std::string stem = o.out + "/collision_" + toString(r.method);
  writeTrialCsv(stem + ".csv", r);
  writeTopViewSvg(stem + "_top_view.svg", {&r}, s.manoeuvre);
  std::printf("wrote %s.csv and %s_top_view.svg\n", stem.c_str(), stem.c_str());
  return 0;
}

int runTune(const Options& o) {
  validateTuneSpec(o.tune);
  std::filesystem::create_directories(o.out);
  std::printf("collision-tune: training seeds 1..%d (%.1f s each), held-out seeds %llu..%llu (%.1f s each), "
              "%d + %d RMP draws per metric, search seed %llu, on %d threads\n",
              o.tune.training_seeds, o.tune.tune_duration,
              static_cast<unsigned long long>(SeedSplit::kHeldOutBase + 1),
              static_cast<unsigned long long>(SeedSplit::kHeldOutBase + static_cast<std::uint64_t>(o.tune.held_out_seeds)),
              o.tune.eval_duration, o.tune.search.rmp_samples, o.tune.search.rmp_refine_samples,
              static_cast<unsigned long long>(o.tune.search.search_seed), o.threads);
  std::fflush(stdout);
  std::string current;
  std::unique_ptr<rmpwbc::sim::ProgressLine> progress;
  const auto start = std::chrono::steady_clock::now();
  const TuneReport rep = runCollisionTuning(o.tune, o.threads, [&](const std::string& phase, std::size_t d, std::size_t t) {
    if (phase != current) {
      current = phase;
      progress = std::make_unique<rmpwbc::sim::ProgressLine>(stderr, phase.c_str());
    }
    progress->update(d, t);
  });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  printTunedTable(stdout, rep);
  writeTuneCandidatesCsv(o.out + "/tune_candidates.csv", rep);
  writeHeldOutRunsCsv(o.out + "/held_out_runs.csv", rep);
  writeTunedTableMarkdown(o.out + "/tuned_table.md", rep, o.command_line);
  writeTunedJson(o.out + "/tuned_summary.json", rep, o.command_line);
  writeParetoSvg(o.out + "/pareto.svg", rep);
  writeFig6HeldOutSvg(o.out + "/fig6_held_out.svg", rep);
  std::printf("\n%zu candidates x %zu training seeds and %zu held-out rows x %zu seeds in %.1f s wall on %d threads "
              "(tuning %.1f s, held-out %.1f s); wrote %s/{tune_candidates.csv,held_out_runs.csv,tuned_table.md,"
              "tuned_summary.json,pareto.svg,fig6_held_out.svg}\n",
              rep.candidates.size(), rep.training_seeds.size(), rep.held_out.size(), rep.held_out_seeds.size(), wall,
              o.threads, rep.tuning_wall_seconds, rep.held_out_wall_seconds, o.out.c_str());
  return 0;
}

int runScaling(const Options& o) {
  const InstructionCounts ic = o.instructions.empty() ? InstructionCounts{} : readInstructionCounts(o.instructions);
  std::filesystem::create_directories(o.out);
  const ScalingTrajectory traj = scalingTrajectory(5.0);
  int active = 0;
  for (int t : traj.active_ticks) active += t > 0 ? 1 : 0;
  std::printf("collision-scaling: %zu ticks of the manoeuvre with amplitude x%.3f (closest approach %.1f mm), %d of "
              "%zu cross-leg pairs ever within %.2f m; the %d most active: %d..%d ticks each\n",
              traj.q.size(), traj.manoeuvre.ax / Manoeuvre{}.ax, 1e3 * kScalingClearance, active, traj.pairs.size(),
              kScalingActivation, kScalingMaxPairs, traj.active_ticks[static_cast<std::size_t>(kScalingMaxPairs - 1)],
              traj.active_ticks.front());
  std::vector<ScalingPoint> points;
  std::printf("%-10s %5s %10s %10s %8s %8s %8s %8s %8s %14s\n", "method", "pairs", "mean [us]", "p99 [us]", "within",
              "rows", "active", "iter", "leaves", "instr/tick");
  for (const char* m : {"cbf", "cbf-slack", "rmp"})
    for (int n : scalingPairCounts()) {
      points.push_back(measureScaling(m, n, traj));
      const ScalingPoint& p = points.back();
      const auto it = ic.find({p.method, p.pairs});
      std::printf("%-10s %5d %10.1f %10.1f %8.2f %8.2f %8.2f %8.2f %8.2f %14.0f\n", m, n, p.mean_us, p.p99_us,
                  p.within_mean, p.rows_mean, p.active_mean, p.iterations_mean, p.leaves_mean,
                  it == ic.end() ? 0.0 : it->second);
    }
  writeScalingCsv(o.out + "/scaling.csv", points, ic);
  writeScalingSvg(o.out + "/scaling.svg", points, ic, traj);
  std::printf("wrote %s/{scaling.csv,scaling.svg}\n", o.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  const std::string command = argv[1];
  if (command == "--help" || command == "-h" || command == "help") {
    usage(stdout);
    return 0;
  }
  try {
    if (command == "print-config") {
      if (argc > 2) throw std::invalid_argument("print-config takes no options");
      std::fputs(experimentConfigText(MethodParams{}, Manoeuvre{}).c_str(), stdout);
      return 0;
    }
    if (command != "collision-sweep" && command != "collision" && command != "collision-tune" &&
        command != "collision-scaling")
      throw std::invalid_argument("unknown command: " + command);
    const Options o = parse(command, argc, argv);
    if (command == "collision-sweep") return runSweep(o);
    if (command == "collision-tune") return runTune(o);
    if (command == "collision-scaling") return runScaling(o);
    return runOne(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mc-sim: %s\n", e.what());
    return 2;
  }
}

// mc-sim: Mini Cheetah's high-speed self-collision experiment (sim_host/experiments/self_collision/mc_collision_scenario.hpp).
//   mc-sim collision-sweep [options]   the paper's Fig. 6 sweep (none once; APF, CBF, RMP at every alpha)
//   mc-sim collision [options]         one trial, with its time series and top view
// Exit code 0 when the runs ran (collisions are data), 2 on bad input or a failed run.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "sim_host/experiments/self_collision/mc_collision_outputs.hpp"
#include "sim_host/experiments/self_collision/mc_collision_sweep.hpp"
#include "sim_host/support/progress_line.hpp"

namespace {

using namespace rmpwbc::sim::mc;

void usage(std::FILE* out) {
  std::fprintf(out,
               "usage: mc-sim collision-sweep [--alphas a,b,...] [--methods apf,cbf,rmp] [--duration s] [--seed n]\n"
               "                              [--threads n] [--top-view-alpha a] [--out dir]\n"
               "       mc-sim collision [--method none|apf|cbf|rmp] [--alpha a] [--duration s] [--seed n] [--out dir]\n"
               "Mini Cheetah welded upside down tracks a crossing foot manoeuvre (0.05 s cycles); CBF a1 = a2 = alpha,\n"
               "APF and RMP Kp = 2 alpha. Defaults: alphas 2,5,10,20,50,100,200,500,1000,2000, duration 5 s, seed 1,\n"
               "threads = cores, top-view alpha 200, out out/collision-sweep (collision: out/collision).\n");
}

double parseNumber(const std::string& flag, const std::string& text) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty()) throw std::invalid_argument(flag + ": not a number: '" + text + "'");
  return v;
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
  CollisionMethod method = CollisionMethod::kRmp;
  double alpha = 200.0;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::string out;
};

Options parse(const std::string& command, int argc, char** argv) {
  Options o;
  for (int i = 2; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      usage(stdout);
      std::exit(0);
    }
    if (i + 1 >= argc) throw std::invalid_argument(flag + ": needs a value");
    const std::string value = argv[++i];
    const bool sweep = command == "collision-sweep";
    if (flag == "--duration") {
      o.sweep.trial.duration = parseNumber(flag, value);
    } else if (flag == "--seed") {
      const double s = parseNumber(flag, value);
      if (!(s >= 0.0) || s != std::floor(s) || s > 1e15) throw std::invalid_argument("--seed: a non-negative integer");
      o.sweep.trial.seed = static_cast<std::uint64_t>(s);
    } else if (flag == "--out") {
      o.out = value;
    } else if (sweep && flag == "--alphas") {
      o.sweep.alphas.clear();
      for (const std::string& a : splitList(value)) o.sweep.alphas.push_back(parseNumber(flag, a));
    } else if (sweep && flag == "--methods") {
      o.sweep.methods.clear();
      for (const std::string& m : splitList(value)) o.sweep.methods.push_back(parseMethod(m));
    } else if (sweep && flag == "--threads") {
      const double t = parseNumber(flag, value);
      if (!(t >= 1.0) || t != std::floor(t) || t > 256) throw std::invalid_argument("--threads: an integer in 1..256");
      o.threads = static_cast<int>(t);
    } else if (sweep && flag == "--top-view-alpha") {
      o.sweep.top_view_alpha = parseNumber(flag, value);
    } else if (!sweep && flag == "--method") {
      o.method = parseMethod(value);
    } else if (!sweep && flag == "--alpha") {
      o.alpha = parseNumber(flag, value);
    } else {
      throw std::invalid_argument("unknown option for " + command + ": " + flag);
    }
  }
  if (o.out.empty()) o.out = command == "collision-sweep" ? "out/collision-sweep" : "out/collision";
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
  s.alpha = o.alpha;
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
    if (command != "collision-sweep" && command != "collision") throw std::invalid_argument("unknown command: " + command);
    const Options o = parse(command, argc, argv);
    return command == "collision-sweep" ? runSweep(o) : runOne(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mc-sim: %s\n", e.what());
    return 2;
  }
}

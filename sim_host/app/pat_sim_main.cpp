// pat-sim: run Pat's simulation scenarios from the command line. See --help.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>

#include "sim_host/app/pat_locomotion_scenarios.hpp"
#include "sim_host/app/pat_push_sweep.hpp"
#include "sim_host/app/pat_push_sweep_outputs.hpp"
#include "sim_host/app/pat_scenarios.hpp"
#include "sim_host/app/progress_line.hpp"
#include "sim_host/hil/pat_hil_server.hpp"

namespace {

constexpr const char* kUsage =
    "usage: pat-sim <scenario> [options]\n"
    "       pat-sim sweep [sweep options]\n"
    "scenarios:\n"
    "  step                  Pat steps in place under the full controller (estimator, gait, TVR, MPC, WBC with\n"
    "                        RMPs, WBIC) through the HAL motor bus and the emulated MIT-mode motors\n"
    "  push                  as step, with one push on the base; --strategy baseline|proposed|no-avoidance\n"
    "  stand                 Pat holds a standing equilibrium (placeholder joint-PD + LQR balance controller)\n"
    "  hil                   serve the world to a separate pat-firmware process (pat-sim hil --help)\n"
    "  sweep                 the paper's push-recovery experiment (Table I, Fig. 4(c)): one push run per force,\n"
    "                        direction, instant, strategy and seed; writes sweep.csv, .json, .svg, prints Table I\n"
    "options:\n"
    "  --duration <s>        simulated time (default 10)\n"
    "  --seed <n>            run seed (noise streams derive from it; default 1)\n"
    "  --push-force <N>      push on the base centre of mass (default 0: none)\n"
    "  --push-direction <deg> direction in the transverse plane, 0 = forward (+x), 90 = left (+y) (default 90)\n"
    "  --push-start <s>      (default 2.14 for push: in a right swing; 3 for stand)\n"
    "  --push-duration <s>   (default 0.02)\n"
    "  --height <m>          commanded base height (default 0.45)\n"
    "  --actuation <mit-can|direct>  stand: motors on the in-process CAN bus (default) or the direct-torque path\n"
    "  --no-balance          pure joint PD (demonstrates that it topples)\n"
    "  --config <file>       step/push: controller configuration (default: the source tree's sim_host/config/pat.cfg)\n"
    "  --strategy <s>        push: baseline (conservative region), proposed (extended region + collision RMPs,\n"
    "                        default), no-avoidance (extended region, collision RMPs off)\n"
    "  --true-state          step/push: feed the controller the simulator's true state instead of the estimate\n"
    "  --out <folder>        write <scenario>.csv, .json, .svg (and <scenario>_feet.svg) there\n"
    "  --help                this text\n"
    "sweep options (pat-sim sweep ...):\n"
    "  --forces <a:b:step>   push forces in N, or one value (default 10:100:10)\n"
    "  --directions <a:b:step> push directions in deg, 0 = forward, 90 = left (default 0:315:45)\n"
    "  --instants <list>     of T1,T2,T3,T4 in the first gait cycle after 2 s: T1/T3 middle of the double stance\n"
    "                        before the right/left swing, T2/T4 middle of the right/left swing (default all four)\n"
    "  --strategies <list>   of baseline,proposed,no-avoidance (default baseline,proposed)\n"
    "  --seeds <n>           seeds 1..n per push (default 1); seed k is pat-sim push --seed k\n"
    "  --threads <n>         worker threads (default: the hardware's thread count)\n"
    "  --out <folder>        where sweep.csv, sweep.json, sweep.svg go (default out/sweep)\n"
    "  --config <file>       controller configuration (default: the source tree's sim_host/config/pat.cfg)\n"
    "  --true-state          feed the controller the simulator's true state\n"
    "  every push lasts 0.02 s; a trial fails when the base drops below 0.25 m, the legs collide or the safety\n"
    "  supervisor stops within 3 s after the push. Exit code 0 when the sweep ran (failed trials are data), 2 on\n"
    "  bad input\n";

[[noreturn]] void fail(const std::string& message) {
  std::fprintf(stderr, "pat-sim: %s\n(run pat-sim --help for usage)\n", message.c_str());
  std::exit(2);
}

unsigned defaultThreads() { return std::max(1u, std::thread::hardware_concurrency()); }

void printUsage() { std::fputs(kUsage, stdout); }

double parseNumber(const std::string& flag, const char* text) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v)) fail("flag " + flag + " needs a number, got '" + text + "'");
  return v;
}

// pat-sim sweep [options]: the paper's push-recovery experiment.
int runSweep(int argc, char** argv) {
  using namespace rmpwbc::sim;
  PushSweep sweep;
  std::string out = "out/sweep";
  int threads = static_cast<int>(std::min(defaultThreads(), 1024u));
  try {
    for (int i = 2; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) fail("flag " + a + " needs a value");
        return argv[++i];
      };
      if (a == "--help" || a == "-h") {
        printUsage();
        return 0;
      } else if (a == "--forces") {
        sweep.forces = parseValueRange(a, value());
      } else if (a == "--directions") {
        sweep.directions_deg = parseValueRange(a, value());
      } else if (a == "--instants") {
        sweep.instants = parsePushInstants(a, value());
      } else if (a == "--strategies") {
        sweep.strategies = parsePushStrategies(a, value());
      } else if (a == "--seeds") {
        sweep.seeds = parseCount(a, value(), 100000);
      } else if (a == "--threads") {
        threads = parseCount(a, value(), 1024);
      } else if (a == "--out") {
        out = value();
        if (out.empty()) fail("--out needs a folder");
      } else if (a == "--config") {
        sweep.config_path = value();
      } else if (a == "--true-state") {
        sweep.true_state = true;
      } else {
        fail("sweep: unknown flag or argument '" + a + "'");
      }
    }
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  PushSweepPlan plan;
  try {
    plan = planPushSweep(sweep);
    // Fail on an unusable output folder now, not after the sweep has run.
    std::filesystem::create_directories(out);
  } catch (const std::exception& e) {
    fail(e.what());
  }

  std::printf("sweep: %zu trials = %zu forces x %zu directions x %zu instants x %zu strategies x %d seed%s, on %d "
              "thread%s\n",
              plan.trials.size(), sweep.forces.size(), sweep.directions_deg.size(), sweep.instants.size(),
              sweep.strategies.size(), sweep.seeds, sweep.seeds == 1 ? "" : "s", threads, threads == 1 ? "" : "s");
  std::printf("  push %.3f s, failure within %.1f s after it; instants (gait period %.3f s):", sweep.push_duration,
              sweep.evaluation_window, plan.gait.period);
  for (PushInstant instant : sweep.instants) {
    std::printf(" %s %.3f s", toString(instant), plan.instant_times[static_cast<std::size_t>(instant)]);
  }
  std::printf("\n");
  std::fflush(stdout);
  try {
    const auto start = std::chrono::steady_clock::now();
    ProgressLine progress(stderr, "sweep");
    const std::vector<PushTrialResult> results =
        runPushSweep(plan, threads, [&](std::size_t done, std::size_t total) { progress.update(done, total); });
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const PushSweepSummary summary = summarizePushSweep(plan, results);
    writePushSweepOutputs(plan, results, summary, PushSweepRunInfo{threads, wall}, out);
    std::printf("\n%s\n", formatPushSweepTable(plan, summary).c_str());
    std::printf("%zu trials in %s wall on %d thread%s; wrote %s/sweep.{csv,json,svg,cfg}\n", results.size(),
                ProgressLine::formatDuration(wall).c_str(), threads, threads == 1 ? "" : "s", out.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\npat-sim: %s\n", e.what());
    return 2;
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rmpwbc::sim;
  if (argc < 2) fail("no scenario given");
  if (std::string(argv[1]) == "sweep") return runSweep(argc, argv);
  if (std::string(argv[1]) == "hil") return runHilCommand(argc, argv);
  std::string scenario;
  std::string out;
  StandScenarioOptions o;
  LocomotionScenarioOptions lo;
  bool push_start_given = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) fail("flag " + a + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      printUsage();
      return 0;
    } else if (a == "--duration") {
      o.duration = parseNumber(a, value());
      if (!(o.duration > 0.0) || o.duration > 3600.0) fail("--duration must be in (0, 3600] s");
    } else if (a == "--seed") {
      const char* v = value();
      char* end = nullptr;
      const unsigned long long s = std::strtoull(v, &end, 10);
      if (end == v || *end != '\0' || v[0] == '-') fail(std::string("--seed needs a non-negative integer, got '") + v + "'");
      o.seed = s;
    } else if (a == "--push-force") {
      o.push_force = parseNumber(a, value());
      if (std::abs(o.push_force) > 1e4) fail("--push-force beyond 10 kN is not a push");
    } else if (a == "--push-direction") {
      o.push_direction_deg = parseNumber(a, value());
    } else if (a == "--push-start") {
      o.push_start = parseNumber(a, value());
      if (o.push_start < 0.0) fail("--push-start must be >= 0");
      push_start_given = true;
    } else if (a == "--push-duration") {
      o.push_duration = parseNumber(a, value());
      if (o.push_duration < 0.0) fail("--push-duration must be >= 0");
    } else if (a == "--height") {
      o.base_height = parseNumber(a, value());
      if (o.base_height < 0.3 || o.base_height > 0.5) fail("--height must be in [0.3, 0.5] m");
    } else if (a == "--actuation") {
      const std::string v = value();
      if (v == "mit-can") o.actuation = PatActuation::kMitCan;
      else if (v == "direct") o.actuation = PatActuation::kDirect;
      else fail("--actuation must be mit-can or direct, got '" + v + "'");
    } else if (a == "--no-balance") {
      o.balance = false;
    } else if (a == "--config") {
      lo.config_path = value();
    } else if (a == "--strategy") {
      const std::string v = value();
      if (v == "baseline") lo.strategy = PushStrategy::kBaseline;
      else if (v == "proposed") lo.strategy = PushStrategy::kProposed;
      else if (v == "no-avoidance") lo.strategy = PushStrategy::kNoAvoidance;
      else fail("--strategy must be baseline, proposed or no-avoidance, got '" + v + "'");
    } else if (a == "--true-state") {
      lo.true_state = true;
    } else if (a == "--out") {
      out = value();
    } else if (!a.empty() && a[0] == '-') {
      fail("unknown flag '" + a + "'");
    } else if (scenario.empty()) {
      scenario = a;
    } else {
      fail("more than one scenario given ('" + scenario + "', '" + a + "')");
    }
  }
  if (scenario.empty()) fail("no scenario given");
  if (scenario == "step" || scenario == "push") {
    lo.scenario = scenario;
    lo.duration = o.duration;
    lo.seed = o.seed;
    lo.push_force = o.push_force;
    lo.push_direction_deg = o.push_direction_deg;
    if (push_start_given) lo.push_start = o.push_start;
    lo.push_duration = o.push_duration;
    if (scenario == "push" && lo.push_force == 0.0) fail("push needs --push-force");
    try {
      const LocomotionScenarioResult r = runLocomotionScenario(lo);
      if (!out.empty()) writeLocomotionOutputs(lo, r, out);
      std::printf("%s%s%s: %s after %.3f s simulated (%.2f s wall, real-time factor %.1f), %s state\n",
                  scenario.c_str(), scenario == "push" ? " " : "", scenario == "push" ? toString(lo.strategy) : "",
                  r.success() ? "recovered" : (r.fallen || r.safety_stop) ? "FAILED" : "collided", r.simulated_time,
                  r.wall_time, r.real_time_factor, lo.true_state ? "true" : "estimated");
      if (scenario == "push") {
        std::printf("  push %.1f N at %.1f deg for %.3f s from t = %.3f s\n", lo.push_force, lo.push_direction_deg,
                    lo.push_duration, lo.push_start);
      }
      if (r.fallen) std::printf("  fell (base below 0.25 m) at %.3f s\n", r.fall_time);
      if (r.safety_stop) std::printf("  safety stop at %.3f s: %s\n", r.safety_time, r.safety_reason.c_str());
      std::printf("  touchdowns %zu (crossing steps %d), max touchdown error %.3f m\n", r.touchdowns.size(),
                  r.crossing_steps, r.max_touchdown_error);
      std::printf("  max |base height - command| %.3f m, max |yaw| %.3f rad\n", r.max_height_error, r.max_yaw);
      std::printf("  leg self-collisions %llu (deepest %.4f m, min clearance %.4f m)\n",
                  static_cast<unsigned long long>(r.self_collisions), r.max_penetration, r.min_capsule_clearance);
      if (!out.empty()) {
        std::printf("  wrote %s/%s.{csv,json,svg} and %s_feet.svg\n", out.c_str(), scenario.c_str(), scenario.c_str());
      }
      return r.success() ? 0 : 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "pat-sim: %s\n", e.what());
      return 2;
    }
  }
  if (scenario == "sweep") fail("sweep must come first: pat-sim sweep [sweep options]");
  if (scenario != "stand") fail("unknown scenario '" + scenario + "' (available: step, push, stand, sweep)");
  try {
    const StandScenarioResult r = runStandScenario(o);
    if (!out.empty()) writeStandOutputs(o, r, out);
    std::printf("stand: %s after %.3f s simulated (%.2f s wall, real-time factor %.1f)\n",
                r.fallen ? "FELL" : "standing", r.simulated_time, r.wall_time, r.real_time_factor);
    if (r.fallen) std::printf("  fell at %.3f s\n", r.fall_time);
    std::printf("  base height: final %.4f m, max |error| %.4f m (command %.3f m), min %.4f m\n",
                r.final_base_height, r.max_height_error, o.base_height, r.min_base_height);
    std::printf("  max lateral excursion %.4f m; self-collisions %llu (min capsule clearance %.4f m)\n",
                r.max_lateral_excursion, static_cast<unsigned long long>(r.self_collisions), r.min_capsule_clearance);
    if (!out.empty()) std::printf("  wrote %s/stand.{csv,json,svg}\n", out.c_str());
    return r.fallen ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pat-sim: %s\n", e.what());
    return 2;
  }
}

// Real-time factor of the full stack in closed loop: Pat stepping in place under the locomotion controller
// (estimator, gait, TVR, MPC, WBC with RMPs, WBIC) through the HAL motor bus and the emulated MIT-mode motors,
// one world on one core. Counter "rtf": simulated seconds per wall second (goal: at least 20).
#include <benchmark/benchmark.h>

#include "sim_host/scenarios/pat_locomotion_scenario.hpp"

namespace {

void runScenario(benchmark::State& state, const rmpwbc::sim::LocomotionScenarioOptions& o) {
  double simulated = 0.0, wall = 0.0;
  bool success = true;
  for (auto _ : state) {
    const auto r = rmpwbc::sim::runLocomotionScenario(o);
    simulated += r.simulated_time;
    wall += r.wall_time;
    success = success && r.success();
    benchmark::DoNotOptimize(r.max_height_error);
  }
  state.counters["rtf"] = wall > 0.0 ? simulated / wall : 0.0;
  // A run that fell measures a shorter, different workload: say so rather than report its speed.
  if (!success) state.SkipWithError("the scenario did not succeed");
}

void BM_StepInPlace(benchmark::State& state) {
  rmpwbc::sim::LocomotionScenarioOptions o;
  o.scenario = "step";
  o.duration = 5.0;
  runScenario(state, o);
}

void BM_PushProposed(benchmark::State& state) {
  rmpwbc::sim::LocomotionScenarioOptions o;
  o.scenario = "push";
  o.duration = 5.0;
  o.push_force = 125.0;
  o.strategy = rmpwbc::sim::PushStrategy::kProposed;
  runScenario(state, o);
}

}  // namespace

BENCHMARK(BM_StepInPlace)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PushProposed)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();

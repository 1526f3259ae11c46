// Real-time factor of the simulator with the stand controller in the loop: simulated seconds per wall second,
// one core (one world, one thread). Reported as the counter "rtf".
#include <benchmark/benchmark.h>

#include "sim_host/scenarios/pat_stand_scenario.hpp"

namespace {

void runStand(benchmark::State& state, rmpwbc::sim::PatActuation actuation) {
  rmpwbc::sim::StandScenarioOptions o;
  o.duration = 2.0;
  o.record = false;
  o.actuation = actuation;
  double simulated = 0.0, wall = 0.0;
  bool fell = false;
  for (auto _ : state) {
    const auto r = rmpwbc::sim::runStandScenario(o);
    simulated += r.simulated_time;
    wall += r.wall_time;
    fell = fell || r.fallen;
    benchmark::DoNotOptimize(r.final_base_height);
  }
  state.counters["rtf"] = wall > 0.0 ? simulated / wall : 0.0;
  // A run that fell stops early and measures something else.
  if (fell) state.SkipWithError("the robot fell");
}

void BM_StandDirect(benchmark::State& state) { runStand(state, rmpwbc::sim::PatActuation::kDirect); }
void BM_StandMitCan(benchmark::State& state) { runStand(state, rmpwbc::sim::PatActuation::kMitCan); }

}  // namespace

BENCHMARK(BM_StandDirect)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StandMitCan)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();

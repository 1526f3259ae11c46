// The paper's scaling argument, measured over the whole 5 s manoeuvre (sim_host/experiments/self_collision/
// mc_collision_scaling.hpp): one controller update per state, for N = 1 .. 64 distinct pairs of Mini Cheetah with
// split shanks, ranked by how often they are within the activation distance (0.05 m, the same for the CBF's rows
// and the RMP's leaves). One benchmark iteration is the whole trajectory (5000 ticks); the counters give the
// per-tick mean and p99 (us), the CBF QP's rows, active rows and iterations (mean, max), the RMP's live leaves.
#include <benchmark/benchmark.h>

#include "sim_host/experiments/self_collision/mc_collision_scaling.hpp"

namespace {

using rmpwbc::sim::mc::ScalingTrajectory;

const ScalingTrajectory& trajectory() {
  static const ScalingTrajectory t = rmpwbc::sim::mc::scalingTrajectory(5.0);
  return t;
}

void replay(benchmark::State& state, const char* method) {
  const int pairs = static_cast<int>(state.range(0));
  const ScalingTrajectory& t = trajectory();
  rmpwbc::sim::mc::ScalingPoint p;
  for (auto _ : state) {
    p = rmpwbc::sim::mc::measureScaling(method, pairs, t);
    // Not DoNotOptimize(p.mean_us): Google Benchmark 1.7's "+m,r" constraint on a double read back garbage under
    // GCC 12 here; the replay is an opaque library call anyway.
    benchmark::ClobberMemory();
  }
  state.counters["pairs"] = pairs;
  state.counters["tick_mean_us"] = p.mean_us;
  state.counters["tick_p99_us"] = p.p99_us;
  state.counters["within_dact"] = p.within_mean;
  state.counters["rows_mean"] = p.rows_mean;
  state.counters["rows_max"] = p.rows_max;
  state.counters["active_mean"] = p.active_mean;
  state.counters["active_max"] = p.active_max;
  state.counters["qp_iter_mean"] = p.iterations_mean;
  state.counters["qp_iter_max"] = p.iterations_max;
  state.counters["leaves_mean"] = p.leaves_mean;
  state.counters["failed_ticks"] = p.failed_ticks;
}

void BM_TrajectoryCbf(benchmark::State& state) { replay(state, "cbf"); }
void BM_TrajectoryCbfSlack(benchmark::State& state) { replay(state, "cbf-slack"); }
void BM_TrajectoryRmp(benchmark::State& state) { replay(state, "rmp"); }
void BM_TrajectoryNone(benchmark::State& state) { replay(state, "none"); }

void pairCounts(benchmark::internal::Benchmark* b) {
  for (int n : rmpwbc::sim::mc::scalingPairCounts()) b->Arg(n);
  b->Iterations(1)->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_TrajectoryCbf)->Apply(pairCounts);
BENCHMARK(BM_TrajectoryCbfSlack)->Apply(pairCounts);
BENCHMARK(BM_TrajectoryRmp)->Apply(pairCounts);
BENCHMARK(BM_TrajectoryNone)->Arg(1)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

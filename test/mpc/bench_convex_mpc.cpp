// MPC solve time, cold (no warm start) and warm (re-solve one tick later), standing and mid-swing.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "test/mpc/locomotion_loop.hpp"

namespace {

using rmpwbc::mpc::test::LocomotionLoop;

// Brings a loop to a state in the middle of stepping (t = 1.0 s: a swing is in progress).
void prepare(LocomotionLoop& loop, bool stepping, double until) {
  rmpwbc::gait::GaitCommand start{stepping ? rmpwbc::gait::CommandType::kStepInPlace : rmpwbc::gait::CommandType::kNone,
                                  Eigen::Vector2d::Zero()};
  loop.tick(start);
  while (loop.time < until) loop.tick({});
}

void solveLoop(benchmark::State& state, bool stepping, bool warm) {
  LocomotionLoop loop;
  prepare(loop, stepping, stepping ? 1.05 : 0.1);
  const auto s = loop.sim.state();
  const auto holds = loop.footholds();
  auto& mpc = *loop.mpc;
  for (auto _ : state) {
    if (!warm) mpc.reset();
    mpc.update(s, loop.command, loop.schedule, holds, loop.output);
    benchmark::DoNotOptimize(loop.output.forces);
  }
  state.counters["vars"] = loop.output.num_variables;
  state.counters["iters"] = loop.output.qp_iterations;
  state.counters["warm"] = loop.output.warm_started ? 1 : 0;
}

// After a +0.25 m/s lateral push (extended region), where bounds and friction constraints are active.
void solvePushed(benchmark::State& state, bool warm) {
  LocomotionLoop loop;
  rmpwbc::planning::TvrParameters tvr;
  tvr.region.type = rmpwbc::planning::SteppingRegionType::kExtended;
  loop.planner.setParameters(tvr);
  loop.tick({rmpwbc::gait::CommandType::kStepInPlace, Eigen::Vector2d::Zero()});
  int most_iterations = -1;
  while (loop.time < 2.0) {
    loop.tick({});
    if (std::abs(loop.time - 1.2) < 1e-3) loop.sim.velocity.y() += 0.25;
    if (loop.time > 1.2 && loop.output.qp_iterations > most_iterations) most_iterations = loop.output.qp_iterations;
    if (loop.time > 1.2 && loop.output.qp_iterations >= 10) break;
  }
  const auto s = loop.sim.state();
  const auto holds = loop.footholds();
  auto& mpc = *loop.mpc;
  for (auto _ : state) {
    if (!warm) mpc.reset();
    mpc.update(s, loop.command, loop.schedule, holds, loop.output);
    benchmark::DoNotOptimize(loop.output.forces);
  }
  state.counters["vars"] = loop.output.num_variables;
  state.counters["iters"] = loop.output.qp_iterations;
  state.counters["warm"] = loop.output.warm_started ? 1 : 0;
}
void BM_MpcPushedCold(benchmark::State& s) { solvePushed(s, false); }
void BM_MpcPushedWarm(benchmark::State& s) { solvePushed(s, true); }
BENCHMARK(BM_MpcPushedCold)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MpcPushedWarm)->Unit(benchmark::kMicrosecond);

void BM_MpcStandingCold(benchmark::State& s) { solveLoop(s, false, false); }
void BM_MpcStandingWarm(benchmark::State& s) { solveLoop(s, false, true); }
void BM_MpcSwingCold(benchmark::State& s) { solveLoop(s, true, false); }
void BM_MpcSwingWarm(benchmark::State& s) { solveLoop(s, true, true); }
// The QP alone (factorisation and dual active set) on the standing problem, to split the time.
void BM_QpOnlyStanding(benchmark::State& state) {
  LocomotionLoop loop;
  prepare(loop, false, 0.1);
  auto solver = std::make_unique<rmpwbc::mpc::test::Mpc::Solver>();
  Eigen::Matrix<double, rmpwbc::mpc::test::Mpc::kMaxVars, 1> x;
  for (auto _ : state) {
    solver->solve(loop.mpc->qpProblem(), x);
    benchmark::DoNotOptimize(x);
  }
}
BENCHMARK(BM_QpOnlyStanding)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MpcStandingCold)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MpcStandingWarm)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MpcSwingCold)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MpcSwingWarm)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

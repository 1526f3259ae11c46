// Solve times of the dense QP solver on the project's two shapes, cold and warm. Each benchmark iteration is one
// solve of a problem from a precomputed seeded sequence; the counters report the per-solve median and p99 in
// microseconds (the goals: WBIC <= 3 us, MPC <= 300 us cold and <= 100 us warm) and the mean active-set changes.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <random>
#include <vector>

#include "firmware/qp/dense_qp_solver.hpp"
#include "test/qp/qp_shapes.hpp"

namespace rmpwbc::qp::test {
namespace {

using WbicProblem = QpProblem<12, 6, 12>;
using WbicSolver = DenseQpSolver<12, 6, 12>;
using MpcProblem = QpProblem<MpcShape::kMaxVars, 0, MpcShape::kMaxIneq>;
using MpcSolver = DenseQpSolver<MpcShape::kMaxVars, 0, MpcShape::kMaxIneq>;

const std::vector<WbicProblem>& wbicProblems(int contacts) {
  static std::vector<WbicProblem> sets[3];
  auto& set = sets[contacts];
  if (set.empty()) {
    std::mt19937_64 rng(4242 + static_cast<std::uint64_t>(contacts));
    set.resize(256);
    for (auto& p : set) makeWbicProblem(contacts, rng, p);
  }
  return set;
}

// A slowly changing MPC sequence: a pushed robot whose state drifts between ticks; walking phase advances every
// 10 ticks when `walking`.
const std::vector<MpcProblem>& mpcSequence(bool walking) {
  static std::vector<MpcProblem> sequences[2];
  auto& seq = sequences[walking ? 1 : 0];
  if (seq.empty()) {
    const MpcShape mpc;
    std::mt19937_64 rng(99);
    Eigen::VectorXd s = MpcShape::pushedState(rng, 1.5);
    // One draw per statement (test/lint/check_random_draws.sh), in GCC's former order for the operands of the
    // difference: the right one first.
    const Eigen::VectorXd unpushed = MpcShape::pushedState(rng, 0.0);
    const Eigen::VectorXd pushed = MpcShape::pushedState(rng, 1.0);
    const Eigen::VectorXd drift = pushed - unpushed;
    seq.resize(100);
    for (std::size_t t = 0; t < seq.size(); ++t) {
      s += 0.004 * drift;
      mpc.build(s, walking ? MpcShape::walking(static_cast<int>(t) / 10) : MpcShape::standing(), seq[t]);
    }
  }
  return seq;
}

void report(benchmark::State& state, std::vector<double>& times_us, double iterations, double solves) {
  std::sort(times_us.begin(), times_us.end());
  if (!times_us.empty()) {
    state.counters["median_us"] = times_us[times_us.size() / 2];
    state.counters["p99_us"] = times_us[std::min(times_us.size() - 1, times_us.size() * 99 / 100)];
  }
  state.counters["qp_iters"] = solves > 0 ? iterations / solves : 0.0;
}

template <class Solver, class Problem, class X>
void timedLoop(benchmark::State& state, Solver& solver, const std::vector<Problem>& problems, X& x, bool warm,
               bool reuse_factor) {
  std::vector<double> times;
  times.reserve(1 << 20);
  double iterations = 0;
  double solves = 0;
  std::size_t i = 0;
  solver.setWarmStart(warm);
  if (reuse_factor) solver.factorizeHessian(problems[0]);
  for (auto _ : state) {
    const auto& p = problems[i];
    if (i == 0) solver.resetWarmStart();  // the sequence wraps around: not a small change
    const auto t0 = std::chrono::steady_clock::now();
    const QpStatus status = reuse_factor ? solver.solveWithFactorizedHessian(p, x) : solver.solve(p, x);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(x.data());
    if (status != QpStatus::kOptimal) state.SkipWithError("solve failed");
    if (times.size() < times.capacity()) times.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    iterations += solver.info().iterations;
    solves += 1;
    i = (i + 1) % problems.size();
  }
  report(state, times, iterations, solves);
}

void BM_WbicCold(benchmark::State& state) {
  auto solver = std::make_unique<WbicSolver>();
  Eigen::Matrix<double, 12, 1> x;
  timedLoop(state, *solver, wbicProblems(static_cast<int>(state.range(0))), x, false, false);
}
BENCHMARK(BM_WbicCold)->Arg(2)->Arg(1)->ArgName("contacts");

void BM_MpcCold(benchmark::State& state) {
  auto solver = std::make_unique<MpcSolver>();
  Eigen::Matrix<double, MpcShape::kMaxVars, 1> x;
  timedLoop(state, *solver, mpcSequence(state.range(0) != 0), x, false, false);
}
BENCHMARK(BM_MpcCold)->Arg(0)->Arg(1)->ArgName("walking")->Unit(benchmark::kMicrosecond);

void BM_MpcWarm(benchmark::State& state) {
  auto solver = std::make_unique<MpcSolver>();
  Eigen::Matrix<double, MpcShape::kMaxVars, 1> x;
  timedLoop(state, *solver, mpcSequence(state.range(0) != 0), x, true, false);
}
BENCHMARK(BM_MpcWarm)->Arg(0)->Arg(1)->ArgName("walking")->Unit(benchmark::kMicrosecond);

// Standing: H is the same for every tick (yaw and schedule fixed), so its factorisation is reused.
void BM_MpcWarmReusedFactor(benchmark::State& state) {
  auto solver = std::make_unique<MpcSolver>();
  Eigen::Matrix<double, MpcShape::kMaxVars, 1> x;
  timedLoop(state, *solver, mpcSequence(false), x, true, true);
}
BENCHMARK(BM_MpcWarmReusedFactor)->Unit(benchmark::kMicrosecond);

void BM_MpcColdReusedFactor(benchmark::State& state) {
  auto solver = std::make_unique<MpcSolver>();
  Eigen::Matrix<double, MpcShape::kMaxVars, 1> x;
  timedLoop(state, *solver, mpcSequence(false), x, false, true);
}
BENCHMARK(BM_MpcColdReusedFactor)->Unit(benchmark::kMicrosecond);

void BM_MpcFactorizeOnly(benchmark::State& state) {
  auto solver = std::make_unique<MpcSolver>();
  const auto& seq = mpcSequence(false);
  for (auto _ : state) benchmark::DoNotOptimize(solver->factorizeHessian(seq[0]));
}
BENCHMARK(BM_MpcFactorizeOnly)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace rmpwbc::qp::test

BENCHMARK_MAIN();

// Whole-body-control tick on Pat: projection + RMPflow + WBIC QP + inverse dynamics + kinematics level.
// Goals: median <= 20 us, p99 <= 40 us per tick; <= 1 us per added collision pair.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <random>
#include <vector>

#include "test/wbc/pat_fixture.hpp"

namespace {

using namespace rmpwbc;
using test::Pat;

template <int kPairs>
void runTick(benchmark::State& state, bool single, int pairs) {
  using Wbc = wbc::WholeBodyController<Pat, kPairs>;
  std::mt19937_64 rng(81);
  Pat::ConfigVector q = test::patStandingConfiguration();
  if (single) q(10) = 0.6;  // right leg crossing towards the stance leg: the collision RMP is active
  Pat::TangentVector v = Pat::TangentVector::Zero();
  test::perturbState(rng, 0.03, 0.2, q, v);
  Pat::Data d;
  Wbc::computeModel(d, q, v);
  auto w = std::make_unique<Wbc>();
  const auto cmd = single ? test::patSingleSupportCommand<kPairs>(*w, d, pairs)
                          : test::patDoubleSupportCommand<kPairs>(*w, d, pairs);
  typename Wbc::Output out;
  std::vector<double> samples;
  samples.reserve(1 << 20);
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    w->update(d, cmd, out);
    benchmark::DoNotOptimize(out.tau.data());
    const auto t1 = std::chrono::steady_clock::now();
    if (samples.size() < samples.capacity()) samples.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  if (out.status.result != Wbc::Result::kOk) state.SkipWithError("tick did not succeed");
  std::sort(samples.begin(), samples.end());
  if (!samples.empty()) {
    state.counters["p50_us"] = samples[samples.size() / 2];
    state.counters["p99_us"] = samples[std::min(samples.size() - 1, samples.size() * 99 / 100)];
    state.counters["max_us"] = samples.back();
  }
  state.counters["active_pairs"] = out.status.active_collision_pairs;
}

void BM_WbcTickSingleSupportOnePair(benchmark::State& s) { runTick<1>(s, true, 1); }
void BM_WbcTickDoubleSupportOnePair(benchmark::State& s) { runTick<1>(s, false, 1); }
void BM_WbcTickSingleSupportNoPair(benchmark::State& s) { runTick<1>(s, true, 0); }
void BM_WbcTickSingleSupport4Pairs(benchmark::State& s) { runTick<4>(s, true, 4); }
void BM_WbcTickSingleSupport16Pairs(benchmark::State& s) { runTick<16>(s, true, 16); }
void BM_WbcTickSingleSupport64Pairs(benchmark::State& s) { runTick<64>(s, true, 64); }

// The model evaluation the tick needs (kinematics, mass matrix, bias, gravity, feet), for reference.
void BM_PatModelForTick(benchmark::State& state) {
  std::mt19937_64 rng(82);
  Pat::ConfigVector q = test::patStandingConfiguration();
  Pat::TangentVector v = Pat::TangentVector::Zero();
  test::perturbState(rng, 0.03, 0.2, q, v);
  Pat::Data d;
  for (auto _ : state) {
    wbc::WholeBodyController<Pat, 1>::computeModel(d, q, v);
    benchmark::DoNotOptimize(d.mass_matrix.data());
  }
}

BENCHMARK(BM_WbcTickSingleSupportOnePair)->MinTime(1.0);
BENCHMARK(BM_WbcTickDoubleSupportOnePair)->MinTime(1.0);
BENCHMARK(BM_WbcTickSingleSupportNoPair)->MinTime(0.5);
BENCHMARK(BM_WbcTickSingleSupport4Pairs)->MinTime(0.5);
BENCHMARK(BM_WbcTickSingleSupport16Pairs)->MinTime(0.5);
BENCHMARK(BM_WbcTickSingleSupport64Pairs)->MinTime(0.5);
BENCHMARK(BM_PatModelForTick)->MinTime(0.5);

}  // namespace

BENCHMARK_MAIN();

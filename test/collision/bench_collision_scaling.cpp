// The paper's scaling argument, measured: one controller tick of Mini Cheetah's fixed-base WBC against the number
// of capsule pairs (1, 4, 16, 64; the body has 24 distinct pairs, so 64 cycles through them), for the CBF-QP (one
// inequality per pair) and the RMP (one leaf per pair), APF for reference. Every pair is made live: the RMP's and
// APF's switch-off distance is set to 1 m (else far pairs would skip their Jacobians) and the state is the
// manoeuvre's instant where the left/right shanks are 4 mm apart and closing, so CBF rows bind.
#include <benchmark/benchmark.h>

#include "test/collision/collision_fixture.hpp"

namespace {

using rmpwbc::collision::CollisionMethod;
constexpr int kCapacity = 64;

void tick(benchmark::State& state, CollisionMethod method) {
  const int pairs = static_cast<int>(state.range(0));
  auto s = rmpwbc::test::mcState<kCapacity>(0.012, pairs);
  auto config = rmpwbc::sim::mc::controllerConfig(method, 50.0);
  config.wbc.collision.r = 1.0;
  config.apf.range = 1.0;
  rmpwbc::test::McState<kCapacity>::Ctrl controller(config);
  rmpwbc::test::McState<kCapacity>::Ctrl::Output out;
  for (auto _ : state) {
    controller.update(s.d, s.cmd, out);
    benchmark::DoNotOptimize(out.tau.data());
  }
  if (out.status.result != rmpwbc::test::McState<kCapacity>::Ctrl::Result::kOk) state.SkipWithError("controller failed");
  state.counters["pairs"] = pairs;
  state.counters["active"] = out.status.active_pairs;
}

void BM_TickCbf(benchmark::State& state) { tick(state, CollisionMethod::kCbf); }
void BM_TickRmp(benchmark::State& state) { tick(state, CollisionMethod::kRmp); }
void BM_TickApf(benchmark::State& state) { tick(state, CollisionMethod::kApf); }
void BM_TickNone(benchmark::State& state) { tick(state, CollisionMethod::kNone); }

BENCHMARK(BM_TickCbf)->Arg(1)->Arg(4)->Arg(16)->Arg(64)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TickRmp)->Arg(1)->Arg(4)->Arg(16)->Arg(64)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TickApf)->Arg(1)->Arg(4)->Arg(16)->Arg(64)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TickNone)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

// ns per call of the generated models versus the run-time reference implementation.
// The speed goal (docs/model-api.md, codegen/README.md): Pat's updateKinematics + mass matrix + bias + both feet
// (position, Jacobian, Jdot*qdot) in at most 250 ns median.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <vector>

#include "codegen/reference/reference_model.hpp"
#include "rmpwbc/robots/mini_cheetah_model.hpp"
#include "rmpwbc/robots/pat_model.hpp"

namespace {

template <class Robot>
struct Urdf;
template <>
struct Urdf<rmpwbc::robots::Pat> {
  static constexpr const char* kPath = RMPWBC_BENCH_SOURCE_DIR "/codegen/robots/pat.urdf";
};
template <>
struct Urdf<rmpwbc::robots::MiniCheetah> {
  static constexpr const char* kPath = RMPWBC_BENCH_SOURCE_DIR "/codegen/robots/mini_cheetah.urdf";
};

// A pool of random states so branch predictors and caches see varied (but repeatable) inputs.
template <class Robot>
struct States {
  static constexpr int kCount = 64;
  std::array<typename Robot::ConfigVector, kCount> q;
  std::array<typename Robot::TangentVector, kCount> v;
  States() {
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int k = 0; k < kCount; ++k) {
      auto& qk = q[static_cast<std::size_t>(k)];
      auto& vk = v[static_cast<std::size_t>(k)];
      qk.setZero();
      // One draw per statement (test/lint/check_random_draws.sh), in the comma initialiser's order (left to right)
      // and in GCC's former order for a constructor's arguments (last first).
      for (int c = 0; c < 3; ++c) qk[c] = u(rng);
      const double quat_3 = u(rng);
      const double quat_2 = u(rng);
      const double quat_1 = u(rng);
      const double quat_0 = u(rng);
      Eigen::Vector4d quat(quat_0, quat_1, quat_2, quat_3);
      qk.template segment<4>(3) = quat.normalized();
      for (int j = 0; j < Robot::kNumJoints; ++j) qk[7 + j] = 1.5 * u(rng);
      for (int j = 0; j < Robot::kNv; ++j) vk[j] = 2.0 * u(rng);
    }
  }
};

// Each benchmark iteration times a batch of kBatch calls (manual time, reported per call). The counters p50_ns
// and min_ns are the median and the minimum over the batches: on a shared machine the mean picks up every
// preemption, the median of short batches does not.
constexpr int kBatch = 16;

template <class Robot, class F>
void loop(benchmark::State& state, F f) {
  static const States<Robot> states;
  static typename Robot::Data d;
  int k = 0;
  Robot::updateKinematics(d, states.q[0], states.v[0]);
  std::vector<double> batch_ns;
  batch_ns.reserve(1u << 20);
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < kBatch; ++r) {
      f(d, states.q[static_cast<std::size_t>(k)], states.v[static_cast<std::size_t>(k)]);
      benchmark::DoNotOptimize(d);
      benchmark::ClobberMemory();
      k = (k + 1) % States<Robot>::kCount;
    }
    const auto t1 = std::chrono::steady_clock::now();
    const double per_call = std::chrono::duration<double>(t1 - t0).count() / kBatch;
    state.SetIterationTime(per_call);
    if (batch_ns.size() < batch_ns.capacity()) batch_ns.push_back(per_call * 1e9);
  }
  if (!batch_ns.empty()) {
    std::sort(batch_ns.begin(), batch_ns.end());
    state.counters["p50_ns"] = batch_ns[batch_ns.size() / 2];
    state.counters["min_ns"] = batch_ns.front();
  }
}

template <class Robot>
void BM_Kinematics(benchmark::State& s) {
  loop<Robot>(s, [](auto& d, const auto& q, const auto& v) { Robot::updateKinematics(d, q, v); });
}
template <class Robot>
void BM_MassMatrix(benchmark::State& s) {
  loop<Robot>(s, [](auto& d, const auto&, const auto&) { Robot::computeMassMatrix(d); });
}
template <class Robot>
void BM_Bias(benchmark::State& s) {
  loop<Robot>(s, [](auto& d, const auto&, const auto&) { Robot::computeBias(d); });
}
template <class Robot>
void BM_Gravity(benchmark::State& s) {
  loop<Robot>(s, [](auto& d, const auto&, const auto&) { Robot::computeGravity(d); });
}
template <class Robot>
void BM_FootKinematics(benchmark::State& s) {
  loop<Robot>(s, [](auto& d, const auto&, const auto&) { Robot::computeFootKinematics(d); });
}
// The speed goal: everything the whole-body controller needs each tick from the model.
template <class Robot>
void BM_AllTogether(benchmark::State& s) {
  loop<Robot>(s, [](auto& d, const auto& q, const auto& v) {
    Robot::updateKinematics(d, q, v);
    Robot::computeMassMatrix(d);
    Robot::computeBias(d);
    Robot::computeFootKinematics(d);
  });
}
template <class Robot>
void BM_AllWithGravityAndCom(benchmark::State& s) {
  loop<Robot>(s, [](auto& d, const auto& q, const auto& v) {
    Robot::updateKinematics(d, q, v);
    Robot::computeMassMatrix(d);
    Robot::computeBias(d);
    Robot::computeGravity(d);
    Robot::computeFootKinematics(d);
    Robot::computeCenterOfMass(d);
  });
}

template <class Robot>
const rmpwbc::codegen::ReferenceModel& reference() {
  static const auto m = rmpwbc::codegen::ReferenceModel::fromUrdf(Urdf<Robot>::kPath);
  return m;
}

template <class Robot, class F>
void referenceLoop(benchmark::State& state, F f) {
  static const States<Robot> states;
  const auto& m = reference<Robot>();
  int k = 0;
  for (auto _ : state) {
    const Eigen::VectorXd q = states.q[static_cast<std::size_t>(k)];
    const Eigen::VectorXd v = states.v[static_cast<std::size_t>(k)];
    f(m, q, v);
    k = (k + 1) % States<Robot>::kCount;
  }
}

template <class Robot>
void BM_ReferenceMassMatrix(benchmark::State& s) {
  referenceLoop<Robot>(s, [](const auto& m, const auto& q, const auto&) { benchmark::DoNotOptimize(m.massMatrix(q)); });
}
template <class Robot>
void BM_ReferenceBias(benchmark::State& s) {
  referenceLoop<Robot>(s, [](const auto& m, const auto& q, const auto& v) { benchmark::DoNotOptimize(m.bias(q, v)); });
}
template <class Robot>
void BM_ReferenceGravity(benchmark::State& s) {
  referenceLoop<Robot>(s, [](const auto& m, const auto& q, const auto&) { benchmark::DoNotOptimize(m.gravity(q)); });
}
template <class Robot>
void BM_ReferenceFootKinematics(benchmark::State& s) {
  referenceLoop<Robot>(s, [](const auto& m, const auto& q, const auto& v) {
    for (int k = 0; k < Robot::kNumFeet; ++k) {
      const auto& f = m.tree().frames[static_cast<std::size_t>(Robot::kFootFrames[static_cast<std::size_t>(k)])];
      benchmark::DoNotOptimize(m.framePosition(q, Robot::kFootFrames[static_cast<std::size_t>(k)]));
      benchmark::DoNotOptimize(m.pointJacobian(q, f.body, f.position));
      benchmark::DoNotOptimize(m.pointJdotQdot(q, v, f.body, f.position));
    }
  });
}
template <class Robot>
void BM_ReferenceAllTogether(benchmark::State& s) {
  referenceLoop<Robot>(s, [](const auto& m, const auto& q, const auto& v) {
    benchmark::DoNotOptimize(m.massMatrix(q));
    benchmark::DoNotOptimize(m.bias(q, v));
    for (int k = 0; k < Robot::kNumFeet; ++k) {
      const auto& f = m.tree().frames[static_cast<std::size_t>(Robot::kFootFrames[static_cast<std::size_t>(k)])];
      benchmark::DoNotOptimize(m.framePosition(q, Robot::kFootFrames[static_cast<std::size_t>(k)]));
      benchmark::DoNotOptimize(m.pointJacobian(q, f.body, f.position));
      benchmark::DoNotOptimize(m.pointJdotQdot(q, v, f.body, f.position));
    }
  });
}

using rmpwbc::robots::MiniCheetah;
using rmpwbc::robots::Pat;

#define RMPWBC_MODEL_BENCH(name)          \
  BENCHMARK_TEMPLATE(name, Pat);          \
  BENCHMARK_TEMPLATE(name, MiniCheetah);
#define RMPWBC_GENERATED_BENCH(name)                     \
  BENCHMARK_TEMPLATE(name, Pat)->UseManualTime();        \
  BENCHMARK_TEMPLATE(name, MiniCheetah)->UseManualTime();

RMPWBC_GENERATED_BENCH(BM_Kinematics)
RMPWBC_GENERATED_BENCH(BM_MassMatrix)
RMPWBC_GENERATED_BENCH(BM_Bias)
RMPWBC_GENERATED_BENCH(BM_Gravity)
RMPWBC_GENERATED_BENCH(BM_FootKinematics)
RMPWBC_GENERATED_BENCH(BM_AllTogether)
RMPWBC_GENERATED_BENCH(BM_AllWithGravityAndCom)
RMPWBC_MODEL_BENCH(BM_ReferenceMassMatrix)
RMPWBC_MODEL_BENCH(BM_ReferenceBias)
RMPWBC_MODEL_BENCH(BM_ReferenceGravity)
RMPWBC_MODEL_BENCH(BM_ReferenceFootKinematics)
RMPWBC_MODEL_BENCH(BM_ReferenceAllTogether)

}  // namespace

BENCHMARK_MAIN();

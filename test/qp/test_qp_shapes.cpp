// The project's QP shapes (WBIC for Pat, condensed convex MPC), warm starting, factorisation reuse and the
// no-allocation guarantee.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <random>

#include "firmware/qp/dense_qp_solver.hpp"
#include "test/qp/qp_shapes.hpp"
#include "test/qp/qp_test_util.hpp"
#include "test/support/allocation_counter.hpp"

namespace rmpwbc::qp::test {
namespace {

constexpr std::uint64_t kSeed = 777001;
using WbicFixture = Fixture<12, 6, 12>;
using MpcFixture = Fixture<MpcShape::kMaxVars, 0, MpcShape::kMaxIneq>;

TEST(qpShapes, WbicDoubleAndSingleSupport) {
  WbicFixture f;
  std::mt19937_64 rng(kSeed);
  int active_total = 0;
  KktResiduals worst;
  for (int trial = 0; trial < 2000; ++trial) {
    const int contacts = (trial % 3 == 0) ? 1 : 2;
    makeWbicProblem(contacts, rng, *f.problem);
    ASSERT_EQ(f.solver->solve(*f.problem, f.x), QpStatus::kOptimal) << "seed " << kSeed << " trial " << trial;
    const KktResiduals k = kktResiduals(*f.solver, *f.problem, f.x);
    expectKkt(k, "wbic", kSeed, trial);
    worst.stationarity = std::max(worst.stationarity, k.stationarity);
    worst.primal = std::max(worst.primal, k.primal);
    active_total += f.solver->info().active_inequalities;
  }
  std::printf("wbic: 2000 problems, mean active inequalities %.2f, worst stationarity %.1e primal %.1e\n",
              active_total / 2000.0, worst.stationarity, worst.primal);
  EXPECT_GT(active_total, 200) << "the instances should exercise the friction cone";
}

TEST(qpShapes, MpcStandingAndWalking) {
  MpcFixture f;
  const MpcShape mpc;
  std::mt19937_64 rng(kSeed + 1);
  KktResiduals worst;
  int max_active = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const auto schedule = (trial % 4 == 0) ? MpcShape::standing() : MpcShape::walking(trial % MpcShape::kHorizon);
    mpc.build(MpcShape::pushedState(rng, 0.5 + 0.05 * trial), schedule, *f.problem);
    ASSERT_EQ(f.solver->solve(*f.problem, f.x), QpStatus::kOptimal) << "seed " << kSeed + 1 << " trial " << trial;
    const KktResiduals k = kktResiduals(*f.solver, *f.problem, f.x);
    expectKkt(k, "mpc", kSeed + 1, trial);
    worst.stationarity = std::max(worst.stationarity, k.stationarity);
    worst.primal = std::max(worst.primal, k.primal);
    max_active = std::max(max_active, f.solver->info().active_inequalities);
  }
  std::printf("mpc: 40 problems (n 66..120, m 132..240), max active %d, worst stationarity %.1e primal %.1e\n",
              max_active, worst.stationarity, worst.primal);
  EXPECT_GT(max_active, 5);
}

// A slowly changing MPC sequence: the state drifts a little between solves (one control tick of a push recovery).
TEST(qpShapes, WarmStartMatchesColdWithFewerIterations) {
  MpcFixture cold;
  MpcFixture warm;
  warm.solver->setWarmStart(true);
  const MpcShape mpc;
  std::mt19937_64 rng(kSeed + 2);
  Eigen::VectorXd s = MpcShape::pushedState(rng, 1.5);
  // One draw per statement (test/lint/check_random_draws.sh), in GCC's former order for the operands of the
  // difference: the right one first.
  const Eigen::VectorXd unpushed = MpcShape::pushedState(rng, 0.0);
  const Eigen::VectorXd pushed = MpcShape::pushedState(rng, 1.0);
  Eigen::VectorXd velocity_drift = pushed - unpushed;
  int cold_iterations = 0;
  int warm_iterations = 0;
  int warm_additions = 0;
  int warm_used = 0;
  int schur_used = 0;
  for (int tick = 0; tick < 60; ++tick) {
    s += 0.004 * velocity_drift;
    mpc.build(s, MpcShape::walking(tick / 10), *cold.problem);
    *warm.problem = *cold.problem;
    ASSERT_EQ(cold.solver->solve(*cold.problem, cold.x), QpStatus::kOptimal) << "tick " << tick;
    ASSERT_EQ(warm.solver->solve(*warm.problem, warm.x), QpStatus::kOptimal) << "tick " << tick;
    EXPECT_LE((warm.x - cold.x).norm(), 1e-8 * (1.0 + cold.x.norm())) << "seed " << kSeed + 2 << " tick " << tick;
    expectKkt(kktResiduals(*warm.solver, *warm.problem, warm.x), "warm", kSeed + 2, tick);
    cold_iterations += cold.solver->info().iterations;
    warm_iterations += warm.solver->info().iterations;
    warm_additions += warm.solver->info().warm_start_additions;
    warm_used += warm.solver->info().warm_started ? 1 : 0;
    schur_used += warm.solver->info().schur_settled ? 1 : 0;
  }
  std::printf("warm start over 60 solves: cold %d iterations; warm %d iterations + %d installed constraints, "
              "%d warm starts used (%d settled by the Schur complement)\n", cold_iterations, warm_iterations,
              warm_additions, warm_used, schur_used);
  EXPECT_GE(schur_used, 30);
  EXPECT_LT(warm_iterations, cold_iterations / 4);
  EXPECT_LE(warm_iterations + warm_additions, cold_iterations);  // equal when the cold run never drops
  EXPECT_GE(warm_used, 50);
}

// The Schur-complement warm start: it settles a re-solve whose previous active set is still optimal (same
// solution as cold, KKT), steps aside when the set has changed (the dual method then finds the new one), and can
// be switched off.
TEST(qpShapes, SchurWarmStartSettlesUnchangedSetsAndStepsAsideOtherwise) {
  MpcFixture cold;
  MpcFixture warm;
  warm.solver->setWarmStart(true);
  const MpcShape mpc;
  std::mt19937_64 rng(kSeed + 7);
  mpc.build(MpcShape::pushedState(rng, 1.5), MpcShape::standing(), *cold.problem);
  *warm.problem = *cold.problem;
  ASSERT_EQ(warm.solver->solve(*warm.problem, warm.x), QpStatus::kOptimal);
  ASSERT_GT(warm.solver->info().active_inequalities, 10) << "the test needs a problem with many active constraints";
  EXPECT_FALSE(warm.solver->info().schur_settled) << "the first solve has no previous set";
  // The same problem again: the previous set is optimal.
  ASSERT_EQ(warm.solver->solve(*warm.problem, warm.x), QpStatus::kOptimal);
  EXPECT_TRUE(warm.solver->info().schur_settled);
  EXPECT_EQ(warm.solver->info().iterations, 0);
  ASSERT_EQ(cold.solver->solve(*cold.problem, cold.x), QpStatus::kOptimal);
  EXPECT_LE((warm.x - cold.x).norm(), 1e-9 * (1.0 + cold.x.norm()));
  expectKkt(kktResiduals(*warm.solver, *warm.problem, warm.x), "schur", kSeed + 7, 0);
  // A different push: the active set changes, the Schur test fails and the dual method takes over.
  mpc.build(MpcShape::pushedState(rng, 1.5), MpcShape::standing(), *cold.problem);
  *warm.problem = *cold.problem;
  ASSERT_EQ(warm.solver->solve(*warm.problem, warm.x), QpStatus::kOptimal);
  ASSERT_EQ(cold.solver->solve(*cold.problem, cold.x), QpStatus::kOptimal);
  EXPECT_FALSE(warm.solver->info().schur_settled);
  EXPECT_TRUE(warm.solver->info().warm_started || warm.solver->info().warm_start_rejected);
  EXPECT_LE((warm.x - cold.x).norm(), 1e-8 * (1.0 + cold.x.norm()));
  expectKkt(kktResiduals(*warm.solver, *warm.problem, warm.x), "schur fallback", kSeed + 7, 1);
  // Switched off: the same re-solve goes through the ordinary warm start.
  QpSettings settings = warm.solver->settings();
  settings.schur_first = false;
  warm.solver->setSettings(settings);
  ASSERT_EQ(warm.solver->solve(*warm.problem, warm.x), QpStatus::kOptimal);
  EXPECT_FALSE(warm.solver->info().schur_settled);
  EXPECT_TRUE(warm.solver->info().warm_started);
  EXPECT_LE((warm.x - cold.x).norm(), 1e-8 * (1.0 + cold.x.norm()));
}

// Standing: H does not change, so the factor is reused and the warm start continues from the previous J and R.
TEST(qpShapes, HotStartWithReusedFactorMatchesCold) {
  MpcFixture hot;
  MpcFixture cold;
  hot.solver->setWarmStart(true);
  const MpcShape mpc;
  std::mt19937_64 rng(kSeed + 7);
  Eigen::VectorXd s = MpcShape::pushedState(rng, 1.5);
  // One draw per statement, the right operand first (GCC's former order, as above).
  const Eigen::VectorXd unpushed = MpcShape::pushedState(rng, 0.0);
  const Eigen::VectorXd pushed = MpcShape::pushedState(rng, 1.0);
  const Eigen::VectorXd drift = pushed - unpushed;
  mpc.build(s, MpcShape::standing(), *hot.problem);
  ASSERT_EQ(hot.solver->factorizeHessian(*hot.problem), QpStatus::kOptimal);
  int reused = 0;
  int hot_iterations = 0;
  int cold_iterations = 0;
  for (int tick = 0; tick < 100; ++tick) {
    s += 0.004 * drift;
    mpc.build(s, MpcShape::standing(), *hot.problem);
    *cold.problem = *hot.problem;
    ASSERT_EQ(hot.solver->solveWithFactorizedHessian(*hot.problem, hot.x), QpStatus::kOptimal) << "tick " << tick;
    ASSERT_EQ(cold.solver->solve(*cold.problem, cold.x), QpStatus::kOptimal);
    EXPECT_LE((hot.x - cold.x).norm(), 1e-8 * (1.0 + cold.x.norm())) << "seed " << kSeed + 7 << " tick " << tick;
    expectKkt(kktResiduals(*hot.solver, *hot.problem, hot.x), "hot", kSeed + 7, tick);
    reused += hot.solver->info().factorisation_reused ? 1 : 0;
    hot_iterations += hot.solver->info().iterations + hot.solver->info().warm_start_additions;
    cold_iterations += cold.solver->info().iterations;
  }
  std::printf("hot start over 100 solves: %d reused J/R, %d updates vs %d cold iterations\n", reused,
              hot_iterations, cold_iterations);
  EXPECT_GE(reused, 80);
  EXPECT_LT(hot_iterations, cold_iterations / 3);
}

TEST(qpShapes, WarmStartSurvivesChangingDimensions) {
  WbicFixture f;
  f.solver->setWarmStart(true);
  WbicFixture reference;
  std::mt19937_64 rng(kSeed + 3);
  for (int trial = 0; trial < 500; ++trial) {
    makeWbicProblem(1 + (trial / 7) % 2, rng, *f.problem);  // contact count switches every 7 solves
    *reference.problem = *f.problem;
    ASSERT_EQ(f.solver->solve(*f.problem, f.x), QpStatus::kOptimal) << "trial " << trial;
    ASSERT_EQ(reference.solver->solve(*reference.problem, reference.x), QpStatus::kOptimal);
    EXPECT_LE((f.x - reference.x).norm(), 1e-9 * (1.0 + reference.x.norm())) << "trial " << trial;
    if (trial % 50 == 0) f.solver->resetWarmStart();
  }
  // After an infeasible problem the next solve still works.
  f.problem->b_in(4) = 1e6;  // f_z >= 1e6 together with f_z <= 120
  EXPECT_EQ(f.solver->solve(*f.problem, f.x), QpStatus::kInfeasible);
  makeWbicProblem(2, rng, *f.problem);
  EXPECT_EQ(f.solver->solve(*f.problem, f.x), QpStatus::kOptimal);
}

TEST(qpShapes, FactorisationReuseGivesTheSameSolution) {
  MpcFixture f;
  MpcFixture reference;
  const MpcShape mpc;
  std::mt19937_64 rng(kSeed + 4);
  mpc.build(MpcShape::pushedState(rng), MpcShape::standing(), *f.problem);
  ASSERT_EQ(f.solver->factorizeHessian(*f.problem), QpStatus::kOptimal);
  for (int trial = 0; trial < 10; ++trial) {
    // Same H (same schedule and yaw), new state: only g changes; the bounds change too.
    mpc.build(MpcShape::pushedState(rng), MpcShape::standing(), *f.problem);
    f.problem->b_in(5 + 6 * trial) = -20.0;  // a lower f_max on one contact
    *reference.problem = *f.problem;
    ASSERT_EQ(f.solver->solveWithFactorizedHessian(*f.problem, f.x), QpStatus::kOptimal);
    ASSERT_EQ(reference.solver->solve(*reference.problem, reference.x), QpStatus::kOptimal);
    EXPECT_LE((f.x - reference.x).norm(), 1e-9 * (1.0 + reference.x.norm()));
  }
}

template <class FixtureT, class Build>
void expectNoAllocation(FixtureT& f, Build&& build) {
  if (!rmpwbc::test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable";
  build();
  QpStatus s1, s2, s3, s4, s5;
  std::size_t count = 0;
  {
    rmpwbc::test::AllocationScope scope;
    Eigen::internal::set_is_malloc_allowed(false);
    f.solver->setWarmStart(false);
    s1 = f.solver->solve(*f.problem, f.x);
    f.solver->setWarmStart(true);
    s2 = f.solver->solve(*f.problem, f.x);  // warm
    s3 = f.solver->factorizeHessian(*f.problem);
    s4 = f.solver->solveWithFactorizedHessian(*f.problem, f.x);
    f.problem->b_in(0) = std::numeric_limits<double>::quiet_NaN();
    s5 = f.solver->solve(*f.problem, f.x);
    Eigen::internal::set_is_malloc_allowed(true);
    count = scope.allocations();
  }
  EXPECT_EQ(count, 0u);
  EXPECT_EQ(s1, QpStatus::kOptimal);
  EXPECT_EQ(s2, QpStatus::kOptimal);
  EXPECT_EQ(s3, QpStatus::kOptimal);
  EXPECT_EQ(s4, QpStatus::kOptimal);
  EXPECT_EQ(s5, QpStatus::kInvalidInput);
}

TEST(qpShapes, SolvingAllocatesNothingWbic) {
  WbicFixture f;
  std::mt19937_64 rng(kSeed + 5);
  expectNoAllocation(f, [&] { makeWbicProblem(2, rng, *f.problem); });
}

TEST(qpShapes, SolvingAllocatesNothingMpc) {
  MpcFixture f;
  const MpcShape mpc;
  std::mt19937_64 rng(kSeed + 6);
  expectNoAllocation(f, [&] { mpc.build(MpcShape::pushedState(rng), MpcShape::standing(), *f.problem); });
}

}  // namespace
}  // namespace rmpwbc::qp::test

// Seeded random problems: KKT conditions on thousands of instances and brute-force agreement on tiny ones.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <random>

#include "firmware/qp/dense_qp_solver.hpp"
#include "test/qp/qp_test_util.hpp"

namespace rmpwbc::qp::test {
namespace {

constexpr std::uint64_t kSeed = 20261213;

TEST(qpRandom, TinyProblemsMatchBruteForceEnumeration) {
  Fixture<4, 2, 6> f;
  std::mt19937_64 rng(kSeed);
  std::uniform_int_distribution<int> dim_n(1, 4), dim_me(0, 2), dim_mi(0, 6), kind(0, 5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int optimal = 0;
  int infeasible = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    ProblemSpec spec;
    spec.n = dim_n(rng);
    spec.m_eq = std::min(dim_me(rng), spec.n);
    spec.m_in = dim_mi(rng);
    spec.condition = std::pow(10.0, 4.0 * unit(rng));
    spec.kind = static_cast<ProblemKind>(kind(rng));
    randomProblem(spec, rng, *f.problem);
    // A quarter of the instances get random right-hand sides: some of those are infeasible.
    if (unit(rng) < 0.25) {
      for (int i = 0; i < f.problem->num_ineq; ++i) f.problem->b_in(i) = 2.0 * unit(rng) - 0.5;
    }
    const DenseProblem dense = toDense(*f.problem);
    Eigen::VectorXd x_bf;
    double f_bf = 0.0;
    const bool feasible = bruteForceSolve(dense, x_bf, f_bf);
    const QpStatus status = f.solver->solve(*f.problem, f.x);
    if (feasible) {
      ASSERT_EQ(status, QpStatus::kOptimal) << "seed " << kSeed << " trial " << trial;
      const double tol = 1e-6 * (1.0 + x_bf.norm());
      EXPECT_LE((f.x.head(spec.n) - x_bf).norm(), tol) << "seed " << kSeed << " trial " << trial;
      EXPECT_NEAR(f.solver->info().objective, f_bf, 1e-7 * (1.0 + std::abs(f_bf))) << "trial " << trial;
      expectKkt(kktResiduals(*f.solver, *f.problem, f.x), "tiny", kSeed, trial);
      ++optimal;
    } else {
      EXPECT_EQ(status, QpStatus::kInfeasible) << "seed " << kSeed << " trial " << trial;
      ++infeasible;
    }
    EXPECT_TRUE(f.x.tail(4 - spec.n).isZero()) << "padding of x must stay zero";
  }
  std::printf("tiny: %d optimal, %d infeasible (brute force agreed)\n", optimal, infeasible);
  EXPECT_GT(infeasible, 50);
}

template <int N, int ME, int MI>
void runKktSweep(int trials, int n_min, std::uint64_t seed, const char* name) {
  Fixture<N, ME, MI> f;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> dim_n(n_min, N), dim_me(0, ME), dim_mi(0, MI), kind(0, 5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  KktResiduals worst;
  int max_active = 0;
  for (int trial = 0; trial < trials; ++trial) {
    ProblemSpec spec;
    spec.n = dim_n(rng);
    spec.m_eq = std::min(dim_me(rng), spec.n - 1);
    spec.m_in = dim_mi(rng);
    spec.condition = std::pow(10.0, 6.0 * unit(rng));
    spec.kind = static_cast<ProblemKind>(kind(rng));
    randomProblem(spec, rng, *f.problem);
    const QpStatus status = f.solver->solve(*f.problem, f.x);
    ASSERT_EQ(status, QpStatus::kOptimal) << name << " seed " << seed << " trial " << trial;
    const KktResiduals k = kktResiduals(*f.solver, *f.problem, f.x);
    expectKkt(k, name, seed, trial);
    worst.stationarity = std::max(worst.stationarity, k.stationarity);
    worst.primal = std::max(worst.primal, k.primal);
    worst.complementarity = std::max(worst.complementarity, k.complementarity);
    max_active = std::max(max_active, f.solver->info().active_set_size);
  }
  std::printf("%s: %d problems, worst stationarity %.2e primal %.2e complementarity %.2e, max active %d\n", name,
              trials, worst.stationarity, worst.primal, worst.complementarity, max_active);
}

// Warm starts on random problems with equalities: each problem is re-solved after a small change of g (the
// previous active set is usually still optimal: the Schur-complement path) and after a large one (usually not:
// the dual method); every warm solution equals the cold one and satisfies KKT.
TEST(qpRandom, WarmStartsAfterSmallAndLargeChangesMatchCold) {
  Fixture<30, 8, 60> cold;
  Fixture<30, 8, 60> warm;
  warm.solver->setWarmStart(true);
  std::mt19937_64 rng(kSeed + 4);
  std::uniform_int_distribution<int> dim_me(0, 8), kind(0, 5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  int schur = 0;
  int dual = 0;
  for (int trial = 0; trial < 200; ++trial) {
    ProblemSpec spec;
    spec.n = 30;
    spec.m_eq = dim_me(rng);
    spec.m_in = 60;
    spec.condition = std::pow(10.0, 4.0 * unit(rng));
    spec.kind = static_cast<ProblemKind>(kind(rng));
    randomProblem(spec, rng, *cold.problem);
    warm.solver->resetWarmStart();
    *warm.problem = *cold.problem;
    if (warm.solver->solve(*warm.problem, warm.x) != QpStatus::kOptimal) continue;  // infeasible instances
    for (const double change : {1e-6, 1.0}) {
      for (int k = 0; k < spec.n; ++k) cold.problem->g(k) += change * normal(rng) * (1.0 + std::abs(cold.problem->g(k)));
      *warm.problem = *cold.problem;
      const QpStatus sc = cold.solver->solve(*cold.problem, cold.x);
      const QpStatus sw = warm.solver->solve(*warm.problem, warm.x);
      ASSERT_EQ(sw, sc) << "trial " << trial << " change " << change;
      if (sc != QpStatus::kOptimal) break;
      EXPECT_LE((warm.x - cold.x).norm(), 1e-7 * (1.0 + cold.x.norm())) << "trial " << trial << " change " << change;
      expectKkt(kktResiduals(*warm.solver, *warm.problem, warm.x), "warm", kSeed + 4, trial);
      (warm.solver->info().schur_settled ? schur : dual) += 1;
    }
  }
  std::printf("warm re-solves: %d settled by the Schur complement, %d by the dual method\n", schur, dual);
  EXPECT_GT(schur, 50);
  EXPECT_GT(dual, 50);
}

TEST(qpRandom, KktHoldsSmall) { runKktSweep<12, 6, 24>(2000, 1, kSeed + 1, "n<=12"); }
TEST(qpRandom, KktHoldsMedium) { runKktSweep<40, 12, 80>(300, 13, kSeed + 2, "n<=40"); }
TEST(qpRandom, KktHoldsLarge) { runKktSweep<100, 10, 200>(20, 80, kSeed + 3, "n<=100"); }

}  // namespace
}  // namespace rmpwbc::qp::test

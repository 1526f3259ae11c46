// Infeasibility, bad input, the iteration cap and hand-computed examples.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <random>

#include "firmware/qp/dense_qp_solver.hpp"
#include "test/qp/qp_test_util.hpp"

namespace rmpwbc::qp::test {
namespace {

constexpr std::uint64_t kSeed = 20261213;

TEST(qpEdge, InfeasibleProblemsAreReported) {
  Fixture<12, 6, 24> f;
  std::mt19937_64 rng(kSeed + 4);
  std::uniform_int_distribution<int> dim_n(1, 12), dim_me(0, 4), dim_mi(2, 24);
  for (int trial = 0; trial < 500; ++trial) {
    const int n = dim_n(rng);
    // One draw per statement (test/lint/check_random_draws.sh), in GCC's former order for a call's arguments:
    // the inequality count (the later argument) first.
    const int m_in = dim_mi(rng);
    const int m_eq = std::min(dim_me(rng), n - 1);
    randomInfeasibleProblem(n, m_eq, m_in, rng, *f.problem);
    EXPECT_EQ(f.solver->solve(*f.problem, f.x), QpStatus::kInfeasible) << "seed " << kSeed + 4 << " trial " << trial;
    EXPECT_TRUE(f.x.allFinite());
  }
}

TEST(qpEdge, InconsistentEqualitiesAndEmptyBoxAreInfeasible) {
  Fixture<4, 2, 6> f;
  auto& p = *f.problem;
  p.H.setIdentity();
  p.g.setZero();
  p.num_eq = 2;
  p.num_ineq = 0;
  p.A_eq.setZero();
  p.num_vars = 3;
  p.A_eq.row(0) << 1, 1, 0, 0;
  p.A_eq.row(1) << 2, 2, 0, 0;  // parallel to row 0 ...
  p.b_eq << 1, 3;            // ... with an inconsistent right-hand side
  EXPECT_EQ(f.solver->solve(p, f.x), QpStatus::kInfeasible);
  p.b_eq(1) = 2;  // consistent: redundant, skipped
  EXPECT_EQ(f.solver->solve(p, f.x), QpStatus::kOptimal);
  EXPECT_EQ(f.solver->info().redundant_equalities, 1);
  EXPECT_NEAR(f.x(0), 0.5, 1e-12);
  p.num_eq = 0;
  p.num_ineq = 2;
  p.A_in.setZero();
  p.A_in(0, 1) = 1;   // x1 >= 1
  p.A_in(1, 1) = -1;  // x1 <= 0.5
  p.b_in << 1, -0.5, 0, 0, 0, 0;
  EXPECT_EQ(f.solver->solve(p, f.x), QpStatus::kInfeasible);
  // A zero row with a positive bound (0 >= 1) is infeasible; with a non-positive one it is ignored.
  p.num_ineq = 1;
  p.A_in.row(0).setZero();
  p.b_in(0) = 1.0;
  EXPECT_EQ(f.solver->solve(p, f.x), QpStatus::kInfeasible);
  p.b_in(0) = -1.0;
  EXPECT_EQ(f.solver->solve(p, f.x), QpStatus::kOptimal);
}

TEST(qpEdge, BadInputGivesTheRightStatus) {
  Fixture<4, 2, 6> f;
  std::mt19937_64 rng(kSeed + 5);
  auto& p = *f.problem;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto fresh = [&] { randomProblem(ProblemSpec{4, 2, 6, 10.0, ProblemKind::kGeneric}, rng, p); };
  auto expectStatus = [&](QpStatus expected, const char* what) {
    f.x.setConstant(7.0);
    EXPECT_EQ(f.solver->solve(p, f.x), expected) << what;
    EXPECT_EQ(f.solver->info().status, expected) << what;
    if (expected == QpStatus::kInvalidInput || expected == QpStatus::kNotConvex) {
      EXPECT_TRUE(f.x.isZero()) << what << ": x must be zeroed on failure";
    }
  };
  fresh();
  expectStatus(QpStatus::kOptimal, "baseline");
  fresh(); p.H(1, 2) = nan; p.H(2, 1) = nan; expectStatus(QpStatus::kInvalidInput, "NaN in H");
  fresh(); p.g(0) = inf; expectStatus(QpStatus::kInvalidInput, "Inf in g");
  fresh(); p.A_eq(1, 3) = nan; expectStatus(QpStatus::kInvalidInput, "NaN in A_eq");
  fresh(); p.b_eq(0) = -inf; expectStatus(QpStatus::kInvalidInput, "Inf in b_eq");
  fresh(); p.A_in(5, 0) = inf; expectStatus(QpStatus::kInvalidInput, "Inf in A_in");
  fresh(); p.b_in(2) = nan; expectStatus(QpStatus::kInvalidInput, "NaN in b_in");
  fresh(); p.num_vars = 0; expectStatus(QpStatus::kInvalidInput, "no variables");
  fresh(); p.num_vars = 5; expectStatus(QpStatus::kInvalidInput, "too many variables");
  fresh(); p.num_eq = -1; expectStatus(QpStatus::kInvalidInput, "negative equality count");
  fresh(); p.num_eq = 3; expectStatus(QpStatus::kInvalidInput, "too many equalities");
  fresh(); p.num_ineq = 7; expectStatus(QpStatus::kInvalidInput, "too many inequalities");
  fresh(); p.H(0, 1) += 1.0; expectStatus(QpStatus::kInvalidInput, "asymmetric H");
  fresh(); p.H(3, 3) = -1.0; expectStatus(QpStatus::kNotConvex, "indefinite H");
  fresh(); p.H.setZero(); expectStatus(QpStatus::kNotConvex, "zero H");
  fresh();
  p.H.setIdentity();
  p.H(3, 3) = 1e-15;
  expectStatus(QpStatus::kNotConvex, "ill-conditioned H");
  // NaN outside the used blocks is never read.
  fresh();
  p.num_vars = 3;
  p.num_eq = 1;
  p.num_ineq = 4;
  p.H.row(3).setConstant(nan);
  p.H.col(3).setConstant(nan);
  p.A_eq.row(1).setConstant(nan);
  p.A_in.bottomRows(2).setConstant(nan);
  p.A_in.col(3).setConstant(nan);
  expectStatus(QpStatus::kOptimal, "NaN in padding");
  // Solving with a factor of another size, or before any factorisation, is refused.
  DenseQpSolver<4, 2, 6> fresh_solver;
  EXPECT_EQ(fresh_solver.solveWithFactorizedHessian(p, f.x), QpStatus::kInvalidInput);
  EXPECT_EQ(fresh_solver.factorizeHessian(p), QpStatus::kOptimal);
  p.num_vars = 2;
  EXPECT_EQ(fresh_solver.solveWithFactorizedHessian(p, f.x), QpStatus::kInvalidInput);
}

// The symmetry and finiteness check of H runs in 8 x 8 tiles with a ragged edge, and the Cholesky in column blocks of
// 32: a single bad entry anywhere in the used block (either triangle) must be caught, the padding never read, and
// the factor right for sizes on and across the block boundaries.
TEST(qpEdge, BadEntriesAnywhereInALargeHessianAreCaught) {
  Fixture<48, 2, 8> f;
  std::mt19937_64 rng(kSeed + 6);
  auto& p = *f.problem;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const int n : {7, 8, 9, 16, 31, 32, 33, 40, 47, 48}) {
    randomProblem(ProblemSpec{n, 2, 8, 10.0, ProblemKind::kGeneric}, rng, p);
    ASSERT_EQ(f.solver->solve(p, f.x), QpStatus::kOptimal) << "n " << n;
    expectKkt(kktResiduals(*f.solver, p, f.x), "large H", kSeed + 6, n);
    const auto original = p.H;
    std::uniform_int_distribution<int> index(0, n - 1);
    for (int trial = 0; trial < 40; ++trial) {
      int i = index(rng);
      int j = index(rng);
      if (i == j) j = (i + 1) % n;
      for (const double bad : {nan, inf, -inf, 1.0}) {
        p.H = original;
        if (bad == 1.0) {
          p.H(i, j) += 1.0;  // asymmetric
        } else {
          p.H(i, j) = bad;  // one triangle only, or both (then also not finite)
          if (trial % 2 == 0) p.H(j, i) = bad;
        }
        EXPECT_EQ(f.solver->solve(p, f.x), QpStatus::kInvalidInput) << "n " << n << " H(" << i << "," << j << ") = " << bad;
      }
    }
    p.H = original;
    if (n < 48) {
      p.H.bottomRows(48 - n).setConstant(nan);
      p.H.rightCols(48 - n).setConstant(nan);
      EXPECT_EQ(f.solver->solve(p, f.x), QpStatus::kOptimal) << "n " << n << ": padding read";
    }
  }
}

// A cold solve whose equality-constrained minimum satisfies every inequality is settled by the Schur test
// (no active-set update, no L^-T); one whose minimum violates an inequality is not, and both are correct.
TEST(qpEdge, ColdSolveWithInactiveInequalitiesIsSettledDirectly) {
  Fixture<4, 2, 6> f;
  auto& p = *f.problem;
  p.num_vars = 3;
  p.num_eq = 1;
  p.num_ineq = 3;
  p.H.setZero();
  p.H.diagonal() << 2.0, 4.0, 1.0, 0.0;
  p.g << -2.0, 4.0, -1.0, 0.0;  // unconstrained minimum (1, -1, 1)
  p.A_eq.setZero();
  p.A_eq.row(0) << 0.0, 0.0, 1.0, 0.0;
  p.b_eq << 3.0, 0.0;  // x2 = 3 (the second row is unused padding: num_eq = 1)
  p.A_in.setZero();
  for (int i = 0; i < 3; ++i) p.A_in(i, i) = 1.0;
  p.b_in << -5.0, -5.0, -5.0, 0, 0, 0;  // x >= -5: inactive at (1, -1, 3)
  ASSERT_EQ(f.solver->solve(p, f.x), QpStatus::kOptimal);
  EXPECT_TRUE(f.solver->info().schur_settled);
  EXPECT_EQ(f.solver->info().iterations, 0);
  EXPECT_NEAR(f.x(0), 1.0, 1e-14);
  EXPECT_NEAR(f.x(1), -1.0, 1e-14);
  EXPECT_NEAR(f.x(2), 3.0, 1e-14);
  EXPECT_NEAR(f.solver->equalityMultipliers()(0), 2.0, 1e-12);  // H x + g = A_eq^T lambda: 1 * 3 - 1 = 2
  p.b_in(1) = 0.0;  // x1 >= 0 now cuts the minimum off: the dual method adds it
  ASSERT_EQ(f.solver->solve(p, f.x), QpStatus::kOptimal);
  EXPECT_FALSE(f.solver->info().schur_settled);
  EXPECT_NEAR(f.x(1), 0.0, 1e-14);
  EXPECT_NEAR(f.solver->inequalityMultipliers()(1), 4.0, 1e-12);  // 4 * 0 + 4 = mu
  expectKkt(kktResiduals(*f.solver, p, f.x), "edge", 0, 0);
}

TEST(qpEdge, IterationLimitIsHonoured) {
  Fixture<12, 6, 24> f;
  std::mt19937_64 rng(kSeed + 6);
  int limited = 0;
  for (int trial = 0; trial < 200; ++trial) {
    randomProblem(ProblemSpec{12, 4, 24, 1e3, ProblemKind::kGeneric}, rng, *f.problem);
    QpSettings settings;
    ASSERT_EQ(f.solver->solve(*f.problem, f.x), QpStatus::kOptimal);
    const int needed = f.solver->info().iterations;
    for (int cap : {0, 1, needed / 2, needed - 1, needed}) {
      if (cap < 0) continue;
      settings.max_iterations = cap;
      DenseQpSolver<12, 6, 24> capped(settings);
      const QpStatus status = capped.solve(*f.problem, f.x);
      EXPECT_LE(capped.info().iterations, cap);
      if (cap < needed) {
        EXPECT_EQ(status, QpStatus::kIterationLimit) << "trial " << trial << " cap " << cap;
        EXPECT_TRUE(f.x.allFinite());
        ++limited;
      } else {
        EXPECT_EQ(status, QpStatus::kOptimal);
      }
    }
  }
  EXPECT_GT(limited, 500);
}

TEST(qpEdge, HandComputedExamples) {
  // min 0.5 (x0^2 + x1^2) - x0 - x1  s.t. x0 + x1 <= 1 (as -x0 - x1 >= -1), x0 >= 0.8: x = (0.8, 0.2).
  Fixture<4, 2, 6> f;
  auto& p = *f.problem;
  p.num_vars = 2;
  p.num_eq = 0;
  p.num_ineq = 2;
  p.H.setIdentity();
  p.g << -1, -1, 0, 0;
  p.A_in.row(0) << -1, -1, 0, 0;
  p.A_in.row(1) << 1, 0, 0, 0;
  p.b_in.head(2) << -1, 0.8;
  ASSERT_EQ(f.solver->solve(p, f.x), QpStatus::kOptimal);
  EXPECT_NEAR(f.x(0), 0.8, 1e-14);
  EXPECT_NEAR(f.x(1), 0.2, 1e-14);
  // Stationarity: x - (1,1) = mu0 (-1,-1) + mu1 (1,0): mu0 = 0.8, mu1 = 0.6.
  EXPECT_NEAR(f.solver->inequalityMultipliers()(0), 0.8, 1e-14);
  EXPECT_NEAR(f.solver->inequalityMultipliers()(1), 0.6, 1e-14);
  EXPECT_EQ(f.solver->info().active_set_size, 2);
  EXPECT_NEAR(f.solver->info().objective, 0.5 * (0.64 + 0.04) - 1.0, 1e-14);
  // Equality-only and one variable.
  // One variable: min x^2 - 2x s.t. x >= 3.
  p.num_vars = 1;
  p.num_ineq = 1;
  p.H(0, 0) = 2.0;
  p.g(0) = -2.0;
  p.A_in(0, 0) = 1.0;
  p.b_in(0) = 3.0;
  ASSERT_EQ(f.solver->solve(p, f.x), QpStatus::kOptimal);
  EXPECT_NEAR(f.x(0), 3.0, 1e-15);
  EXPECT_NEAR(f.solver->inequalityMultipliers()(0), 4.0, 1e-14);
}

TEST(qpEdge, ZeroMaximumConstraintCountsCompile) {
  Fixture<3, 0, 0> unconstrained;
  unconstrained.problem->H = Eigen::Vector3d(1, 2, 4).asDiagonal();
  unconstrained.problem->g << 1, 1, 1;
  ASSERT_EQ(unconstrained.solver->solve(*unconstrained.problem, unconstrained.x), QpStatus::kOptimal);
  EXPECT_TRUE(unconstrained.x.isApprox(Eigen::Vector3d(-1, -0.5, -0.25)));
  Fixture<3, 1, 0> eq_only;
  eq_only.problem->H.setIdentity();
  eq_only.problem->g.setZero();
  eq_only.problem->A_eq << 1, 1, 1;
  eq_only.problem->b_eq << 3;
  ASSERT_EQ(eq_only.solver->solve(*eq_only.problem, eq_only.x), QpStatus::kOptimal);
  EXPECT_TRUE(eq_only.x.isApprox(Eigen::Vector3d(1, 1, 1)));
  EXPECT_NEAR(eq_only.solver->equalityMultipliers()(0), 1.0, 1e-14);
}

}  // namespace
}  // namespace rmpwbc::qp::test

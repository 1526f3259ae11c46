// Helpers for the QP solver tests: seeded random problem generators, an independent KKT checker and a brute-force
// active-set enumeration for tiny problems. Test code, so it may allocate (Eigen dynamic matrices).
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>

#include "firmware/qp/dense_qp_solver.hpp"

namespace rmpwbc::qp::test {

// Tolerances the tests demand of an optimal solution (all relative, see kktResiduals). The solver's own
// primal tolerance is 1e-9; these leave one order of magnitude for rounding in the checker.
inline constexpr double kStationarityTol = 1e-8;
inline constexpr double kPrimalTol = 1e-8;
inline constexpr double kComplementarityTol = 1e-8;

struct KktResiduals {
  double stationarity = 0.0;     // ||H x + g - A_eq^T lambda - A_in^T mu||_inf / (1 + max of the terms' norms)
  double primal = 0.0;           // max_i violation_i / (||a_i|| + |b_i|), equalities by |residual|
  double dual = 0.0;             // max(0, -min mu)
  double complementarity = 0.0;  // max_i |mu_i s_i| / ((1 + |mu_i|)(||a_i|| + |b_i|))
};

// Dense copies of the active blocks of a fixed-size problem.
struct DenseProblem {
  Eigen::MatrixXd H, A_eq, A_in;
  Eigen::VectorXd g, b_eq, b_in;
};

template <class Problem>
DenseProblem toDense(const Problem& p) {
  DenseProblem d;
  const int n = p.num_vars;
  d.H = p.H.topLeftCorner(n, n);
  d.g = p.g.head(n);
  d.A_eq.resize(p.num_eq, n);
  d.b_eq.resize(p.num_eq);
  d.A_in.resize(p.num_ineq, n);
  d.b_in.resize(p.num_ineq);
  if constexpr (Problem::kMaxEqualities > 0) {
    d.A_eq = p.A_eq.topLeftCorner(p.num_eq, n);
    d.b_eq = p.b_eq.head(p.num_eq);
  }
  if constexpr (Problem::kMaxInequalities > 0) {
    d.A_in = p.A_in.topLeftCorner(p.num_ineq, n);
    d.b_in = p.b_in.head(p.num_ineq);
  }
  return d;
}

inline double rowScale(const Eigen::VectorXd& a, double b) { return std::max(a.norm() + std::abs(b), 1e-300); }

inline KktResiduals kktResiduals(const DenseProblem& p, const Eigen::VectorXd& x, const Eigen::VectorXd& lambda,
                                 const Eigen::VectorXd& mu) {
  KktResiduals k;
  const Eigen::VectorXd hx = p.H * x;
  const Eigen::VectorXd ael = p.A_eq.transpose() * lambda;
  const Eigen::VectorXd aim = p.A_in.transpose() * mu;
  const Eigen::VectorXd grad = hx + p.g - ael - aim;
  const double scale = 1.0 + std::max({hx.lpNorm<Eigen::Infinity>(), p.g.lpNorm<Eigen::Infinity>(),
                                       ael.lpNorm<Eigen::Infinity>(), aim.lpNorm<Eigen::Infinity>()});
  k.stationarity = grad.size() > 0 ? grad.lpNorm<Eigen::Infinity>() / scale : 0.0;
  for (Eigen::Index e = 0; e < p.A_eq.rows(); ++e) {
    const double res = p.A_eq.row(e).dot(x) - p.b_eq(e);
    k.primal = std::max(k.primal, std::abs(res) / rowScale(p.A_eq.row(e).transpose(), p.b_eq(e)));
  }
  for (Eigen::Index i = 0; i < p.A_in.rows(); ++i) {
    const double s = p.A_in.row(i).dot(x) - p.b_in(i);
    const double sc = rowScale(p.A_in.row(i).transpose(), p.b_in(i));
    k.primal = std::max(k.primal, std::max(0.0, -s) / sc);
    k.dual = std::max(k.dual, std::max(0.0, -mu(i)));
    k.complementarity = std::max(k.complementarity, std::abs(mu(i) * s) / ((1.0 + std::abs(mu(i))) * sc));
  }
  return k;
}

template <class Solver, class Problem, class Vec>
KktResiduals kktResiduals(const Solver& solver, const Problem& p, const Vec& x) {
  const DenseProblem d = toDense(p);
  Eigen::VectorXd lambda(p.num_eq);
  Eigen::VectorXd mu(p.num_ineq);
  if constexpr (Problem::kMaxEqualities > 0) lambda = solver.equalityMultipliers().head(p.num_eq);
  if constexpr (Problem::kMaxInequalities > 0) mu = solver.inequalityMultipliers().head(p.num_ineq);
  return kktResiduals(d, x.head(p.num_vars), lambda, mu);
}

// Brute force for tiny problems: the optimum of a strictly convex QP is the equality-constrained minimiser of
// some subset of inequalities (plus the equalities), so the feasible such minimiser of least objective is it.
// Returns false when no subset gives a feasible point (the problem is infeasible).
inline bool bruteForceSolve(const DenseProblem& p, Eigen::VectorXd& x_best, double& f_best, double feas_tol = 1e-9) {
  const int n = static_cast<int>(p.H.rows());
  const int me = static_cast<int>(p.A_eq.rows());
  const int mi = static_cast<int>(p.A_in.rows());
  bool found = false;
  f_best = std::numeric_limits<double>::infinity();
  for (int mask = 0; mask < (1 << mi); ++mask) {
    int k = me;
    for (int i = 0; i < mi; ++i) k += (mask >> i) & 1;
    Eigen::MatrixXd A(k, n);
    Eigen::VectorXd b(k);
    int row = 0;
    for (int e = 0; e < me; ++e, ++row) {
      A.row(row) = p.A_eq.row(e);
      b(row) = p.b_eq(e);
    }
    for (int i = 0; i < mi; ++i) {
      if ((mask >> i) & 1) {
        A.row(row) = p.A_in.row(i);
        b(row) = p.b_in(i);
        ++row;
      }
    }
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + k, n + k);
    K.topLeftCorner(n, n) = p.H;
    K.topRightCorner(n, k) = A.transpose();
    K.bottomLeftCorner(k, n) = A;
    Eigen::VectorXd rhs(n + k);
    rhs.head(n) = -p.g;
    rhs.tail(k) = b;
    const Eigen::VectorXd sol = K.completeOrthogonalDecomposition().solve(rhs);
    const Eigen::VectorXd x = sol.head(n);
    // Dependent, inconsistent subsets give a least-squares point that violates its own constraints: rejected below.
    bool feasible = x.allFinite();
    for (int e = 0; e < me && feasible; ++e) {
      feasible = std::abs(p.A_eq.row(e).dot(x) - p.b_eq(e)) <= feas_tol * rowScale(p.A_eq.row(e).transpose(), p.b_eq(e));
    }
    for (int i = 0; i < mi && feasible; ++i) {
      feasible = p.A_in.row(i).dot(x) - p.b_in(i) >= -feas_tol * rowScale(p.A_in.row(i).transpose(), p.b_in(i));
    }
    if (!feasible) continue;
    const double f = 0.5 * x.dot(p.H * x) + p.g.dot(x);
    if (f < f_best) {
      f_best = f;
      x_best = x;
      found = true;
    }
  }
  return found;
}

// Symmetric positive definite matrix with eigenvalues spread log-uniformly over [1, condition].
inline Eigen::MatrixXd randomSpd(int n, double condition, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd M(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = normal(rng);
  const Eigen::MatrixXd Q = M.householderQr().householderQ();
  Eigen::VectorXd eig(n);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < n; ++i) eig(i) = std::pow(condition, unit(rng));
  if (n > 1) {
    eig(0) = 1.0;
    eig(n - 1) = condition;
  }
  Eigen::MatrixXd H = Q * eig.asDiagonal() * Q.transpose();
  return 0.5 * (H + H.transpose());
}

inline Eigen::VectorXd randomVector(int n, double scale, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, scale);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v(i) = normal(rng);
  return v;
}

// Kinds of random problem, to cover the degenerate corners as well as generic ones.
enum class ProblemKind {
  kGeneric,            // random constraints, feasible by construction, about a third tight at a reference point
  kDegenerate,         // duplicated, scaled and combined rows (weakly redundant, all tight at one vertex)
  kBounds,             // box bounds plus a few general rows
  kEqualityOnly,       // no inequalities
  kUnconstrained,      // no constraints at all
  kRedundantEquality,  // equalities with exact linear combinations of earlier ones (consistent)
};

struct ProblemSpec {
  int n = 4;
  int m_eq = 1;
  int m_in = 4;
  double condition = 1e3;
  ProblemKind kind = ProblemKind::kGeneric;
};

// Fills a fixed-size problem with a random instance. The unused padding is filled with NaN to prove it is never
// read.
template <class Problem>
void randomProblem(const ProblemSpec& spec, std::mt19937_64& rng, Problem& p) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  p.H.setConstant(nan);
  p.g.setConstant(nan);
  p.A_eq.setConstant(nan);
  p.b_eq.setConstant(nan);
  p.A_in.setConstant(nan);
  p.b_in.setConstant(nan);
  const int n = spec.n;
  int me = spec.m_eq;
  int mi = spec.m_in;
  if (spec.kind == ProblemKind::kEqualityOnly) mi = 0;
  if (spec.kind == ProblemKind::kUnconstrained) me = mi = 0;
  p.num_vars = n;
  p.num_eq = me;
  p.num_ineq = mi;
  p.H.topLeftCorner(n, n) = randomSpd(n, spec.condition, rng);
  const Eigen::VectorXd x_ref = randomVector(n, 1.0, rng);
  // g pulls the unconstrained minimum well away from x_ref so that constraints bind.
  const Eigen::VectorXd x_target = x_ref + randomVector(n, 3.0, rng);
  p.g.head(n) = -(p.H.topLeftCorner(n, n) * x_target);
  for (int e = 0; e < me; ++e) {
    Eigen::VectorXd a = randomVector(n, 1.0, rng);
    if (spec.kind == ProblemKind::kRedundantEquality && e >= 1 && unit(rng) < 0.5) {
      // One draw per statement (test/lint/check_random_draws.sh), in GCC's former order for the operands of the
      // difference (right first).
      const double scale_previous = unit(rng);
      const double scale_first = unit(rng);
      a = scale_first * p.A_eq.row(0).head(n).transpose() -
          2.0 * scale_previous * p.A_eq.row(e - 1).head(n).transpose();
    }
    p.A_eq.row(e).head(n) = a.transpose();
    p.b_eq(e) = a.dot(x_ref);
  }
  for (int i = 0; i < mi; ++i) {
    Eigen::VectorXd a = randomVector(n, 1.0, rng);
    double slack = 0.0;  // active at x_ref with probability 0.35
    if (unit(rng) >= 0.35) slack = unit(rng);
    if (spec.kind == ProblemKind::kDegenerate && i >= 2) {
      const double c = unit(rng);
      const int j = static_cast<int>(unit(rng) * i) % i;
      const int k = static_cast<int>(unit(rng) * i) % i;
      const Eigen::VectorXd aj = p.A_in.row(j).head(n).transpose();
      const Eigen::VectorXd ak = p.A_in.row(k).head(n).transpose();
      if (c < 0.25) {
        a = aj;  // exact duplicate
        slack = aj.dot(x_ref) - p.b_in(j);
      } else if (c < 0.5) {
        a = (1.0 + 3.0 * unit(rng)) * aj;  // scaled duplicate, tight together with row j
        slack = 0.0;
      } else if (c < 0.75) {
        a = aj + ak;  // positive combination: weakly redundant, degenerate vertex
        slack = 0.0;
      }
    }
    if (spec.kind == ProblemKind::kBounds && i < 2 * n) {
      a.setZero();
      const int var = i / 2;
      a(var) = (i % 2 == 0) ? 1.0 : -1.0;
      slack = 0.2 * unit(rng);
    }
    p.A_in.row(i).head(n) = a.transpose();
    p.b_in(i) = a.dot(x_ref) - slack;
  }
}

// Infeasible instances with a Farkas certificate: y >= 0, A^T y = 0, b^T y > 0.
template <class Problem>
void randomInfeasibleProblem(int n, int m_eq, int m_in, std::mt19937_64& rng, Problem& p) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  randomProblem(ProblemSpec{n, m_eq, m_in, 1e2, ProblemKind::kGeneric}, rng, p);
  // The last row is minus a positive combination of k others; its bound makes the sum of bounds positive.
  const int k = std::min(m_in - 1, 1 + static_cast<int>(unit(rng) * 3.0));
  Eigen::VectorXd combo = Eigen::VectorXd::Zero(n);
  double b_sum = 0.0;
  for (int j = 0; j < k; ++j) {
    const double y = 0.1 + unit(rng);
    combo += y * p.A_in.row(j).head(n).transpose();
    b_sum += y * p.b_in(j);
  }
  p.A_in.row(m_in - 1).head(n) = -combo.transpose();
  p.b_in(m_in - 1) = -b_sum + 0.1 + unit(rng);
}

// Solver, problem (both heap-allocated once: they are large) and solution vector of one size.
template <int N, int ME, int MI>
struct Fixture {
  std::unique_ptr<DenseQpSolver<N, ME, MI>> solver = std::make_unique<DenseQpSolver<N, ME, MI>>();
  std::unique_ptr<QpProblem<N, ME, MI>> problem = std::make_unique<QpProblem<N, ME, MI>>();
  Eigen::Matrix<double, N, 1> x = Eigen::Matrix<double, N, 1>::Zero();
};

inline void expectKkt(const KktResiduals& k, const char* what, std::uint64_t seed, int trial) {
  EXPECT_LE(k.stationarity, kStationarityTol) << what << " seed " << seed << " trial " << trial;
  EXPECT_LE(k.primal, kPrimalTol) << what << " seed " << seed << " trial " << trial;
  EXPECT_LE(k.dual, 0.0) << what << " seed " << seed << " trial " << trial;
  EXPECT_LE(k.complementarity, kComplementarityTol) << what << " seed " << seed << " trial " << trial;
}

}  // namespace rmpwbc::qp::test

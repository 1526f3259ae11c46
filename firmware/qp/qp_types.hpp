// Status, settings, result information and the problem container of the dense QP solver.
//
// The problem is   minimize 0.5 x^T H x + g^T x   subject to   A_eq x = b_eq,   A_in x >= b_in
// with H symmetric positive definite. Matrices are stored at their compile-time maximum size; only the leading
// blocks given by the runtime counts (num_vars, num_eq, num_ineq) are read. Entries outside those blocks are
// never looked at, so a caller can shrink a problem (fewer contacts, eliminated swing forces) without clearing.
#pragma once

#include <Eigen/Core>

namespace rmpwbc::qp {

enum class QpStatus {
  kOptimal,         // KKT conditions hold to the tolerances in QpSettings.
  kInfeasible,      // The constraints admit no point (detected by the dual method: no dual step direction left).
  kIterationLimit,  // QpSettings::max_iterations active-set changes were not enough.
  kInvalidInput,    // NaN/Inf in the used blocks, counts out of range, H not symmetric, or no factorisation.
  kNotConvex,       // H is not positive definite, or its Cholesky factor is too ill-conditioned to trust.
};

// Human-readable name for logs; never allocates.
constexpr const char* toString(QpStatus status) {
  switch (status) {
    case QpStatus::kOptimal: return "optimal";
    case QpStatus::kInfeasible: return "infeasible";
    case QpStatus::kIterationLimit: return "iteration limit";
    case QpStatus::kInvalidInput: return "invalid input";
    case QpStatus::kNotConvex: return "not convex";
  }
  return "unknown";
}

struct QpSettings {
  // Cap on active-set changes per call (each constraint addition or removal counts one, equalities and warm-start
  // installations included), so a solve does at most this many O(n^2) updates.
  int max_iterations = 1000;
  // Inequality i is satisfied when a_i^T x - b_i >= -primal_tolerance * (||a_i||_2 + |b_i|); equalities alike.
  double primal_tolerance = 1e-9;
  // A constraint normal n is linearly dependent on the active set when the part of n orthogonal to the active
  // normals (in the H^-1 metric) is below dependency_tolerance times the H^-1 norm of n.
  double dependency_tolerance = 1e-10;
  // H is rejected as not convex when min(diag L)^2 <= min_pivot_ratio * max(diag L)^2 for its Cholesky
  // factor L (a cheap lower bound on the condition number: cond(H) >= max/min of that ratio).
  double min_pivot_ratio = 1e-13;
  // |H_ij - H_ji| <= symmetry_tolerance * max|H_kk| is required; only the lower triangle is used after that.
  double symmetry_tolerance = 1e-9;
  // Start from the previous solve's active set (see DenseQpSolver::setWarmStart).
  bool warm_start = false;
  // Before the dual method, solve the KKT system of a guessed active set directly (Schur complement, no O(n^2)
  // update per constraint) and accept it if it is optimal: the equalities, plus on a warm start the previous
  // active inequalities. Settles re-solves whose active set did not change, and problems whose
  // equality-constrained minimum is feasible, without ever forming L^-T.
  bool schur_first = true;
};

struct QpInfo {
  QpStatus status = QpStatus::kInvalidInput;
  // Active-set changes made by the dual method in this call: equality additions, inequality additions and drops
  // (including drops that repair a warm-start set, and a rejected warm attempt before its cold restart).
  int iterations = 0;
  // Previous active inequalities installed in the factorisation before the dual method started (one update each,
  // no line search). Counted against max_iterations together with `iterations`.
  int warm_start_additions = 0;
  int active_set_size = 0;       // Equalities (not counted if redundant) plus active inequalities.
  int active_inequalities = 0;   // Inequalities in the final active set.
  double objective = 0.0;        // 0.5 x^T H x + g^T x at the returned x (0 when x was zeroed).
  double max_violation = 0.0;    // max over constraints of (b_i - a_i^T x) for inequalities, |.| for equalities.
  bool warm_started = false;     // The returned solution came from the warm-start path.
  bool factorisation_reused = false;  // ... and continued from the previous solve's J and R (hot start).
  bool warm_start_rejected = false;  // A warm start was requested but fell back to a cold start.
  // The solution came from the Schur-complement test of the guessed active set (QpSettings::schur_first), without
  // active-set updates. See DenseQpSolver::trySchurSolve.
  bool schur_settled = false;
  int redundant_equalities = 0;  // Equalities skipped as linear combinations of earlier ones (consistent).
};

template <int kMaxVars, int kMaxEq, int kMaxIneq>
struct QpProblem {
  static_assert(kMaxVars > 0 && kMaxEq >= 0 && kMaxIneq >= 0, "QP dimensions must be non-negative");
  static constexpr int kMaxVariables = kMaxVars;
  static constexpr int kMaxEqualities = kMaxEq;
  static constexpr int kMaxInequalities = kMaxIneq;
  Eigen::Matrix<double, kMaxVars, kMaxVars> H = Eigen::Matrix<double, kMaxVars, kMaxVars>::Zero();
  Eigen::Matrix<double, kMaxVars, 1> g = Eigen::Matrix<double, kMaxVars, 1>::Zero();
  Eigen::Matrix<double, kMaxEq, kMaxVars> A_eq = Eigen::Matrix<double, kMaxEq, kMaxVars>::Zero();
  Eigen::Matrix<double, kMaxEq, 1> b_eq = Eigen::Matrix<double, kMaxEq, 1>::Zero();
  Eigen::Matrix<double, kMaxIneq, kMaxVars> A_in = Eigen::Matrix<double, kMaxIneq, kMaxVars>::Zero();
  Eigen::Matrix<double, kMaxIneq, 1> b_in = Eigen::Matrix<double, kMaxIneq, 1>::Zero();
  int num_vars = kMaxVars;
  int num_eq = kMaxEq;
  int num_ineq = kMaxIneq;
};

}  // namespace rmpwbc::qp

// The dual active-set algorithm of DenseQpSolver (dense_qp_solver.hpp has the contract, firmware/qp/README.md the
// numerics), on runtime-sized blocks of the owner's fixed-size workspace.
#include "firmware/qp/dual_active_set_solver.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

// GCC 12 reports false -Warray-bounds errors for Eigen's vectorised loops over runtime-sized blocks (it cannot see
// that a block stays inside its storage).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Warray-bounds"
#pragma GCC diagnostic ignored "-Wstringop-overflow"
#endif

namespace rmpwbc::qp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Consecutive solves that continue from the previous solve's J and R (rounding in J grows slowly with each
// update); after this many the warm set is rebuilt from the clean factor J0.
constexpr int kMaxHotChain = 20;

// Active-set entries: inequality i is stored as i, equality e as -(e + 1).
constexpr int encodeEquality(int e) { return -(e + 1); }
constexpr int decodeEquality(int code) { return -code - 1; }

// Cholesky factor of the lower triangle of a diagonal block (at most kCholeskyBlock rows in choleskyInPlace), in
// place; false if a pivot is not positive. Right-looking, column by column on raw pointers: every access is a
// contiguous column segment. Eigen's unblocked version builds a block expression and a gemv call per column, which
// on these runtime-strided views made a whole WBIC-shaped solve 1.31 times as long as the per-shape template's;
// with this kernel it is 1.18 times (measured: firmware/qp/README.md, "Compiled once").
constexpr int kCholeskyBlock = 32;
template <class Block>
bool choleskyDiagonalBlock(Block& A) {
  const int size = static_cast<int>(A.rows());
  const Eigen::Index ld = A.outerStride();
  double* a = A.data();
  for (int k = 0; k < size; ++k) {
    double* column_k = a + k * ld;
    if (!(column_k[k] > 0.0)) return false;
    const double l_kk = std::sqrt(column_k[k]);
    column_k[k] = l_kk;
    const double inverse = 1.0 / l_kk;  // one division per column, not one per entry
    for (int i = k + 1; i < size; ++i) column_k[i] *= inverse;
    for (int j = k + 1; j < size; ++j) {
      double* column_j = a + j * ld;
      const double l_jk = column_k[j];
      for (int i = j; i < size; ++i) column_j[i] -= l_jk * column_k[i];
    }
  }
  return true;
}

// Cholesky factor of the lower triangle of A, in place; false if a pivot is not positive. Right-looking in column
// blocks of 32: the diagonal block column by column, the panel below it by a triangular solve, the rest of the
// lower triangle by one symmetric rank-32 update. About n^3/6 multiply-adds like the column-by-column version,
// but the update reuses each loaded panel entry many times (about 25 % faster at n = 120 on x86-64-v3, no slower
// on SSE2). The product kernels' blocking workspace is sized at run time and taken from the stack (Eigen's
// alloca path, below EIGEN_STACK_ALLOCATION_LIMIT), never from the heap: the allocation tests build with
// EIGEN_RUNTIME_NO_MALLOC.
template <class Block>
bool choleskyInPlace(Block& A) {
  constexpr int kBlock = kCholeskyBlock;
  const int n = static_cast<int>(A.rows());
  for (int k = 0; k < n; k += kBlock) {
    const int size = std::min(kBlock, n - k);
    const int rest = n - k - size;
    auto A11 = A.block(k, k, size, size);
    if (!choleskyDiagonalBlock(A11)) return false;
    if (rest > 0) {
      auto A21 = A.block(k + size, k, rest, size);
      A11.template triangularView<Eigen::Lower>().transpose().template solveInPlace<Eigen::OnTheRight>(A21);
      A.block(k + size, k + size, rest, rest).template selfadjointView<Eigen::Lower>().rankUpdate(A21, -1.0);
    }
  }
  return true;
}

}  // namespace

DualActiveSetSolver::DualActiveSetSolver(const QpSettings& settings, const QpWorkspace& w)
    : settings_(settings),
      max_vars_(w.max_vars),
      max_eq_(w.max_eq),
      max_ineq_(w.max_ineq),
      flag_count_(std::max(w.max_ineq, 1)),
      warm_enabled_(settings.warm_start),
      L_(w.L, w.max_vars, w.max_vars),
      J0_(w.J0, w.max_vars, w.max_vars),
      J_(w.J, w.max_vars, w.max_vars),
      R_(w.R, w.max_vars, w.max_vars),
      N_(w.N, w.max_vars, w.max_vars),
      d_(w.d, w.max_vars),
      z_(w.z, w.max_vars),
      r_(w.r, w.max_vars),
      u_(w.u, w.max_vars),
      a_(w.a, w.max_vars),
      work_(w.work, w.max_vars),
      slack_(w.slack, w.max_ineq),
      row_scale_(w.row_scale, w.max_ineq),
      scaled_slack_(w.scaled_slack, w.max_ineq),
      eq_multipliers_(w.eq_multipliers, w.max_eq),
      ineq_multipliers_(w.ineq_multipliers, w.max_ineq),
      active_(w.active),
      warm_set_(w.warm_set),
      first_nonzero_(w.first_nonzero),
      inequality_active_(w.inequality_active),
      sparse_index_(w.sparse_index),
      sparse_nnz_(w.sparse_nnz) {
  L_.setZero();
  J0_.setZero();
  J_.setZero();
  R_.setZero();
  N_.setZero();
  d_.setZero();
  z_.setZero();
  r_.setZero();
  u_.setZero();
  a_.setZero();
  work_.setZero();
  slack_.setZero();
  row_scale_.setZero();
  scaled_slack_.setZero();
  eq_multipliers_.setZero();
  ineq_multipliers_.setZero();
  std::fill_n(active_, max_vars_, 0);
  std::fill_n(warm_set_, max_vars_, 0);
  std::fill_n(first_nonzero_, max_vars_, 0);
  std::fill_n(sparse_nnz_, flag_count_, 0);
  std::fill_n(sparse_index_, flag_count_, QpSparseIndex{});
  clearInequalityFlags();
}

void DualActiveSetSolver::setSettings(const QpSettings& settings) {
  settings_ = settings;
  warm_enabled_ = settings.warm_start;
}

void DualActiveSetSolver::setWarmStart(bool enabled) {
  warm_enabled_ = enabled;
  settings_.warm_start = enabled;
}

void DualActiveSetSolver::clearInequalityFlags() { std::fill_n(inequality_active_, flag_count_, 0); }

QpStatus DualActiveSetSolver::solve(const QpProblemView& problem, VectorMap x) {
  const QpStatus factor_status = factorizeHessian(problem);
  if (factor_status != QpStatus::kOptimal) {
    x.setZero();
    return finishEarly(factor_status);
  }
  return solveWithFactorizedHessian(problem, x);
}

// Factorises H (the leading num_vars block) and keeps the factor for solveWithFactorizedHessian. Returns
// kOptimal on success, kInvalidInput or kNotConvex otherwise (the previous factor is then discarded).
QpStatus DualActiveSetSolver::factorizeHessian(const QpProblemView& problem) {
  factor_vars_ = -1;
  ++factor_id_;
  hot_valid_ = false;
  const int n = problem.num_vars;
  if (n < 1 || n > max_vars_) return QpStatus::kInvalidInput;
  const auto H = problem.H.topLeftCorner(n, n);
  if (!H.diagonal().allFinite()) return QpStatus::kInvalidInput;
  const double max_diag = H.diagonal().cwiseAbs().maxCoeff();
  // One pass over the strict lower triangle: finite, and equal to its mirror image within the tolerance (the
  // comparison is written so that a NaN or Inf above the diagonal fails it too).
  const double tol = settings_.symmetry_tolerance * std::max(max_diag, 1e-300);
  // In 8 x 8 tiles (fixed-size, so vectorised; the mirror tile is read from 8 cache lines, not one per entry);
  // the tiles on the diagonal and the ragged edge entry by entry.
  constexpr int kTile = 8;
  const auto mirrored = [&](int i, int j) {
    const double lower = H(i, j);
    return std::isfinite(lower) && std::abs(lower - H(j, i)) <= tol;
  };
  const int whole = n - n % kTile;
  for (int j0 = 0; j0 < n; j0 += kTile) {
    const int j1 = std::min(n, j0 + kTile);
    for (int j = j0; j < j1; ++j) {
      for (int i = j + 1; i < j1; ++i) {
        if (!mirrored(i, j)) return QpStatus::kInvalidInput;
      }
    }
    for (int i0 = j1; i0 < n; i0 += kTile) {
      if (i0 + kTile <= whole && j1 - j0 == kTile) {
        const auto lower = H.block<kTile, kTile>(i0, j0);
        const auto upper = H.block<kTile, kTile>(j0, i0);
        // Entry-wise comparisons, so that a NaN or Inf in either tile fails them (Inf - Inf is NaN).
        if (!((lower - upper.transpose()).array().abs() <= tol).all()) return QpStatus::kInvalidInput;
      } else {
        for (int j = j0; j < j1; ++j) {
          for (int i = i0; i < std::min(n, i0 + kTile); ++i) {
            if (!mirrored(i, j)) return QpStatus::kInvalidInput;
          }
        }
      }
    }
  }
  auto L = L_.topLeftCorner(n, n);
  L.triangularView<Eigen::Lower>() = H;
  if (!choleskyInPlace(L)) return QpStatus::kNotConvex;
  const double min_l = L.diagonal().minCoeff();
  const double max_l = L.diagonal().maxCoeff();
  if (!(min_l > 0.0) || min_l * min_l <= settings_.min_pivot_ratio * max_l * max_l) return QpStatus::kNotConvex;
  // J0 = L^-T (the dual method's starting basis) is formed on first use: a warm start that the Schur
  // complement test settles never needs it.
  j0_valid_ = false;
  factor_vars_ = n;
  return QpStatus::kOptimal;
}

// Solves with the factor from the last successful factorizeHessian(); problem.H is not read. problem.num_vars
// must equal the factorised size, else kInvalidInput.
QpStatus DualActiveSetSolver::solveWithFactorizedHessian(const QpProblemView& problem, VectorMap x) {
  info_ = QpInfo{};
  scanned_rows_ = -1;
  const bool hot_possible = hot_valid_;
  hot_valid_ = false;
  if (factor_vars_ < 1 || problem.num_vars != factor_vars_ || !validateConstraints(problem) ||
      !scanInequalityRows(problem, problem.num_vars, problem.num_ineq)) {
    x.setZero();
    return finishEarly(QpStatus::kInvalidInput);
  }
  QpStatus status = QpStatus::kInvalidInput;
  if (warm_enabled_ && warm_count_ > 0) {
    const bool hot = hot_possible && canReuseActiveFactorisation(problem);
    if (!hot && settings_.schur_first && trySchurSolve(problem, x, true)) {
      info_.warm_started = true;
      return finishSchur(problem, x);
    }
    if (!ensureStartingBasis()) {
      x.setZero();
      return finishEarly(QpStatus::kNotConvex);
    }
    status = runDual(problem, x, hot ? StartMode::kHot : StartMode::kWarm);
    if (status == QpStatus::kOptimal) {
      info_.warm_started = true;
      info_.factorisation_reused = hot;
      hot_chain_ = hot ? hot_chain_ + 1 : 0;
    } else {
      // A warm start that does not end at an optimum is not trusted: redo the solve from scratch with what is
      // left of the iteration budget (the cap bounds the whole call, warm attempt included).
      info_.warm_start_rejected = true;
      hot_chain_ = 0;
      status = runDual(problem, x, StartMode::kCold);
    }
  } else {
    hot_chain_ = 0;
    if (settings_.schur_first && trySchurSolve(problem, x, false)) return finishSchur(problem, x);
    if (!ensureStartingBasis()) {
      x.setZero();
      return finishEarly(QpStatus::kNotConvex);
    }
    status = runDual(problem, x, StartMode::kCold);
  }
  finalize(problem, x, status);
  return status;
}

// Forms J0 = L^-T for the factor in L_ if not done yet. J0 is upper triangular, J0^T H J0 = I, J0 J0^T = H^-1.
// Column blocks of J0 have nonzeros only down to their last row, so each block is solved against the leading
// triangle only: about n^3/6 multiply-adds instead of n^3/2 for a solve against the whole identity.
bool DualActiveSetSolver::ensureStartingBasis() {
  if (j0_valid_) return true;
  const int n = factor_vars_;
  if (n < 1) return false;
  auto L = L_.topLeftCorner(n, n);
  auto J0 = J0_.topLeftCorner(n, n);
  J0.setZero();
  constexpr int kInverseBlock = 16;
  for (int j0 = 0; j0 < n; j0 += kInverseBlock) {
    const int j1 = std::min(n, j0 + kInverseBlock);
    auto block = J0.block(0, j0, j1, j1 - j0);
    block.block(j0, 0, j1 - j0, j1 - j0).setIdentity();
    L.topLeftCorner(j1, j1).triangularView<Eigen::Lower>().transpose().solveInPlace(block);
  }
  j0_valid_ = J0.allFinite();
  return j0_valid_;
}

// M <- L^-1 M for the first `count` columns of M, whose first nonzero rows first_nonzero_[c] are non-decreasing
// in c. Row block by row block: the columns not yet started (their rows in this block and above are zero, and
// stay zero: L is lower triangular) are skipped, the rest get a small triangular solve on the block and one
// matrix product for the rows below. Sum over columns of (n - first)^2 / 2 multiply-adds, in matrix-matrix
// kernels instead of one triangular solve per column.
void DualActiveSetSolver::forwardSubstituteSorted(MatrixMap& M, int n, int count) const {
  constexpr int kRowBlock = 16;
  const auto L = L_.topLeftCorner(n, n);
  int started = 0;
  for (int r0 = 0; r0 < n; r0 += kRowBlock) {
    const int rows = std::min(kRowBlock, n - r0);
    while (started < count && first_nonzero_[started] < r0 + rows) ++started;
    if (started == 0) continue;
    auto X = M.block(r0, 0, rows, started);
    L.block(r0, r0, rows, rows).triangularView<Eigen::Lower>().solveInPlace(X);
    const int below = n - r0 - rows;
    if (below > 0) M.block(r0 + rows, 0, below, started).noalias() -= L.block(r0 + rows, r0, below, rows) * X;
  }
}

QpStatus DualActiveSetSolver::finishSchur(const QpProblemView& problem, VectorMap& x) {
  info_.schur_settled = true;
  hot_chain_ = 0;
  finalize(problem, x, QpStatus::kOptimal);
  hot_valid_ = false;  // J and R were not built: the next warm solve cannot continue from them
  return QpStatus::kOptimal;
}

// A solve without active-set updates: solve the KKT system of a guessed active set W (all equalities, plus the
// previous active inequalities when `with_previous_set`) directly,
//   H x + g = N u,  N^T x = b_W   ->   S u = b_W + B^T y,  x = -L^-T (y - B u),
// with B = L^-1 N, y = L^-1 g and S = B^T B (the Schur complement, q x q), and accept it when it is the optimum:
// inequality multipliers >= 0 and every other inequality satisfied. Costs about n^2 q / 2 + q^2 n / 2
// multiply-adds at most (B's columns keep the leading zeros of N's, so a constraint on late variables is cheap)
// against about 2 n^2 q for installing W one update at a time, and needs neither J0 nor J (with W empty it is
// the unconstrained minimum, two triangular solves). Returns false, changing nothing the dual method relies on,
// when W is dependent, not optimal or not feasible; the caller then runs the dual method (warm or cold).
bool DualActiveSetSolver::trySchurSolve(const QpProblemView& problem, VectorMap& x, bool with_previous_set) {
  const int n = problem.num_vars;
  const int me = problem.num_eq;
  const int mi = problem.num_ineq;
  const int guessed = with_previous_set ? warm_count_ : 0;
  if (guessed + me > n) return false;
  clearInequalityFlags();
  auto L = L_.topLeftCorner(n, n);
  // The guessed set in active_: equalities first (they stay first: the multipliers after them are the
  // inequalities'), then the inequalities sorted by their first nonzero column, for the blocked solves below.
  int m = 0;
  for (int e = 0; e < me; ++e) {
    active_[m] = encodeEquality(e);
    first_nonzero_[m++] = max_vars_;  // set from the row below
  }
  for (int w = 0; w < guessed; ++w) {
    const int i = warm_set_[w];
    if (i < 0 || i >= mi || inequality_active_[i] != 0) continue;
    inequality_active_[i] = 1;
    const int first = firstNonzeroOfInequality(problem, i, n);
    int slot = m++;
    for (; slot > me && first_nonzero_[slot - 1] > first; --slot) {
      active_[slot] = active_[slot - 1];
      first_nonzero_[slot] = first_nonzero_[slot - 1];
    }
    active_[slot] = i;
    first_nonzero_[slot] = first;
  }
  // N's columns in J_ (scratch: J and R are rebuilt by the next dual run), right-hand sides in work_.
  for (int c = 0; c < m; ++c) {
    const int code = active_[c];
    if (code >= 0) {
      if (max_ineq_ > 0) J_.col(c).head(n) = problem.A_in.row(code).head(n).transpose();
    } else {
      if (max_eq_ > 0) {
        J_.col(c).head(n) = problem.A_eq.row(decodeEquality(code)).head(n).transpose();
        int first = 0;
        while (first < n && J_(first, c) == 0.0) ++first;
        first_nonzero_[c] = first;
      }
    }
    work_(c) = rhsOf(problem, code);
    if (first_nonzero_[c] >= n) return abandonSchur();  // a zero row: dependent
  }
  // The blocked solve needs first nonzeros non-decreasing: an equality starting later than an inequality after
  // it is treated as starting with it (its extra leading entries are zeros).
  for (int c = m - 2; c >= 0; --c) {
    first_nonzero_[c] =
        std::min(first_nonzero_[c], first_nonzero_[c + 1]);
  }
  // B = L^-1 N (keeps N's leading zeros: L is lower triangular).
  forwardSubstituteSorted(J_, n, m);
  auto B = J_.topLeftCorner(n, m);
  // y = L^-1 g in d_.
  d_.head(n) = problem.g.head(n);
  L.triangularView<Eigen::Lower>().solveInPlace(d_.head(n));
  // S = B^T B (lower triangle) in R_, row block by row block over the columns started by then.
  auto S = R_.topLeftCorner(m, m);
  S.triangularView<Eigen::Lower>().setZero();
  {
    constexpr int kRowBlock = 16;
    int started = 0;
    for (int r0 = 0; r0 < n; r0 += kRowBlock) {
      const int rows = std::min(kRowBlock, n - r0);
      while (started < m && first_nonzero_[started] < r0 + rows) ++started;
      if (started == 0) continue;
      S.topLeftCorner(started, started).selfadjointView<Eigen::Lower>().rankUpdate(
          J_.block(r0, 0, rows, started).transpose());
    }
  }
  auto u = u_.head(m);
  z_.head(n) = d_.head(n);
  if (m > 0) {
    // Dependency: S's Cholesky pivot l_jj is the part of column j of B orthogonal to the earlier ones, but
    // computed from a Gram matrix, so only to about sqrt(eps) relative accuracy. Anything within 1e-4 (relative)
    // of dependent is left to the dual method, which orthogonalises accurately.
    r_.head(m) = S.diagonal();
    if (!choleskyDiagonalBlock(S)) return abandonSchur();
    constexpr double kGramDependency = 1e-8;  // on l_jj^2 / S_jj
    for (int j = 0; j < m; ++j) {
      if (!(S(j, j) * S(j, j) > kGramDependency * r_(j))) return abandonSchur();
    }
    // u = S^-1 (b_W + B^T y).
    u.noalias() = B.transpose() * d_.head(n);
    u += work_.head(m);
    S.triangularView<Eigen::Lower>().solveInPlace(u);
    S.triangularView<Eigen::Lower>().transpose().solveInPlace(u);
    z_.head(n).noalias() -= B * u;
  }
  // x = -L^-T (y - B u).
  L.triangularView<Eigen::Lower>().transpose().solveInPlace(z_.head(n));
  x.setZero();
  x.head(n) = -z_.head(n);
  if (!x.head(n).allFinite() || !u.allFinite()) return abandonSchur();
  // Dual feasibility: inequality multipliers >= 0 (rounding below zero is clamped, at a relative 1e-12).
  const double u_floor = m > 0 ? -1e-12 * std::max(1.0, u.cwiseAbs().maxCoeff()) : 0.0;
  for (int j = me; j < m; ++j) {
    if (u(j) < u_floor) return abandonSchur();
    u(j) = std::max(u(j), 0.0);
  }
  // Primal feasibility: the set's own constraints hold (a consistency check of the solve) and no other is
  // violated.
  if (!activeRowsSatisfied(problem, m, x)) return abandonSchur();
  if (max_ineq_ > 0) {
    computeSlacks(problem, n, mi, x);
    if (mostViolatedInactive(mi) >= 0) return abandonSchur();
  }
  q_ = m;
  num_active_eq_ = me;
  info_.redundant_equalities = 0;
  return true;
}

// Index of the first nonzero entry of inequality row i (n if none).
int DualActiveSetSolver::firstNonzeroOfInequality(const QpProblemView& problem, int i, int n) const {
  if (max_ineq_ > 0) {
    const int nnz = sparse_nnz_[i];
    if (nnz > 0) return sparse_index_[i][0];
    if (nnz == 0) return n;
    int first = 0;
    while (first < n && problem.A_in(i, first) == 0.0) ++first;
    return first;
  } else {
    (void)problem;
    (void)i;
    return n;
  }
}

bool DualActiveSetSolver::abandonSchur() {
  clearInequalityFlags();
  q_ = 0;
  return false;
}

// Whether the J and R left by the previous optimal solve still describe the current problem: same factor of H,
// same variable and equality counts, and bit-identical active constraint rows.
bool DualActiveSetSolver::canReuseActiveFactorisation(const QpProblemView& problem) const {
  const int n = problem.num_vars;
  if (hot_factor_id_ != factor_id_ || hot_vars_ != n || hot_num_eq_ != problem.num_eq || hot_redundant_eq_ != 0 ||
      hot_chain_ >= kMaxHotChain) {
    return false;
  }
  for (int j = 0; j < q_; ++j) {
    const int code = active_[j];
    if (code >= 0) {
      if (max_ineq_ > 0) {
        if (code >= problem.num_ineq || problem.A_in.row(code).head(n).transpose() != N_.col(j).head(n)) {
          return false;
        }
      }
    } else {
      if (max_eq_ > 0) {
        const int e = decodeEquality(code);
        if (e >= problem.num_eq || problem.A_eq.row(e).head(n).transpose() != N_.col(j).head(n)) return false;
      }
    }
  }
  return true;
}

QpStatus DualActiveSetSolver::finishEarly(QpStatus status) {
  const int iterations = info_.iterations;
  info_ = QpInfo{};
  info_.iterations = iterations;
  info_.status = status;
  eq_multipliers_.setZero();
  ineq_multipliers_.setZero();
  clearInequalityFlags();
  return status;
}

bool DualActiveSetSolver::validateConstraints(const QpProblemView& problem) const {
  const int n = problem.num_vars;
  if (problem.num_eq < 0 || problem.num_eq > max_eq_ || problem.num_ineq < 0 || problem.num_ineq > max_ineq_) {
    return false;
  }
  if (!problem.g.head(n).allFinite()) return false;
  if (max_eq_ > 0) {
    const int me = problem.num_eq;
    if (!problem.A_eq.topLeftCorner(me, n).allFinite() || !problem.b_eq.head(me).allFinite()) return false;
  }
  if (max_ineq_ > 0) {
    const int mi = problem.num_ineq;
    if (!problem.b_in.head(mi).allFinite()) return false;  // A_in: scanInequalityRows, in the same pass
  }
  return true;
}

// d = J^T a, z = J2 d2 (the primal step direction), r = R^-1 d1 (the dual step direction).
// Returns ||d2||; sets d_norm = ||d||.
double DualActiveSetSolver::computeDirection(int n, double& d_norm) {
  auto J = J_.topLeftCorner(n, n);
  if (current_nnz_ >= 0) {
    // Sparse row (friction-cone and bound rows touch 3 variables): d = sum_k a_k J(k, :)^T.
    // On raw pointers: a row of the runtime-strided J as an Eigen expression costs more than the 3 n multiply-adds.
    double* d = d_.data();
    std::fill_n(d, n, 0.0);
    const Eigen::Index ld = J_.outerStride();
    for (int t = 0; t < current_nnz_; ++t) {
      const int k = sparse_index_[current_row_][t];
      const double a_k = a_(k);
      const double* row = J_.data() + k;
      for (int j = 0; j < n; ++j) d[j] += a_k * row[j * ld];
    }
  } else {
    d_.head(n).noalias() = J.transpose() * a_.head(n);
  }
  const int k = n - q_;
  if (k > 0) {
    z_.head(n).noalias() = J.rightCols(k) * d_.segment(q_, k);
  } else {
    z_.head(n).setZero();
  }
  if (q_ > 0) {
    r_.head(q_) = d_.head(q_);
    auto r = r_.head(q_);
    R_.topLeftCorner(q_, q_).triangularView<Eigen::Upper>().solveInPlace(r);
  }
  d_norm = d_.head(n).norm();
  return k > 0 ? d_.segment(q_, k).norm() : 0.0;
}

bool DualActiveSetSolver::isDependent(double d2_norm, double d_norm) const {
  return !(d2_norm > settings_.dependency_tolerance * d_norm) || d2_norm == 0.0;
}

// Appends the constraint whose direction was just computed: one Householder reflection on the columns q..n-1 of
// J zeroes d2 below its first entry, so J^T N = [R; 0] keeps holding with R one column wider.
void DualActiveSetSolver::addToActiveSet(int n, int code, double multiplier, double d2_norm) {
  const int k = n - q_;
  const double d0 = d_(q_);
  const double alpha = d0 >= 0.0 ? -d2_norm : d2_norm;
  if (k > 1) {
    // v = d2 - alpha e1, P = I - beta v v^T, J2 v = z - alpha J_q (no extra matrix-vector product needed).
    const double beta = 1.0 / (d2_norm * (d2_norm + std::abs(d0)));
    work_.head(n) = z_.head(n) - alpha * J_.col(q_).head(n);
    d_(q_) = d0 - alpha;
    auto J2 = J_.block(0, q_, n, k);
    J2.noalias() -= (beta * work_.head(n)) * d_.segment(q_, k).transpose();
    R_.col(q_).head(q_) = d_.head(q_);
    R_(q_, q_) = alpha;
  } else {
    // Single remaining column: no rotation needed, d2 is already a multiple of e1.
    R_.col(q_).head(q_) = d_.head(q_);
    R_(q_, q_) = d0;
  }
  active_[q_] = code;
  u_(q_) = multiplier;
  ++q_;
  if (code >= 0 && code < max_ineq_) inequality_active_[code] = 1;
}

// Removes the active constraint at position l: shift the columns of R left, then Givens rotations on rows
// (j, j+1) restore the triangle; the same rotations act on the columns j, j+1 of J.
void DualActiveSetSolver::dropFromActiveSet(int n, int l) {
  const int code = active_[l];
  if (code >= 0 && code < max_ineq_) inequality_active_[code] = 0;
  for (int j = l; j < q_ - 1; ++j) {
    active_[j] = active_[j + 1];
    u_(j) = u_(j + 1);
    R_.col(j).head(j + 2) = R_.col(j + 1).head(j + 2);
  }
  for (int j = l; j < q_ - 1; ++j) {
    const double a = R_(j, j);
    const double b = R_(j + 1, j);
    if (b == 0.0) continue;
    const double h = std::hypot(a, b);
    const double c = a / h;
    const double s = b / h;
    R_(j, j) = h;
    R_(j + 1, j) = 0.0;
    for (int col = j + 1; col < q_ - 1; ++col) {
      const double x0 = R_(j, col);
      const double x1 = R_(j + 1, col);
      R_(j, col) = c * x0 + s * x1;
      R_(j + 1, col) = -s * x0 + c * x1;
    }
    double* jj = J_.col(j).data();
    double* jk = J_.col(j + 1).data();
    for (int i = 0; i < n; ++i) {
      const double x0 = jj[i];
      const double x1 = jk[i];
      jj[i] = c * x0 + s * x1;
      jk[i] = -s * x0 + c * x1;
    }
  }
  --q_;
  R_.col(q_).head(q_ + 1).setZero();
}

void DualActiveSetSolver::loadInequality(const QpProblemView& problem, int i, int n) {
  if (max_ineq_ > 0) {
    a_.head(n) = problem.A_in.row(i).head(n).transpose();
    current_nnz_ = sparse_nnz_[i];
    current_row_ = i;
  }
}
void DualActiveSetSolver::loadEquality(const QpProblemView& problem, int e, int n) {
  if (max_eq_ > 0) a_.head(n) = problem.A_eq.row(e).head(n).transpose();
  current_nnz_ = -1;
}

// Row scales and sparsity pattern of the inequality rows (rows with at most kQpSparseMaxNnz nonzeros are handled
// by index lists; scanned_all_sparse_ says whether every row is), once per solve. Returns false if A_in has a
// non-finite entry.
bool DualActiveSetSolver::scanInequalityRows(const QpProblemView& problem, int n, int mi) {
  bool all_sparse = true;
  bool finite = true;
  if (max_ineq_ > 0) {
    // Column by column: A_in is column-major, so this reads memory contiguously.
    row_scale_.head(mi).setZero();
    for (int i = 0; i < mi; ++i) sparse_nnz_[i] = 0;
    const auto visit = [&](int i, int k, double v) {
      finite = finite && std::isfinite(v);
      row_scale_(i) += v * v;
      int& nnz = sparse_nnz_[i];
      if (nnz < 0) return;
      if (nnz == kQpSparseMaxNnz) {
        nnz = -1;
      } else {
        sparse_index_[i][nnz++] = k;
      }
    };
    for (int k = 0; k < n; ++k) {
      const double* column = problem.A_in.col(k).data();
      // Most entries are zero: test groups of 8 at once on their bit patterns (an OR of integers, which the
      // compiler vectorises; shifting out the sign bit makes -0.0 count as zero, and NaN and Inf have nonzero
      // bits, so they are visited) and visit only the groups with a nonzero.
      constexpr int kGroup = 8;
      int i = 0;
      for (; i + kGroup <= mi; i += kGroup) {
        std::array<std::uint64_t, kGroup> bits;
        std::memcpy(bits.data(), column + i, sizeof bits);
        std::uint64_t any = 0;
        for (const std::uint64_t b : bits) any |= b;
        if ((any << 1) == 0) continue;
        for (int t = i; t < i + kGroup; ++t) {
          if (column[t] != 0.0) visit(t, k, column[t]);
        }
      }
      for (; i < mi; ++i) {
        if (column[i] != 0.0) visit(i, k, column[i]);
      }
    }
    for (int i = 0; i < mi; ++i) {
      row_scale_(i) = std::sqrt(row_scale_(i)) + std::abs(problem.b_in(i));
      all_sparse = all_sparse && sparse_nnz_[i] >= 0;
    }
  }
  scanned_rows_ = mi;
  scanned_all_sparse_ = all_sparse;
  return finite;
}
// a_i^T x for a sparse inequality row (its index list from scanInequalityRows).
double DualActiveSetSolver::sparseRowDot(const QpProblemView& problem, int i, const VectorMap& x) const {
  double sum = 0.0;
  if (max_ineq_ > 0) {
    const auto& index = sparse_index_[i];
    for (int t = 0; t < sparse_nnz_[i]; ++t) {
      const int k = index[t];
      sum += problem.A_in(i, k) * x(k);
    }
  }
  return sum;
}

// slack_(i) = a_i^T x - b_i for the inactive inequalities (all of them when the rows are dense).
void DualActiveSetSolver::computeSlacks(const QpProblemView& problem, int n, int mi, const VectorMap& x) {
  if (max_ineq_ > 0) {
    if (scanned_all_sparse_) {
      for (int i = 0; i < mi; ++i) {
        if (inequality_active_[i] != 0) continue;
        slack_(i) = sparseRowDot(problem, i, x) - problem.b_in(i);
      }
    } else {
      slack_.head(mi).noalias() = problem.A_in.topLeftCorner(mi, n) * x.head(n);
      slack_.head(mi) -= problem.b_in.head(mi);
    }
  } else {
    (void)problem;
    (void)n;
    (void)mi;
    (void)x;
  }
}

// The inactive inequality with the most negative scaled slack s_i / (||a_i|| + |b_i|) below -primal_tolerance,
// or -1 if none (slack_ from computeSlacks).
int DualActiveSetSolver::mostViolatedInactive(int mi) {
  // The scaled slacks first, in one pass the compiler vectorises (a division per row is most of the cost), then
  // the search; inactive rows only.
  for (int i = 0; i < mi; ++i) {
    scaled_slack_(i) = slack_(i) / std::max(row_scale_(i), std::numeric_limits<double>::min());
  }
  int p = -1;
  double worst = -settings_.primal_tolerance;
  for (int i = 0; i < mi; ++i) {
    if (inequality_active_[i] != 0) continue;
    if (scaled_slack_(i) < worst) {
      worst = scaled_slack_(i);
      p = i;
    }
  }
  return p;
}

// Whether x satisfies the first `count` active-set constraints as equalities, to primal_tolerance (fails when
// the set is numerically inconsistent).
bool DualActiveSetSolver::activeRowsSatisfied(const QpProblemView& problem, int count, const VectorMap& x) {
  const int n = problem.num_vars;
  for (int j = 0; j < count; ++j) {
    const int code = active_[j];
    if (code >= 0) {
      loadInequality(problem, code, n);
    } else {
      loadEquality(problem, decodeEquality(code), n);
    }
    const double b = rhsOf(problem, code);
    if (std::abs(a_.head(n).dot(x.head(n)) - b) > settings_.primal_tolerance * (a_.head(n).norm() + std::abs(b))) {
      return false;
    }
  }
  return true;
}

double DualActiveSetSolver::rhsOf(const QpProblemView& problem, int code) const {
  if (code >= 0) {
    if (max_ineq_ > 0) return problem.b_in(code);
  } else {
    if (max_eq_ > 0) return problem.b_eq(decodeEquality(code));
  }
  return 0.0;
}

// x and the multipliers of the equality-constrained problem on the current active set, straight from the
// factorisation: with y1 = R^-T b_A, x = J1 y1 - J2 J2^T g and u = R^-1 (y1 + J1^T g).
void DualActiveSetSolver::recomputeFromActiveSet(const QpProblemView& problem, int n, VectorMap& x) {
  auto J = J_.topLeftCorner(n, n);
  const int k = n - q_;
  x.head(n).setZero();
  if (q_ > 0) {
    for (int j = 0; j < q_; ++j) work_(j) = rhsOf(problem, active_[j]);
    auto y1 = work_.head(q_);
    R_.topLeftCorner(q_, q_).triangularView<Eigen::Upper>().transpose().solveInPlace(y1);
    x.head(n).noalias() = J.leftCols(q_) * y1;
    r_.head(q_).noalias() = J.leftCols(q_).transpose() * problem.g.head(n);
    u_.head(q_) = y1 + r_.head(q_);
    auto u = u_.head(q_);
    R_.topLeftCorner(q_, q_).triangularView<Eigen::Upper>().solveInPlace(u);
  }
  if (k > 0) {
    d_.segment(q_, k).noalias() = J.rightCols(k).transpose() * problem.g.head(n);
    x.head(n).noalias() -= J.rightCols(k) * d_.segment(q_, k);
  }
}

// One dual active-set run from the given start. Counters in info_ accumulate over runs within one call.
QpStatus DualActiveSetSolver::runDual(const QpProblemView& problem, VectorMap& x, StartMode mode) {
  const int n = problem.num_vars;
  const int me = problem.num_eq;
  const int mi = problem.num_ineq;
  const double ptol = settings_.primal_tolerance;
  if (mode != StartMode::kHot) {
    info_.redundant_equalities = 0;
    q_ = 0;
    num_active_eq_ = 0;
    clearInequalityFlags();
    J_.topLeftCorner(n, n) = J0_.topLeftCorner(n, n);
    R_.topLeftCorner(n, n).setZero();
    x.setZero();
    // Unconstrained minimum x = -H^-1 g = -J0 J0^T g.
    auto J0 = J0_.topLeftCorner(n, n);
    work_.head(n).noalias() = J0.triangularView<Eigen::Upper>().transpose() * problem.g.head(n);
    // Subtracted from the zeroed x rather than assigned negated: a product inside another expression is evaluated
    // into a temporary, which for these runtime-sized views would be a heap allocation.
    x.head(n).noalias() -= J0.triangularView<Eigen::Upper>() * work_.head(n);

    // Equalities first; they stay in the active set for good.
    for (int e = 0; e < me; ++e) {
      if (!budgetLeft()) return QpStatus::kIterationLimit;
      loadEquality(problem, e, n);
      const double b = rhsOf(problem, encodeEquality(e));
      double d_norm = 0.0;
      const double d2_norm = computeDirection(n, d_norm);
      const double s = a_.head(n).dot(x.head(n)) - b;
      if (isDependent(d2_norm, d_norm)) {
        if (std::abs(s) <= ptol * (a_.head(n).norm() + std::abs(b))) {
          ++info_.redundant_equalities;
          continue;
        }
        return QpStatus::kInfeasible;
      }
      const double t = -s / (d2_norm * d2_norm);
      x.head(n) += t * z_.head(n);
      if (q_ > 0) u_.head(q_) -= t * r_.head(q_);
      addToActiveSet(n, encodeEquality(e), t, d2_norm);
      ++num_active_eq_;
      ++info_.iterations;
    }
  } else {
    // Hot start: J_, R_, active_ and q_ are those of the previous optimal solve; only the flags are rebuilt.
    clearInequalityFlags();
    if (max_ineq_ > 0) {
      for (int j = num_active_eq_; j < q_; ++j) {
        inequality_active_[active_[j]] = 1;
      }
    }
    x.setZero();
  }

  if (max_ineq_ > 0) {
    if (mode == StartMode::kWarm) installWarmSet(problem);
    if (mode != StartMode::kCold) {
      if (!repairStartingPoint(problem, x)) return QpStatus::kInvalidInput;  // caller falls back to cold
    }
    for (;;) {
      // Step 1: the most violated inactive constraint (scaled), or done.
      computeSlacks(problem, n, mi, x);
      const int p = mostViolatedInactive(mi);
      if (p < 0) return QpStatus::kOptimal;
      loadInequality(problem, p, n);
      const double bp = problem.b_in(p);
      double sp = slack_(p);
      double up = 0.0;
      // Step 2: move the dual (and, when possible, the primal) until p becomes active.
      for (;;) {
        if (!budgetLeft()) return QpStatus::kIterationLimit;
        double d_norm = 0.0;
        const double d2_norm = computeDirection(n, d_norm);
        // Partial (dual) step length: the first active inequality whose multiplier reaches zero.
        double t1 = kInf;
        int l = -1;
        if (q_ > num_active_eq_) {
          const double r_floor = 16.0 * std::numeric_limits<double>::epsilon() *
                                 std::max(1.0, r_.head(q_).cwiseAbs().maxCoeff());
          for (int j = num_active_eq_; j < q_; ++j) {
            if (r_(j) > r_floor) {
              const double ratio = u_(j) / r_(j);
              if (ratio < t1) {
                t1 = ratio;
                l = j;
              }
            }
          }
        }
        const bool dependent = isDependent(d2_norm, d_norm);
        const double t2 = dependent ? kInf : -sp / (d2_norm * d2_norm);
        if (t1 == kInf && t2 == kInf) return QpStatus::kInfeasible;
        if (t2 == kInf) {
          // Dual-only step: p is a combination of active normals; free it by dropping l.
          u_.head(q_) -= t1 * r_.head(q_);
          up += t1;
          u_(l) = 0.0;
          clampMultipliers();
          dropFromActiveSet(n, l);
          ++info_.iterations;
          continue;
        }
        const double t = std::min(t1, t2);
        x.head(n) += t * z_.head(n);
        if (q_ > 0) u_.head(q_) -= t * r_.head(q_);
        up += t;
        if (t2 <= t1) {
          clampMultipliers();
          addToActiveSet(n, p, up, d2_norm);
          ++info_.iterations;
          break;
        }
        u_(l) = 0.0;
        clampMultipliers();
        dropFromActiveSet(n, l);
        ++info_.iterations;
        sp = a_.head(n).dot(x.head(n)) - bp;
      }
    }
  } else {
    (void)mi;
    return mode == StartMode::kCold ? QpStatus::kOptimal : QpStatus::kInvalidInput;
  }
}

// Rounding can leave an inequality multiplier a hair below zero; the dual method needs them non-negative.
void DualActiveSetSolver::clampMultipliers() {
  for (int j = num_active_eq_; j < q_; ++j) u_(j) = std::max(u_(j), 0.0);
}

// Installs the previous active inequalities in the factorisation (no line search), skipping stale indices and
// ones that are linearly dependent on what is already active.
void DualActiveSetSolver::installWarmSet(const QpProblemView& problem) {
  const int n = problem.num_vars;
  const int mi = problem.num_ineq;
  for (int w = 0; w < warm_count_; ++w) {
    const int i = warm_set_[w];
    if (i < 0 || i >= mi || inequality_active_[i] != 0 || q_ >= n) continue;
    if (!budgetLeft()) return;
    loadInequality(problem, i, n);
    double d_norm = 0.0;
    const double d2_norm = computeDirection(n, d_norm);
    if (isDependent(d2_norm, d_norm)) continue;
    addToActiveSet(n, i, 0.0, d2_norm);
    ++info_.warm_start_additions;
  }
}

// Makes (x, active set) a valid starting pair of the dual method: x minimises the objective on the active
// constraints taken as equalities, which x must satisfy (the primal check: fails when the set is numerically
// inconsistent), and every active inequality multiplier is >= 0 (those that are not are dropped one by one,
// most negative first, recomputing x each time). Returns false when the set is not usable.
bool DualActiveSetSolver::repairStartingPoint(const QpProblemView& problem, VectorMap& x) {
  const int n = problem.num_vars;
  for (int guard = 0; guard <= max_vars_; ++guard) {
    recomputeFromActiveSet(problem, n, x);
    if (!x.head(n).allFinite() || !u_.head(q_).allFinite()) return false;
    if (!activeRowsSatisfied(problem, q_, x)) return false;
    int worst = -1;
    double worst_u = 0.0;
    for (int j = num_active_eq_; j < q_; ++j) {
      if (u_(j) < worst_u) {
        worst_u = u_(j);
        worst = j;
      }
    }
    if (worst < 0) return true;
    if (!budgetLeft()) return false;
    dropFromActiveSet(n, worst);
    ++info_.iterations;
  }
  return false;
}

void DualActiveSetSolver::finalize(const QpProblemView& problem, VectorMap& x, QpStatus status) {
  const int n = problem.num_vars;
  info_.status = status;
  eq_multipliers_.setZero();
  ineq_multipliers_.setZero();
  info_.active_inequalities = 0;
  for (int j = 0; j < q_; ++j) {
    const int code = active_[j];
    if (code >= 0) {
      if (max_ineq_ > 0) ineq_multipliers_(code) = u_(j);
      ++info_.active_inequalities;
    } else {
      if (max_eq_ > 0) eq_multipliers_(decodeEquality(code)) = u_(j);
    }
  }
  info_.active_set_size = q_;
  // Objective and worst constraint violation at the returned x.
  work_.head(n).noalias() = problem.H.topLeftCorner(n, n).selfadjointView<Eigen::Lower>() * x.head(n);
  info_.objective = 0.5 * x.head(n).dot(work_.head(n)) + problem.g.head(n).dot(x.head(n));
  double violation = 0.0;
  if (max_eq_ > 0) {
    for (int e = 0; e < problem.num_eq; ++e) {
      violation = std::max(violation, std::abs(problem.A_eq.row(e).head(n).dot(x.head(n)) - problem.b_eq(e)));
    }
  }
  if (max_ineq_ > 0) {
    const int mi = problem.num_ineq;
    if (scanned_rows_ == mi && scanned_all_sparse_) {
      // The rows' sparsity is known from this call: 3 multiply-adds a row instead of n.
      for (int i = 0; i < mi; ++i) violation = std::max(violation, problem.b_in(i) - sparseRowDot(problem, i, x));
    } else {
      slack_.head(mi).noalias() = problem.A_in.topLeftCorner(mi, n) * x.head(n);
      for (int i = 0; i < mi; ++i) violation = std::max(violation, problem.b_in(i) - slack_(i));
    }
  }
  info_.max_violation = violation;
  if (status == QpStatus::kOptimal) {
    // Remember the active set for a warm start, and its rows for checking whether J and R can be reused.
    warm_count_ = 0;
    for (int j = 0; j < q_; ++j) {
      const int code = active_[j];
      if (code >= 0) {
        warm_set_[warm_count_++] = code;
        if (max_ineq_ > 0) N_.col(j).head(n) = problem.A_in.row(code).head(n).transpose();
      } else {
        if (max_eq_ > 0) N_.col(j).head(n) = problem.A_eq.row(decodeEquality(code)).head(n).transpose();
      }
    }
    hot_valid_ = true;
    hot_factor_id_ = factor_id_;
    hot_vars_ = n;
    hot_num_eq_ = problem.num_eq;
    hot_redundant_eq_ = info_.redundant_equalities;
  }
}

}  // namespace rmpwbc::qp

// Dense strictly convex QP solver for the control tick: a dual active-set method of the Goldfarb-Idnani family.
//
//   minimize 0.5 x^T H x + g^T x   subject to   A_eq x = b_eq,   A_in x >= b_in,   H symmetric positive definite.
//
// Conventions (see firmware/qp/README.md for the numerics):
//   * Stationarity is H x + g = A_eq^T lambda + A_in^T mu with mu >= 0: equalityMultipliers() is lambda and
//     inequalityMultipliers() is mu (zero for inactive or redundant constraints).
//   * All memory is inside the object; matrices are fixed at the maximum sizes and only the leading blocks given by
//     the runtime counts are used. solve() never allocates, never throws and stops after max_iterations.
//   * x on return: kOptimal -> the minimiser. kInfeasible / kIterationLimit -> the last dual iterate (satisfies the
//     equalities and the inequalities in the active set, may violate others; info().max_violation says how much;
//     do not apply it blindly). kInvalidInput / kNotConvex -> x is set to zero. Entries at index >= num_vars are
//     always zero.
//
// The object is large for big maximum sizes (about 5 kMaxVars^2 doubles): keep it as a member of a preallocated
// controller object, not on a small real-time stack.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "firmware/qp/qp_types.hpp"

// GCC 12 reports false -Warray-bounds errors for Eigen's vectorised loops over runtime-sized blocks of fixed-size
// objects (it cannot see that the block stays inside the object). The pragmas cover code inlined from this file.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Warray-bounds"
#pragma GCC diagnostic ignored "-Wstringop-overflow"
#endif

namespace rmpwbc::qp {

template <int kMaxVars, int kMaxEq, int kMaxIneq>
class DenseQpSolver {
 public:
  static_assert(kMaxVars > 0 && kMaxEq >= 0 && kMaxIneq >= 0, "QP dimensions must be non-negative");
  using Problem = QpProblem<kMaxVars, kMaxEq, kMaxIneq>;
  using VarVector = Eigen::Matrix<double, kMaxVars, 1>;
  using VarMatrix = Eigen::Matrix<double, kMaxVars, kMaxVars>;
  using EqVector = Eigen::Matrix<double, kMaxEq, 1>;
  using IneqVector = Eigen::Matrix<double, kMaxIneq, 1>;

  explicit DenseQpSolver(const QpSettings& settings = {}) : settings_(settings) {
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
    active_.fill(0);
    warm_set_.fill(0);
    inequality_active_.fill(0);
    warm_enabled_ = settings.warm_start;
  }

  void setSettings(const QpSettings& settings) {
    settings_ = settings;
    warm_enabled_ = settings.warm_start;
  }
  [[nodiscard]] const QpSettings& settings() const { return settings_; }

  // Cold or warm (setWarmStart) solve, factorising H first.
  QpStatus solve(const Problem& problem, VarVector& x) {
    const QpStatus factor_status = factorizeHessian(problem);
    if (factor_status != QpStatus::kOptimal) {
      x.setZero();
      return finishEarly(factor_status);
    }
    return solveWithFactorizedHessian(problem, x);
  }

  // Warm start: begin from the active set of the last successful solve (the MPC re-solves a slowly changing
  // problem). The set is checked and the solver falls back to a cold start when it is not usable.
  void setWarmStart(bool enabled) {
    warm_enabled_ = enabled;
    settings_.warm_start = enabled;
  }
  void resetWarmStart() { warm_count_ = 0; }

  // Factorises H (the leading num_vars block) and keeps the factor for solveWithFactorizedHessian. Returns
  // kOptimal on success, kInvalidInput or kNotConvex otherwise (the previous factor is then discarded).
  QpStatus factorizeHessian(const Problem& problem) {
    factor_vars_ = -1;
    ++factor_id_;
    hot_valid_ = false;
    const int n = problem.num_vars;
    if (n < 1 || n > kMaxVars) return QpStatus::kInvalidInput;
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
          const auto lower = H.template block<kTile, kTile>(i0, j0);
          const auto upper = H.template block<kTile, kTile>(j0, i0);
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
    L.template triangularView<Eigen::Lower>() = H;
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
  QpStatus solveWithFactorizedHessian(const Problem& problem, VarVector& x) {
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

  [[nodiscard]] const QpInfo& info() const { return info_; }
  [[nodiscard]] const IneqVector& inequalityMultipliers() const { return ineq_multipliers_; }
  [[nodiscard]] const EqVector& equalityMultipliers() const { return eq_multipliers_; }
  // Whether inequality i is in the final active set of the last solve.
  [[nodiscard]] bool isInequalityActive(int i) const {
    if constexpr (kMaxIneq > 0) {
      return i >= 0 && i < kMaxIneq && inequality_active_[static_cast<std::size_t>(i)] != 0;
    } else {
      (void)i;
      return false;
    }
  }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  // Consecutive solves that continue from the previous solve's J and R (rounding in J grows slowly with each
  // update); after this many the warm set is rebuilt from the clean factor J0.
  static constexpr int kMaxHotChain = 20;

  enum class StartMode {
    kCold,  // unconstrained minimum, equalities added, then the dual method
    kWarm,  // as cold, then the previous active inequalities installed without line search
    kHot,   // the previous solve's J, R and active set kept as they are (same factor and active rows)
  };

  // Cholesky factor of the lower triangle of A, in place; false if a pivot is not positive. Right-looking in column
  // blocks of 32: the diagonal block column by column, the panel below it by a triangular solve, the rest of the
  // lower triangle by one symmetric rank-32 update. About n^3/6 multiply-adds like the column-by-column version,
  // but the update reuses each loaded panel entry many times (about 25 % faster at n = 120 on x86-64-v3, no slower
  // on SSE2); the product kernels' workspace is fixed-size (the blocks' maximum size is kMaxVars).
  template <class Block>
  static bool choleskyInPlace(Block& A) {
    constexpr int kBlock = 32;
    const int n = static_cast<int>(A.rows());
    for (int k = 0; k < n; k += kBlock) {
      const int size = std::min(kBlock, n - k);
      const int rest = n - k - size;
      auto A11 = A.block(k, k, size, size);
      if (Eigen::internal::llt_inplace<double, Eigen::Lower>::unblocked(A11) != -1) return false;
      if (rest > 0) {
        auto A21 = A.block(k + size, k, rest, size);
        A11.template triangularView<Eigen::Lower>().transpose().template solveInPlace<Eigen::OnTheRight>(A21);
        A.block(k + size, k + size, rest, rest).template selfadjointView<Eigen::Lower>().rankUpdate(A21, -1.0);
      }
    }
    return true;
  }

  // Forms J0 = L^-T for the factor in L_ if not done yet. J0 is upper triangular, J0^T H J0 = I, J0 J0^T = H^-1.
  // Column blocks of J0 have nonzeros only down to their last row, so each block is solved against the leading
  // triangle only: about n^3/6 multiply-adds instead of n^3/2 for a solve against the whole identity.
  bool ensureStartingBasis() {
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
      L.topLeftCorner(j1, j1).template triangularView<Eigen::Lower>().transpose().solveInPlace(block);
    }
    j0_valid_ = J0.allFinite();
    return j0_valid_;
  }

  // M <- L^-1 M for the first `count` columns of M, whose first nonzero rows first_nonzero_[c] are non-decreasing
  // in c. Row block by row block: the columns not yet started (their rows in this block and above are zero, and
  // stay zero: L is lower triangular) are skipped, the rest get a small triangular solve on the block and one
  // matrix product for the rows below. Sum over columns of (n - first)^2 / 2 multiply-adds, in matrix-matrix
  // kernels instead of one triangular solve per column.
  void forwardSubstituteSorted(VarMatrix& M, int n, int count) const {
    constexpr int kRowBlock = 16;
    const auto L = L_.topLeftCorner(n, n);
    int started = 0;
    for (int r0 = 0; r0 < n; r0 += kRowBlock) {
      const int rows = std::min(kRowBlock, n - r0);
      while (started < count && first_nonzero_[static_cast<std::size_t>(started)] < r0 + rows) ++started;
      if (started == 0) continue;
      auto X = M.block(r0, 0, rows, started);
      L.block(r0, r0, rows, rows).template triangularView<Eigen::Lower>().solveInPlace(X);
      const int below = n - r0 - rows;
      if (below > 0) M.block(r0 + rows, 0, below, started).noalias() -= L.block(r0 + rows, r0, below, rows) * X;
    }
  }

  QpStatus finishSchur(const Problem& problem, VarVector& x) {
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
  bool trySchurSolve(const Problem& problem, VarVector& x, bool with_previous_set) {
    const int n = problem.num_vars;
    const int me = problem.num_eq;
    const int mi = problem.num_ineq;
    const int guessed = with_previous_set ? warm_count_ : 0;
    if (guessed + me > n) return false;
    inequality_active_.fill(0);
    auto L = L_.topLeftCorner(n, n);
    // The guessed set in active_: equalities first (they stay first: the multipliers after them are the
    // inequalities'), then the inequalities sorted by their first nonzero column, for the blocked solves below.
    int m = 0;
    for (int e = 0; e < me; ++e) {
      active_[static_cast<std::size_t>(m)] = encodeEquality(e);
      first_nonzero_[static_cast<std::size_t>(m++)] = kMaxVars;  // set from the row below
    }
    for (int w = 0; w < guessed; ++w) {
      const int i = warm_set_[static_cast<std::size_t>(w)];
      if (i < 0 || i >= mi || inequality_active_[static_cast<std::size_t>(i)] != 0) continue;
      inequality_active_[static_cast<std::size_t>(i)] = 1;
      const int first = firstNonzeroOfInequality(problem, i, n);
      int slot = m++;
      for (; slot > me && first_nonzero_[static_cast<std::size_t>(slot - 1)] > first; --slot) {
        active_[static_cast<std::size_t>(slot)] = active_[static_cast<std::size_t>(slot - 1)];
        first_nonzero_[static_cast<std::size_t>(slot)] = first_nonzero_[static_cast<std::size_t>(slot - 1)];
      }
      active_[static_cast<std::size_t>(slot)] = i;
      first_nonzero_[static_cast<std::size_t>(slot)] = first;
    }
    // N's columns in J_ (scratch: J and R are rebuilt by the next dual run), right-hand sides in work_.
    for (int c = 0; c < m; ++c) {
      const int code = active_[static_cast<std::size_t>(c)];
      if (code >= 0) {
        if constexpr (kMaxIneq > 0) J_.col(c).head(n) = problem.A_in.row(code).head(n).transpose();
      } else {
        if constexpr (kMaxEq > 0) {
          J_.col(c).head(n) = problem.A_eq.row(decodeEquality(code)).head(n).transpose();
          int first = 0;
          while (first < n && J_(first, c) == 0.0) ++first;
          first_nonzero_[static_cast<std::size_t>(c)] = first;
        }
      }
      work_(c) = rhsOf(problem, code);
      if (first_nonzero_[static_cast<std::size_t>(c)] >= n) return abandonSchur();  // a zero row: dependent
    }
    // The blocked solve needs first nonzeros non-decreasing: an equality starting later than an inequality after
    // it is treated as starting with it (its extra leading entries are zeros).
    for (int c = m - 2; c >= 0; --c) {
      first_nonzero_[static_cast<std::size_t>(c)] =
          std::min(first_nonzero_[static_cast<std::size_t>(c)], first_nonzero_[static_cast<std::size_t>(c + 1)]);
    }
    // B = L^-1 N (keeps N's leading zeros: L is lower triangular).
    forwardSubstituteSorted(J_, n, m);
    auto B = J_.topLeftCorner(n, m);
    // y = L^-1 g in d_.
    d_.head(n) = problem.g.head(n);
    L.template triangularView<Eigen::Lower>().solveInPlace(d_.head(n));
    // S = B^T B (lower triangle) in R_, row block by row block over the columns started by then.
    auto S = R_.topLeftCorner(m, m);
    S.template triangularView<Eigen::Lower>().setZero();
    {
      constexpr int kRowBlock = 16;
      int started = 0;
      for (int r0 = 0; r0 < n; r0 += kRowBlock) {
        const int rows = std::min(kRowBlock, n - r0);
        while (started < m && first_nonzero_[static_cast<std::size_t>(started)] < r0 + rows) ++started;
        if (started == 0) continue;
        S.topLeftCorner(started, started).template selfadjointView<Eigen::Lower>().rankUpdate(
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
      if (Eigen::internal::llt_inplace<double, Eigen::Lower>::unblocked(S) != -1) return abandonSchur();
      constexpr double kGramDependency = 1e-8;  // on l_jj^2 / S_jj
      for (int j = 0; j < m; ++j) {
        if (!(S(j, j) * S(j, j) > kGramDependency * r_(j))) return abandonSchur();
      }
      // u = S^-1 (b_W + B^T y).
      u.noalias() = B.transpose() * d_.head(n);
      u += work_.head(m);
      S.template triangularView<Eigen::Lower>().solveInPlace(u);
      S.template triangularView<Eigen::Lower>().transpose().solveInPlace(u);
      z_.head(n).noalias() -= B * u;
    }
    // x = -L^-T (y - B u).
    L.template triangularView<Eigen::Lower>().transpose().solveInPlace(z_.head(n));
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
    if constexpr (kMaxIneq > 0) {
      computeSlacks(problem, n, mi, x);
      if (mostViolatedInactive(mi) >= 0) return abandonSchur();
    }
    q_ = m;
    num_active_eq_ = me;
    info_.redundant_equalities = 0;
    return true;
  }

  // Index of the first nonzero entry of inequality row i (n if none).
  int firstNonzeroOfInequality(const Problem& problem, int i, int n) const {
    if constexpr (kMaxIneq > 0) {
      const int nnz = sparse_nnz_[static_cast<std::size_t>(i)];
      if (nnz > 0) return sparse_index_[static_cast<std::size_t>(i)][0];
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

  bool abandonSchur() {
    inequality_active_.fill(0);
    q_ = 0;
    return false;
  }

  // Whether the J and R left by the previous optimal solve still describe the current problem: same factor of H,
  // same variable and equality counts, and bit-identical active constraint rows.
  bool canReuseActiveFactorisation(const Problem& problem) const {
    const int n = problem.num_vars;
    if (hot_factor_id_ != factor_id_ || hot_vars_ != n || hot_num_eq_ != problem.num_eq || hot_redundant_eq_ != 0 ||
        hot_chain_ >= kMaxHotChain) {
      return false;
    }
    for (int j = 0; j < q_; ++j) {
      const int code = active_[static_cast<std::size_t>(j)];
      if (code >= 0) {
        if constexpr (kMaxIneq > 0) {
          if (code >= problem.num_ineq || problem.A_in.row(code).head(n).transpose() != N_.col(j).head(n)) {
            return false;
          }
        }
      } else {
        if constexpr (kMaxEq > 0) {
          const int e = decodeEquality(code);
          if (e >= problem.num_eq || problem.A_eq.row(e).head(n).transpose() != N_.col(j).head(n)) return false;
        }
      }
    }
    return true;
  }

  bool budgetLeft() const { return info_.iterations + info_.warm_start_additions < settings_.max_iterations; }

  // Active-set entries: inequality i is stored as i, equality e as -(e + 1).
  static constexpr int encodeEquality(int e) { return -(e + 1); }
  static constexpr int decodeEquality(int code) { return -code - 1; }

  QpStatus finishEarly(QpStatus status) {
    const int iterations = info_.iterations;
    info_ = QpInfo{};
    info_.iterations = iterations;
    info_.status = status;
    eq_multipliers_.setZero();
    ineq_multipliers_.setZero();
    inequality_active_.fill(0);
    return status;
  }

  bool validateConstraints(const Problem& problem) const {
    const int n = problem.num_vars;
    if (problem.num_eq < 0 || problem.num_eq > kMaxEq || problem.num_ineq < 0 || problem.num_ineq > kMaxIneq) {
      return false;
    }
    if (!problem.g.head(n).allFinite()) return false;
    if constexpr (kMaxEq > 0) {
      const int me = problem.num_eq;
      if (!problem.A_eq.topLeftCorner(me, n).allFinite() || !problem.b_eq.head(me).allFinite()) return false;
    }
    if constexpr (kMaxIneq > 0) {
      const int mi = problem.num_ineq;
      if (!problem.b_in.head(mi).allFinite()) return false;  // A_in: scanInequalityRows, in the same pass
    }
    return true;
  }

  // d = J^T a, z = J2 d2 (the primal step direction), r = R^-1 d1 (the dual step direction).
  // Returns ||d2||; sets d_norm = ||d||.
  double computeDirection(int n, double& d_norm) {
    auto J = J_.topLeftCorner(n, n);
    if (current_nnz_ >= 0) {
      // Sparse row (friction-cone and bound rows touch 3 variables): d = sum_k a_k J(k, :)^T.
      d_.head(n).setZero();
      for (int t = 0; t < current_nnz_; ++t) {
        const int k = sparse_index_[static_cast<std::size_t>(current_row_)][static_cast<std::size_t>(t)];
        d_.head(n) += a_(k) * J.row(k).transpose();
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
      R_.topLeftCorner(q_, q_).template triangularView<Eigen::Upper>().solveInPlace(r);
    }
    d_norm = d_.head(n).norm();
    return k > 0 ? d_.segment(q_, k).norm() : 0.0;
  }

  bool isDependent(double d2_norm, double d_norm) const {
    return !(d2_norm > settings_.dependency_tolerance * d_norm) || d2_norm == 0.0;
  }

  // Appends the constraint whose direction was just computed: one Householder reflection on the columns q..n-1 of
  // J zeroes d2 below its first entry, so J^T N = [R; 0] keeps holding with R one column wider.
  void addToActiveSet(int n, int code, double multiplier, double d2_norm) {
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
    active_[static_cast<std::size_t>(q_)] = code;
    u_(q_) = multiplier;
    ++q_;
    if (code >= 0 && code < kMaxIneq) inequality_active_[static_cast<std::size_t>(code)] = 1;
  }

  // Removes the active constraint at position l: shift the columns of R left, then Givens rotations on rows
  // (j, j+1) restore the triangle; the same rotations act on the columns j, j+1 of J.
  void dropFromActiveSet(int n, int l) {
    const int code = active_[static_cast<std::size_t>(l)];
    if (code >= 0 && code < kMaxIneq) inequality_active_[static_cast<std::size_t>(code)] = 0;
    for (int j = l; j < q_ - 1; ++j) {
      active_[static_cast<std::size_t>(j)] = active_[static_cast<std::size_t>(j + 1)];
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

  void loadInequality(const Problem& problem, int i, int n) {
    if constexpr (kMaxIneq > 0) {
      a_.head(n) = problem.A_in.row(i).head(n).transpose();
      current_nnz_ = sparse_nnz_[static_cast<std::size_t>(i)];
      current_row_ = i;
    }
  }
  void loadEquality(const Problem& problem, int e, int n) {
    if constexpr (kMaxEq > 0) a_.head(n) = problem.A_eq.row(e).head(n).transpose();
    current_nnz_ = -1;
  }

  // Row scales and sparsity pattern of the inequality rows (rows with at most kSparseMaxNnz nonzeros are handled
  // by index lists; scanned_all_sparse_ says whether every row is), once per solve. Returns false if A_in has a
  // non-finite entry.
  bool scanInequalityRows(const Problem& problem, int n, int mi) {
    bool all_sparse = true;
    bool finite = true;
    if constexpr (kMaxIneq > 0) {
      // Column by column: A_in is column-major, so this reads memory contiguously.
      row_scale_.head(mi).setZero();
      for (int i = 0; i < mi; ++i) sparse_nnz_[static_cast<std::size_t>(i)] = 0;
      const auto visit = [&](int i, int k, double v) {
        finite = finite && std::isfinite(v);
        row_scale_(i) += v * v;
        int& nnz = sparse_nnz_[static_cast<std::size_t>(i)];
        if (nnz < 0) return;
        if (nnz == kSparseMaxNnz) {
          nnz = -1;
        } else {
          sparse_index_[static_cast<std::size_t>(i)][static_cast<std::size_t>(nnz++)] = k;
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
        all_sparse = all_sparse && sparse_nnz_[static_cast<std::size_t>(i)] >= 0;
      }
    }
    scanned_rows_ = mi;
    scanned_all_sparse_ = all_sparse;
    return finite;
  }
  // a_i^T x for a sparse inequality row (its index list from scanInequalityRows).
  double sparseRowDot(const Problem& problem, int i, const VarVector& x) const {
    double sum = 0.0;
    if constexpr (kMaxIneq > 0) {
      const auto& index = sparse_index_[static_cast<std::size_t>(i)];
      for (int t = 0; t < sparse_nnz_[static_cast<std::size_t>(i)]; ++t) {
        const int k = index[static_cast<std::size_t>(t)];
        sum += problem.A_in(i, k) * x(k);
      }
    }
    return sum;
  }

  // slack_(i) = a_i^T x - b_i for the inactive inequalities (all of them when the rows are dense).
  void computeSlacks(const Problem& problem, int n, int mi, const VarVector& x) {
    if constexpr (kMaxIneq > 0) {
      if (scanned_all_sparse_) {
        for (int i = 0; i < mi; ++i) {
          if (inequality_active_[static_cast<std::size_t>(i)] != 0) continue;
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
  int mostViolatedInactive(int mi) {
    // The scaled slacks first, in one pass the compiler vectorises (a division per row is most of the cost), then
    // the search; inactive rows only.
    for (int i = 0; i < mi; ++i) {
      scaled_slack_(i) = slack_(i) / std::max(row_scale_(i), std::numeric_limits<double>::min());
    }
    int p = -1;
    double worst = -settings_.primal_tolerance;
    for (int i = 0; i < mi; ++i) {
      if (inequality_active_[static_cast<std::size_t>(i)] != 0) continue;
      if (scaled_slack_(i) < worst) {
        worst = scaled_slack_(i);
        p = i;
      }
    }
    return p;
  }

  // Whether x satisfies the first `count` active-set constraints as equalities, to primal_tolerance (fails when
  // the set is numerically inconsistent).
  bool activeRowsSatisfied(const Problem& problem, int count, const VarVector& x) {
    const int n = problem.num_vars;
    for (int j = 0; j < count; ++j) {
      const int code = active_[static_cast<std::size_t>(j)];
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

  double rhsOf(const Problem& problem, int code) const {
    if (code >= 0) {
      if constexpr (kMaxIneq > 0) return problem.b_in(code);
    } else {
      if constexpr (kMaxEq > 0) return problem.b_eq(decodeEquality(code));
    }
    return 0.0;
  }

  // x and the multipliers of the equality-constrained problem on the current active set, straight from the
  // factorisation: with y1 = R^-T b_A, x = J1 y1 - J2 J2^T g and u = R^-1 (y1 + J1^T g).
  void recomputeFromActiveSet(const Problem& problem, int n, VarVector& x) {
    auto J = J_.topLeftCorner(n, n);
    const int k = n - q_;
    x.head(n).setZero();
    if (q_ > 0) {
      for (int j = 0; j < q_; ++j) work_(j) = rhsOf(problem, active_[static_cast<std::size_t>(j)]);
      auto y1 = work_.head(q_);
      R_.topLeftCorner(q_, q_).template triangularView<Eigen::Upper>().transpose().solveInPlace(y1);
      x.head(n).noalias() = J.leftCols(q_) * y1;
      r_.head(q_).noalias() = J.leftCols(q_).transpose() * problem.g.head(n);
      u_.head(q_) = y1 + r_.head(q_);
      auto u = u_.head(q_);
      R_.topLeftCorner(q_, q_).template triangularView<Eigen::Upper>().solveInPlace(u);
    }
    if (k > 0) {
      d_.segment(q_, k).noalias() = J.rightCols(k).transpose() * problem.g.head(n);
      x.head(n).noalias() -= J.rightCols(k) * d_.segment(q_, k);
    }
  }

  // One dual active-set run from the given start. Counters in info_ accumulate over runs within one call.
  QpStatus runDual(const Problem& problem, VarVector& x, StartMode mode) {
    const int n = problem.num_vars;
    const int me = problem.num_eq;
    const int mi = problem.num_ineq;
    const double ptol = settings_.primal_tolerance;
    if (mode != StartMode::kHot) {
      info_.redundant_equalities = 0;
      q_ = 0;
      num_active_eq_ = 0;
      inequality_active_.fill(0);
      J_.topLeftCorner(n, n) = J0_.topLeftCorner(n, n);
      R_.topLeftCorner(n, n).setZero();
      x.setZero();
      // Unconstrained minimum x = -H^-1 g = -J0 J0^T g.
      auto J0 = J0_.topLeftCorner(n, n);
      work_.head(n).noalias() = J0.template triangularView<Eigen::Upper>().transpose() * problem.g.head(n);
      x.head(n).noalias() = -(J0.template triangularView<Eigen::Upper>() * work_.head(n));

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
      inequality_active_.fill(0);
      if constexpr (kMaxIneq > 0) {
        for (int j = num_active_eq_; j < q_; ++j) {
          inequality_active_[static_cast<std::size_t>(active_[static_cast<std::size_t>(j)])] = 1;
        }
      }
      x.setZero();
    }

    if constexpr (kMaxIneq > 0) {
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
  void clampMultipliers() {
    for (int j = num_active_eq_; j < q_; ++j) u_(j) = std::max(u_(j), 0.0);
  }

  // Installs the previous active inequalities in the factorisation (no line search), skipping stale indices and
  // ones that are linearly dependent on what is already active.
  void installWarmSet(const Problem& problem) {
    const int n = problem.num_vars;
    const int mi = problem.num_ineq;
    for (int w = 0; w < warm_count_; ++w) {
      const int i = warm_set_[static_cast<std::size_t>(w)];
      if (i < 0 || i >= mi || inequality_active_[static_cast<std::size_t>(i)] != 0 || q_ >= n) continue;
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
  bool repairStartingPoint(const Problem& problem, VarVector& x) {
    const int n = problem.num_vars;
    for (int guard = 0; guard <= kMaxVars; ++guard) {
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

  void finalize(const Problem& problem, VarVector& x, QpStatus status) {
    const int n = problem.num_vars;
    info_.status = status;
    eq_multipliers_.setZero();
    ineq_multipliers_.setZero();
    info_.active_inequalities = 0;
    for (int j = 0; j < q_; ++j) {
      const int code = active_[static_cast<std::size_t>(j)];
      if (code >= 0) {
        if constexpr (kMaxIneq > 0) ineq_multipliers_(code) = u_(j);
        ++info_.active_inequalities;
      } else {
        if constexpr (kMaxEq > 0) eq_multipliers_(decodeEquality(code)) = u_(j);
      }
    }
    info_.active_set_size = q_;
    // Objective and worst constraint violation at the returned x.
    work_.head(n).noalias() = problem.H.topLeftCorner(n, n).template selfadjointView<Eigen::Lower>() * x.head(n);
    info_.objective = 0.5 * x.head(n).dot(work_.head(n)) + problem.g.head(n).dot(x.head(n));
    double violation = 0.0;
    if constexpr (kMaxEq > 0) {
      for (int e = 0; e < problem.num_eq; ++e) {
        violation = std::max(violation, std::abs(problem.A_eq.row(e).head(n).dot(x.head(n)) - problem.b_eq(e)));
      }
    }
    if constexpr (kMaxIneq > 0) {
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
        const int code = active_[static_cast<std::size_t>(j)];
        if (code >= 0) {
          warm_set_[static_cast<std::size_t>(warm_count_++)] = code;
          if constexpr (kMaxIneq > 0) N_.col(j).head(n) = problem.A_in.row(code).head(n).transpose();
        } else {
          if constexpr (kMaxEq > 0) N_.col(j).head(n) = problem.A_eq.row(decodeEquality(code)).head(n).transpose();
        }
      }
      hot_valid_ = true;
      hot_factor_id_ = factor_id_;
      hot_vars_ = n;
      hot_num_eq_ = problem.num_eq;
      hot_redundant_eq_ = info_.redundant_equalities;
    }
  }

  QpSettings settings_;
  bool warm_enabled_ = false;
  int factor_vars_ = -1;  // size of the factor in L_, -1 when none
  bool j0_valid_ = false;  // J0_ holds L^-T for that factor
  unsigned factor_id_ = 0;  // incremented by every factorisation
  // State of the last optimal solve, for reusing its J and R (hot start).
  bool hot_valid_ = false;
  unsigned hot_factor_id_ = 0;
  int hot_vars_ = 0;
  int hot_num_eq_ = 0;
  int hot_redundant_eq_ = 0;
  int hot_chain_ = 0;
  int q_ = 0;             // active-set size
  int num_active_eq_ = 0;
  VarMatrix L_;   // Cholesky factor of H (lower triangle)
  VarMatrix J0_;  // L^-T
  VarMatrix J_;   // L^-T Q, the working basis
  VarMatrix R_;   // upper triangular, J^T N_active = [R; 0]
  VarMatrix N_;   // active constraint normals of the last optimal solve (columns), for the hot-start check
  VarVector d_, z_, r_, u_, a_, work_;
  IneqVector slack_, row_scale_, scaled_slack_;
  EqVector eq_multipliers_;
  IneqVector ineq_multipliers_;
  std::array<int, kMaxVars> active_{};
  std::array<int, kMaxVars> warm_set_{};
  std::array<int, kMaxVars> first_nonzero_{};  // per column of B in the Schur warm start
  int warm_count_ = 0;
  std::array<unsigned char, (kMaxIneq > 0 ? kMaxIneq : 1)> inequality_active_{};
  static constexpr int kSparseMaxNnz = 8;
  using SparseIndex = std::array<int, kSparseMaxNnz>;
  std::array<SparseIndex, (kMaxIneq > 0 ? kMaxIneq : 1)> sparse_index_{};
  std::array<int, (kMaxIneq > 0 ? kMaxIneq : 1)> sparse_nnz_{};
  // Sparsity of the row in a_: -1 dense, else the number of entries of sparse_index_[current_row_].
  int current_nnz_ = -1;
  int current_row_ = 0;
  // Rows scanned by scanInequalityRows in the current call (-1: none yet), and whether all were sparse.
  int scanned_rows_ = -1;
  bool scanned_all_sparse_ = false;
  QpInfo info_;
};

}  // namespace rmpwbc::qp

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

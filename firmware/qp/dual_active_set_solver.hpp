// The dense QP solver's algorithm, compiled once for every problem size (dual_active_set_solver.cpp).
//
// DenseQpSolver<kMaxVars, kMaxEq, kMaxIneq> owns the fixed-size workspace and hands this class views of it; the
// algorithm itself works on runtime-sized blocks of those views, so it needs no compile-time sizes. Compiling it
// once instead of once per problem shape is what keeps the many solver shapes (WBIC, MPC, collision QP, the
// tests' random shapes) from each paying several seconds of Eigen template instantiation in every unit.
// Use DenseQpSolver (dense_qp_solver.hpp); this header is its implementation detail.
#pragma once

#include <Eigen/Core>
#include <array>

#include "firmware/qp/qp_types.hpp"

namespace rmpwbc::qp {

// A QpProblem seen through maps of its fixed-size storage (capacity x capacity, column-major, contiguous).
struct QpProblemView {
  Eigen::Map<const Eigen::MatrixXd> H;
  Eigen::Map<const Eigen::VectorXd> g;
  Eigen::Map<const Eigen::MatrixXd> A_eq;
  Eigen::Map<const Eigen::VectorXd> b_eq;
  Eigen::Map<const Eigen::MatrixXd> A_in;
  Eigen::Map<const Eigen::VectorXd> b_in;
  int num_vars;
  int num_eq;
  int num_ineq;
};

// Rows with at most this many nonzeros are handled through index lists (friction-cone and bound rows touch 3).
inline constexpr int kQpSparseMaxNnz = 8;
using QpSparseIndex = std::array<int, kQpSparseMaxNnz>;

// Where the workspace lives: pointers into a DenseQpSolver's members, with their capacities.
struct QpWorkspace {
  int max_vars = 0;
  int max_eq = 0;
  int max_ineq = 0;
  double* L = nullptr;   // max_vars x max_vars each
  double* J0 = nullptr;
  double* J = nullptr;
  double* R = nullptr;
  double* N = nullptr;
  double* d = nullptr;   // max_vars each
  double* z = nullptr;
  double* r = nullptr;
  double* u = nullptr;
  double* a = nullptr;
  double* work = nullptr;
  double* slack = nullptr;  // max_ineq each
  double* row_scale = nullptr;
  double* scaled_slack = nullptr;
  double* ineq_multipliers = nullptr;
  double* eq_multipliers = nullptr;  // max_eq
  int* active = nullptr;             // max_vars each
  int* warm_set = nullptr;
  int* first_nonzero = nullptr;
  unsigned char* inequality_active = nullptr;  // max(max_ineq, 1) each
  QpSparseIndex* sparse_index = nullptr;
  int* sparse_nnz = nullptr;
};

class DualActiveSetSolver {
 public:
  DualActiveSetSolver(const QpSettings& settings, const QpWorkspace& workspace);
  // The views point into the owner's storage: a copy would share it.
  DualActiveSetSolver(const DualActiveSetSolver&) = delete;
  DualActiveSetSolver& operator=(const DualActiveSetSolver&) = delete;

  void setSettings(const QpSettings& settings);
  [[nodiscard]] const QpSettings& settings() const { return settings_; }
  void setWarmStart(bool enabled);
  void resetWarmStart() { warm_count_ = 0; }

  // x has the capacity max_vars. See DenseQpSolver for the contract of each.
  QpStatus solve(const QpProblemView& problem, Eigen::Map<Eigen::VectorXd> x);
  QpStatus factorizeHessian(const QpProblemView& problem);
  QpStatus solveWithFactorizedHessian(const QpProblemView& problem, Eigen::Map<Eigen::VectorXd> x);

  [[nodiscard]] const QpInfo& info() const { return info_; }
  [[nodiscard]] bool isInequalityActive(int i) const {
    return i >= 0 && i < max_ineq_ && inequality_active_[i] != 0;
  }

 private:
  using MatrixMap = Eigen::Map<Eigen::MatrixXd>;
  using VectorMap = Eigen::Map<Eigen::VectorXd>;

  enum class StartMode {
    kCold,  // unconstrained minimum, equalities added, then the dual method
    kWarm,  // as cold, then the previous active inequalities installed without line search
    kHot,   // the previous solve's J, R and active set kept as they are (same factor and active rows)
  };

  bool ensureStartingBasis();
  void forwardSubstituteSorted(MatrixMap& M, int n, int count) const;
  QpStatus finishSchur(const QpProblemView& problem, VectorMap& x);
  bool trySchurSolve(const QpProblemView& problem, VectorMap& x, bool with_previous_set);
  int firstNonzeroOfInequality(const QpProblemView& problem, int i, int n) const;
  bool abandonSchur();
  bool canReuseActiveFactorisation(const QpProblemView& problem) const;
  bool budgetLeft() const { return info_.iterations + info_.warm_start_additions < settings_.max_iterations; }
  QpStatus finishEarly(QpStatus status);
  bool validateConstraints(const QpProblemView& problem) const;
  double computeDirection(int n, double& d_norm);
  bool isDependent(double d2_norm, double d_norm) const;
  void addToActiveSet(int n, int code, double multiplier, double d2_norm);
  void dropFromActiveSet(int n, int l);
  void loadInequality(const QpProblemView& problem, int i, int n);
  void loadEquality(const QpProblemView& problem, int e, int n);
  bool scanInequalityRows(const QpProblemView& problem, int n, int mi);
  double sparseRowDot(const QpProblemView& problem, int i, const VectorMap& x) const;
  void computeSlacks(const QpProblemView& problem, int n, int mi, const VectorMap& x);
  int mostViolatedInactive(int mi);
  bool activeRowsSatisfied(const QpProblemView& problem, int count, const VectorMap& x);
  double rhsOf(const QpProblemView& problem, int code) const;
  void recomputeFromActiveSet(const QpProblemView& problem, int n, VectorMap& x);
  QpStatus runDual(const QpProblemView& problem, VectorMap& x, StartMode mode);
  void clampMultipliers();
  void installWarmSet(const QpProblemView& problem);
  bool repairStartingPoint(const QpProblemView& problem, VectorMap& x);
  void finalize(const QpProblemView& problem, VectorMap& x, QpStatus status);
  void clearInequalityFlags();

  QpSettings settings_;
  int max_vars_;
  int max_eq_;
  int max_ineq_;
  int flag_count_;  // entries of inequality_active_, sparse_index_, sparse_nnz_: max(max_ineq, 1)
  bool warm_enabled_ = false;
  int factor_vars_ = -1;    // size of the factor in L_, -1 when none
  bool j0_valid_ = false;   // J0_ holds L^-T for that factor
  unsigned factor_id_ = 0;  // incremented by every factorisation
  // State of the last optimal solve, for reusing its J and R (hot start).
  bool hot_valid_ = false;
  unsigned hot_factor_id_ = 0;
  int hot_vars_ = 0;
  int hot_num_eq_ = 0;
  int hot_redundant_eq_ = 0;
  int hot_chain_ = 0;
  int q_ = 0;  // active-set size
  int num_active_eq_ = 0;
  MatrixMap L_;   // Cholesky factor of H (lower triangle)
  MatrixMap J0_;  // L^-T
  MatrixMap J_;   // L^-T Q, the working basis
  MatrixMap R_;   // upper triangular, J^T N_active = [R; 0]
  MatrixMap N_;   // active constraint normals of the last optimal solve (columns), for the hot-start check
  VectorMap d_, z_, r_, u_, a_, work_;
  VectorMap slack_, row_scale_, scaled_slack_;
  VectorMap eq_multipliers_;
  VectorMap ineq_multipliers_;
  int* active_;
  int* warm_set_;
  int* first_nonzero_;  // per column of B in the Schur warm start
  int warm_count_ = 0;
  unsigned char* inequality_active_;
  QpSparseIndex* sparse_index_;
  int* sparse_nnz_;
  // Sparsity of the row in a_: -1 dense, else the number of entries of sparse_index_[current_row_].
  int current_nnz_ = -1;
  int current_row_ = 0;
  // Rows scanned by scanInequalityRows in the current call (-1: none yet), and whether all were sparse.
  int scanned_rows_ = -1;
  bool scanned_all_sparse_ = false;
  QpInfo info_;
};

}  // namespace rmpwbc::qp

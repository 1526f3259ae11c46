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
// controller object, not on a small real-time stack. It holds the workspace only; the algorithm is
// DualActiveSetSolver (dual_active_set_solver.cpp), compiled once for all sizes. Not copyable: the algorithm's
// views point into this object.
#pragma once

#include <Eigen/Core>
#include <array>

#include "firmware/qp/dual_active_set_solver.hpp"
#include "firmware/qp/qp_types.hpp"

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

  explicit DenseQpSolver(const QpSettings& settings = {}) : algorithm_(settings, workspace()) {}
  DenseQpSolver(const DenseQpSolver&) = delete;
  DenseQpSolver& operator=(const DenseQpSolver&) = delete;

  void setSettings(const QpSettings& settings) { algorithm_.setSettings(settings); }
  [[nodiscard]] const QpSettings& settings() const { return algorithm_.settings(); }

  // Cold or warm (setWarmStart) solve, factorising H first.
  QpStatus solve(const Problem& problem, VarVector& x) { return algorithm_.solve(view(problem), map(x)); }

  // Warm start: begin from the active set of the last successful solve (the MPC re-solves a slowly changing
  // problem). The set is checked and the solver falls back to a cold start when it is not usable.
  void setWarmStart(bool enabled) { algorithm_.setWarmStart(enabled); }
  void resetWarmStart() { algorithm_.resetWarmStart(); }

  // Factorises H (the leading num_vars block) and keeps the factor for solveWithFactorizedHessian. Returns
  // kOptimal on success, kInvalidInput or kNotConvex otherwise (the previous factor is then discarded).
  QpStatus factorizeHessian(const Problem& problem) { return algorithm_.factorizeHessian(view(problem)); }

  // Solves with the factor from the last successful factorizeHessian(); problem.H is not read. problem.num_vars
  // must equal the factorised size, else kInvalidInput.
  QpStatus solveWithFactorizedHessian(const Problem& problem, VarVector& x) {
    return algorithm_.solveWithFactorizedHessian(view(problem), map(x));
  }

  [[nodiscard]] const QpInfo& info() const { return algorithm_.info(); }
  [[nodiscard]] const IneqVector& inequalityMultipliers() const { return ineq_multipliers_; }
  [[nodiscard]] const EqVector& equalityMultipliers() const { return eq_multipliers_; }
  // Whether inequality i is in the final active set of the last solve.
  [[nodiscard]] bool isInequalityActive(int i) const { return algorithm_.isInequalityActive(i); }

 private:
  static constexpr int kFlagCount = kMaxIneq > 0 ? kMaxIneq : 1;

  static QpProblemView view(const Problem& p) {
    return QpProblemView{{p.H.data(), kMaxVars, kMaxVars},   {p.g.data(), kMaxVars},
                         {p.A_eq.data(), kMaxEq, kMaxVars},  {p.b_eq.data(), kMaxEq},
                         {p.A_in.data(), kMaxIneq, kMaxVars}, {p.b_in.data(), kMaxIneq},
                         p.num_vars,                          p.num_eq,
                         p.num_ineq};
  }
  static Eigen::Map<Eigen::VectorXd> map(VarVector& x) { return {x.data(), kMaxVars}; }

  QpWorkspace workspace() {
    QpWorkspace w;
    w.max_vars = kMaxVars;
    w.max_eq = kMaxEq;
    w.max_ineq = kMaxIneq;
    w.L = L_.data();
    w.J0 = J0_.data();
    w.J = J_.data();
    w.R = R_.data();
    w.N = N_.data();
    w.d = d_.data();
    w.z = z_.data();
    w.r = r_.data();
    w.u = u_.data();
    w.a = a_.data();
    w.work = work_.data();
    w.slack = slack_.data();
    w.row_scale = row_scale_.data();
    w.scaled_slack = scaled_slack_.data();
    w.ineq_multipliers = ineq_multipliers_.data();
    w.eq_multipliers = eq_multipliers_.data();
    w.active = active_.data();
    w.warm_set = warm_set_.data();
    w.first_nonzero = first_nonzero_.data();
    w.inequality_active = inequality_active_.data();
    w.sparse_index = sparse_index_.data();
    w.sparse_nnz = sparse_nnz_.data();
    return w;
  }

  // The workspace (zeroed by the algorithm's constructor). Declared before algorithm_, which points into it.
  VarMatrix L_, J0_, J_, R_, N_;
  VarVector d_, z_, r_, u_, a_, work_;
  IneqVector slack_, row_scale_, scaled_slack_, ineq_multipliers_;
  EqVector eq_multipliers_;
  std::array<int, kMaxVars> active_;
  std::array<int, kMaxVars> warm_set_;
  std::array<int, kMaxVars> first_nonzero_;
  std::array<unsigned char, kFlagCount> inequality_active_;
  std::array<QpSparseIndex, kFlagCount> sparse_index_;
  std::array<int, kFlagCount> sparse_nnz_;
  DualActiveSetSolver algorithm_;
};

}  // namespace rmpwbc::qp

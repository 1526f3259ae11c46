// Strict task priority by successive null-space projection, for any metric W (paper Sec. II-B).
//
// With W = A (the mass matrix) this is the dynamically consistent recursion of the paper / Kim et al.:
//   J_pre   = J_i N_{i-1}
//   Jbar    = W^-1 J_pre^T (J_pre W^-1 J_pre^T)^+        (dynamically consistent pseudo-inverse for W = A)
//   u_i     = u_{i-1} + Jbar (target_i - J_i u_{i-1})    (u = qdd, target = xdd_cmd - Jdot qdot)
//   N_i     = N_{i-1} (I - Jbar J_pre)  =  N_{i-1} - Jbar J_pre
// starting from u = 0, N = I, the first level being the stacked contacts (target -Jc_dot qdot), so that
// qdd_0 = Jc_bar (-Jcdot qdot) and N_0 = I - Jc_bar Jc. With W = I it is the ordinary pseudo-inverse recursion
// used by the kinematics-level WBC (u = delta q or qdot). The simplification N_{i-1} Jbar = Jbar holds because
// N_{i-1} is a W-orthogonal projector (N W^-1 = W^-1 N^T, N^2 = N); it saves a product and keeps N exactly a
// projector up to rounding.
//
// (J_pre W^-1 J_pre^T)^+ uses the truncated eigen pseudo-inverse (rmp/symmetric_pseudo_inverse.hpp): directions
// of a task that lost rank (singular Jacobian, or conflict with a higher-priority task) are dropped instead of
// producing huge accelerations, and the realised part of the task stays exact.
//
// Usage per tick: reset(W_inv); for each level addLevel(J) then apply(J, target, u) for each quantity u the
// level acts on (the kinematics level applies the same projector to delta q and to qdot).
#pragma once

#include <Eigen/Core>

#include "firmware/rmp/symmetric_pseudo_inverse.hpp"

namespace rmpwbc::wbc {

template <int kNv, int kMaxRows>
class NullSpaceProjection {
 public:
  using Matrix = Eigen::Matrix<double, kNv, kNv>;
  using Vector = Eigen::Matrix<double, kNv, 1>;
  using Jacobian = Eigen::Matrix<double, Eigen::Dynamic, kNv, Eigen::ColMajor, kMaxRows, kNv>;
  using JacobianT = Eigen::Matrix<double, kNv, Eigen::Dynamic, Eigen::ColMajor, kNv, kMaxRows>;
  using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxRows, kMaxRows>;
  using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxRows, 1>;

  void setPseudoInverseSettings(const rmp::PseudoInverseSettings& s) { pinv_settings_ = s; }

  // W_inv: inverse of the weighting metric (A^-1 for the dynamic level, identity for the kinematic level).
  void reset(const Matrix& W_inv) {
    W_inv_ = W_inv;
    N_.setIdentity();
    levels_ = 0;
  }

  // Projects the level's Jacobian into the current null space, forms its pseudo-inverse and shrinks the null
  // space. Returns the numerical rank of the projected task (its realisable dimension). J: rows <= kMaxRows.
  template <class JDerived>
  int addLevel(const Eigen::MatrixBase<JDerived>& J) {
    const Eigen::Index m = J.rows();
    J_pre_.resize(m, kNv);
    J_pre_.noalias() = J * N_;
    JW_.resize(m, kNv);
    JW_.noalias() = J_pre_ * W_inv_;
    Small lambda_inv(m, m);
    lambda_inv.noalias() = JW_ * J_pre_.transpose();
    lambda_inv = 0.5 * (lambda_inv + lambda_inv.transpose()).eval();
    Small lambda(m, m);
    const int rank = rmp::symmetricPseudoInverse(lambda_inv, lambda, pinv_settings_);
    J_bar_.resize(kNv, m);
    J_bar_.noalias() = JW_.transpose() * lambda;  // W^-1 J_pre^T Lambda (W^-1 symmetric)
    N_.noalias() -= J_bar_ * J_pre_;
    ++levels_;
    return rank;
  }

  // u += Jbar (target - J u) with the last level's pseudo-inverse. J is the level's own (unprojected) Jacobian.
  template <class JDerived, class TDerived>
  void apply(const Eigen::MatrixBase<JDerived>& J, const Eigen::MatrixBase<TDerived>& target, Vector& u) const {
    SmallVector residual(J.rows());
    residual.noalias() = target - J * u;
    u.noalias() += J_bar_ * residual;
  }

  [[nodiscard]] const Matrix& nullSpace() const { return N_; }
  [[nodiscard]] const JacobianT& lastPseudoInverse() const { return J_bar_; }
  [[nodiscard]] int levels() const { return levels_; }

 private:
  Matrix W_inv_ = Matrix::Identity();
  Matrix N_ = Matrix::Identity();
  Jacobian J_pre_;
  Jacobian JW_;
  JacobianT J_bar_;
  rmp::PseudoInverseSettings pinv_settings_{};
  int levels_ = 0;
};

}  // namespace rmpwbc::wbc

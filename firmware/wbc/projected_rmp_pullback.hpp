// The paper's modified root pullback (Sec. II-C): realise the RMP tree's configuration-space RMP (f, M) only in
// the null space N_k of the k higher-priority tasks (contact included).
//
//   M_rmp   = N_k^T M N_k
//   f_rmp   = N_k^T (f - M qdd_k)
//   qdd_cmd = qdd_k + N_k M_rmp^+ f_rmp
// This is the closed-form solution of  min_qdd sum_i || J_i qdd + Jdot_i qdot - xdd_i ||^2_{M_i}
// subject to qdd = qdd_k + N_k qdd_rmp (tested against a dense KKT solve). Because the correction lies in
// range(N_k), every higher-priority task's acceleration J_j qdd_k is kept exactly, whatever the RMPs ask.
// M_rmp is singular by construction (it vanishes on null(N_k) and wherever the leaves put no metric); the
// truncated eigen pseudo-inverse gives the minimum-norm qdd_rmp, i.e. no motion in directions nobody asked for.
#pragma once

#include <Eigen/Core>

#include "firmware/rmp/rmp.hpp"
#include "firmware/rmp/symmetric_pseudo_inverse.hpp"

namespace rmpwbc::wbc {

template <int kNv>
struct ProjectedPullbackResult {
  int rank = 0;  // rank of M_rmp: how many directions the RMPs actually steer
};

template <int kNv>
ProjectedPullbackResult<kNv> projectedRmpPullback(const Eigen::Matrix<double, kNv, 1>& qdd_k,
                                                  const Eigen::Matrix<double, kNv, kNv>& N_k,
                                                  const rmp::NaturalRmp<kNv>& root,
                                                  const rmp::PseudoInverseSettings& settings,
                                                  Eigen::Matrix<double, kNv, 1>& qdd_cmd) {
  using Matrix = Eigen::Matrix<double, kNv, kNv>;
  using Vector = Eigen::Matrix<double, kNv, 1>;
  Matrix MN;
  MN.noalias() = root.M * N_k;
  Matrix M_rmp;
  M_rmp.noalias() = N_k.transpose() * MN;
  M_rmp = 0.5 * (M_rmp + M_rmp.transpose()).eval();
  Vector r = root.f;
  r.noalias() -= root.M * qdd_k;
  Vector f_rmp;
  f_rmp.noalias() = N_k.transpose() * r;
  Matrix M_rmp_pinv;
  ProjectedPullbackResult<kNv> result;
  result.rank = rmp::symmetricPseudoInverse(M_rmp, M_rmp_pinv, settings);
  Vector qdd_rmp;
  qdd_rmp.noalias() = M_rmp_pinv * f_rmp;
  qdd_cmd = qdd_k;
  qdd_cmd.noalias() += N_k * qdd_rmp;
  return result;
}

}  // namespace rmpwbc::wbc

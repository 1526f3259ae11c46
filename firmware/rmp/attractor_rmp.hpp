// Attractor RMP: a PD acceleration policy with feed-forward and the operational-space inertia as metric.
//
//   a = xdd_des + Kp (x_des - x) + Kd (xd_des - xd)          (per-axis gains, units 1/s^2 and 1/s)
//   M = scale * Lambda,  Lambda = (J A^-1 J^T)^+            (kg for a point; the paper's choice of metric)
// With this metric the attractor's pullback J^T Lambda J is the dynamically consistent projector's metric, so a
// lone attractor resolves to the operational-space control acceleration J_bar a. The paper notes it is not a
// geometric dynamical system; it is used as it is in the paper. `metric_scale` (dimensionless) sets its priority
// relative to the collision RMPs.
#pragma once

#include <Eigen/Core>

#include "firmware/rmp/rmp.hpp"
#include "firmware/rmp/symmetric_pseudo_inverse.hpp"

namespace rmpwbc::rmp {

template <int kDim>
struct AttractorRmpParams {
  Eigen::Matrix<double, kDim, 1> kp = Eigen::Matrix<double, kDim, 1>::Constant(300.0);  // 1/s^2
  Eigen::Matrix<double, kDim, 1> kd = Eigen::Matrix<double, kDim, 1>::Constant(15.0);   // 1/s
  double metric_scale = 1.0;                                                            // dimensionless
  PseudoInverseSettings lambda_inverse{};
};

template <int kDim>
struct AttractorReference {
  Eigen::Matrix<double, kDim, 1> x = Eigen::Matrix<double, kDim, 1>::Zero();
  Eigen::Matrix<double, kDim, 1> xd = Eigen::Matrix<double, kDim, 1>::Zero();
  Eigen::Matrix<double, kDim, 1> xdd = Eigen::Matrix<double, kDim, 1>::Zero();
};

// Evaluates the attractor given the current task state (x, xd), its Jacobian J and the inverse mass matrix.
// Writes the natural form (f = M a, M) and the acceleration a; returns the rank of J A^-1 J^T.
template <int kDim, int kNv>
int evaluateAttractorRmp(const Eigen::Matrix<double, kDim, 1>& x, const Eigen::Matrix<double, kDim, 1>& xd,
                         const AttractorReference<kDim>& ref, const AttractorRmpParams<kDim>& params,
                         const Eigen::Matrix<double, kDim, kNv>& J, const Eigen::Matrix<double, kNv, kNv>& A_inv,
                         NaturalRmp<kDim>& out, Eigen::Matrix<double, kDim, 1>& a) {
  a = ref.xdd + params.kp.cwiseProduct(ref.x - x) + params.kd.cwiseProduct(ref.xd - xd);
  const Eigen::Matrix<double, kDim, kNv> JAinv = J * A_inv;
  Eigen::Matrix<double, kDim, kDim> Lambda_inv;
  Lambda_inv.noalias() = JAinv * J.transpose();
  Lambda_inv = 0.5 * (Lambda_inv + Lambda_inv.transpose()).eval();
  Eigen::Matrix<double, kDim, kDim> Lambda;
  const int rank = symmetricPseudoInverse(Lambda_inv, Lambda, params.lambda_inverse);
  out.M = params.metric_scale * Lambda;
  out.f.noalias() = out.M * a;
  return rank;
}

}  // namespace rmpwbc::rmp

// RMPs and the RMP algebra (pushforward, pullback, resolve) on fixed-size Eigen types.
//
// An RMP on an m-dimensional space is (a, M) in canonical form or (f, M) = (M a, M) in natural form; M is a
// symmetric PSD metric. An RMP tree maps the configuration space (root) to task spaces (leaves) through task maps
// x_child = phi(x_parent) with Jacobian J and curvature term Jdot * xdot_parent:
//   pushforward   x_child, xdot_child = J xdot_parent            (the caller evaluates phi itself)
//   pullback      f_parent += J^T (f_child - M_child Jdot xdot_parent),   M_parent += J^T M_child J
//   resolve       a = M^+ f
// Pullback is additive over children, so a tree of any shape is evaluated by pulling leaves into their parents,
// then those into theirs, down to the root (composition is tested against the flattened chain rule). Everything is
// templated on the dimensions so the same code serves Pat (nv = 12) and Mini Cheetah (nv = 18) and plain-matrix
// tests.
#pragma once

#include <Eigen/Core>

#include "firmware/rmp/symmetric_pseudo_inverse.hpp"

namespace rmpwbc::rmp {

template <int kDim>
struct NaturalRmp {
  Eigen::Matrix<double, kDim, 1> f = Eigen::Matrix<double, kDim, 1>::Zero();
  Eigen::Matrix<double, kDim, kDim> M = Eigen::Matrix<double, kDim, kDim>::Zero();
  void setZero() {
    f.setZero();
    M.setZero();
  }
};

// xdot_child = J xdot_parent.
template <int kChild, int kParent>
void pushforward(const Eigen::Matrix<double, kChild, kParent>& J, const Eigen::Matrix<double, kParent, 1>& xdot_parent,
                 Eigen::Matrix<double, kChild, 1>& xdot_child) {
  xdot_child.noalias() = J * xdot_parent;
}

// Adds the child's contribution to the parent: f += J^T (f_c - M_c Jdot xdot), M += J^T M_c J.
// JBlock may be a fixed-size matrix or a block expression of one with kChild rows.
template <int kChild, int kParent, class JType>
void pullbackAdd(const NaturalRmp<kChild>& child, const JType& J, const Eigen::Matrix<double, kChild, 1>& jdot_xdot,
                 NaturalRmp<kParent>& parent) {
  const Eigen::Matrix<double, kChild, 1> f_eff = child.f - child.M * jdot_xdot;
  parent.f.noalias() += J.transpose() * f_eff;
  const Eigen::Matrix<double, kChild, kParent> MJ = child.M * J;
  parent.M.noalias() += J.transpose() * MJ;
}

// a = M^+ f (canonical form of a natural RMP). Returns the rank of M.
template <int kDim>
int resolve(const NaturalRmp<kDim>& rmp, Eigen::Matrix<double, kDim, 1>& a, const PseudoInverseSettings& settings = {}) {
  Eigen::Matrix<double, kDim, kDim> M_pinv;
  const int rank = symmetricPseudoInverse(rmp.M, M_pinv, settings);
  a.noalias() = M_pinv * rmp.f;
  return rank;
}

}  // namespace rmpwbc::rmp

// A static standing equilibrium in double support for a point-foot robot, from the generated model.
//
// Start-up code (iterative, not on the tick path). Given a nominal joint posture and a base height:
//   1. the feet are placed where the nominal posture puts them (x, y), on the ground (z = foot height);
//   2. the base, upright, at the commanded height, is shifted fore/aft until the centre of mass is above the
//      line through the feet (with point feet there is no other static equilibrium), the joints following by
//      leg inverse kinematics (Newton on the foot positions);
//   3. the contact forces are the minimum-norm solution of the base's six equilibrium equations (rank 5: a
//      squeeze along the line between the feet does nothing), and the joint torques balance the rest:
//        g_base = Jc_base^T f,   tau = g_joints - Jc_joints^T f.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <stdexcept>

namespace rmpwbc::sim {

template <class Robot>
struct StandEquilibrium {
  typename Robot::ConfigVector q;                            // base upright at the height, joints from IK
  typename Robot::JointVector tau;                           // static joint torques
  std::array<Eigen::Vector3d, Robot::kNumFeet> foot_position;  // world
  std::array<Eigen::Vector3d, Robot::kNumFeet> foot_force;     // on the robot, world
  double com_offset = 0.0;                                   // m, horizontal CoM distance from the foot line
};

namespace detail {

// Newton iterations on the joints so that the feet reach `targets` with the base pose of q fixed. Returns the
// final foot position error norm.
template <class Robot>
double solveFeetIk(typename Robot::Data& d, typename Robot::ConfigVector& q,
                   const std::array<Eigen::Vector3d, Robot::kNumFeet>& targets) {
  constexpr int nf = Robot::kNumFeet;
  constexpr int nj = Robot::kNumJoints;
  static_assert(3 * nf == nj, "leg IK assumes three joints per foot (point-foot robot)");
  double err = 0.0;
  for (int it = 0; it < 50; ++it) {
    Robot::updateKinematics(d, q, Robot::TangentVector::Zero());
    Robot::computeFootKinematics(d);
    Eigen::Matrix<double, 3 * nf, 1> e;
    Eigen::Matrix<double, 3 * nf, nj> jj;
    for (int f = 0; f < nf; ++f) {
      e.template segment<3>(3 * f) = targets[static_cast<std::size_t>(f)] - d.foot_position[static_cast<std::size_t>(f)];
      jj.template block<3, nj>(3 * f, 0) = d.foot_jacobian[static_cast<std::size_t>(f)].template rightCols<nj>();
    }
    err = e.norm();
    if (err < 1e-13) break;
    q.template tail<nj>() += jj.fullPivLu().solve(e);
  }
  return err;
}

}  // namespace detail

// Throws std::runtime_error if no equilibrium is found (legs too short for the height, singular legs).
template <class Robot>
StandEquilibrium<Robot> computeStandEquilibrium(const typename Robot::JointVector& posture, double base_height,
                                                double foot_height) {
  constexpr int nf = Robot::kNumFeet;
  constexpr int nj = Robot::kNumJoints;
  constexpr int nv = Robot::kNv;
  typename Robot::Data d;
  StandEquilibrium<Robot> eq;
  typename Robot::ConfigVector q;
  q << 0.0, 0.0, base_height, 0.0, 0.0, 0.0, 1.0, posture;
  Robot::updateKinematics(d, q, Robot::TangentVector::Zero());
  Robot::computeFootKinematics(d);
  std::array<Eigen::Vector3d, nf> targets;
  Eigen::Vector3d foot_mean = Eigen::Vector3d::Zero();
  for (int f = 0; f < nf; ++f) {
    targets[f] = d.foot_position[f];
    targets[f].z() = foot_height;
    foot_mean += targets[f] / nf;
  }
  // Base fore/aft shift until the CoM is above the feet (their mean: for two feet the line through them is
  // lateral, so only x matters; y stays symmetric).
  double x = 0.0;
  for (int it = 0; it < 200; ++it) {
    q[0] = x;
    if (detail::solveFeetIk<Robot>(d, q, targets) > 1e-9) {
      throw std::runtime_error("stand equilibrium: the feet cannot reach the ground at this base height");
    }
    Robot::updateKinematics(d, q, Robot::TangentVector::Zero());
    Robot::computeCenterOfMass(d);
    const double off = d.com_position.x() - foot_mean.x();
    eq.com_offset = std::abs(off);
    if (eq.com_offset < 1e-12) break;
    x -= off;  // the CoM moves with most of the mass (base + upper legs): converges geometrically
  }
  if (eq.com_offset > 1e-9) throw std::runtime_error("stand equilibrium: CoM could not be placed over the feet");

  Robot::updateKinematics(d, q, Robot::TangentVector::Zero());
  Robot::computeFootKinematics(d);
  Robot::computeGravity(d);
  Eigen::Matrix<double, 3 * nf, nv> jc;
  for (int f = 0; f < nf; ++f) jc.template block<3, nv>(3 * f, 0) = d.foot_jacobian[f];
  const Eigen::Matrix<double, 6, 3 * nf> jb_t = jc.template leftCols<6>().transpose();
  const Eigen::Matrix<double, 3 * nf, 1> force =
      Eigen::CompleteOrthogonalDecomposition<Eigen::Matrix<double, 6, 3 * nf>>(jb_t).solve(d.gravity.template head<6>());
  if ((jb_t * force - d.gravity.template head<6>()).norm() > 1e-6 * d.gravity.norm()) {
    throw std::runtime_error("stand equilibrium: contact forces cannot balance the base");
  }
  eq.q = q;
  eq.tau = d.gravity.template tail<nj>() - jc.template rightCols<nj>().transpose() * force;
  for (int f = 0; f < nf; ++f) {
    eq.foot_position[f] = targets[f];
    eq.foot_force[f] = force.template segment<3>(3 * f);
  }
  return eq;
}

}  // namespace rmpwbc::sim

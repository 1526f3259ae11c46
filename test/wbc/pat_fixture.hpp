// Pat states and commands shared by the Pat-based WBC tests and benchmarks.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <random>

#include "firmware/control/pat_whole_body_controller.hpp"
#include "rmpwbc/robots/pat_model.hpp"

namespace rmpwbc::test {

using Pat = rmpwbc::robots::Pat;
inline constexpr int kPatLeftShankCapsule = 1;
inline constexpr int kPatRightShankCapsule = 3;

// The data sheet's standing posture, optionally perturbed (joint angles, base attitude, velocities).
inline Pat::ConfigVector patStandingConfiguration() {
  Pat::ConfigVector q = Pat::ConfigVector::Zero();
  q.head<3>() << 0.0, 0.0, 0.45;
  q.segment<4>(3) << 0.0, 0.0, 0.0, 1.0;
  q.tail<6>() << 0.16, -0.46, 1.2, -0.16, -0.46, 1.2;
  return q;
}

inline void perturbState(std::mt19937_64& rng, double angle_scale, double velocity_scale, Pat::ConfigVector& q,
                         Pat::TangentVector& v) {
  std::normal_distribution<double> n(0.0, 1.0);
  for (int j = 0; j < 6; ++j) q(7 + j) += angle_scale * n(rng);
  // One draw per statement: the operands of one expression are evaluated in an order the compiler chooses (GCC 12
  // right to left, clang 14 left to right), and the state must be the same for a seed whatever compiles it. Drawn
  // in GCC's former order, so the states (and the tests' cases) are those the suite was written against.
  const double yaw = 0.5 * angle_scale * n(rng);
  const double pitch = 0.5 * angle_scale * n(rng);
  const double roll = 0.5 * angle_scale * n(rng);
  Eigen::Quaterniond quat(Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()) *
                          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                          Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  q.segment<4>(3) = quat.coeffs();
  for (int i = 0; i < Pat::kNv; ++i) v(i) = velocity_scale * n(rng);
}

// Left foot in stance, right leg swinging towards the left leg (the leg-crossing case the paper is about).
template <int kPairs>
typename wbc::WholeBodyController<Pat, kPairs>::Command patSingleSupportCommand(
    const wbc::WholeBodyController<Pat, kPairs>& wbc, const Pat::Data& d, int num_pairs) {
  auto cmd = wbc.defaultCommand();
  cmd.in_contact = {true, false};
  cmd.reaction_force_mpc[0] << 0.0, 0.0, Pat::kTotalMass * Pat::kGravity;
  cmd.body_position.position = d.body_position[0] + Eigen::Vector3d(0.01, -0.01, 0.005);
  cmd.body_orientation.rotation = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  cmd.swing_foot[1].position = d.foot_position[1] + Eigen::Vector3d(0.03, 0.06, 0.04);
  cmd.swing_foot[1].velocity << 0.1, 0.3, 0.0;
  cmd.num_collision_pairs = num_pairs;
  for (int i = 0; i < num_pairs; ++i) cmd.collision_pairs[static_cast<std::size_t>(i)] = {kPatRightShankCapsule, kPatLeftShankCapsule};
  return cmd;
}

template <int kPairs>
typename wbc::WholeBodyController<Pat, kPairs>::Command patDoubleSupportCommand(
    const wbc::WholeBodyController<Pat, kPairs>& wbc, const Pat::Data& d, int num_pairs) {
  auto cmd = wbc.defaultCommand();
  cmd.in_contact = {true, true};
  for (auto& f : cmd.reaction_force_mpc) f << 0.0, 0.0, 0.5 * Pat::kTotalMass * Pat::kGravity;
  cmd.body_position.position = d.body_position[0] + Eigen::Vector3d(0.0, 0.01, -0.01);
  cmd.body_orientation.rotation = Eigen::AngleAxisd(-0.03, Eigen::Vector3d::UnitY()).toRotationMatrix();
  cmd.num_collision_pairs = num_pairs;
  for (int i = 0; i < num_pairs; ++i) cmd.collision_pairs[static_cast<std::size_t>(i)] = {kPatRightShankCapsule, kPatLeftShankCapsule};
  return cmd;
}

}  // namespace rmpwbc::test

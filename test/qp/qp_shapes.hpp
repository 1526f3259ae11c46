// Problems shaped like the project's two QPs, for the tests and the benchmark.
//
// WBIC (paper eq. qp_cost, after Kim et al.'s WBIC): variables [delta_fb (6); delta_f (3 per contact)], cost
// delta_fb^T Q1 delta_fb + delta_f^T Q2 delta_f, the six floating-base rows of the dynamics as equalities and, per
// point contact, a 4-face friction pyramid (mu 0.7) and normal-force bounds on f = f_mpc + delta_f.
//
// Convex MPC (Di Carlo et al.): single rigid body with Pat's mass and inertia, 13 states (roll-pitch-yaw, position,
// angular and linear velocity, gravity), Euler-discretised over a 20-step horizon of one 0.6 s gait period,
// condensed to the forces only: H = 2 (B^T L B + alpha I), g = 2 B^T L (A s0 - ref). Force variables of a foot in
// swing are eliminated (columns dropped), so the active variable count changes with the gait phase.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <random>

#include "firmware/qp/qp_types.hpp"

namespace rmpwbc::qp::test {

inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

constexpr double kPatMass = 5.4;
constexpr double kFriction = 0.7;
constexpr double kGravity = 9.81;

// Friction pyramid and normal bounds for the force block starting at column `col`, written as
// rows `row..row+5` of A f >= b where f = offset + (variables at col..col+2).
template <class Problem>
void addContactConstraints(Problem& p, int row, int col, const Eigen::Vector3d& offset, double f_min, double f_max) {
  const double mu = kFriction;
  const std::array<Eigen::Vector3d, 6> normals = {
      Eigen::Vector3d(-1, 0, mu), Eigen::Vector3d(1, 0, mu), Eigen::Vector3d(0, -1, mu),
      Eigen::Vector3d(0, 1, mu),  Eigen::Vector3d(0, 0, 1),  Eigen::Vector3d(0, 0, -1)};
  const std::array<double, 6> bounds = {0.0, 0.0, 0.0, 0.0, f_min, -f_max};
  for (int k = 0; k < 6; ++k) {
    p.A_in.row(row + k).setZero();
    p.A_in.row(row + k).segment(col, 3) = normals[static_cast<std::size_t>(k)].transpose();
    p.b_in(row + k) = bounds[static_cast<std::size_t>(k)] - normals[static_cast<std::size_t>(k)].dot(offset);
  }
}

// One WBIC instance for Pat with 1 or 2 point contacts; the random draw varies posture, the commanded
// acceleration and the MPC force reference (sometimes outside the friction cone, so that constraints bind).
template <class Problem>
void makeWbicProblem(int contacts, std::mt19937_64& rng, Problem& p) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int n = 6 + 3 * contacts;
  p.H.setZero();
  p.g.setZero();
  p.A_eq.setZero();
  p.b_eq.setZero();
  p.A_in.setZero();
  p.b_in.setZero();
  p.num_vars = n;
  p.num_eq = 6;
  p.num_ineq = 6 * contacts;
  // Cost weights as in the MIT WBIC: the floating-base relaxation costs more than deviating from the MPC force.
  for (int i = 0; i < 6; ++i) p.H(i, i) = 2.0 * 1.0;
  for (int i = 6; i < n; ++i) p.H(i, i) = 2.0 * 0.005;
  // Composite inertia of the floating base about the base origin.
  // One draw per statement (test/lint/check_random_draws.sh), here and below in GCC's former order for a
  // constructor's arguments: last first.
  const double com_z = normal(rng);
  const double com_y = normal(rng);
  const double com_x = normal(rng);
  const Eigen::Vector3d com(0.01 * com_x, 0.01 * com_y, -0.10 + 0.01 * com_z);
  Eigen::Matrix3d inertia = Eigen::Vector3d(0.06, 0.06, 0.02).asDiagonal();
  inertia += 0.005 * Eigen::Matrix3d::Identity() * unit(rng);
  Eigen::Matrix<double, 6, 6> M;  // rows/cols: angular, linear (spatial order)
  M.topLeftCorner<3, 3>() = inertia - kPatMass * skew(com) * skew(com);
  M.topRightCorner<3, 3>() = kPatMass * skew(com);
  M.bottomLeftCorner<3, 3>() = -kPatMass * skew(com);
  M.bottomRightCorner<3, 3>() = kPatMass * Eigen::Matrix3d::Identity();
  // Commanded floating-base acceleration and bias: gravity plus a random demand.
  Eigen::Matrix<double, 6, 1> acc;
  for (int i = 0; i < 6; ++i) acc(i) = (i < 3 ? 6.0 : 4.0) * normal(rng);
  Eigen::Matrix<double, 6, 1> bias = Eigen::Matrix<double, 6, 1>::Zero();
  bias.tail<3>() = Eigen::Vector3d(0, 0, kPatMass * kGravity);
  bias.head<3>() = skew(com) * Eigen::Vector3d(0, 0, kPatMass * kGravity);
  // Dynamics rows: M (acc + delta_fb) + bias = sum_i Jfb_i^T (f_mpc_i + delta_f_i).
  p.A_eq.block(0, 0, 6, 6) = M;
  Eigen::Matrix<double, 6, 1> rhs = -(M * acc + bias);
  for (int c = 0; c < contacts; ++c) {
    const double side = (c == 0) ? 1.0 : -1.0;
    const double foot_z = normal(rng);
    const double foot_y = normal(rng);
    const double foot_x = normal(rng);
    const Eigen::Vector3d foot(0.03 * foot_x, side * (0.12 + 0.02 * foot_y), -0.45 + 0.02 * foot_z);
    Eigen::Matrix<double, 6, 3> jt;  // force -> spatial wrench on the base
    jt.topRows<3>() = skew(foot);
    jt.bottomRows<3>() = Eigen::Matrix3d::Identity();
    p.A_eq.block(0, 6 + 3 * c, 6, 3) = -jt;
    const double fz = kPatMass * kGravity / contacts * (0.6 + 0.8 * unit(rng));
    const double f_mpc_y = normal(rng);
    const double f_mpc_x = normal(rng);
    const Eigen::Vector3d f_mpc(0.6 * fz * f_mpc_x, 0.6 * fz * f_mpc_y, fz);
    rhs += jt * f_mpc;
    addContactConstraints(p, 6 * c, 6 + 3 * c, f_mpc, 1.0, 120.0);
  }
  p.b_eq.head(6) = rhs;
}

// The condensed single-rigid-body MPC of Pat.
class MpcShape {
 public:
  static constexpr int kHorizon = 20;
  static constexpr int kStates = 13;
  static constexpr int kMaxVars = kHorizon * 6;
  static constexpr int kMaxIneq = kHorizon * 12;

  // stance[k][leg]: whether the leg is in contact at step k.
  using Schedule = std::array<std::array<bool, 2>, kHorizon>;

  static Schedule standing() {
    Schedule s{};
    for (auto& k : s) k = {true, true};
    return s;
  }
  // One gait period: left swing, double support, right swing, double support (offset by `phase` steps).
  static Schedule walking(int phase) {
    Schedule s{};
    for (int k = 0; k < kHorizon; ++k) {
      const int t = (k + phase) % kHorizon;
      s[static_cast<std::size_t>(k)] = {!(t < 8), !(t >= 10 && t < 18)};
    }
    return s;
  }

  MpcShape() {
    inertia_ = Eigen::Vector3d(0.06, 0.06, 0.025).asDiagonal();
    weights_.resize(kStates);
    weights_ << 5, 5, 1, 2, 2, 50, 0.1, 0.1, 0.3, 1, 1, 1, 0;
  }

  // Fills p for the state s0 (13) and schedule, tracking a standing reference at height 0.45 m.
  template <class Problem>
  void build(const Eigen::VectorXd& s0, const Schedule& schedule, Problem& p, double alpha = 1e-4) const {
    const double dt = 0.6 / kHorizon;
    // Continuous dynamics for yaw 0 (small roll/pitch), Euler discretisation.
    Eigen::MatrixXd Ad = Eigen::MatrixXd::Identity(kStates, kStates);
    Ad.block(0, 6, 3, 3) += dt * Eigen::Matrix3d::Identity();
    Ad.block(3, 9, 3, 3) += dt * Eigen::Matrix3d::Identity();
    Ad(11, 12) += dt;  // gravity state (= -g) drives v_z
    const Eigen::Matrix3d inertia_inv = inertia_.inverse();
    std::array<Eigen::Vector3d, 2> feet = {Eigen::Vector3d(0.0, 0.12, -0.45), Eigen::Vector3d(0.0, -0.12, -0.45)};
    // Columns of the condensed B for each active force variable.
    std::array<int, kHorizon * 2> first_col{};
    int n = 0;
    for (int k = 0; k < kHorizon; ++k) {
      for (int leg = 0; leg < 2; ++leg) {
        first_col[static_cast<std::size_t>(2 * k + leg)] = schedule[static_cast<std::size_t>(k)][static_cast<std::size_t>(leg)] ? n : -1;
        if (schedule[static_cast<std::size_t>(k)][static_cast<std::size_t>(leg)]) n += 3;
      }
    }
    Eigen::MatrixXd Bqp = Eigen::MatrixXd::Zero(kStates * kHorizon, n);
    Eigen::MatrixXd Aqp(kStates * kHorizon, kStates);
    Eigen::MatrixXd power = Ad;
    for (int k = 0; k < kHorizon; ++k) {
      Aqp.block(kStates * k, 0, kStates, kStates) = power;
      power = Ad * power;
    }
    for (int j = 0; j < kHorizon; ++j) {
      for (int leg = 0; leg < 2; ++leg) {
        const int col = first_col[static_cast<std::size_t>(2 * j + leg)];
        if (col < 0) continue;
        Eigen::MatrixXd Bj = Eigen::MatrixXd::Zero(kStates, 3);
        Bj.block(6, 0, 3, 3) = dt * inertia_inv * skew(feet[static_cast<std::size_t>(leg)]);
        Bj.block(9, 0, 3, 3) = dt / kPatMass * Eigen::Matrix3d::Identity();
        // Force at step j affects states j+1..H: A^(k-1-j) B_j for k > j.
        Eigen::MatrixXd block = Bj;
        for (int k = j; k < kHorizon; ++k) {
          Bqp.block(kStates * k, col, kStates, 3) = block;
          block = Ad * block;
        }
      }
    }
    Eigen::VectorXd ref = Eigen::VectorXd::Zero(kStates * kHorizon);
    for (int k = 0; k < kHorizon; ++k) {
      ref(kStates * k + 5) = 0.45;
      ref(kStates * k + 12) = -kGravity;
    }
    const Eigen::VectorXd L = weights_.replicate(kHorizon, 1);
    const Eigen::MatrixXd LB = L.asDiagonal() * Bqp;
    Eigen::MatrixXd H = 2.0 * (Bqp.transpose() * LB);
    H.diagonal().array() += 2.0 * alpha;
    p.H.setZero();
    p.g.setZero();
    p.A_in.setZero();
    p.b_in.setZero();
    p.H.topLeftCorner(n, n) = 0.5 * (H + H.transpose());
    p.g.head(n) = 2.0 * LB.transpose() * (Aqp * s0 - ref);
    p.num_vars = n;
    p.num_ineq = 0;
    for (int k = 0; k < kHorizon; ++k) {
      for (int leg = 0; leg < 2; ++leg) {
        const int col = first_col[static_cast<std::size_t>(2 * k + leg)];
        if (col < 0) continue;
        addContactConstraints(p, p.num_ineq, col, Eigen::Vector3d::Zero(), 0.0, 40.0);
        p.num_ineq += 6;
      }
    }
  }

  // A standing state perturbed by a push: body tilted and moving sideways.
  static Eigen::VectorXd pushedState(std::mt19937_64& rng, double push = 1.0) {
    std::normal_distribution<double> normal(0.0, 1.0);
    Eigen::VectorXd s = Eigen::VectorXd::Zero(kStates);
    // One draw per statement (test/lint/check_random_draws.sh), in GCC's former order for the arguments of
    // Eigen::Vector3d(x, y, z): z first.
    for (int i = 2; i >= 0; --i) s(i) = 0.1 * push * normal(rng);
    s(5) = 0.45 + 0.03 * push * normal(rng);
    for (int i = 8; i >= 6; --i) s(i) = 1.0 * push * normal(rng);
    const double velocity_z = normal(rng);
    const double velocity_y = normal(rng);
    const double velocity_x = normal(rng);
    s.segment(9, 3) = 0.8 * push * Eigen::Vector3d(velocity_x, velocity_y, 0.3 * velocity_z);
    s(12) = -kGravity;
    return s;
  }

 private:
  Eigen::Matrix3d inertia_;
  Eigen::VectorXd weights_;
};

}  // namespace rmpwbc::qp::test

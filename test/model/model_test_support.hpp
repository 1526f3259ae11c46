// Shared helpers for the model tests: the robots under test, their reference models, seeded random states.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <memory>
#include <random>
#include <string>

#include "codegen/reference/reference_model.hpp"
#include "rmpwbc/robots/mini_cheetah_model.hpp"
#include "rmpwbc/robots/pat_model.hpp"

namespace rmpwbc::test {

template <class Robot>
struct RobotUnderTest;
template <>
struct RobotUnderTest<robots::Pat> {
  static constexpr const char* kUrdf = RMPWBC_SOURCE_DIR "/codegen/robots/pat.urdf";
  static constexpr const char* kName = "Pat";
};
template <>
struct RobotUnderTest<robots::MiniCheetah> {
  static constexpr const char* kUrdf = RMPWBC_SOURCE_DIR "/codegen/robots/mini_cheetah.urdf";
  static constexpr const char* kName = "MiniCheetah";
};

using Robots = ::testing::Types<robots::Pat, robots::MiniCheetah>;

struct RobotNames {
  template <class T>
  static std::string GetName(int /*index*/) {
    return RobotUnderTest<T>::kName;
  }
};

// One reference model per robot, parsed once (start-up code: allocation is fine here).
template <class Robot>
const codegen::ReferenceModel& referenceModel() {
  static const codegen::ReferenceModel model = codegen::ReferenceModel::fromUrdf(RobotUnderTest<Robot>::kUrdf);
  return model;
}

constexpr std::uint64_t kModelSeed = 0x5eed2026u;
constexpr int kRandomStates = 1000;
// Generated versus reference: relative to the larger of 1 and the reference's largest entry.
constexpr double kExactTolerance = 1e-10;

template <class A, class B>
double relativeError(const A& a, const B& b) {
  const double scale = std::max(1.0, b.cwiseAbs().maxCoeff());
  return (a - b).cwiseAbs().maxCoeff() / scale;
}

template <class Robot>
struct RandomState {
  typename Robot::ConfigVector q;
  typename Robot::TangentVector v;
};

// Base anywhere near the origin with any orientation; joints over a full turn (beyond the limits on purpose:
// the algorithms must hold everywhere); velocities of a few rad/s, as in a fast swing.
template <class Robot>
RandomState<Robot> randomState(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  RandomState<Robot> s;
  for (int k = 0; k < 3; ++k) s.q[k] = u(rng);
  // One draw per statement (test/lint/check_random_draws.sh), in GCC's former order: last argument first.
  const double quat_3 = n(rng);
  const double quat_2 = n(rng);
  const double quat_1 = n(rng);
  const double quat_0 = n(rng);
  Eigen::Vector4d quat(quat_0, quat_1, quat_2, quat_3);
  quat.normalize();
  s.q.template segment<4>(3) = quat;
  for (int j = 0; j < Robot::kNumJoints; ++j) s.q[7 + j] = 3.14159 * u(rng);
  for (int k = 0; k < Robot::kNv; ++k) s.v[k] = (k < 6 ? 1.5 : 4.0) * n(rng);
  return s;
}

// Converts to the reference model's dynamic vectors.
template <class V>
Eigen::VectorXd dyn(const V& x) {
  return Eigen::VectorXd(x);
}

// The generated data of one state, everything computed.
template <class Robot>
std::unique_ptr<typename Robot::Data> evaluate(const typename Robot::ConfigVector& q,
                                               const typename Robot::TangentVector& v) {
  auto d = std::make_unique<typename Robot::Data>();
  Robot::updateKinematics(*d, q, v);
  Robot::computeMassMatrix(*d);
  Robot::computeBias(*d);
  Robot::computeGravity(*d);
  Robot::computeFootKinematics(*d);
  Robot::computeCenterOfMass(*d);
  return d;
}

inline std::string seedNote(std::uint64_t seed, int state) {
  return "seed " + std::to_string(seed) + ", state " + std::to_string(state);
}

}  // namespace rmpwbc::test

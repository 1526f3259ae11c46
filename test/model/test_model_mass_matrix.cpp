// The generated mass matrix: equals the reference CRBA, is symmetric positive definite, gives the kinetic energy
// of the body twists plus the reflected rotor inertia, and carries the robot's total mass.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "test/model/model_test_support.hpp"

namespace rmpwbc::test {
namespace {

template <class Robot>
class modelMassMatrix : public ::testing::Test {};
TYPED_TEST_SUITE(modelMassMatrix, Robots, RobotNames);

TYPED_TEST(modelMassMatrix, MatchesReference) {
  using Robot = TypeParam;
  const auto& ref = referenceModel<Robot>();
  std::mt19937_64 rng(kModelSeed + 10);
  for (int s = 0; s < kRandomStates; ++s) {
    const auto st = randomState<Robot>(rng);
    const auto d = evaluate<Robot>(st.q, st.v);
    ASSERT_LT(relativeError(d->mass_matrix, ref.massMatrix(dyn(st.q))), kExactTolerance) << seedNote(kModelSeed + 10, s);
  }
}

TYPED_TEST(modelMassMatrix, SymmetricPositiveDefinite) {
  using Robot = TypeParam;
  std::mt19937_64 rng(kModelSeed + 11);
  for (int s = 0; s < kRandomStates; ++s) {
    const auto st = randomState<Robot>(rng);
    const auto d = evaluate<Robot>(st.q, st.v);
    ASSERT_TRUE(d->mass_matrix == d->mass_matrix.transpose()) << seedNote(kModelSeed + 11, s);
    Eigen::SelfAdjointEigenSolver<typename Robot::MassMatrix> eig(d->mass_matrix);
    ASSERT_GT(eig.eigenvalues().minCoeff(), 0.0) << seedNote(kModelSeed + 11, s);
    Eigen::LLT<typename Robot::MassMatrix> llt(d->mass_matrix);
    ASSERT_EQ(llt.info(), Eigen::Success);
  }
}

// 0.5 v^T M v equals the sum of the bodies' kinetic energies from their twists plus 0.5 I_r g^2 qd^2 per joint.
TYPED_TEST(modelMassMatrix, KineticEnergyFromBodyTwists) {
  using Robot = TypeParam;
  const auto& ref = referenceModel<Robot>();
  std::mt19937_64 rng(kModelSeed + 12);
  for (int s = 0; s < kRandomStates; ++s) {
    const auto st = randomState<Robot>(rng);
    const auto d = evaluate<Robot>(st.q, st.v);
    // The generated body velocities, independently of the reference's recursion.
    double e = 0.0;
    for (int b = 0; b < Robot::kNumBodies; ++b) {
      const auto ub = static_cast<std::size_t>(b);
      const auto& desc = Robot::kDescription.bodies[ub];
      const Eigen::Matrix3d R = d->body_rotation[ub];
      const Eigen::Vector3d c(desc.com[0], desc.com[1], desc.com[2]);
      Eigen::Matrix3d Ic;
      for (int k = 0; k < 9; ++k) Ic(k / 3, k % 3) = desc.inertia[static_cast<std::size_t>(k)];
      const Eigen::Vector3d w = d->body_angular_velocity[ub];
      const Eigen::Vector3d vc = d->body_linear_velocity[ub] + w.cross(R * c);
      const Eigen::Vector3d wb = R.transpose() * w;
      e += 0.5 * desc.mass * vc.squaredNorm() + 0.5 * wb.dot(Ic * wb);
    }
    for (int j = 0; j < Robot::kNumJoints; ++j) {
      e += 0.5 * Robot::kReflectedRotorInertia[static_cast<std::size_t>(j)] * st.v[6 + j] * st.v[6 + j];
    }
    const double em = 0.5 * st.v.dot(d->mass_matrix * st.v);
    ASSERT_NEAR(em, e, 1e-10 * std::max(1.0, e)) << seedNote(kModelSeed + 12, s);
    ASSERT_NEAR(em, ref.kineticEnergy(dyn(st.q), dyn(st.v)), 1e-10 * std::max(1.0, e));
  }
}

TYPED_TEST(modelMassMatrix, CarriesTheTotalMass) {
  using Robot = TypeParam;
  std::mt19937_64 rng(kModelSeed + 13);
  const auto st = randomState<Robot>(rng);
  const auto d = evaluate<Robot>(st.q, st.v);
  EXPECT_LT(relativeError(d->mass_matrix.template topLeftCorner<3, 3>(),
                          (Robot::kTotalMass * Eigen::Matrix3d::Identity()).eval()),
            1e-14);
  EXPECT_NEAR(Robot::kTotalMass, referenceModel<Robot>().totalMass(), 1e-12);
}

TYPED_TEST(modelMassMatrix, ReflectedRotorInertiaOnTheDiagonal) {
  using Robot = TypeParam;
  for (int j = 0; j < Robot::kNumJoints; ++j) {
    const auto& b = Robot::kDescription.bodies[static_cast<std::size_t>(j + 1)];
    EXPECT_DOUBLE_EQ(Robot::kReflectedRotorInertia[static_cast<std::size_t>(j)],
                     b.gear_ratio * b.gear_ratio * b.rotor_inertia);
  }
}

}  // namespace
}  // namespace rmpwbc::test

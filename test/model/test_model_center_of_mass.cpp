// The generated centre of mass, its velocity and Jacobian: against the reference and finite differences.
#include <gtest/gtest.h>

#include "test/model/model_test_support.hpp"

namespace rmpwbc::test {
namespace {

template <class Robot>
class modelCenterOfMass : public ::testing::Test {};
TYPED_TEST_SUITE(modelCenterOfMass, Robots, RobotNames);

TYPED_TEST(modelCenterOfMass, MatchesReferenceAndFiniteDifferences) {
  using Robot = TypeParam;
  const auto& ref = referenceModel<Robot>();
  std::mt19937_64 rng(kModelSeed + 40);
  const double h = 1e-6;
  typename Robot::ConfigVector qp, qm;
  for (int s = 0; s < kRandomStates; ++s) {
    const auto st = randomState<Robot>(rng);
    const auto d = evaluate<Robot>(st.q, st.v);
    ASSERT_LT(relativeError(d->com_position, ref.centerOfMass(dyn(st.q))), kExactTolerance);
    ASSERT_LT(relativeError(d->com_jacobian, ref.centerOfMassJacobian(dyn(st.q))), kExactTolerance);
    ASSERT_LT(relativeError(d->com_velocity, (d->com_jacobian * st.v).eval()), kExactTolerance);
    Robot::integrate(st.q, st.v, h, qp);
    Robot::integrate(st.q, st.v, -h, qm);
    const Eigen::Vector3d fd = (evaluate<Robot>(qp, st.v)->com_position - evaluate<Robot>(qm, st.v)->com_position) / (2 * h);
    ASSERT_LT(relativeError(d->com_velocity, fd), 1e-6) << seedNote(kModelSeed + 40, s);
  }
}

// The momentum of the whole robot is m * com_velocity: the first three rows of M v.
TYPED_TEST(modelCenterOfMass, LinearMomentumFromMassMatrix) {
  using Robot = TypeParam;
  std::mt19937_64 rng(kModelSeed + 41);
  for (int s = 0; s < kRandomStates; ++s) {
    const auto st = randomState<Robot>(rng);
    const auto d = evaluate<Robot>(st.q, st.v);
    const Eigen::Vector3d p_base = (d->mass_matrix * st.v).template head<3>();  // base coordinates
    const Eigen::Vector3d p_world = d->body_rotation[0] * p_base;
    ASSERT_LT(relativeError(p_world, (Robot::kTotalMass * d->com_velocity).eval()), 1e-10);
  }
}

}  // namespace
}  // namespace rmpwbc::test

// The generated gravity vector: equals the reference, and is the gradient of the potential energy
// m g z_com along every tangent direction (central differences with integrate()).
#include <gtest/gtest.h>

#include "test/model/model_test_support.hpp"

namespace rmpwbc::test {
namespace {

template <class Robot>
class modelGravity : public ::testing::Test {};
TYPED_TEST_SUITE(modelGravity, Robots, RobotNames);

TYPED_TEST(modelGravity, MatchesReference) {
  using Robot = TypeParam;
  const auto& ref = referenceModel<Robot>();
  std::mt19937_64 rng(kModelSeed + 30);
  for (int s = 0; s < kRandomStates; ++s) {
    const auto st = randomState<Robot>(rng);
    const auto d = evaluate<Robot>(st.q, st.v);
    ASSERT_LT(relativeError(d->gravity, ref.gravity(dyn(st.q))), kExactTolerance) << seedNote(kModelSeed + 30, s);
  }
}

TYPED_TEST(modelGravity, IsTheGradientOfPotentialEnergy) {
  using Robot = TypeParam;
  std::mt19937_64 rng(kModelSeed + 31);
  const double h = 1e-6;
  typename Robot::ConfigVector qp, qm;
  auto potential = [](const typename Robot::ConfigVector& q) {
    const typename Robot::TangentVector zero = Robot::TangentVector::Zero();
    const auto d = evaluate<Robot>(q, zero);
    return Robot::kTotalMass * Robot::kGravity * d->com_position.z();
  };
  for (int s = 0; s < kRandomStates; ++s) {
    const auto st = randomState<Robot>(rng);
    const auto d = evaluate<Robot>(st.q, st.v);
    typename Robot::TangentVector g_fd;
    for (int k = 0; k < Robot::kNv; ++k) {
      const typename Robot::TangentVector e = Robot::TangentVector::Unit(k);
      Robot::integrate(st.q, e, h, qp);
      Robot::integrate(st.q, e, -h, qm);
      g_fd[k] = (potential(qp) - potential(qm)) / (2 * h);
    }
    ASSERT_LT(relativeError(d->gravity, g_fd), 1e-7) << seedNote(kModelSeed + 31, s);
  }
}

TYPED_TEST(modelGravity, IndependentOfVelocity) {
  using Robot = TypeParam;
  std::mt19937_64 rng(kModelSeed + 32);
  const auto st = randomState<Robot>(rng);
  const auto d1 = evaluate<Robot>(st.q, st.v);
  const auto d2 = evaluate<Robot>(st.q, Robot::TangentVector::Zero());
  EXPECT_TRUE(d1->gravity == d2->gravity);
}

}  // namespace
}  // namespace rmpwbc::test

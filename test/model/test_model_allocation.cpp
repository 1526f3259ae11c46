// The generated model functions run on the control tick: they must not touch the heap.
#include <gtest/gtest.h>

#include "test/model/model_test_support.hpp"
#include "test/support/allocation_counter.hpp"

namespace rmpwbc::test {
namespace {

template <class Robot>
class modelAllocation : public ::testing::Test {};
TYPED_TEST_SUITE(modelAllocation, Robots, RobotNames);

TYPED_TEST(modelAllocation, GeneratedFunctionsAllocateNothing) {
  if (!allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable (sanitizer build)";
  using Robot = TypeParam;
  std::mt19937_64 rng(kModelSeed + 50);
  auto d = std::make_unique<typename Robot::Data>();
  auto J = std::make_unique<typename Robot::PointJacobian>();
  auto Jb = std::make_unique<typename Robot::BodyJacobian>();
  Eigen::Vector3d a;
  Eigen::Matrix<double, 6, 1> ab;
  typename Robot::ConfigVector q2;
  typename Robot::TangentVector w;
  const auto st = randomState<Robot>(rng);
  std::size_t allocations = 0;
  {
    Eigen::internal::set_is_malloc_allowed(false);
    AllocationScope scope;
    for (int rep = 0; rep < 10; ++rep) {
      Robot::updateKinematics(*d, st.q, st.v);
      Robot::computeMassMatrix(*d);
      Robot::computeBias(*d);
      Robot::computeGravity(*d);
      Robot::computeFootKinematics(*d);
      Robot::computeCenterOfMass(*d);
      for (int b = 0; b < Robot::kNumBodies; ++b) {
        Robot::pointJacobian(*d, b, d->body_position[static_cast<std::size_t>(b)], *J);
        Robot::pointJdotQdot(*d, b, d->body_position[static_cast<std::size_t>(b)], a);
        Robot::bodyJacobian(*d, b, *Jb);
        Robot::bodyJdotQdot(*d, b, ab);
      }
      Robot::integrate(st.q, st.v, 0.002, q2);
      Robot::difference(st.q, q2, w);
    }
    allocations = scope.allocations();
    Eigen::internal::set_is_malloc_allowed(true);
  }
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace rmpwbc::test

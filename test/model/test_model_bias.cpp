// The generated bias (Coriolis and centrifugal terms): equals the reference RNEA, and with the reference's
// Coriolis matrix C (C v = bias) satisfies the skew-symmetry of Mdot - 2C, Mdot by central differences of the
// generated mass matrix along q(t) = q (+) t v.
#include <gtest/gtest.h>

#include "test/model/model_test_support.hpp"

namespace rmpwbc::test {
namespace {

template <class Robot>
class modelBias : public ::testing::Test {};
TYPED_TEST_SUITE(modelBias, Robots, RobotNames);

TYPED_TEST(modelBias, MatchesReference) {
  using Robot = TypeParam;
  const auto& ref = referenceModel<Robot>();
  std::mt19937_64 rng(kModelSeed + 20);
  for (int s = 0; s < kRandomStates; ++s) {
    const auto st = randomState<Robot>(rng);
    const auto d = evaluate<Robot>(st.q, st.v);
    ASSERT_LT(relativeError(d->bias, ref.bias(dyn(st.q), dyn(st.v))), kExactTolerance) << seedNote(kModelSeed + 20, s);
  }
}

TYPED_TEST(modelBias, QuadraticInVelocity) {
  using Robot = TypeParam;
  std::mt19937_64 rng(kModelSeed + 21);
  for (int s = 0; s < kRandomStates; ++s) {
    const auto st = randomState<Robot>(rng);
    const auto d1 = evaluate<Robot>(st.q, st.v);
    const typename Robot::TangentVector v2 = 2.0 * st.v;
    const auto d2 = evaluate<Robot>(st.q, v2);
    ASSERT_LT(relativeError(d2->bias, (4.0 * d1->bias).eval()), 1e-12);
  }
}

TYPED_TEST(modelBias, MdotMinusTwoCIsSkewSymmetric) {
  using Robot = TypeParam;
  const auto& ref = referenceModel<Robot>();
  std::mt19937_64 rng(kModelSeed + 22);
  const double h = 1e-6;
  typename Robot::ConfigVector qp, qm;
  for (int s = 0; s < kRandomStates; ++s) {
    const auto st = randomState<Robot>(rng);
    const auto d = evaluate<Robot>(st.q, st.v);
    Robot::integrate(st.q, st.v, h, qp);
    Robot::integrate(st.q, st.v, -h, qm);
    const typename Robot::MassMatrix Mdot =
        (evaluate<Robot>(qp, st.v)->mass_matrix - evaluate<Robot>(qm, st.v)->mass_matrix) / (2 * h);
    const Eigen::MatrixXd C = ref.coriolisMatrix(dyn(st.q), dyn(st.v));
    ASSERT_LT(relativeError(C * dyn(st.v), dyn(d->bias)), 1e-10) << seedNote(kModelSeed + 22, s);
    const Eigen::MatrixXd N = Mdot - 2.0 * C;
    ASSERT_LT(relativeError(N + N.transpose(), Eigen::MatrixXd::Zero(N.rows(), N.cols())), 1e-6)
        << seedNote(kModelSeed + 22, s);
    // The power balance that the skew symmetry implies: v^T Mdot v = 2 v^T bias.
    ASSERT_NEAR(st.v.dot(Mdot * st.v), 2.0 * st.v.dot(d->bias), 1e-6 * std::max(1.0, std::abs(st.v.dot(d->bias))));
  }
}

}  // namespace
}  // namespace rmpwbc::test

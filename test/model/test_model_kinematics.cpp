// Forward kinematics, Jacobians and Jdot*qdot of the generated models: against the reference implementation and
// against finite differences of the generated forward kinematics along the configuration manifold.
#include <gtest/gtest.h>

#include "test/model/model_test_support.hpp"

namespace rmpwbc::test {
namespace {

template <class Robot>
class modelKinematics : public ::testing::Test {};
TYPED_TEST_SUITE(modelKinematics, Robots, RobotNames);

TYPED_TEST(modelKinematics, BodiesAndFramesMatchReference) {
  using Robot = TypeParam;
  const auto& ref = referenceModel<Robot>();
  std::mt19937_64 rng(kModelSeed);
  for (int s = 0; s < kRandomStates; ++s) {
    const auto st = randomState<Robot>(rng);
    const auto d = evaluate<Robot>(st.q, st.v);
    const Eigen::VectorXd q = dyn(st.q), v = dyn(st.v);
    for (int b = 0; b < Robot::kNumBodies; ++b) {
      const auto ub = static_cast<std::size_t>(b);
      const Eigen::Isometry3d T = ref.bodyPose(q, b);
      ASSERT_LT(relativeError(d->body_rotation[ub], T.linear()), kExactTolerance) << seedNote(kModelSeed, s);
      ASSERT_LT(relativeError(d->body_position[ub], T.translation()), kExactTolerance) << seedNote(kModelSeed, s);
      const codegen::ReferenceModel::Vector6 tw = ref.bodyVelocity(q, v, b);
      ASSERT_LT(relativeError(d->body_angular_velocity[ub], tw.head<3>()), kExactTolerance) << seedNote(kModelSeed, s);
      ASSERT_LT(relativeError(d->body_linear_velocity[ub], tw.tail<3>()), kExactTolerance) << seedNote(kModelSeed, s);
    }
    for (int f = 0; f < Robot::kNumFrames; ++f) {
      ASSERT_LT(relativeError(d->frame_position[static_cast<std::size_t>(f)], ref.framePosition(q, f)), kExactTolerance)
          << seedNote(kModelSeed, s) << ", frame " << f;
    }
  }
}

TYPED_TEST(modelKinematics, JacobiansMatchReference) {
  using Robot = TypeParam;
  const auto& ref = referenceModel<Robot>();
  std::mt19937_64 rng(kModelSeed + 1);
  typename Robot::PointJacobian J;
  typename Robot::BodyJacobian Jb;
  Eigen::Vector3d a;
  Eigen::Matrix<double, 6, 1> ab;
  for (int s = 0; s < kRandomStates; ++s) {
    const auto st = randomState<Robot>(rng);
    const auto d = evaluate<Robot>(st.q, st.v);
    const Eigen::VectorXd q = dyn(st.q), v = dyn(st.v);
    for (int k = 0; k < Robot::kNumFeet; ++k) {
      const auto& frame = ref.tree().frames[static_cast<std::size_t>(Robot::kFootFrames[static_cast<std::size_t>(k)])];
      const auto uk = static_cast<std::size_t>(k);
      ASSERT_LT(relativeError(d->foot_jacobian[uk], ref.pointJacobian(q, frame.body, frame.position)), kExactTolerance)
          << seedNote(kModelSeed + 1, s);
      ASSERT_LT(relativeError(d->foot_jdot_qdot[uk], ref.pointJdotQdot(q, v, frame.body, frame.position)),
                kExactTolerance)
          << seedNote(kModelSeed + 1, s);
    }
    // Capsule end points and any body: the run-time-body functions.
    for (int f = 0; f < Robot::kNumFrames; ++f) {
      const auto& frame = ref.tree().frames[static_cast<std::size_t>(f)];
      Robot::pointJacobian(*d, frame.body, d->frame_position[static_cast<std::size_t>(f)], J);
      ASSERT_LT(relativeError(J, ref.pointJacobian(q, frame.body, frame.position)), kExactTolerance);
      Robot::pointJdotQdot(*d, frame.body, d->frame_position[static_cast<std::size_t>(f)], a);
      ASSERT_LT(relativeError(a, ref.pointJdotQdot(q, v, frame.body, frame.position)), kExactTolerance);
    }
    for (int b = 0; b < Robot::kNumBodies; ++b) {
      Robot::bodyJacobian(*d, b, Jb);
      ASSERT_LT(relativeError(Jb, ref.bodyJacobian(q, b)), kExactTolerance) << seedNote(kModelSeed + 1, s);
      Robot::bodyJdotQdot(*d, b, ab);
      ASSERT_LT(relativeError(ab, ref.bodyJdotQdot(q, v, b)), kExactTolerance) << seedNote(kModelSeed + 1, s);
    }
  }
}

// J v is the derivative of the position along q(t) = q (+) t v; Jdot v is the derivative of J(q(t)) v
// (v is constant along that curve, so vdot = 0).
TYPED_TEST(modelKinematics, JacobiansMatchFiniteDifferences) {
  using Robot = TypeParam;
  std::mt19937_64 rng(kModelSeed + 2);
  const double h = 1e-6;
  typename Robot::ConfigVector qp, qm;
  typename Robot::PointJacobian J;
  typename Robot::BodyJacobian Jb;
  Eigen::Matrix<double, 6, 1> ab;
  for (int s = 0; s < kRandomStates; ++s) {
    const auto st = randomState<Robot>(rng);
    const auto d = evaluate<Robot>(st.q, st.v);
    Robot::integrate(st.q, st.v, h, qp);
    Robot::integrate(st.q, st.v, -h, qm);
    const auto dp = evaluate<Robot>(qp, st.v);
    const auto dm = evaluate<Robot>(qm, st.v);
    for (int k = 0; k < Robot::kNumFeet; ++k) {
      const auto uk = static_cast<std::size_t>(k);
      const Eigen::Vector3d vel_fd = (dp->foot_position[uk] - dm->foot_position[uk]) / (2 * h);
      ASSERT_LT(relativeError(d->foot_jacobian[uk] * st.v, vel_fd), 1e-6) << seedNote(kModelSeed + 2, s);
      const Eigen::Vector3d acc_fd = (dp->foot_jacobian[uk] * st.v - dm->foot_jacobian[uk] * st.v) / (2 * h);
      ASSERT_LT(relativeError(d->foot_jdot_qdot[uk], acc_fd), 1e-5) << seedNote(kModelSeed + 2, s);
    }
    for (int f = 0; f < Robot::kNumFrames; ++f) {
      const auto uf = static_cast<std::size_t>(f);
      const int body = referenceModel<Robot>().tree().frames[uf].body;
      Robot::pointJacobian(*d, body, d->frame_position[uf], J);
      ASSERT_LT(relativeError(J * st.v, (dp->frame_position[uf] - dm->frame_position[uf]) / (2 * h)), 1e-6);
    }
    for (int b = 0; b < Robot::kNumBodies; ++b) {
      const auto ub = static_cast<std::size_t>(b);
      Robot::bodyJacobian(*d, b, Jb);
      const Eigen::Vector3d lin_fd = (dp->body_position[ub] - dm->body_position[ub]) / (2 * h);
      // Angular velocity from the rotation: [w]x = Rdot R^T.
      const Eigen::Matrix3d W = (dp->body_rotation[ub] - dm->body_rotation[ub]) / (2 * h) * d->body_rotation[ub].transpose();
      const Eigen::Vector3d ang_fd(W(2, 1), W(0, 2), W(1, 0));
      const Eigen::Matrix<double, 6, 1> tw = Jb * st.v;
      ASSERT_LT(relativeError(tw.template head<3>(), ang_fd), 1e-6) << seedNote(kModelSeed + 2, s);
      ASSERT_LT(relativeError(tw.template tail<3>(), lin_fd), 1e-6) << seedNote(kModelSeed + 2, s);
      typename Robot::BodyJacobian Jp, Jm;
      Robot::bodyJacobian(*dp, b, Jp);
      Robot::bodyJacobian(*dm, b, Jm);
      Robot::bodyJdotQdot(*d, b, ab);
      ASSERT_LT(relativeError(ab, ((Jp - Jm) * st.v / (2 * h)).eval()), 1e-5) << seedNote(kModelSeed + 2, s);
    }
  }
}

TYPED_TEST(modelKinematics, IntegrateAndDifferenceAreInverse) {
  using Robot = TypeParam;
  std::mt19937_64 rng(kModelSeed + 3);
  typename Robot::ConfigVector q1, q2;
  typename Robot::TangentVector w;
  for (int s = 0; s < kRandomStates; ++s) {
    const auto st = randomState<Robot>(rng);
    const double dt = 0.3;
    Robot::integrate(st.q, st.v, dt, q1);
    ASSERT_NEAR(q1.template segment<4>(3).norm(), 1.0, 1e-14);
    Robot::difference(st.q, q1, w);
    // |omega dt| may exceed pi for fast spins; the logarithm then returns the equivalent shorter rotation.
    if ((dt * st.v.template segment<3>(3)).norm() < 3.0) {
      ASSERT_LT(relativeError(w, (dt * st.v).eval()), 1e-10) << seedNote(kModelSeed + 3, s);
    }
    Robot::integrate(st.q, w, 1.0, q2);
    ASSERT_LT(relativeError(q2.template head<3>(), q1.template head<3>()), 1e-10);
    const Eigen::Quaterniond a(q1[6], q1[3], q1[4], q1[5]), b(q2[6], q2[3], q2[4], q2[5]);
    ASSERT_NEAR(std::abs(a.dot(b)), 1.0, 1e-12);
    ASSERT_LT(relativeError(q2.template tail<Robot::kNumJoints>(), q1.template tail<Robot::kNumJoints>()), 1e-12);
  }
}

TYPED_TEST(modelKinematics, OutOfRangeBodyGivesZero) {
  using Robot = TypeParam;
  std::mt19937_64 rng(kModelSeed + 4);
  const auto st = randomState<Robot>(rng);
  const auto d = evaluate<Robot>(st.q, st.v);
  typename Robot::PointJacobian J;
  J.setOnes();
  Robot::pointJacobian(*d, Robot::kNumBodies, Eigen::Vector3d::Zero(), J);
  EXPECT_TRUE(J.isZero(0.0));
  typename Robot::BodyJacobian Jb;
  Jb.setOnes();
  Robot::bodyJacobian(*d, -1, Jb);
  EXPECT_TRUE(Jb.isZero(0.0));
}

}  // namespace
}  // namespace rmpwbc::test

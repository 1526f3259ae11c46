// The whole-body controller on Pat, double and single support, at seeded random states near standing.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>
#include <string>

#include "test/support/allocation_counter.hpp"
#include "test/wbc/pat_fixture.hpp"

namespace {

using namespace rmpwbc;
using test::Pat;
constexpr int kPairs = control::kPatCollisionPairs;  // the locomotion controller's
using Wbc = control::PatWholeBodyController;

struct State {
  Pat::ConfigVector q;
  Pat::TangentVector v;
  Pat::Data d;
};

State randomState(std::mt19937_64& rng, double right_abduction = -0.16) {
  State s;
  s.q = test::patStandingConfiguration();
  s.q(10) = right_abduction;
  s.v.setZero();
  test::perturbState(rng, 0.05, 0.3, s.q, s.v);
  Wbc::computeModel(s.d, s.q, s.v);
  return s;
}

Wbc::Command command(const Wbc& w, const State& s, bool single, int pairs) {
  return single ? test::patSingleSupportCommand<kPairs>(w, s.d, pairs)
                : test::patDoubleSupportCommand<kPairs>(w, s.d, pairs);
}

class PatWbc : public ::testing::TestWithParam<bool> {};  // param: single support

TEST_P(PatWbc, ContactConstraintAndHierarchyAreRealisedExactly) {
  const bool single = GetParam();
  const std::uint64_t seed = single ? 61 : 62;
  std::mt19937_64 rng(seed);
  Wbc w;
  for (int trial = 0; trial < 50; ++trial) {
    const State s = randomState(rng, single ? 0.6 : -0.16);
    const Wbc::Command cmd = command(w, s, single, 1);
    Wbc::Output out;
    w.update(s.d, cmd, out);
    SCOPED_TRACE(::testing::Message() << "seed " << seed << " trial " << trial);
    ASSERT_EQ(out.status.result, Wbc::Result::kOk);
    ASSERT_EQ(out.status.num_contacts, single ? 1 : 2);
    ASSERT_EQ(out.status.contact_rank, single ? 3 : 6);
    // Jc qdd_cmd + Jcdot qdot = 0.
    const Eigen::VectorXd contact = w.contactJacobian() * out.qdd_cmd + w.contactJdotQdot();
    ASSERT_LT(contact.norm(), 1e-8 * (1.0 + out.qdd_cmd.norm()));
    // Body orientation and body position accelerations are realised.
    for (int level = 0; level < 2; ++level) {
      const auto& t = w.taskState(level);
      ASSERT_EQ(out.status.task_rank[static_cast<std::size_t>(level)], 3);
      ASSERT_LT((t.J * out.qdd_cmd + t.jdot_qdot - t.xdd_cmd).norm(), 1e-7 * (1.0 + t.xdd_cmd.norm()));
    }
    if (single) {
      ASSERT_GT(out.status.rmp_rank, 0);
    } else {
      ASSERT_EQ(out.status.rmp_rank, 0);  // 12 constraints on 12 DoF: nothing left for the RMPs
    }
  }
}

TEST_P(PatWbc, HigherPriorityTasksAreUnaffectedByTheRmps) {
  const bool single = GetParam();
  const std::uint64_t seed = single ? 63 : 64;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Wbc w;
  const State s = randomState(rng, single ? 0.65 : -0.16);
  Wbc::Command cmd = command(w, s, single, 1);
  Wbc::Output base;
  w.update(s.d, cmd, base);
  const Pat::TangentVector qdd_k = w.hierarchyAcceleration();
  double max_change = 0.0;
  for (int k = 0; k < 20; ++k) {
    // Arbitrary swing references, collision RMP parameters and pair counts.
    Wbc::Command c2 = cmd;
    // One draw per statement (test/lint/check_random_draws.sh), in GCC's former order for the arguments of
    // Eigen::Vector3d(x, y, z): z first.
    for (int i = 2; i >= 0; --i) c2.swing_foot[1].position[i] += 0.1 * n(rng);
    for (int i = 2; i >= 0; --i) c2.swing_foot[1].acceleration[i] = 20.0 * n(rng);
    c2.num_collision_pairs = k % (kPairs + 1);
    // right shank / right thigh against left shank / left thigh
    c2.collision_pairs = {{{3, 1}, {3, 0}, {2, 1}, {2, 0}}};
    wbc::WbcConfig cfg;
    cfg.collision.kp = 10.0 + 100.0 * std::abs(n(rng));
    cfg.collision.mu = 0.01 + std::abs(n(rng));
    cfg.swing_attractor_metric_scale = 0.1 + std::abs(n(rng));
    Wbc w2(cfg);
    Wbc::Output out;
    w2.update(s.d, c2, out);
    ASSERT_EQ(out.status.result, Wbc::Result::kOk);
    ASSERT_LT((w2.hierarchyAcceleration() - qdd_k).norm(), 1e-12 * (1.0 + qdd_k.norm()));
    ASSERT_LT((w2.contactJacobian() * out.qdd_cmd + w2.contactJdotQdot()).norm(), 1e-8 * (1.0 + out.qdd_cmd.norm()));
    for (int level = 0; level < 2; ++level) {
      const auto& t = w2.taskState(level);
      ASSERT_LT((t.J * (out.qdd_cmd - base.qdd_cmd)).norm(), 1e-8 * (1.0 + out.qdd_cmd.norm())) << "seed " << seed;
    }
    max_change = std::max(max_change, (out.qdd_cmd - base.qdd_cmd).norm());
  }
  if (single) {
    EXPECT_GT(max_change, 1.0);  // the RMPs did change the command (the test is not vacuous)
  } else {
    EXPECT_LT(max_change, 1e-8);
  }
}


TEST(PatWbcSingleSupport, LoneSwingAttractorIsRealisedWhenFeasible) {
  std::mt19937_64 rng(65);
  Wbc w;
  const State s = randomState(rng);
  const Wbc::Command cmd = test::patSingleSupportCommand<kPairs>(w, s.d, 0);
  Wbc::Output out;
  w.update(s.d, cmd, out);
  ASSERT_EQ(out.status.rmp_rank, 3);
  const auto& g = w.config().swing_foot;
  const Eigen::Vector3d xd = s.d.foot_jacobian[1] * s.v;
  const Eigen::Vector3d a = cmd.swing_foot[1].acceleration +
                            g.kp.cwiseProduct(cmd.swing_foot[1].position - s.d.foot_position[1]) +
                            g.kd.cwiseProduct(cmd.swing_foot[1].velocity - xd);
  const Eigen::Vector3d realised = s.d.foot_jacobian[1] * out.qdd_cmd + s.d.foot_jdot_qdot[1];
  EXPECT_LT((realised - a).norm(), 1e-6 * a.norm());
}

TEST(PatWbcSingleSupport, CollisionRmpPushesTheShanksApart) {
  std::mt19937_64 rng(66);
  Wbc w;
  State s = randomState(rng, 0.68);
  s.v.setZero();
  s.v(9) = 1.0;  // right abduction (v index 6 + 3) swinging inwards: the shanks approach
  Wbc::computeModel(s.d, s.q, s.v);
  Wbc::Command cmd = test::patSingleSupportCommand<kPairs>(w, s.d, 1);
  cmd.swing_foot[1].position = s.d.foot_position[0];  // an attractor that pulls straight into the stance leg
  Wbc::Output with;
  w.update(s.d, cmd, with);
  ASSERT_EQ(with.status.active_collision_pairs, 1);
  const auto& e = w.collisionSet().entry(0);
  ASSERT_LT(e.task.x, w.config().collision.r);
  ASSERT_LT(e.task.xd, 0.0);
  const double xdd_with = e.task.J * with.qdd_cmd + e.task.jdot_qdot;
  const Eigen::Matrix<double, 1, Pat::kNv> J = e.task.J;
  const double h = e.task.jdot_qdot;
  cmd.num_collision_pairs = 0;
  Wbc::Output without;
  w.update(s.d, cmd, without);
  const double xdd_without = J * without.qdd_cmd + h;
  EXPECT_GT(xdd_with, xdd_without + 1.0) << xdd_with << " vs " << xdd_without;
}

TEST(PatWbcSingleSupport, DistanceJacobianMatchesFiniteDifferences) {
  const std::uint64_t seed = 67;
  std::mt19937_64 rng(seed);
  Wbc w;
  for (int trial = 0; trial < 20; ++trial) {
    State s = randomState(rng, 0.7);
    s.v *= 3.0;
    Wbc::computeModel(s.d, s.q, s.v);
    const Wbc::Command cmd = test::patSingleSupportCommand<kPairs>(w, s.d, 1);
    Wbc::Output out;
    w.update(s.d, cmd, out);
    const auto& e = w.collisionSet().entry(0);
    ASSERT_LT(e.task.x, w.config().collision.r);
    auto distance = [&](double t) {
      Pat::ConfigVector qt;
      Pat::integrate(s.q, s.v, t, qt);
      Pat::Data dt;
      Pat::updateKinematics(dt, qt, s.v);
      auto world = [&](int c) {
        const auto& cap = Pat::kDescription.capsules[static_cast<std::size_t>(c)];
        const auto b = static_cast<std::size_t>(cap.body);
        return geometry::Capsule{dt.body_position[b] + dt.body_rotation[b] * Eigen::Vector3d(cap.p0[0], cap.p0[1], cap.p0[2]),
                                 dt.body_position[b] + dt.body_rotation[b] * Eigen::Vector3d(cap.p1[0], cap.p1[1], cap.p1[2]),
                                 cap.radius};
      };
      return geometry::capsuleDistance(world(test::kPatRightShankCapsule), world(test::kPatLeftShankCapsule)).distance;
    };
    const double hstep = 1e-6;
    const double xd_fd = (distance(hstep) - distance(-hstep)) / (2.0 * hstep);
    ASSERT_NEAR(e.task.xd, xd_fd, 1e-6 * (1.0 + std::abs(xd_fd))) << "seed " << seed << " trial " << trial;
    ASSERT_NEAR((e.task.J * s.v)(0), xd_fd, 1e-6 * (1.0 + std::abs(xd_fd)));
  }
}

TEST_P(PatWbc, WbicSatisfiesDynamicsFrictionAndForwardDynamics) {
  const bool single = GetParam();
  const std::uint64_t seed = single ? 68 : 69;
  std::mt19937_64 rng(seed);
  Wbc w;
  for (int trial = 0; trial < 50; ++trial) {
    const State s = randomState(rng, single ? 0.6 : -0.16);
    const Wbc::Command cmd = command(w, s, single, 1);
    Wbc::Output out;
    w.update(s.d, cmd, out);
    SCOPED_TRACE(::testing::Message() << "seed " << seed << " trial " << trial);
    ASSERT_EQ(out.status.wbic, wbc::WbicStatus::kOk);
    const Pat::MassMatrix& A = s.d.mass_matrix;
    const Pat::TangentVector h = s.d.bias + s.d.gravity;
    Pat::TangentVector jc_f = Pat::TangentVector::Zero();
    for (int f = 0; f < 2; ++f) {
      if (!cmd.in_contact[static_cast<std::size_t>(f)]) {
        ASSERT_EQ(out.reaction_force[static_cast<std::size_t>(f)].norm(), 0.0);
        continue;
      }
      const Eigen::Vector3d fr = out.reaction_force[static_cast<std::size_t>(f)];
      jc_f += s.d.foot_jacobian[static_cast<std::size_t>(f)].transpose() * fr;
      const auto mu = w.config().friction_coefficient;
      ASSERT_GE(fr.z(), cmd.normal_force_min[static_cast<std::size_t>(f)] - 1e-7);
      ASSERT_LE(fr.z(), cmd.normal_force_max[static_cast<std::size_t>(f)] + 1e-7);
      ASSERT_LE(std::abs(fr.x()), mu * fr.z() + 1e-7);
      ASSERT_LE(std::abs(fr.y()), mu * fr.z() + 1e-7);
    }
    // Floating-base equations of motion.
    ASSERT_LT((A * out.qdd + h - jc_f).head<6>().norm(), 1e-8 * (1.0 + h.norm()));
    // Forward dynamics: A qdd = S^T tau + Jc^T f - b - g reproduces the commanded (relaxed) acceleration, whose
    // joint part is exactly the RMP/hierarchy command.
    Pat::TangentVector rhs = jc_f - h;
    rhs.tail<6>() += out.tau;
    const Pat::TangentVector qdd_fd = A.llt().solve(rhs);
    ASSERT_LT((qdd_fd - out.qdd).norm(), 1e-8 * (1.0 + out.qdd.norm()));
    ASSERT_LT((out.qdd - out.qdd_cmd).tail<6>().norm(), 1e-15);
  }
}

TEST_P(PatWbc, KinematicLevelKeepsContactsAndRealisesTheBodyTasks) {
  const bool single = GetParam();
  std::mt19937_64 rng(single ? 70 : 71);
  Wbc w;
  const State s = randomState(rng, single ? 0.6 : -0.16);
  Wbc::Command cmd = command(w, s, single, 1);
  cmd.body_orientation.angular_velocity << 0.1, -0.2, 0.05;
  cmd.body_position.velocity << 0.2, 0.0, -0.1;
  Wbc::Output out;
  w.update(s.d, cmd, out);
  const Pat::TangentVector& dq = w.kinematicDeltaQ();
  const Pat::TangentVector& qd = w.kinematicQdot();
  EXPECT_LT((w.contactJacobian() * dq).norm(), 1e-10);
  EXPECT_LT((w.contactJacobian() * qd).norm(), 1e-10);
  for (int level = 0; level < 2; ++level) {
    const auto& t = w.taskState(level);
    EXPECT_LT((t.J * dq - t.position_error).norm(), 1e-8) << level;
    EXPECT_LT((t.J * qd - t.velocity_des).norm(), 1e-8) << level;
  }
  EXPECT_LT((out.q_des - (s.q.tail<6>() + dq.tail<6>())).norm(), 1e-15);
  EXPECT_LT((out.qd_des - qd.tail<6>()).norm(), 1e-15);
  if (single) {  // the swing foot task is the last level and feasible in single support
    EXPECT_LT((s.d.foot_jacobian[1] * dq - (cmd.swing_foot[1].position - s.d.foot_position[1])).norm(), 1e-8);
  }
}

TEST_P(PatWbc, WholeTickAllocatesNothing) {
  if (!rmpwbc::test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable";
  const bool single = GetParam();
  std::mt19937_64 rng(72);
  Wbc w;
  State s = randomState(rng, single ? 0.6 : -0.16);
  const Wbc::Command cmd = command(w, s, single, kPairs);
  Wbc::Output out;
  std::size_t allocations = 0;
  {
    rmpwbc::test::AllocationScope scope;
    Eigen::internal::set_is_malloc_allowed(false);
    Wbc::computeModel(s.d, s.q, s.v);
    w.update(s.d, cmd, out);
    w.update(s.d, cmd, out);
    Eigen::internal::set_is_malloc_allowed(true);
    allocations = scope.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(out.status.result, Wbc::Result::kOk);
}

TEST(PatWbcCommand, InvalidCommandGivesASafeOutput) {
  std::mt19937_64 rng(73);
  Wbc w;
  const State s = randomState(rng);
  Wbc::Command cmd = test::patSingleSupportCommand<kPairs>(w, s.d, 1);
  cmd.collision_pairs[0].capsule_b = 99;
  Wbc::Output out;
  w.update(s.d, cmd, out);
  EXPECT_EQ(out.status.result, Wbc::Result::kInvalidCommand);
  EXPECT_EQ(out.tau.norm(), 0.0);
  EXPECT_LT((out.q_des - s.q.tail<6>()).norm(), 1e-15);
  cmd = test::patSingleSupportCommand<kPairs>(w, s.d, 1);
  cmd.swing_foot[1].position.x() = std::numeric_limits<double>::quiet_NaN();
  w.update(s.d, cmd, out);
  EXPECT_EQ(out.status.result, Wbc::Result::kInvalidCommand);
  cmd = test::patSingleSupportCommand<kPairs>(w, s.d, 1);
  cmd.num_collision_pairs = kPairs + 1;
  w.update(s.d, cmd, out);
  EXPECT_EQ(out.status.result, Wbc::Result::kInvalidCommand);
}

std::string supportName(const ::testing::TestParamInfo<bool>& p) { return p.param ? "SingleSupport" : "DoubleSupport"; }
INSTANTIATE_TEST_SUITE_P(Pat, PatWbc, ::testing::Values(false, true), supportName);

}  // namespace

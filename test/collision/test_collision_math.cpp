// The mathematics of the collision-avoidance alternatives on Mini Cheetah welded upside down (firmware/collision):
// APF force direction and range, the collision RMP's metric for separating pairs, the CBF-QP's barrier condition
// and KKT conditions at its solution (with the distance's derivatives checked by finite differences), "CBF with
// nothing active = none", infeasibility reporting, the slack-relaxed CBF (equal to the hard one where that is
// feasible, KKT where it is not), the activation distance, torque limits for all methods, the fixed-base attractor
// metric, zero allocation for all methods and variants, bad input.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "test/collision/collision_fixture.hpp"
#include "test/support/allocation_counter.hpp"

namespace rmpwbc::test {
namespace {

using collision::CollisionMethod;
using sim::mc::Robot;
constexpr int kPairs = sim::mc::kMaxPairs;
using State = McState<kPairs>;
using Ctrl = State::Ctrl;
constexpr int kJ = Robot::kNumJoints;

// Times on the manoeuvre (start phase 5 pi / 4): 0 all pairs apart; 0.012 s the left/right shanks 4 mm apart and
// closing at 2.3 m/s; 0.030 s the left/right pairs separating after their closest approach.
constexpr double kApart = 0.0;
constexpr double kClosing = 0.012;
constexpr double kSeparating = 0.030;

// Signed distance of a pair at joint angles q (base as in `base`), from the model's kinematics: an evaluation
// independent of the controller's Jacobians.
double pairDistance(const Robot::ConfigVector& q, int ca, int cb) {
  Robot::Data d;
  Robot::updateKinematics(d, q, Robot::TangentVector::Zero());
  return geometry::capsuleDistance(collision::worldCapsule<Robot>(d, ca), collision::worldCapsule<Robot>(d, cb))
      .distance;
}

Robot::ConfigVector alongJoints(const Robot::ConfigVector& q, const Eigen::Matrix<double, kJ, 1>& dq) {
  Robot::ConfigVector out = q;
  out.tail<kJ>() += dq;
  return out;
}

Ctrl::Output run(Ctrl& c, const State& s) {
  Ctrl::Output out;
  c.update(s.d, s.cmd, out);
  return out;
}

TEST(ApfRepulsion, ForceAlongTheNormalLinearInDistanceAndZeroBeyondRange) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  collision::ApfParams p;
  p.kp = 123.0;
  p.range = 0.04;
  for (int trial = 0; trial < 200; ++trial) {
    // One draw per statement (test/lint/check_random_draws.sh), in GCC's former order: last argument first.
    const double nz = g(rng);
    const double ny = g(rng);
    const double nx = g(rng);
    const Eigen::Vector3d n = Eigen::Vector3d(nx, ny, nz).normalized();
    const double lambda = 0.05 + std::abs(g(rng));
    const double h = -0.02 + 0.08 * std::abs(g(rng)) / 3.0;
    const collision::ApfWitnessForces f = collision::apfWitnessForces(h, n, lambda, p);
    if (h >= p.range) {
      EXPECT_EQ(f.magnitude, 0.0) << "h " << h;
      EXPECT_EQ(f.force_a.norm(), 0.0);
      continue;
    }
    EXPECT_NEAR(f.magnitude, lambda * p.kp * (p.range - h) / p.range, 1e-12 * f.magnitude);
    EXPECT_LT(f.force_a.cross(n).norm(), 1e-12 * f.magnitude);  // along the normal ...
    EXPECT_GT(f.force_a.dot(n), 0.0);                             // ... pushing A away from B
    EXPECT_EQ((f.force_a + f.force_b).norm(), 0.0);
  }
  EXPECT_DOUBLE_EQ(collision::apfRepulsiveAcceleration(0.0, p), p.kp);
  EXPECT_EQ(collision::apfRepulsiveAcceleration(p.range, p), 0.0);
  EXPECT_EQ(collision::apfRepulsiveAcceleration(std::nan(""), p), 0.0);
  EXPECT_EQ(collision::apfWitnessForces(0.0, Eigen::Vector3d::UnitX(), std::nan(""), p).magnitude, 0.0);
}

// The APF's torque is J_x^T F with F = Lambda_x kp (1 - h/range): J_x here by finite differences of the distance.
TEST(ApfController, AddsTheWitnessForcesThroughTheDistanceJacobian) {
  State s = mcState<kPairs>(kClosing);
  Ctrl none(sim::mc::controllerConfig(CollisionMethod::kNone, 20.0));
  Ctrl apf(sim::mc::controllerConfig(CollisionMethod::kApf, 20.0));
  const Ctrl::Output o0 = run(none, s);
  const Ctrl::Output o1 = run(apf, s);
  ASSERT_EQ(o1.status.result, Ctrl::Result::kOk);
  ASSERT_EQ(o0.status.saturated_joints, 0);
  ASSERT_EQ(o1.status.saturated_joints, 0);
  ASSERT_GT(o1.status.active_pairs, 0);
  const Eigen::Matrix<double, kJ, kJ> Ajj = s.d.mass_matrix.bottomRightCorner<kJ, kJ>();
  Eigen::Matrix<double, kJ, 1> expected = Eigen::Matrix<double, kJ, 1>::Zero();
  const auto& cfg = apf.config().apf;
  int in_range = 0;
  for (int i = 0; i < s.cmd.num_pairs; ++i) {
    const auto& p = s.cmd.pairs[static_cast<std::size_t>(i)];
    const double h = pairDistance(s.q, p.capsule_a, p.capsule_b);
    if (h >= cfg.range) continue;
    ++in_range;
    Eigen::Matrix<double, 1, kJ> jx;
    constexpr double eps = 1e-7;
    for (int j = 0; j < kJ; ++j) {
      Eigen::Matrix<double, kJ, 1> dq = Eigen::Matrix<double, kJ, 1>::Zero();
      dq[j] = eps;
      jx[j] = (pairDistance(alongJoints(s.q, dq), p.capsule_a, p.capsule_b) -
               pairDistance(alongJoints(s.q, -dq), p.capsule_a, p.capsule_b)) / (2.0 * eps);
    }
    const double lambda = 1.0 / (jx * Ajj.inverse() * jx.transpose())(0, 0);
    expected += jx.transpose() * lambda * cfg.kp * (1.0 - h / cfg.range);
  }
  EXPECT_EQ(in_range, o1.status.active_pairs);
  EXPECT_LT((o1.tau - o0.tau - expected).norm(), 1e-5 * (1.0 + expected.norm()))
      << "APF torque " << (o1.tau - o0.tau).transpose() << "\nexpected  " << expected.transpose();
}

TEST(CollisionRmp, MetricVanishesForPairsMovingApart) {
  rmp::CollisionRmpParams p;  // the scenario's: r 0.05
  p.r = 0.05;
  for (double x : {0.0, 0.01, 0.03, 0.049}) {
    double previous = std::numeric_limits<double>::infinity();
    for (double xd = -2.0; xd <= 2.0; xd += 0.05) {
      const double m = rmp::evaluateCollisionRmp(x, xd, p).metric;
      EXPECT_LE(m, previous) << "x " << x << " xd " << xd;  // less priority the faster the pair separates
      previous = m;
    }
    const double approaching = rmp::evaluateCollisionRmp(x, -1.0, p).metric;
    EXPECT_GT(approaching, 0.0);
    EXPECT_LT(rmp::evaluateCollisionRmp(x, 1.0, p).metric, 1e-4 * approaching);  // sigma(1 m/s) = 4.5e-5
    EXPECT_EQ(rmp::evaluateCollisionRmp(x, 100.0, p).metric, 0.0);
  }
  // In the controller: every pair within range that separates at more than 0.5 m/s has (almost) no metric.
  State s = mcState<kPairs>(kSeparating);
  Ctrl rmp(sim::mc::controllerConfig(CollisionMethod::kRmp, 200.0));
  ASSERT_EQ(run(rmp, s).status.result, Ctrl::Result::kOk);
  const auto& set = rmp.wholeBodyController().collisionSet();
  int separating = 0;
  for (int i = 0; i < set.activeCount(); ++i) {
    const auto& e = set.entry(i);
    if (e.task.x > p.r || e.task.xd < 0.5) continue;
    ++separating;
    EXPECT_LT(e.rmp.metric, 1e-2 * rmp::evaluateCollisionRmp(e.task.x, -e.task.xd, rmp.config().wbc.collision).metric);
  }
  EXPECT_GT(separating, 0);
}

// At the CBF-QP's solution every pair's row satisfies hdd + 2 alpha hd + alpha^2 h >= 0 (to the solver's
// tolerance), the active rows with equality; KKT holds; and the distance derivatives the rows use agree with
// finite differences of the distance along the motion.
TEST(CbfQp, BarrierConditionAndKktAtTheSolution) {
  State s = mcState<kPairs>(kClosing);
  const double alpha = 50.0;
  Ctrl cbf(sim::mc::controllerConfig(CollisionMethod::kCbf, alpha));
  const Ctrl::Output out = run(cbf, s);
  ASSERT_EQ(out.status.result, Ctrl::Result::kOk);
  ASSERT_EQ(out.status.qp, qp::QpStatus::kOptimal);
  ASSERT_GT(out.status.active_pairs, 0) << "the state was chosen so that the barrier binds";
  const collision::CbfParams p = collision::cbfFromAlpha(alpha);
  const auto& problem = cbf.cbfProblem();
  const auto& solver = cbf.cbfSolver();
  int active = 0;
  for (int i = 0; i < s.cmd.num_pairs; ++i) {
    const auto& t = cbf.pairTask(i);
    const double hdd = t.J.tail<kJ>().dot(out.qdd) + t.jdot_qdot;
    const double residual = collision::cbfResidual(t.x, t.xd, hdd, p);
    const double scale = t.J.tail<kJ>().norm() * out.qdd.norm() + std::abs(problem.b_in(i)) + 1.0;
    EXPECT_GE(residual, -1e-9 * scale) << "pair " << i;
    if (solver.isInequalityActive(i)) {
      ++active;
      EXPECT_NEAR(residual, 0.0, 1e-8 * scale) << "active pair " << i;
    }
  }
  EXPECT_EQ(active, out.status.active_pairs);
  // KKT: H x + g = A^T lambda, lambda >= 0, lambda_i (a_i x - b_i) = 0, a_i x >= b_i.
  const int m = problem.num_ineq;
  const Eigen::VectorXd lambda = solver.inequalityMultipliers().head(m);
  const Eigen::MatrixXd A = problem.A_in.topRows(m);
  const Eigen::VectorXd slack = A * out.qdd - problem.b_in.head(m);
  const Eigen::VectorXd stationarity = problem.H * out.qdd + problem.g - A.transpose() * lambda;
  EXPECT_LT(stationarity.norm(), 1e-8 * (1.0 + problem.g.norm()));
  for (int i = 0; i < m; ++i) {
    EXPECT_GE(lambda[i], 0.0);
    EXPECT_GE(slack[i], -1e-9 * (1.0 + std::abs(problem.b_in(i))));
    EXPECT_LT(std::abs(lambda[i] * slack[i]), 1e-7 * (1.0 + std::abs(problem.b_in(i)) * (1.0 + lambda[i])));
  }
  // The torques that realise it stay within the effort limits (the torque rows), so nothing is clamped.
  EXPECT_EQ(out.status.saturated_joints, 0);
  // Independent check of h, hd, hdd along q(tau) = q + v tau + qdd tau^2 / 2 (base fixed).
  constexpr double dt = 1e-5;
  for (int i = 0; i < s.cmd.num_pairs; ++i) {
    if (!solver.isInequalityActive(i)) continue;
    const auto& pr = s.cmd.pairs[static_cast<std::size_t>(i)];
    const auto at = [&](double tau) {
      const Eigen::Matrix<double, kJ, 1> dq = s.v.tail<kJ>() * tau + 0.5 * out.qdd * tau * tau;
      return pairDistance(alongJoints(s.q, dq), pr.capsule_a, pr.capsule_b);
    };
    const double h0 = at(0.0);
    const double hd_fd = (at(dt) - at(-dt)) / (2.0 * dt);
    const double hdd_fd = (at(dt) - 2.0 * h0 + at(-dt)) / (dt * dt);
    const auto& t = cbf.pairTask(i);
    const double hdd = t.J.tail<kJ>().dot(out.qdd) + t.jdot_qdot;
    EXPECT_NEAR(t.x, h0, 1e-12);
    EXPECT_NEAR(t.xd, hd_fd, 1e-6 * (1.0 + std::abs(hd_fd)));
    // The curvature Jdot_x qdot neglects the links' own rotation while a witness point slides (documented in
    // rmp/distance_task_map.hpp): exact for the left/right shanks here (parallel axes), 17 % off for the crossing
    // front/hind shanks at 3.8 m/s. The barrier condition is exact only in the controller's model of hdd; the
    // bound below is what that approximation costs here (firmware/collision/README.md).
    EXPECT_NEAR(hdd, hdd_fd, 0.2 * std::abs(hdd_fd) + 1.0) << "pair " << i;
    std::printf("pair %d: h %.5f m, hd %.4f m/s, hdd model %.2f / finite difference %.2f m/s^2\n", i, t.x, t.xd, hdd,
                hdd_fd);
  }
}

TEST(CbfQp, WithNothingActiveItIsTheNominalController) {
  // All pairs apart and a large alpha: no barrier binds (a small alpha binds already here: h may then only decay
  // slowly, and the pairs approach at up to 4 m/s).
  State s = mcState<kPairs>(kApart);
  Ctrl none(sim::mc::controllerConfig(CollisionMethod::kNone, 2000.0));
  Ctrl cbf(sim::mc::controllerConfig(CollisionMethod::kCbf, 2000.0));
  const Ctrl::Output o0 = run(none, s);
  const Ctrl::Output o1 = run(cbf, s);
  ASSERT_EQ(o1.status.qp, qp::QpStatus::kOptimal);
  EXPECT_EQ(o1.status.active_pairs, 0);
  EXPECT_EQ(cbf.cbfSolver().info().active_inequalities, 0);
  EXPECT_LT((o1.qdd - o0.qdd).norm(), 1e-9 * o0.qdd.norm());
  EXPECT_LT((o1.tau - o0.tau).norm(), 1e-9 * (1.0 + o0.tau.norm()));
  // ... and "none" realises the feet's attractor accelerations: J_f qdd + Jdot_f v = xdd_des + Kp e + Kd ed.
  const auto& kp = none.config().wbc.swing_foot.kp;
  const auto& kd = none.config().wbc.swing_foot.kd;
  for (std::size_t f = 0; f < static_cast<std::size_t>(Robot::kNumFeet); ++f) {
    const Eigen::Vector3d a = s.d.foot_jacobian[f].rightCols<kJ>() * o0.qdd + s.d.foot_jdot_qdot[f];
    const Eigen::Vector3d xd = s.d.foot_jacobian[f] * s.v;
    const Eigen::Vector3d want = s.cmd.foot[f].acceleration +
                                 kp.cwiseProduct(s.cmd.foot[f].position - s.d.foot_position[f]) +
                                 kd.cwiseProduct(s.cmd.foot[f].velocity - xd);
    EXPECT_LT((a - want).norm(), 1e-6 * (1.0 + want.norm())) << "foot " << f;
  }
}

TEST(CbfQp, InfeasibleIsCountedAndFallsBackToTheNominalAcceleration) {
  // In penetration with a huge alpha the barrier asks for more acceleration than the torque limits allow.
  State s = mcState<kPairs>(0.02);
  Ctrl cbf(sim::mc::controllerConfig(CollisionMethod::kCbf, 1e4));
  const Ctrl::Output out = run(cbf, s);
  EXPECT_EQ(out.status.result, Ctrl::Result::kCbfInfeasible);
  EXPECT_EQ(out.status.qp, qp::QpStatus::kInfeasible);
  EXPECT_EQ(cbf.infeasibleTicks(), 1);
  EXPECT_LT((out.qdd - cbf.nominalAcceleration()).norm(), 1e-15);
  cbf.reset();
  EXPECT_EQ(cbf.infeasibleTicks(), 0);
}

TEST(FixedBaseCollisionController, NoAllocationOnTheTickForAllMethodsAndVariants) {
  if (!allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable (sanitizer build)";
  for (int variant = 0; variant < 7; ++variant) {
    // none, APF, CBF, RMP; then the slack CBF, the RMP with torque limits for all (the projection QP) and the RMP
    // with the fixed-base attractor metric (the joint block's factorisation).
    const CollisionMethod m = variant < 4 ? static_cast<CollisionMethod>(variant)
                                          : (variant == 4 ? CollisionMethod::kCbf : CollisionMethod::kRmp);
    State s = mcState<kPairs>(kClosing);
    auto cfg = sim::mc::controllerConfig(m, variant == 5 ? 2000.0 : 50.0);
    cfg.cbf_slack.enabled = variant == 4;
    cfg.cbf_activation_distance = variant == 4 ? 0.05 : cfg.cbf_activation_distance;
    if (variant == 5) cfg.torque_limits = collision::TorqueLimitMode::kAllMethods;
    cfg.wbc.attractor_metric_fixed_base = variant == 6;
    Ctrl c(cfg);
    Ctrl::Output out;
    std::size_t allocations = 0;
    {
      AllocationScope scope;
      Eigen::internal::set_is_malloc_allowed(false);
      Ctrl::Wbc::computeModel(s.d, s.q, s.v);
      c.update(s.d, s.cmd, out);
      c.update(s.d, s.cmd, out);
      Eigen::internal::set_is_malloc_allowed(true);
      allocations = scope.allocations();
    }
    EXPECT_EQ(allocations, 0u) << toString(m) << " variant " << variant;
    EXPECT_EQ(out.status.result, Ctrl::Result::kOk) << toString(m) << " variant " << variant;
  }
}

TEST(FixedBaseCollisionController, BadInputIsRefused) {
  State s = mcState<kPairs>(kClosing);
  Ctrl c(sim::mc::controllerConfig(CollisionMethod::kCbf, 50.0));
  State bad = s;
  bad.cmd.pairs[0].capsule_b = 99;
  Ctrl::Output out = run(c, bad);
  EXPECT_EQ(out.status.result, Ctrl::Result::kInvalidCommand);
  EXPECT_EQ(out.tau.norm(), 0.0);
  bad = s;
  bad.cmd.num_pairs = kPairs + 1;
  EXPECT_EQ(run(c, bad).status.result, Ctrl::Result::kInvalidCommand);
  bad = s;
  bad.cmd.foot[2].position.x() = std::nan("");
  out = run(c, bad);
  EXPECT_EQ(out.status.result, Ctrl::Result::kWbcFailed);
  EXPECT_EQ(out.tau.norm(), 0.0);
  collision::FixedBaseCollisionConfig cfg = c.config();
  cfg.cbf.a1 = -1.0;
  EXPECT_FALSE(c.setConfig(cfg));
  cfg = c.config();
  cfg.apf.range = 0.0;
  EXPECT_FALSE(c.setConfig(cfg));
  EXPECT_EQ(c.config().cbf.a1, 50.0);
  collision::CollisionMethod m{};
  EXPECT_FALSE(collision::parseCollisionMethod("cbff", m));
  EXPECT_TRUE(collision::parseCollisionMethod("rmp", m));
  EXPECT_EQ(m, CollisionMethod::kRmp);
}


// The slack-relaxed CBF (an exact penalty): where the hard QP is feasible and its multipliers are below the linear
// penalty, the relaxed QP has the same solution with every slack zero.
TEST(SlackCbf, EqualsTheHardCbfWhereTheHardOneIsFeasible) {
  State s = mcState<kPairs>(kClosing);
  auto hard_cfg = sim::mc::controllerConfig(CollisionMethod::kCbf, 50.0);
  auto slack_cfg = hard_cfg;
  slack_cfg.cbf_slack.enabled = true;
  Ctrl hard(hard_cfg);
  Ctrl slack(slack_cfg);
  const Ctrl::Output oh = run(hard, s);
  const Ctrl::Output os = run(slack, s);
  ASSERT_EQ(oh.status.qp, qp::QpStatus::kOptimal);
  ASSERT_GT(oh.status.active_pairs, 0) << "the barrier must bind for the comparison to mean anything";
  ASSERT_EQ(os.status.qp, qp::QpStatus::kOptimal);
  const auto& lambda = hard.cbfSolver().inequalityMultipliers();
  EXPECT_LT(lambda.head(hard.cbfProblem().num_ineq).maxCoeff(), slack_cfg.cbf_slack.linear)
      << "precondition of exactness: the hard multipliers are below the linear penalty";
  EXPECT_LT((os.qdd - oh.qdd).norm(), 1e-7 * (1.0 + oh.qdd.norm()));
  EXPECT_LT((os.tau - oh.tau).norm(), 1e-7 * (1.0 + oh.tau.norm()));
  EXPECT_EQ(os.status.active_pairs, oh.status.active_pairs);
  EXPECT_LT(os.status.cbf_max_slack, 1e-9);
  EXPECT_EQ(slack.relaxedTicks(), 0);
}

// Where the hard QP is infeasible (penetration, a huge alpha: the barrier asks for more than the torques give), the
// relaxed QP is solved, the torque rows hold, some slack is positive, and its KKT conditions hold.
TEST(SlackCbf, KktConditionsWhereTheHardOneIsInfeasible) {
  State s = mcState<kPairs>(0.02);
  auto cfg = sim::mc::controllerConfig(CollisionMethod::kCbf, 1e4);
  Ctrl hard(cfg);
  ASSERT_EQ(run(hard, s).status.qp, qp::QpStatus::kInfeasible);
  cfg.cbf_slack.enabled = true;
  Ctrl slack(cfg);
  const Ctrl::Output out = run(slack, s);
  ASSERT_EQ(out.status.result, Ctrl::Result::kOk);
  ASSERT_EQ(out.status.qp, qp::QpStatus::kOptimal);
  EXPECT_GT(out.status.cbf_max_slack, 0.0);
  EXPECT_EQ(slack.relaxedTicks(), 1);
  EXPECT_EQ(slack.infeasibleTicks(), 0);
  EXPECT_EQ(out.status.saturated_joints, 0) << "the torque rows stay hard";
  const auto& p = slack.slackCbfProblem();
  const auto& solver = slack.slackCbfSolver();
  const int n = p.num_vars, m = p.num_ineq, rows = slack.cbfRowCount();
  ASSERT_EQ(n, kJ + rows);
  ASSERT_EQ(m, 2 * rows + 2 * kJ);
  const Eigen::VectorXd z = slack.slackCbfSolution().head(n);
  EXPECT_LT((z.head<kJ>() - out.qdd).norm(), 1e-15 * (1.0 + out.qdd.norm()));
  const Eigen::MatrixXd H = p.H.topLeftCorner(n, n);
  const Eigen::VectorXd g = p.g.head(n);
  const Eigen::MatrixXd A = p.A_in.topLeftCorner(m, n);
  const Eigen::VectorXd b = p.b_in.head(m);
  const Eigen::VectorXd lambda = solver.inequalityMultipliers().head(m);
  const Eigen::VectorXd residual = A * z - b;
  const Eigen::VectorXd stationarity = H * z + g - A.transpose() * lambda;
  EXPECT_LT(stationarity.norm(), 1e-6 * (1.0 + g.norm() + lambda.norm())) << stationarity.transpose();
  for (int i = 0; i < m; ++i) {
    EXPECT_GE(lambda[i], 0.0) << "row " << i;
    EXPECT_GE(residual[i], -1e-7 * (1.0 + std::abs(b[i]))) << "row " << i;
    EXPECT_LT(std::abs(lambda[i] * residual[i]), 1e-5 * (1.0 + std::abs(b[i])) * (1.0 + lambda[i])) << "row " << i;
  }
  // Stationarity in a relaxed row's slack: rho_lin + rho_quad s = lambda_barrier + lambda_(s >= 0), with the
  // latter zero where s > 0: the relaxed rows' multipliers have reached the linear penalty.
  for (int k = 0; k < rows; ++k)
    if (z[kJ + k] > 1e-6) {
      EXPECT_GE(lambda[k], cfg.cbf_slack.linear * (1.0 - 1e-9)) << "row " << k;
    }
}

TEST(SlackCbf, ActivationDistanceBuildsRowsOnlyForClosePairs) {
  State s = mcState<kPairs>(kClosing);
  auto cfg = sim::mc::controllerConfig(CollisionMethod::kCbf, 50.0);
  cfg.cbf_activation_distance = 0.05;
  Ctrl near(cfg);
  const Ctrl::Output out = run(near, s);
  ASSERT_EQ(out.status.qp, qp::QpStatus::kOptimal);
  int close = 0;
  for (int i = 0; i < s.cmd.num_pairs; ++i) close += near.pairTask(i).x < 0.05 ? 1 : 0;
  EXPECT_EQ(out.status.cbf_rows, close);
  EXPECT_LT(close, s.cmd.num_pairs);
  for (int k = 0; k < near.cbfRowCount(); ++k) EXPECT_LT(near.pairTask(near.cbfRowPair(k)).x, 0.05);
  // Dropping the far pairs' rows changes the solution exactly when one of them binds in the all-rows QP: at a small
  // alpha rows bind for pairs far apart (the barrier lets h decay only slowly, whatever the distance), at a large
  // one they do not.
  for (double alpha : {50.0, 2000.0}) {
    auto c = sim::mc::controllerConfig(CollisionMethod::kCbf, alpha);
    Ctrl all(c);
    c.cbf_activation_distance = 0.05;
    Ctrl close_only(c);
    const Ctrl::Output o_all = run(all, s);
    const Ctrl::Output o_close = run(close_only, s);
    ASSERT_EQ(o_all.status.qp, qp::QpStatus::kOptimal);
    ASSERT_EQ(o_close.status.qp, qp::QpStatus::kOptimal);
    int far_binding = 0;
    for (int i = 0; i < s.cmd.num_pairs; ++i)
      far_binding += all.cbfSolver().isInequalityActive(i) && all.pairTask(i).x >= 0.05 ? 1 : 0;
    if (alpha == 50.0) {
      EXPECT_GT(far_binding, 0) << "at alpha 50 some pair at 5 cm or more binds";
      EXPECT_GT((o_close.qdd - o_all.qdd).norm(), 1e-3 * (1.0 + o_all.qdd.norm()));
    } else {
      EXPECT_EQ(far_binding, 0);
      EXPECT_LT((o_close.qdd - o_all.qdd).norm(), 1e-8 * (1.0 + o_all.qdd.norm()));
    }
  }
}

// Torque limits given to all methods: none, APF and RMP project onto the torque box (nothing clamped afterwards);
// where no torque exceeds its limit, the projection is the identity.
TEST(TorqueLimits, GivenToAllMethodsNothingIsClampedAndUnsaturatedTicksAreUnchanged) {
  for (CollisionMethod m : {CollisionMethod::kNone, CollisionMethod::kApf, CollisionMethod::kRmp}) {
    State s = mcState<kPairs>(kClosing);
    auto cfg = sim::mc::controllerConfig(m, 2000.0);  // strong repulsion: the APF's and RMP's torques saturate
    Ctrl clamp(cfg);
    cfg.torque_limits = collision::TorqueLimitMode::kAllMethods;
    Ctrl aware(cfg);
    const Ctrl::Output oc = run(clamp, s);
    const Ctrl::Output oa = run(aware, s);
    ASSERT_EQ(oa.status.result, Ctrl::Result::kOk) << toString(m);
    EXPECT_EQ(oa.status.saturated_joints, 0) << toString(m);
    for (int j = 0; j < kJ; ++j) EXPECT_LE(std::abs(oa.tau[j]), aware.effortLimit(j) * (1.0 + 1e-9)) << toString(m);
    if (oc.status.saturated_joints == 0) {
      EXPECT_FALSE(oa.status.torque_projected) << toString(m);
      EXPECT_LT((oa.tau - oc.tau).norm(), 1e-9 * (1.0 + oc.tau.norm())) << toString(m);
    } else {
      EXPECT_TRUE(oa.status.torque_projected) << toString(m);
    }
  }
  // And the CBF without any torque rows ("none"): its QP has only the barrier rows.
  State s = mcState<kPairs>(kClosing);
  auto cfg = sim::mc::controllerConfig(CollisionMethod::kCbf, 50.0);
  cfg.torque_limits = collision::TorqueLimitMode::kNone;
  Ctrl c(cfg);
  ASSERT_EQ(run(c, s).status.qp, qp::QpStatus::kOptimal);
  EXPECT_EQ(c.cbfProblem().num_ineq, s.cmd.num_pairs);
}

// The fixed-base attractor metric: Lambda = (J_j A_jj^-1 J_j^T)^-1 from the joint block, pulled back to the root;
// the feet's accelerations are still realised exactly (each foot has its own three joints).
TEST(AttractorMetric, FixedBaseMetricIsTheWeldedFeetsOperationalSpaceInertia) {
  State s = mcState<kPairs>(kApart);
  auto cfg = sim::mc::controllerConfig(CollisionMethod::kNone, 50.0);
  cfg.wbc.attractor_metric_fixed_base = true;
  Ctrl fixed(cfg);
  Ctrl floating(sim::mc::controllerConfig(CollisionMethod::kNone, 50.0));
  const Ctrl::Output of = run(fixed, s);
  const Ctrl::Output ofl = run(floating, s);
  ASSERT_EQ(of.status.result, Ctrl::Result::kOk);
  const Eigen::Matrix<double, kJ, kJ> Ajj = s.d.mass_matrix.bottomRightCorner<kJ, kJ>();
  Eigen::Matrix<double, kJ, kJ> expected = Eigen::Matrix<double, kJ, kJ>::Zero();
  for (std::size_t f = 0; f < static_cast<std::size_t>(Robot::kNumFeet); ++f) {
    const Eigen::Matrix<double, 3, kJ> J = s.d.foot_jacobian[f].rightCols<kJ>();
    const Eigen::Matrix3d lambda = (J * Ajj.inverse() * J.transpose()).inverse();
    expected += J.transpose() * lambda * J;
  }
  const Eigen::Matrix<double, kJ, kJ> got = fixed.wholeBodyController().rootRmp().M.bottomRightCorner<kJ, kJ>();
  EXPECT_LT((got - expected).norm(), 1e-8 * expected.norm());
  const Eigen::Matrix<double, kJ, kJ> floating_m = floating.wholeBodyController().rootRmp().M.bottomRightCorner<kJ, kJ>();
  EXPECT_GT((floating_m - expected).norm(), 1e-3 * expected.norm()) << "the two metrics differ";
  EXPECT_LT((of.qdd - ofl.qdd).norm(), 1e-6 * (1.0 + ofl.qdd.norm())) << "alone, the attractors are realised exactly";
}

TEST(FixedBaseCollisionController, BadSlackAndActivationSettingsAreRefused) {
  Ctrl c(sim::mc::controllerConfig(CollisionMethod::kCbf, 50.0));
  collision::FixedBaseCollisionConfig cfg = c.config();
  cfg.cbf_activation_distance = 0.0;
  EXPECT_FALSE(c.setConfig(cfg));
  cfg.cbf_activation_distance = std::nan("");
  EXPECT_FALSE(c.setConfig(cfg));
  cfg = c.config();
  cfg.cbf_slack.linear = -1.0;
  EXPECT_FALSE(c.setConfig(cfg));
  cfg = c.config();
  cfg.cbf_slack.quadratic = 0.0;
  EXPECT_FALSE(c.setConfig(cfg));
  EXPECT_TRUE(std::isinf(c.config().cbf_activation_distance));
  collision::TorqueLimitMode mode{};
  EXPECT_FALSE(collision::parseTorqueLimitMode("some", mode));
  EXPECT_TRUE(collision::parseTorqueLimitMode("all", mode));
  EXPECT_EQ(mode, collision::TorqueLimitMode::kAllMethods);
}

}  // namespace
}  // namespace rmpwbc::test

// Convex MPC: exactness at rest, structure of the QP (swing forces eliminated), friction pyramids and bounds, and
// closed-loop behaviour on a single-rigid-body simulation with the gait and the TVR planner in the loop.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "test/mpc/locomotion_loop.hpp"
#include "test/support/allocation_counter.hpp"

namespace rmpwbc::mpc {
namespace {

using test::kHorizon;
using test::LocomotionLoop;
using test::Mpc;

constexpr double kG = 9.81;

gait::GaitCommand none() { return {}; }
gait::GaitCommand stepInPlace() { return {gait::CommandType::kStepInPlace, Eigen::Vector2d::Zero()}; }

// Checks one tick's forces against the gait state the schedule came from.
void expectForcesAdmissible(const LocomotionLoop& loop, double mu) {
  for (std::size_t f = 0; f < 2; ++f) {
    const Eigen::Vector3d& force = loop.applied[f];
    const gait::FootContact& foot = loop.last_gait.feet[f];
    if (!foot.in_contact) {
      ASSERT_EQ(force.norm(), 0.0) << "force on a swing foot at t = " << loop.time;
      continue;
    }
    const double tol = 1e-6 * (1.0 + force.norm());
    ASSERT_GE(force.z(), foot.min_normal_force - tol) << "t = " << loop.time;
    ASSERT_LE(force.z(), foot.max_normal_force + tol) << "t = " << loop.time;
    ASSERT_LE(std::abs(force.x()), mu * force.z() + tol) << "t = " << loop.time;
    ASSERT_LE(std::abs(force.y()), mu * force.z() + tol) << "t = " << loop.time;
  }
}

TEST(ConvexMpc, AtRestOnTheReferenceTheForcesAreTheGravityShare) {
  LocomotionLoop loop;
  loop.tick(none());
  ASSERT_EQ(loop.output.status, MpcStatus::kOk) << toString(loop.output.qp_status);
  const double half_weight = 0.5 * loop.sim.parameters.mass * kG;
  for (const auto& f : loop.output.forces) {
    EXPECT_NEAR(f.z(), half_weight, 1e-6);
    EXPECT_NEAR(f.head<2>().norm(), 0.0, 1e-6);
  }
  EXPECT_EQ(loop.output.num_variables, 3 * 2 * kHorizon);
  EXPECT_EQ(loop.output.num_constraints, 6 * 2 * kHorizon);
  // The predicted trajectory stays on the reference.
  for (const auto& x : loop.output.predicted_states) EXPECT_LT((x.segment<3>(3) - loop.sim.position).norm(), 1e-6);
}

TEST(ConvexMpc, StandingConvergesToHalfTheWeightPerFootWithoutTangentialForce) {
  // Two point feet support a line: laterally (y, roll) and vertically standing is stable and the MPC must settle
  // there. Sagittally it is an inverted pendulum that only stepping (or a large hip strategy) can hold, so the
  // perturbation leaves x, pitch and yaw (whose correction couples into pitch) at the reference
  // (see firmware/mpc/README.md).
  LocomotionLoop loop;
  loop.sim.position = Eigen::Vector3d(0.0, -0.012, 0.385);
  loop.sim.velocity = Eigen::Vector3d(0.0, 0.03, -0.02);
  loop.sim.setRpy(Eigen::Vector3d(0.03, 0.0, 0.0));
  for (int i = 0; i < 1500; ++i) {
    loop.tick(none());
    ASSERT_EQ(loop.output.status, MpcStatus::kOk) << "t = " << loop.time;
    expectForcesAdmissible(loop, loop.mpc->parameters().friction);
  }
  // Tolerances after 3 s: 1 % of m g / 2 on each normal force, 0.1 N tangential, 5 mm height, 0.01 rad attitude.
  const double half_weight = 0.5 * loop.sim.parameters.mass * kG;
  for (const auto& f : loop.output.forces) {
    EXPECT_NEAR(f.z(), half_weight, 0.01 * half_weight);
    EXPECT_LT(f.head<2>().norm(), 0.1);
  }
  EXPECT_NEAR(loop.sim.position.z(), 0.40, 0.005);
  EXPECT_LT(loop.sim.state().rpy.norm(), 0.01);
}

struct PushCase {
  double push;  // m/s added to the lateral CoM velocity at t = 1.2 s (dual support before the right swing)
  planning::SteppingRegionType region;
};

struct PushResult {
  int ticks = 0;
  int swing_ticks = 0;
  int failed_solves = 0;
  double max_tilt = 0.0;
  double min_height = 1.0;
  double max_height = 0.0;
  Eigen::Vector2d tail_velocity = Eigen::Vector2d::Zero();  // mean over the last cycle
  Eigen::Vector2d tail_offset = Eigen::Vector2d::Zero();    // mean CoM minus reference over the last cycle
};

// Steps in place for 4.8 s with a lateral push at 1.2 s; checks every tick's forces when `check_forces`.
PushResult runPush(const PushCase& c, bool check_forces) {
  LocomotionLoop loop;
  planning::TvrParameters tvr;
  tvr.region.type = c.region;
  // A single rigid body has no shanks that could pass through each other: no fore-aft offset for crossing steps.
  tvr.region.crossing_clearance = 0.0;
  EXPECT_EQ(loop.planner.setParameters(tvr), planning::TvrError::kNone);
  const double mu = loop.mpc->parameters().friction;
  PushResult r;
  int tail_samples = 0;
  r.ticks = static_cast<int>(4.8 / loop.control_period);
  for (int i = 0; i < r.ticks; ++i) {
    loop.tick(i == 0 ? stepInPlace() : none());
    if (std::abs(loop.time - 1.2) < 0.5 * loop.control_period) loop.sim.velocity.y() += c.push;
    r.failed_solves += loop.output.status == MpcStatus::kOk ? 0 : 1;
    if (check_forces) {
      EXPECT_EQ(loop.output.status, MpcStatus::kOk) << "t = " << loop.time << " " << toString(loop.output.qp_status);
      expectForcesAdmissible(loop, mu);
      if (::testing::Test::HasFatalFailure()) return r;
    }
    r.swing_ticks += (!loop.last_gait.feet[0].in_contact || !loop.last_gait.feet[1].in_contact) ? 1 : 0;
    const SrbState s = loop.sim.state();
    r.max_tilt = std::max(r.max_tilt, s.rpy.head<2>().norm());
    r.min_height = std::min(r.min_height, s.position.z());
    r.max_height = std::max(r.max_height, s.position.z());
    if (loop.time > 4.2) {  // the last cycle
      r.tail_velocity += s.linear_velocity.head<2>();
      r.tail_offset += s.position.head<2>() - loop.reference;
      ++tail_samples;
    }
  }
  r.tail_velocity /= tail_samples;
  r.tail_offset /= tail_samples;
  std::printf("push %+.2f m/s, %s region: max tilt %.3f rad, CoM height [%.3f, %.3f] m, "
              "last cycle: mean v (%.3f, %.3f) m/s, mean offset (%.3f, %.3f) m\n",
              c.push, c.region == planning::SteppingRegionType::kExtended ? "extended" : "conservative", r.max_tilt,
              r.min_height, r.max_height, r.tail_velocity.x(), r.tail_velocity.y(), r.tail_offset.x(),
              r.tail_offset.y());
  return r;
}

class SteppingInPlace : public ::testing::TestWithParam<PushCase> {};

// Recovery: upright (tilt < 0.3 rad), CoM height within [0.30, 0.46] m (commanded 0.40), back to stepping in place
// (last-cycle mean velocity < 0.05 m/s, mean position within 8 cm of the reference); every force admissible.
TEST_P(SteppingInPlace, RecoversFromALateralPush) {
  const PushResult r = runPush(GetParam(), true);
  EXPECT_EQ(r.failed_solves, 0);
  EXPECT_GT(r.swing_ticks, r.ticks / 3);  // it really stepped
  EXPECT_LT(r.max_tilt, 0.3);
  EXPECT_GT(r.min_height, 0.30);
  EXPECT_LT(r.max_height, 0.46);
  EXPECT_LT(r.tail_velocity.norm(), 0.05) << r.tail_velocity.transpose();
  EXPECT_LT(r.tail_offset.norm(), 0.08) << r.tail_offset.transpose();
}

// -y: the right foot, which swings next, steps out to catch it. +y: toward the stance side, the hard case for
// the conservative region (the swing foot may not cross the stance leg).
INSTANTIATE_TEST_SUITE_P(Pushes, SteppingInPlace,
                         ::testing::Values(PushCase{-0.3, planning::SteppingRegionType::kConservative},
                                           PushCase{0.15, planning::SteppingRegionType::kConservative},
                                           PushCase{0.25, planning::SteppingRegionType::kExtended}));

// The paper's point on this model: the same +0.25 m/s push that the extended region absorbs (above) topples the
// robot when the swing leg may not cross.
TEST(SteppingInPlaceConservative, FallsWhereTheExtendedRegionRecovers) {
  const PushResult r = runPush(PushCase{0.25, planning::SteppingRegionType::kConservative}, false);
  EXPECT_TRUE(r.max_tilt > 0.85 || r.min_height < 0.25) << "expected a fall";
}

TEST(ConvexMpc, SwingForcesAreEliminatedFromTheQp) {
  LocomotionLoop loop;
  loop.tick(stepInPlace());
  while (loop.last_gait.phase != gait::PhaseKind::kSwing) loop.tick(none());
  ASSERT_EQ(loop.output.status, MpcStatus::kOk);
  int in_contact = 0;
  for (int k = 0; k < kHorizon; ++k) {
    for (const auto& foot : loop.schedule.steps[static_cast<std::size_t>(k)]) {
      in_contact += foot.in_contact && foot.max_normal_force > loop.mpc->parameters().min_contact_force_bound;
    }
  }
  EXPECT_LT(in_contact, 2 * kHorizon);
  EXPECT_EQ(loop.output.num_variables, 3 * in_contact);
  EXPECT_EQ(loop.output.num_constraints, 6 * in_contact);
  const auto swing = static_cast<std::size_t>(gait::index(loop.last_gait.phase_foot));
  EXPECT_EQ(loop.output.forces[swing].norm(), 0.0);
}

TEST(ConvexMpc, PredictionMatchesTheNonlinearSimulationOverOneStep) {
  // The first predicted state (forces held for dt) against the independent SRB integration, from a tilted,
  // moving, yawed state: the yaw-linearised model is accurate to first order.
  const std::uint64_t seed = 99;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    LocomotionLoop loop;
    // One draw per statement (test/lint/check_random_draws.sh), in GCC's former order: last argument first.
    const double pz = u(rng);
    const double py = u(rng);
    const double px = u(rng);
    loop.sim.position = Eigen::Vector3d(0.01 * px, 0.01 * py, 0.40 + 0.01 * pz);
    const double vz = u(rng);
    const double vy = u(rng);
    const double vx = u(rng);
    loop.sim.velocity = 0.1 * Eigen::Vector3d(vx, vy, vz);
    const double wz = u(rng);
    const double wy = u(rng);
    const double wx = u(rng);
    loop.sim.angular_velocity = 0.2 * Eigen::Vector3d(wx, wy, wz);
    const double yaw = u(rng);
    const double pitch = u(rng);
    const double roll = u(rng);
    loop.sim.setRpy(Eigen::Vector3d(0.03 * roll, 0.03 * pitch, 1.0 * yaw));
    test::SrbSimulation sim = loop.sim;
    const SrbState s = sim.state();
    loop.gait.update(0.0, none());
    loop.gait.contactSchedule(0.03, kHorizon, loop.schedule);
    ASSERT_EQ(loop.mpc->update(s, loop.command, loop.schedule, loop.footholds(), loop.output), MpcStatus::kOk);
    for (int i = 0; i < 300; ++i) sim.step(loop.output.forces, loop.feet, 1e-4);
    const SrbState after = sim.state();
    const StateVector& x1 = loop.output.predicted_states[0];
    EXPECT_LT((x1.segment<3>(3) - after.position).norm(), 2e-4);
    EXPECT_LT((x1.segment<3>(9) - after.linear_velocity).norm(), 2e-3);
    EXPECT_LT((x1.segment<3>(0) - after.rpy).norm(), 3e-3);
    EXPECT_LT((x1.segment<3>(6) - after.angular_velocity).norm(), 0.05);
  }
}

TEST(ConvexMpc, DisabledGivesZeroForces) {
  LocomotionLoop loop;
  MpcParameters p = loop.mpc->parameters();
  p.enabled = false;
  ASSERT_EQ(loop.mpc->setParameters(p, loop.mpc->srbParameters()), MpcConfigError::kNone);
  loop.tick(none());
  EXPECT_EQ(loop.output.status, MpcStatus::kDisabled);
  EXPECT_FALSE(loop.output.forces_from_mpc);
  for (const auto& f : loop.output.forces) EXPECT_EQ(f.norm(), 0.0);
}

TEST(ConvexMpc, BadInputFallsBackAndBadParametersAreRejected) {
  LocomotionLoop loop;
  loop.gait.update(0.0, none());
  loop.gait.contactSchedule(0.03, kHorizon, loop.schedule);
  SrbState s = loop.sim.state();
  s.linear_velocity.x() = std::nan("");
  EXPECT_EQ(loop.mpc->update(s, loop.command, loop.schedule, loop.footholds(), loop.output), MpcStatus::kInvalidInput);
  EXPECT_FALSE(loop.output.forces_from_mpc);
  const double half_weight = 0.5 * loop.sim.parameters.mass * kG;
  for (const auto& f : loop.output.forces) EXPECT_NEAR(f.z(), half_weight, 1e-9);  // gravity share fallback
  gait::ContactSchedule<kHorizon> wrong_dt;
  loop.gait.contactSchedule(0.02, kHorizon, wrong_dt);
  EXPECT_EQ(loop.mpc->update(loop.sim.state(), loop.command, wrong_dt, loop.footholds(), loop.output),
            MpcStatus::kInvalidInput);

  MpcParameters p = loop.mpc->parameters();
  p.horizon_steps = kHorizon + 1;
  EXPECT_EQ(loop.mpc->setParameters(p, SrbParameters{}), MpcConfigError::kBadHorizon);
  p = loop.mpc->parameters();
  p.force_weights.x() = 0.0;
  EXPECT_EQ(loop.mpc->setParameters(p, SrbParameters{}), MpcConfigError::kBadWeights);
  SrbParameters srb;
  srb.inertia(0, 0) = -1.0;
  EXPECT_EQ(loop.mpc->setParameters(loop.mpc->parameters(), srb), MpcConfigError::kBadInertia);
  srb = SrbParameters{};
  srb.mass = 0.0;
  EXPECT_EQ(loop.mpc->setParameters(loop.mpc->parameters(), srb), MpcConfigError::kBadMass);
  // A shorter horizon is accepted at start-up.
  p = loop.mpc->parameters();
  p.horizon_steps = 10;
  EXPECT_EQ(loop.mpc->setParameters(p, SrbParameters{}), MpcConfigError::kNone);
}

TEST(ConvexMpc, GaitPlannerAndMpcTickAllocateNothing) {
  if (!rmpwbc::test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable";
  LocomotionLoop loop;
  loop.tick(stepInPlace());
  for (int i = 0; i < 100; ++i) loop.tick(none());  // warm up (first plan, warm start)
  Eigen::internal::set_is_malloc_allowed(false);
  rmpwbc::test::AllocationScope scope;
  for (int i = 0; i < 300; ++i) loop.tick(none());  // covers swings, a mid-swing plan, touchdowns, transitions
  const std::size_t allocations = scope.allocations();
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(loop.output.status, MpcStatus::kOk);
}

}  // namespace
}  // namespace rmpwbc::mpc

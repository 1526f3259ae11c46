// The ODE world: state conversions, free fall, determinism (serial and in parallel threads), no allocation per
// step, ground contact.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstring>
#include <random>
#include <thread>
#include <vector>

#include "sim_host/world/ode_runtime.hpp"
#include "sim_host/world/sim_world.hpp"
#include "test/sim/test_robot.hpp"
#include "test/support/allocation_counter.hpp"

namespace rmpwbc::sim {
namespace {

using World = decltype(makeWorld(test::kTestBiped, WorldSettings{}));

World::ConfigVector randomConfiguration(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  World::ConfigVector q;
  // One draw per statement (test/lint/check_random_draws.sh): in GCC's former order for a constructor's arguments
  // (last first), in the comma initialiser's order for the joints (left to right).
  q[2] = 0.5 + 0.2 * u(rng);
  q[1] = u(rng);
  q[0] = u(rng);
  const double rz = u(rng);
  const double ry = u(rng);
  const double rx = u(rng);
  const double rw = u(rng);
  Eigen::Quaterniond r(rw, rx, ry, rz);
  r.normalize();
  q.segment<4>(3) = r.coeffs();
  // Inside the test robot's limits: abduction, hip, knee per leg.
  auto joints = q.tail<6>();
  for (int leg = 0; leg < 2; ++leg) {
    joints[3 * leg] = 0.5 * u(rng);
    joints[3 * leg + 1] = 0.8 * u(rng);
    joints[3 * leg + 2] = 1.2 + 0.8 * u(rng);
  }
  return q;
}

World::TangentVector randomVelocity(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  World::TangentVector v;
  for (int i = 0; i < v.size(); ++i) v[i] = 2.0 * u(rng);
  return v;
}

// The data sheet's standing posture with the base lowered until the foot spheres touch the ground.
World::ConfigVector standingConfiguration() {
  World::ConfigVector q;
  q << 0, 0, 0.45, 0, 0, 0, 1, 0.16, -0.46, 1.2, -0.16, -0.46, 1.2;
  World world(test::kTestBiped, WorldSettings{});
  world.setState(q, World::TangentVector::Zero());
  Eigen::Vector3d p;
  Eigen::Matrix3d r;
  world.core().bodyPose(3, p, r);
  const Eigen::Vector3d foot = p + r * Eigen::Vector3d(0, 0, -0.23);
  q[2] -= foot.z() - test::kTestBiped.foot_radius;
  return q;
}

TEST(SimWorld, OdeIsDoublePrecision) {
  EXPECT_NE(std::strstr(odeConfiguration(), "ODE_double_precision"), nullptr) << odeConfiguration();
}

TEST(SimWorld, SetStateThenGetStateRoundTrips) {
  const std::uint64_t seed = 11;
  std::mt19937_64 rng(seed);
  World world(test::kTestBiped, WorldSettings{});
  for (int trial = 0; trial < 50; ++trial) {
    const World::ConfigVector q = randomConfiguration(rng);
    const World::TangentVector v = randomVelocity(rng);
    world.setState(q, v);
    World::ConfigVector q2;
    World::TangentVector v2;
    world.getState(q2, v2);
    // Quaternions q and -q are the same rotation.
    const double sign = q.segment<4>(3).dot(q2.segment<4>(3)) < 0.0 ? -1.0 : 1.0;
    q2.segment<4>(3) *= sign;
    EXPECT_LT((q - q2).cwiseAbs().maxCoeff(), 1e-10) << "seed " << seed << " trial " << trial << "\n"
                                                     << q.transpose() << "\n"
                                                     << q2.transpose();
    EXPECT_LT((v - v2).cwiseAbs().maxCoeff(), 1e-10) << "seed " << seed << " trial " << trial << "\n"
                                                     << v.transpose() << "\n"
                                                     << v2.transpose();
  }
}

TEST(SimWorld, FootFramePoseMatchesDescription) {
  World world(test::kTestBiped, WorldSettings{});
  World::ConfigVector q = standingConfiguration();
  world.setState(q, World::TangentVector::Zero());
  Eigen::Vector3d p;
  Eigen::Matrix3d r;
  world.core().bodyPose(3, p, r);
  const Eigen::Vector3d foot = p + r * Eigen::Vector3d(0, 0, -0.23);
  // Independent check of the kinematics, by hand for the left leg: abduction about x, hip and knee about y.
  const Eigen::Matrix3d r_abad = Eigen::AngleAxisd(q[7], Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d r_hip = r_abad * Eigen::AngleAxisd(q[8], Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d r_knee = r_hip * Eigen::AngleAxisd(q[9], Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d expected = q.head<3>() + Eigen::Vector3d(-0.047, 0.045, -0.068) +
                                   r_abad * Eigen::Vector3d(0.059, 0.015, 0) +
                                   r_hip * Eigen::Vector3d(0.017, 0.056, -0.208) + r_knee * Eigen::Vector3d(0, 0, -0.23);
  EXPECT_LT((foot - expected).norm(), 1e-12);
  EXPECT_NEAR(foot.z(), test::kTestBiped.foot_radius, 1e-12);
  EXPECT_GT(foot.y(), 0.05);
}

TEST(SimWorld, FreeFallAcceleratesAtG) {
  WorldSettings s;
  s.ground = false;
  World world(test::kTestBiped, s);
  World::ConfigVector q = standingConfiguration();
  const double z0 = q[2];
  world.setState(q, World::TangentVector::Zero());
  const int steps = 200;
  for (int i = 0; i < steps; ++i) world.step();
  World::TangentVector v;
  world.getState(q, v);
  const double t = steps * s.time_step;
  // No torques, joints only feel their own friction: the base falls freely (orientation stays identity).
  EXPECT_NEAR(v[2], -9.81 * t, 1e-6);
  // Semi-implicit Euler: z = z0 - g h^2 n (n + 1) / 2.
  EXPECT_NEAR(q[2], z0 - 0.5 * 9.81 * s.time_step * s.time_step * steps * (steps + 1), 1e-9);
  EXPECT_NEAR(world.time(), t, 1e-15);
}

struct Trajectory {
  std::vector<double> samples;
};

Trajectory runRandomTorques(std::uint64_t seed, int steps) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 3.0);
  World world(test::kTestBiped, WorldSettings{});
  world.setState(standingConfiguration(), World::TangentVector::Zero());
  world.addBasePush(BasePush{Eigen::Vector3d(0, 20, 0), 0.02, 0.02});
  Trajectory out;
  out.samples.reserve(static_cast<std::size_t>(steps) * (World::kNq + World::kNv));
  World::ConfigVector q;
  World::TangentVector v;
  World::JointVector tau;
  for (int i = 0; i < steps; ++i) {
    if (i % 4 == 0) {
      for (int j = 0; j < tau.size(); ++j) tau[j] = n(rng);
      world.setJointTorques(tau);
    }
    world.step();
    world.getState(q, v);
    out.samples.insert(out.samples.end(), q.data(), q.data() + q.size());
    out.samples.insert(out.samples.end(), v.data(), v.data() + v.size());
  }
  return out;
}

bool bitIdentical(const Trajectory& a, const Trajectory& b) {
  return a.samples.size() == b.samples.size() &&
         std::memcmp(a.samples.data(), b.samples.data(), a.samples.size() * sizeof(double)) == 0;
}

TEST(SimWorld, SameInputsGiveBitIdenticalTrajectories) {
  const Trajectory a = runRandomTorques(5, 800);
  const Trajectory b = runRandomTorques(5, 800);
  EXPECT_TRUE(bitIdentical(a, b));
  const Trajectory c = runRandomTorques(6, 800);
  EXPECT_FALSE(bitIdentical(a, c));
}

TEST(SimWorld, WorldsSteppedInParallelThreadsEqualSerialRuns) {
  const std::vector<std::uint64_t> seeds{1, 2, 3, 4};
  std::vector<Trajectory> serial;
  for (auto s : seeds) serial.push_back(runRandomTorques(s, 600));
  std::vector<Trajectory> parallel(seeds.size());
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    threads.emplace_back([&, i] { parallel[i] = runRandomTorques(seeds[i], 600); });
  }
  for (auto& t : threads) t.join();
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    EXPECT_TRUE(bitIdentical(serial[i], parallel[i])) << "seed " << seeds[i];
  }
}

TEST(SimWorld, WorldCreatedOnOneThreadStepsOnAnother) {
  World world(test::kTestBiped, WorldSettings{});
  world.setState(standingConfiguration(), World::TangentVector::Zero());
  std::thread t([&] {
    for (int i = 0; i < 100; ++i) world.step();
  });
  t.join();
  EXPECT_EQ(world.core().stepCount(), 100);
}

TEST(SimWorld, StepDoesNotAllocateAfterWarmUp) {
  if (!test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable (sanitizers)";
  World world(test::kTestBiped, WorldSettings{});
  world.setState(standingConfiguration(), World::TangentVector::Zero());
  World::JointVector tau = World::JointVector::Constant(0.5);
  world.setJointTorques(tau);
  for (int i = 0; i < 200; ++i) world.step();  // ODE sizes its step arena on first use
  ASSERT_GT(world.core().contactCount(), 0);
  World::ConfigVector q;
  World::TangentVector v;
  test::AllocationScope scope;
  for (int i = 0; i < 200; ++i) {
    world.step();
    world.getState(q, v);
  }
  // ODE keeps its step arena and its contact joint group's memory between steps.
  EXPECT_EQ(scope.allocations(), 0u);
}

TEST(SimWorld, RobotDroppedOnGroundComesToRestOnItsFeet) {
  World world(test::kTestBiped, WorldSettings{});
  World::ConfigVector q = standingConfiguration();
  q[2] += 0.005;
  world.setState(q, World::TangentVector::Zero());
  for (int i = 0; i < 200; ++i) world.step();
  EXPECT_TRUE(world.core().footInContact(0));
  EXPECT_TRUE(world.core().footInContact(1));
  const double fz = world.core().footForce(0).z() + world.core().footForce(1).z();
  EXPECT_GT(fz, 0.0);
  EXPECT_EQ(world.core().droppedContactCount(), 0);
}

}  // namespace
}  // namespace rmpwbc::sim

namespace rmpwbc::sim {
namespace {

// WorldSettings::fixed_base: the base is a kinematic body, held exactly at its pose while the joints move under
// torques and gravity (Mini Cheetah's welded experiment); without it the same torques move the base.
TEST(SimWorld, FixedBaseStaysExactlyWhereItWasPut) {
  std::mt19937_64 rng(23);
  const World::ConfigVector q0 = randomConfiguration(rng);
  for (bool fixed : {true, false}) {
    WorldSettings settings;
    settings.ground = false;
    settings.fixed_base = fixed;
    World world(test::kTestBiped, settings);
    world.setState(q0, World::TangentVector::Zero());
    World::ConfigVector q_start;
    World::TangentVector v;
    world.getState(q_start, v);
    World::JointVector tau;
    for (int k = 0; k < 400; ++k) {
      for (int j = 0; j < tau.size(); ++j) tau[j] = 3.0 * std::sin(0.05 * k + j);
      world.setJointTorques(tau);
      world.step();
    }
    World::ConfigVector q;
    world.getState(q, v);
    EXPECT_GT((q.tail<6>() - q_start.tail<6>()).norm(), 1e-2) << "the joints move";
    if (fixed) {
      EXPECT_LT((q.head<7>() - q_start.head<7>()).norm(), 1e-14);  // ODE re-normalises the quaternion
      EXPECT_EQ(v.head<6>().norm(), 0.0);
    } else {
      EXPECT_GT((q.head<3>() - q_start.head<3>()).norm(), 1e-2) << "free base falls";
    }
  }
}

}  // namespace
}  // namespace rmpwbc::sim

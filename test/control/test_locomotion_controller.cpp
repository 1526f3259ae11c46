// Closed-loop tests of the whole biped controller against the ODE simulation (HAL MotorBus, emulated MIT-mode
// motors, emulated IMU/encoders/mocap, the estimator's state): Pat steps in place and must stay up, at height and
// heading; and the controller tick allocates nothing while it does.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "firmware/control/locomotion_config_file.hpp"
#include "sim_host/scenarios/pat_stepping_setup.hpp"
#include "test/support/allocation_counter.hpp"

namespace {

using rmpwbc::sim::Pat;
using rmpwbc::sim::PatController;

rmpwbc::control::LocomotionConfig tunedConfig() {
  return rmpwbc::control::loadLocomotionConfig(RMPWBC_SOURCE_DIR "/sim_host/config/pat.cfg");
}

// Wraps the controller so that only its update() is counted (the simulator and ODE may allocate).
struct CountingController {
  PatController* controller = nullptr;
  std::size_t allocations = 0;
  std::int64_t ticks = 0;
  rmpwbc::control::ControllerResult update(const PatController::Sensors& sensors, PatController::Commands& commands) {
    Eigen::internal::set_is_malloc_allowed(false);
    rmpwbc::test::AllocationScope scope;
    const rmpwbc::control::ControllerResult r = controller->update(sensors, commands);
    allocations += scope.allocations();
    Eigen::internal::set_is_malloc_allowed(true);
    ++ticks;
    return r;
  }
};

TEST(LocomotionClosedLoop, TunedConfigurationIsAccepted) {
  auto controller = std::make_unique<PatController>();
  EXPECT_EQ(controller->setConfig(tunedConfig()), nullptr);
}

// A bad setting is refused with a message naming it, and the controller keeps its previous configuration.
TEST(LocomotionClosedLoop, InvalidStepRegionIsNamed) {
  auto controller = std::make_unique<PatController>();
  ASSERT_EQ(controller->setConfig(tunedConfig()), nullptr);
  rmpwbc::control::LocomotionConfig bad = tunedConfig();
  bad.tvr.region.crossing_clearance = 0.5;  // beyond the forward limit of 0.26 m
  const char* message = controller->setConfig(bad);
  ASSERT_NE(message, nullptr);
  EXPECT_NE(std::string(message).find("crossing_clearance"), std::string::npos) << message;
  EXPECT_DOUBLE_EQ(controller->config().tvr.region.crossing_clearance, tunedConfig().tvr.region.crossing_clearance);
}

// 10 s of stepping in place on the estimated state: no fall, no safety stop, height and yaw held, no leg collision.
TEST(LocomotionClosedLoop, StepsInPlaceTenSecondsOnEstimatedState) {
  const rmpwbc::control::LocomotionConfig config = tunedConfig();
  auto sim = rmpwbc::sim::makePatSimulation(rmpwbc::sim::standingConfiguration({}));
  auto controller = std::make_unique<PatController>();
  ASSERT_EQ(controller->setConfig(config), nullptr);
  bool commanded = false;
  double max_height_error = 0.0;
  double max_yaw = 0.0;
  double fault_time = -1.0;
  const std::int64_t ticks = static_cast<std::int64_t>(10.0 / 0.002);
  const std::int64_t done = sim->run(*controller, ticks, [&](const auto& s, const auto&) {
    if (!commanded && s.time() > 0.1) {
      controller->command({rmpwbc::gait::CommandType::kStepInPlace, Eigen::Vector2d::Zero()});
      commanded = true;
    }
    if (s.time() > 0.5) {
      max_height_error = std::max(max_height_error, std::abs(s.q()[2] - config.body_height));
      max_yaw = std::max(max_yaw, std::abs(rmpwbc::sim::trueYaw(s)));
    }
    if (controller->status().safety != rmpwbc::safety::SafetyState::kRunning) {
      fault_time = s.time();
      return false;
    }
    return s.q()[2] > 0.2;
  });
  EXPECT_EQ(done, ticks) << "stopped at t = " << sim->time() << " s, base z = " << sim->q()[2]
                         << " m, safety fault: " << rmpwbc::safety::toString(controller->status().fault)
                         << " (at " << fault_time << " s)";
  EXPECT_LT(max_height_error, 0.03) << "m, base height vs command " << config.body_height;
  EXPECT_LT(max_yaw, 0.1) << "rad";
  EXPECT_EQ(sim->selfCollisions().eventCount(), 0u);
  EXPECT_GT(controller->status().swing_count, 10);
}

// The weight shift before the first step (pat.cfg: gait.weight_shift 1 s, offset 3 cm), checked on the true state:
// at its end the feet have not slid (beyond a few mm of the unloaded one) and the CoM is nearly at rest (for scale: the stepping orbit's lift-off speed is
// about 0.25 m/s); at the first lift-off the CoM is beside the first stance foot at the configured offset instead
// of midway between the feet (0.13 m), and the first swing starts after the shift, dual support and unload.
TEST(LocomotionClosedLoop, WeightShiftBringsTheCoMToRestBesideTheFirstStanceFoot) {
  const rmpwbc::control::LocomotionConfig config = tunedConfig();
  ASSERT_GT(config.gait.weight_shift_duration, 0.0);
  auto sim = rmpwbc::sim::makePatSimulation(rmpwbc::sim::standingConfiguration({}));
  auto controller = std::make_unique<PatController>();
  ASSERT_EQ(controller->setConfig(config), nullptr);
  const int stance = 1 - rmpwbc::gait::index(config.gait.first_swing_foot);
  const int swing = 1 - stance;
  rmpwbc::sim::Pat::Data truth{};
  auto evaluateTruth = [&](const auto& s) {
    rmpwbc::sim::Pat::updateKinematics(truth, s.q(), s.v());
    rmpwbc::sim::Pat::computeFootKinematics(truth);
    rmpwbc::sim::Pat::computeCenterOfMass(truth);
  };
  evaluateTruth(*sim);
  const Eigen::Vector3d stance_start = truth.foot_position[stance];
  const Eigen::Vector3d swing_start = truth.foot_position[swing];
  bool commanded = false, lifted = false, shifting = false, shifted = false;
  double command_time = 0.0, liftoff_time = 0.0, shift_end_speed = 0.0, shift_end_stance_slide = 0.0,
         shift_end_swing_slide = 0.0;
  sim->run(*controller, static_cast<std::int64_t>(3.0 / 0.002), [&](const auto& s, const auto&) {
    if (!commanded && s.time() > 0.1) {
      controller->command({rmpwbc::gait::CommandType::kStepInPlace, Eigen::Vector2d::Zero()});
      commanded = true;
      command_time = s.time();
    }
    const bool now_shifting = controller->status().phase == rmpwbc::gait::PhaseKind::kWeightShift;
    if (shifting && !now_shifting) {  // the first tick after the shift
      evaluateTruth(s);
      shifted = true;
      shift_end_speed = truth.com_velocity.head<2>().norm();
      shift_end_stance_slide = (truth.foot_position[stance] - stance_start).head<2>().norm();
      shift_end_swing_slide = (truth.foot_position[swing] - swing_start).head<2>().norm();
    }
    shifting = now_shifting;
    if (commanded && !controller->status().in_contact[swing]) {
      lifted = true;
      liftoff_time = s.time();
      evaluateTruth(s);
      return false;
    }
    return true;
  });
  ASSERT_TRUE(shifted) << "no weight-shift phase, or it did not end";
  ASSERT_TRUE(lifted) << "no lift-off within 3 s";
  EXPECT_LT(shift_end_stance_slide, 0.005) << "m, stance foot slid during the shift";
  // The other foot carries little of the weight at the end of the shift and creeps a few millimetres (8.7 mm
  // measured); a shift too fast for the friction cone slid it 3.5 cm (docs/results/push-fig4b-paper-gait/README.md).
  EXPECT_LT(shift_end_swing_slide, 0.015) << "m, other foot slid during the shift";
  EXPECT_LT(shift_end_speed, 0.1) << "m/s, CoM speed at the end of the shift";
  EXPECT_NEAR(liftoff_time - command_time,
              config.gait.weight_shift_duration + config.gait.dual_support_duration + config.gait.unload_duration,
              0.005);
  const Eigen::Vector2d toward = (swing_start - stance_start).head<2>().normalized();
  const double offset = (truth.com_position - truth.foot_position[stance]).head<2>().dot(toward);
  EXPECT_NEAR(offset, config.weight_shift_com_offset, 0.015) << "m, CoM beside the stance foot at lift-off";
}

// The whole tick (estimator, gait, TVR, swing, MPC, WBC, WBIC QP, supervisor) allocates nothing in closed loop,
// through stand, lift-offs, mid-swing re-plans, MPC solves and touchdowns.
TEST(LocomotionClosedLoop, TickAllocatesNothing) {
  if (!rmpwbc::test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable (sanitizers)";
  auto sim = rmpwbc::sim::makePatSimulation(rmpwbc::sim::standingConfiguration({}));
  auto controller = std::make_unique<PatController>();
  ASSERT_EQ(controller->setConfig(tunedConfig()), nullptr);
  CountingController counting{controller.get()};
  bool commanded = false;
  std::int64_t planned = 0;
  std::int64_t solved = 0;
  sim->run(counting, static_cast<std::int64_t>(1.5 / 0.002), [&](const auto& s, const auto&) {
    if (!commanded && s.time() > 0.1) {
      controller->command({rmpwbc::gait::CommandType::kStepInPlace, Eigen::Vector2d::Zero()});
      commanded = true;
    }
    planned += controller->status().footstep_planned ? 1 : 0;
    solved += controller->status().mpc_solved ? 1 : 0;
    return true;  // keep ticking even after a fall: the safe-state path must not allocate either
  });
  EXPECT_GT(counting.ticks, 500);
  EXPECT_GT(planned, 0) << "no TVR plan was exercised";
  EXPECT_GT(solved, 0) << "no MPC solve was exercised";
  EXPECT_EQ(counting.allocations, 0u);
}

// The same while walking and turning (issue 26): a walk command with forward, sideways and yaw-rate parts from the
// first step on, through the shaper's ramp, the moving and turning reference, the turned stepping regions and the
// lift-off targets ahead. Pat must really walk and turn, or this would be the stepping test again.
TEST(LocomotionClosedLoop, TickAllocatesNothingWhileWalkingAndTurning) {
  if (!rmpwbc::test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable (sanitizers)";
  auto sim = rmpwbc::sim::makePatSimulation(rmpwbc::sim::standingConfiguration({}));
  auto controller = std::make_unique<PatController>();
  ASSERT_EQ(controller->setConfig(tunedConfig()), nullptr);
  CountingController counting{controller.get()};
  bool commanded = false;
  std::int64_t planned = 0;
  std::int64_t solved = 0;
  bool stopped = false;
  sim->run(counting, static_cast<std::int64_t>(4.0 / 0.002), [&](const auto& s, const auto&) {
    if (!commanded && s.time() > 0.1) {
      controller->command({rmpwbc::gait::CommandType::kStepInPlace, Eigen::Vector2d::Zero()});
      controller->command({rmpwbc::gait::CommandType::kWalk, Eigen::Vector2d(0.15, 0.08), 0.4});
      commanded = true;
    }
    planned += controller->status().footstep_planned ? 1 : 0;
    solved += controller->status().mpc_solved ? 1 : 0;
    stopped = stopped || controller->status().safety != rmpwbc::safety::SafetyState::kRunning;
    return true;
  });
  EXPECT_FALSE(stopped) << rmpwbc::safety::toString(controller->status().fault);
  EXPECT_GT(sim->q()[2], 0.3) << "m: fell";
  // About 2.5 s of walking after the 1 s weight shift: at least a third of the commanded way and turn.
  EXPECT_GT(sim->q()[0], 0.1) << "m forward";
  EXPECT_GT(rmpwbc::sim::trueYaw(*sim), 0.3) << "rad turned";
  EXPECT_GT(planned, 0) << "no TVR plan was exercised";
  EXPECT_GT(solved, 0) << "no MPC solve was exercised";
  EXPECT_EQ(counting.allocations, 0u);
}

}  // namespace

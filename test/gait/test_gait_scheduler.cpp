// Gait scheduler: configured durations, continuous force-bound ramps, horizon schedule consistent with the phases,
// commands (stand, step, walk, stop), validation, and no allocation on update.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "firmware/gait/gait_scheduler.hpp"
#include "test/support/allocation_counter.hpp"

namespace rmpwbc::gait {
namespace {

constexpr double kTick = 1e-4;  // s, fine sampling for the timing checks

GaitCommand cmd(CommandType type, Eigen::Vector2d v = Eigen::Vector2d::Zero()) { return {type, v}; }

struct PhaseRecord {
  PhaseKind kind;
  Foot foot;
  double start;
};

// Runs the scheduler from t0 to t1 at kTick and records every phase change.
std::vector<PhaseRecord> recordPhases(GaitScheduler& gait, double t0, double t1) {
  std::vector<PhaseRecord> out;
  const int n = static_cast<int>(std::lround((t1 - t0) / kTick));
  for (int i = 0; i <= n; ++i) {
    const double t = t0 + i * kTick;
    const GaitState& s = gait.update(t, cmd(CommandType::kNone));
    if (out.empty() || out.back().kind != s.phase || out.back().foot != s.phase_foot) {
      out.push_back({s.phase, s.phase_foot, t});
    }
  }
  return out;
}

TEST(GaitScheduler, DefaultsAreValidAndMatchThePaper) {
  GaitParameters p;
  EXPECT_EQ(GaitScheduler::validate(p), ConfigError::kNone);
  EXPECT_DOUBLE_EQ(p.period, 0.6);
  EXPECT_DOUBLE_EQ(p.dual_support_duration, 0.024);
  EXPECT_NEAR(p.swingDuration(), 0.228, 1e-12);
}

TEST(GaitScheduler, PhasesHaveTheConfiguredDurations) {
  GaitParameters p;
  p.period = 0.7;
  p.dual_support_duration = 0.03;
  p.unload_duration = 0.02;
  p.load_duration = 0.04;
  GaitScheduler gait;
  ASSERT_EQ(gait.setParameters(p), ConfigError::kNone);
  gait.update(1.0, cmd(CommandType::kStepInPlace));
  const auto phases = recordPhases(gait, 1.0, 1.0 + 3 * p.period);
  // Stepping started at t = 1.0 with dual support; three cycles give 24 phases plus the start of the fourth.
  ASSERT_GE(phases.size(), 25u);
  const std::array<PhaseKind, 8> kinds = {PhaseKind::kDualSupport, PhaseKind::kUnload, PhaseKind::kSwing,
                                          PhaseKind::kLoad,        PhaseKind::kDualSupport, PhaseKind::kUnload,
                                          PhaseKind::kSwing,       PhaseKind::kLoad};
  const std::array<double, 8> durations = {0.03, 0.02, p.swingDuration(), 0.04, 0.03, 0.02, p.swingDuration(), 0.04};
  for (std::size_t i = 0; i + 1 < phases.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(phases[i].kind, kinds[i % 8]);
    const Foot expected_foot = (i % 8) < 4 ? Foot::kRight : Foot::kLeft;  // right swings first by default
    EXPECT_EQ(phases[i].foot, expected_foot);
    EXPECT_NEAR(phases[i + 1].start - phases[i].start, durations[i % 8], 1.5 * kTick);
  }
}

TEST(GaitScheduler, ForceBoundsRampContinuouslyAndVanishInSwing) {
  for (RampShape shape : {RampShape::kCosine, RampShape::kLinear}) {
    GaitParameters p;
    p.ramp_shape = shape;
    GaitScheduler gait;
    ASSERT_EQ(gait.setParameters(p), ConfigError::kNone);
    gait.update(0.0, cmd(CommandType::kStepInPlace));
    // Largest slope of the ramp: pi/2 * F / T (cosine), F / T (linear).
    const double slope_bound =
        (shape == RampShape::kCosine ? std::numbers::pi / 2 : 1.0) * p.max_normal_force / p.unload_duration;
    std::array<double, 2> previous = {p.max_normal_force, p.max_normal_force};
    double max_step = 0.0;
    const double dt = 1e-5;
    for (int i = 1; i <= static_cast<int>(2 * p.period / dt); ++i) {
      const GaitState& s = gait.update(i * dt, cmd(CommandType::kNone));
      for (int f = 0; f < 2; ++f) {
        const FootContact& foot = s.feet[static_cast<std::size_t>(f)];
        max_step = std::max(max_step, std::abs(foot.max_normal_force - previous[static_cast<std::size_t>(f)]));
        previous[static_cast<std::size_t>(f)] = foot.max_normal_force;
        EXPECT_GE(foot.max_normal_force, foot.min_normal_force);
        EXPECT_GE(foot.min_normal_force, 0.0);
        if (!foot.in_contact) {
          ASSERT_EQ(foot.max_normal_force, 0.0);
          ASSERT_EQ(foot.min_normal_force, 0.0);
          ASSERT_EQ(s.phase, PhaseKind::kSwing);
        }
        if (s.phase == PhaseKind::kDualSupport) {
          ASSERT_DOUBLE_EQ(foot.max_normal_force, p.max_normal_force);
        }
      }
    }
    // Continuity: no change between two samples exceeds the ramp's largest slope times the sample spacing.
    EXPECT_LE(max_step, slope_bound * dt * 1.001) << "shape " << static_cast<int>(shape);
  }
}

TEST(GaitScheduler, SwingProgressAndPlannerTriggerOncePerSwing) {
  GaitScheduler gait;
  gait.update(0.0, cmd(CommandType::kStepInPlace));
  int triggers = 0;
  double last_progress = 0.0;
  const double dt = 0.002;
  for (int i = 1; i <= static_cast<int>(3 * 0.6 / dt); ++i) {
    const GaitState& s = gait.update(i * dt, cmd(CommandType::kNone));
    if (s.phase == PhaseKind::kSwing) {
      const double progress = s.feet[static_cast<std::size_t>(index(s.phase_foot))].swing_progress;
      EXPECT_GE(progress, 0.0);
      EXPECT_LE(progress, 1.0);
      if (s.footstep_plan_due) {
        ++triggers;
        EXPECT_GE(progress, 0.5);
        EXPECT_LT(last_progress, 0.5);
      }
      last_progress = progress;
    } else {
      EXPECT_FALSE(s.footstep_plan_due);
      last_progress = 0.0;
    }
  }
  EXPECT_EQ(triggers, 6);  // three cycles, two swings each
}

TEST(GaitScheduler, HorizonScheduleMatchesThePhasesLaterReached) {
  constexpr int kSteps = 20;
  const std::uint64_t seed = 0x5eed0001;
  std::mt19937_64 rng(seed);
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::uniform_real_distribution<double> start(0.0, 1.2);
  for (int trial = 0; trial < 20; ++trial) {
    GaitScheduler gait;
    gait.update(0.0, cmd(CommandType::kStepInPlace));
    const double t0 = start(rng);
    gait.update(t0, cmd(CommandType::kNone));
    ContactSchedule<kSteps> schedule;
    ASSERT_TRUE(gait.contactSchedule(0.03, kSteps, schedule));
    ASSERT_EQ(schedule.num_steps, kSteps);
    // Replay: a copy advanced to each sample time must report the same contact state and bounds.
    GaitScheduler replay = gait;
    std::array<std::int64_t, 2> touchdowns = {0, 0};
    std::array<bool, 2> was_in_contact = {gait.state().feet[0].in_contact, gait.state().feet[1].in_contact};
    for (int k = 0; k < kSteps; ++k) {
      const double t = t0 + 0.03 * k;
      // Step the replay through the interval to count touchdowns (swing -> contact transitions).
      for (double tau = t0 + 0.03 * std::max(0, k - 1); tau <= t + 1e-12; tau += 0.001) {
        const GaitState& s = replay.update(std::min(tau, t), cmd(CommandType::kNone));
        for (std::size_t f = 0; f < 2; ++f) {
          if (!was_in_contact[f] && s.feet[f].in_contact) ++touchdowns[f];
          was_in_contact[f] = s.feet[f].in_contact;
        }
      }
      const GaitState& s = replay.update(t, cmd(CommandType::kNone));
      for (std::size_t f = 0; f < 2; ++f) {
        const FootScheduleSample& sample = schedule.steps[static_cast<std::size_t>(k)][f];
        ASSERT_EQ(sample.in_contact, s.feet[f].in_contact) << "k " << k << " foot " << f;
        ASSERT_NEAR(sample.max_normal_force, s.feet[f].max_normal_force, 1e-9);
        ASSERT_NEAR(sample.min_normal_force, s.feet[f].min_normal_force, 1e-9);
        if (sample.in_contact) {
          ASSERT_EQ(sample.touchdowns_ahead, touchdowns[f]) << "k " << k << " foot " << f;
        }
      }
    }
  }
}

TEST(GaitScheduler, StopFinishesTheCycleStandFinishesTheSwing) {
  const GaitParameters p;
  {
    GaitScheduler gait;
    gait.update(0.0, cmd(CommandType::kStepInPlace));
    gait.update(0.1, cmd(CommandType::kStop));  // during the first (right) swing
    EXPECT_TRUE(gait.state().stop_pending);
    const GaitState& before = gait.update(p.period - 1e-4, cmd(CommandType::kNone));
    EXPECT_TRUE(before.stepping);  // second swing and load still run
    const GaitState& after = gait.update(p.period + 1e-6, cmd(CommandType::kNone));
    EXPECT_FALSE(after.stepping);
    EXPECT_EQ(after.phase, PhaseKind::kStand);
    EXPECT_TRUE(after.feet[0].in_contact && after.feet[1].in_contact);
  }
  {
    GaitScheduler gait;
    gait.update(0.0, cmd(CommandType::kStepInPlace));
    gait.update(0.1, cmd(CommandType::kStand));
    const double second_dual = 0.5 * p.period;  // the second dual support starts half a cycle in
    EXPECT_TRUE(gait.update(second_dual - 1e-4, cmd(CommandType::kNone)).stepping);
    EXPECT_FALSE(gait.update(second_dual + 1e-6, cmd(CommandType::kNone)).stepping);
  }
  {
    // A new step command cancels a pending stop.
    GaitScheduler gait;
    gait.update(0.0, cmd(CommandType::kStepInPlace));
    gait.update(0.1, cmd(CommandType::kStop));
    gait.update(0.2, cmd(CommandType::kWalk, Eigen::Vector2d(0.3, 0.0)));
    EXPECT_TRUE(gait.update(p.period + 0.01, cmd(CommandType::kNone)).stepping);
    EXPECT_DOUBLE_EQ(gait.state().commanded_velocity.x(), 0.3);
  }
}

TEST(GaitScheduler, CommandsAndTimeAreValidated) {
  GaitScheduler gait;
  gait.update(0.0, cmd(CommandType::kWalk, Eigen::Vector2d(5.0, 0.0)));
  EXPECT_NEAR(gait.state().commanded_velocity.norm(), GaitParameters{}.max_speed, 1e-12);
  EXPECT_EQ(gait.status().clamped_speed_commands, 1);
  gait.update(0.1, cmd(CommandType::kWalk, Eigen::Vector2d(std::nan(""), 0.0)));
  EXPECT_EQ(gait.status().rejected_commands, 1);
  const GaitState kept = gait.state();
  gait.update(0.05, cmd(CommandType::kNone));  // backwards
  gait.update(std::nan(""), cmd(CommandType::kNone));
  EXPECT_EQ(gait.status().rejected_time_updates, 2);
  EXPECT_EQ(gait.state().time, kept.time);
  EXPECT_EQ(gait.setParameters(GaitParameters{}), ConfigError::kBusy);
  ContactSchedule<20> schedule;
  EXPECT_FALSE(gait.contactSchedule(0.0, 20, schedule));
  EXPECT_FALSE(gait.contactSchedule(std::nan(""), 20, schedule));
  EXPECT_FALSE(gait.contactSchedule(0.03, 21, schedule));
  EXPECT_EQ(schedule.num_steps, 0);
}

TEST(GaitScheduler, BadParametersAreRejectedWithAReason) {
  auto check = [](auto mutate, ConfigError expected) {
    GaitParameters p;
    mutate(p);
    GaitScheduler gait;
    EXPECT_EQ(gait.setParameters(p), expected) << toString(expected);
    EXPECT_EQ(gait.status().last_config_error, expected);
    EXPECT_DOUBLE_EQ(gait.parameters().period, 0.6);  // unchanged
  };
  check([](GaitParameters& p) { p.period = std::nan(""); }, ConfigError::kNonFinite);
  check([](GaitParameters& p) { p.unload_duration = 0.0; }, ConfigError::kNonPositiveTransition);
  check([](GaitParameters& p) { p.dual_support_duration = -0.01; }, ConfigError::kNegativeDualSupport);
  check([](GaitParameters& p) { p.period = 0.2; }, ConfigError::kSwingTooShort);
  check([](GaitParameters& p) { p.min_normal_force = 200.0; }, ConfigError::kBadForceBounds);
  check([](GaitParameters& p) { p.footstep_plan_fraction = 1.0; }, ConfigError::kBadPlanFraction);
  check([](GaitParameters& p) { p.max_speed = -1.0; }, ConfigError::kBadMaxSpeed);
  check([](GaitParameters& p) { p.weight_shift_duration = -0.1; }, ConfigError::kBadWeightShift);
  check([](GaitParameters& p) { p.weight_shift_duration = 11.0; }, ConfigError::kBadWeightShift);
  EXPECT_NE(std::string(toString(ConfigError::kSwingTooShort)).find("swing"), std::string::npos);
}

// The weight shift delays the first cycle by its duration: both feet down, progress 0 -> 1, then the ordinary cycle
// shifted in time (phases, touchdown counts and the MPC's schedule alike); a stand command in it stops at once.
TEST(GaitScheduler, WeightShiftDelaysTheFirstCycle) {
  GaitParameters p;
  p.weight_shift_duration = 0.5;
  GaitScheduler gait;
  ASSERT_EQ(gait.setParameters(p), ConfigError::kNone);
  gait.update(1.0, cmd(CommandType::kStepInPlace));
  const auto phases = recordPhases(gait, 1.0, 1.5 + p.period);
  ASSERT_GE(phases.size(), 9u);
  EXPECT_EQ(phases[0].kind, PhaseKind::kWeightShift);
  EXPECT_EQ(phases[0].foot, p.first_swing_foot);
  EXPECT_EQ(phases[1].kind, PhaseKind::kDualSupport);
  EXPECT_NEAR(phases[1].start, 1.5, 2 * kTick);
  EXPECT_EQ(phases[3].kind, PhaseKind::kSwing);
  EXPECT_NEAR(phases[3].start, 1.5 + p.dual_support_duration + p.unload_duration, 2 * kTick);

  GaitScheduler shifting;
  ASSERT_EQ(shifting.setParameters(p), ConfigError::kNone);
  shifting.update(1.0, cmd(CommandType::kStepInPlace));
  const GaitState& s = shifting.update(1.2, cmd(CommandType::kNone));
  EXPECT_TRUE(s.stepping);
  EXPECT_EQ(s.phase, PhaseKind::kWeightShift);
  EXPECT_NEAR(s.phase_progress, 0.4, 1e-12);
  EXPECT_NEAR(s.phase_duration, 0.5, 1e-12);
  EXPECT_TRUE(s.feet[0].in_contact && s.feet[1].in_contact);
  EXPECT_DOUBLE_EQ(s.feet[0].load_factor, 1.0);
  EXPECT_NEAR(s.time_to_touchdown, 0.3 + p.dual_support_duration + p.unload_duration + p.swingDuration(), 1e-12);
  EXPECT_FALSE(s.footstep_plan_due);
  // The horizon schedule sees the delayed first swing: in contact until the first cycle's swing begins.
  ContactSchedule<20> schedule;
  ASSERT_TRUE(shifting.contactSchedule(0.03, 20, schedule));
  for (int k = 0; k < 20; ++k) {
    const double t = 1.2 + 0.03 * k;
    const bool right_swing = t >= 1.5 + p.dual_support_duration + p.unload_duration &&
                             t < 1.5 + p.dual_support_duration + p.unload_duration + p.swingDuration();
    EXPECT_EQ(schedule.steps[static_cast<std::size_t>(k)][index(Foot::kRight)].in_contact, !right_swing) << k;
  }
  // A stand command during the shift ends stepping at once (there is no swing to finish).
  const GaitState& stood = shifting.update(1.3, cmd(CommandType::kStand));
  EXPECT_FALSE(stood.stepping);
  EXPECT_EQ(stood.phase, PhaseKind::kStand);
}

TEST(GaitScheduler, ZeroDualSupportIsAllowed) {
  GaitParameters p;
  p.dual_support_duration = 0.0;
  GaitScheduler gait;
  ASSERT_EQ(gait.setParameters(p), ConfigError::kNone);
  gait.update(0.0, cmd(CommandType::kStepInPlace));
  const auto phases = recordPhases(gait, 0.0, p.period);
  for (const auto& ph : phases) EXPECT_NE(ph.kind, PhaseKind::kDualSupport);
}

TEST(GaitScheduler, UpdateAndScheduleAllocateNothing) {
  if (!test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable (sanitizer build)";
  GaitScheduler gait;
  ContactSchedule<32> schedule;
  gait.update(0.0, cmd(CommandType::kNone));
  Eigen::internal::set_is_malloc_allowed(false);
  test::AllocationScope scope;
  gait.update(0.002, cmd(CommandType::kWalk, Eigen::Vector2d(0.2, 0.1)));
  for (int i = 2; i < 1000; ++i) {
    gait.update(0.002 * i, cmd(i == 900 ? CommandType::kStop : CommandType::kNone));
    gait.contactSchedule(0.03, 20, schedule);
  }
  const std::size_t allocations = scope.allocations();
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace rmpwbc::gait

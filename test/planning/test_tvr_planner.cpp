// TVR footstep planner on the linear inverted pendulum: the velocity-reversal property (analytic), the prediction
// of the switch state (against numerical integration), stepping-region clamps, and a noisy closed-loop LIP
// simulation over many steps in position and velocity modes, in both stepping regions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <Eigen/Geometry>

#include "firmware/planning/tvr_planner.hpp"
#include "test/support/allocation_counter.hpp"

namespace rmpwbc::planning {
namespace {

using gait::Foot;

constexpr double kG = 9.81;
constexpr double kHeight = 0.45;

// Unbounded region, zero feedback and zero nominal width: the pure TVR law.
TvrParameters pureTvr() {
  TvrParameters p;
  p.kappa.setZero();
  p.nominal_step_width = 0.0;
  p.region.type = SteppingRegionType::kExtended;
  p.region.min_forward = -1e3;
  p.region.max_forward = 1e3;
  p.region.max_outward = 1e3;
  p.region.max_crossing = 1e3;
  p.region.side_by_side_min_width = 0.0;
  p.region.crossing_clearance = 0.0;
  return p;
}

// Independent integration of x'' = w^2 (x - p) (RK4).
LipState integrateLip(LipState s, const Eigen::Vector2d& pivot, double omega, double time, int steps = 2000) {
  const double h = time / steps;
  const double w2 = omega * omega;
  for (int i = 0; i < steps; ++i) {
    const Eigen::Vector2d x = s.position;
    const Eigen::Vector2d v = s.velocity;
    const Eigen::Vector2d k1x = v, k1v = w2 * (x - pivot);
    const Eigen::Vector2d k2x = v + 0.5 * h * k1v, k2v = w2 * (x + 0.5 * h * k1x - pivot);
    const Eigen::Vector2d k3x = v + 0.5 * h * k2v, k3v = w2 * (x + 0.5 * h * k2x - pivot);
    const Eigen::Vector2d k4x = v + h * k3v, k4v = w2 * (x + h * k3x - pivot);
    s.position += h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    s.velocity += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }
  return s;
}

TEST(TvrPlanner, VelocityReversesAtTheChosenTime) {
  const std::uint64_t seed = 20160101;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pos(-0.2, 0.2);
  std::uniform_real_distribution<double> vel(-0.8, 0.8);
  std::uniform_real_distribution<double> reversal(0.15, 0.3);
  std::uniform_real_distribution<double> heading(-3.0, 3.0);
  for (int trial = 0; trial < 100; ++trial) {
    TvrParameters p = pureTvr();
    p.reversal_time = reversal(rng);
    TvrPlanner planner;
    ASSERT_EQ(planner.setParameters(p), TvrError::kNone);
    TvrInput in;
    // One draw per statement (test/lint/check_random_draws.sh), in GCC's former order for the arguments of
    // Eigen::Vector2d(x, y): y first.
    in.com_position.y() = pos(rng);
    in.com_position.x() = pos(rng);
    in.com_velocity.y() = vel(rng);
    in.com_velocity.x() = vel(rng);
    in.stance_foot.y() = pos(rng);
    in.stance_foot.x() = pos(rng);
    in.reference_position.y() = pos(rng);  // ignored with kappa = 0
    in.reference_position.x() = pos(rng);
    in.time_to_switch = 0.114;
    in.heading = heading(rng);
    in.com_height = kHeight;
    TvrOutput out;
    ASSERT_EQ(planner.plan(in, out), TvrStatus::kOk);
    const double omega = std::sqrt(kG / kHeight);
    // Switch state against numerical integration.
    const LipState switched = integrateLip({in.com_position, in.com_velocity}, in.stance_foot, omega, 0.114);
    EXPECT_LT((switched.position - out.switch_state.position).norm(), 1e-9);
    EXPECT_LT((switched.velocity - out.switch_state.velocity).norm(), 1e-9);
    // Rolling about the planned foot for t' brings the CoM velocity to zero (both axes), and it changes sign.
    const LipState at_reversal = integrateLip(out.switch_state, out.steps[0].position, omega, p.reversal_time);
    EXPECT_LT(at_reversal.velocity.norm(), 1e-8) << "trial " << trial;
    const LipState later = propagateLip(out.switch_state, out.steps[0].position, omega, p.reversal_time + 0.05);
    for (int a = 0; a < 2; ++a) {
      if (std::abs(out.switch_state.velocity[a]) > 1e-3) {
        EXPECT_LT(later.velocity[a] * out.switch_state.velocity[a], 0.0);
      }
    }
  }
}

TEST(TvrPlanner, FootstepsStayInTheActiveRegion) {
  const std::uint64_t seed = 77;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pos(-0.5, 0.5);
  std::uniform_real_distribution<double> vel(-3.0, 3.0);
  for (SteppingRegionType type : {SteppingRegionType::kConservative, SteppingRegionType::kExtended}) {
    TvrParameters p;
    p.region.type = type;
    TvrPlanner planner;
    ASSERT_EQ(planner.setParameters(p), TvrError::kNone);
    int clamped = 0;
    int crossed = 0;
    for (int trial = 0; trial < 500; ++trial) {
      TvrInput in;
      // One draw per statement, y first (GCC's former order, as above).
      in.com_position.y() = pos(rng);
      in.com_position.x() = pos(rng);
      in.com_velocity.y() = vel(rng);
      in.com_velocity.x() = vel(rng);
      in.stance_foot.y() = pos(rng);
      in.stance_foot.x() = pos(rng);
      in.swing_foot = trial % 2 == 0 ? Foot::kLeft : Foot::kRight;
      in.time_to_switch = 0.1;
      in.heading = 0.3 * pos(rng);
      TvrOutput out;
      ASSERT_EQ(planner.plan(in, out), TvrStatus::kOk);
      Eigen::Vector2d stance = in.stance_foot;
      const Eigen::Rotation2Dd to_heading(-in.heading);
      for (int k = 0; k < out.num_steps; ++k) {
        const PlannedStep& step = out.steps[static_cast<std::size_t>(k)];
        const Eigen::Vector2d offset = to_heading * (step.position - stance);
        ASSERT_TRUE(inSteppingRegion(p.region, step.foot, offset, 1e-9)) << "trial " << trial << " k " << k;
        clamped += step.clamped ? 1 : 0;
        const double side = step.foot == Foot::kLeft ? 1.0 : -1.0;
        crossed += side * offset.y() < 0.0 ? 1 : 0;
        stance = step.position;
      }
      EXPECT_EQ(out.steps[1].foot, gait::otherFoot(out.steps[0].foot));
    }
    EXPECT_GT(clamped, 0);  // the random states are wild enough to need the clamp
    if (type == SteppingRegionType::kConservative) {
      EXPECT_EQ(crossed, 0);
    } else {
      EXPECT_GT(crossed, 0);  // the extended region is used for leg crossing
    }
  }
}

TEST(SteppingRegion, ClampIsAProjectionOntoTheRegion) {
  const std::uint64_t seed = 31337;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  for (SteppingRegionType type : {SteppingRegionType::kConservative, SteppingRegionType::kExtended}) {
    SteppingRegionParameters p;
    p.type = type;
    ASSERT_EQ(validate(p), RegionError::kNone);
    for (int i = 0; i < 2000; ++i) {
      const Foot foot = i % 2 == 0 ? Foot::kLeft : Foot::kRight;
      // One draw per statement, y first (GCC's former order, as above).
      const double offset_y = u(rng);
      const double offset_x = u(rng);
      Eigen::Vector2d offset(offset_x, offset_y);
      const bool inside = inSteppingRegion(p, foot, offset, 0.0);
      const Eigen::Vector2d original = offset;
      const bool moved = clampToSteppingRegion(p, foot, offset);
      EXPECT_TRUE(inSteppingRegion(p, foot, offset, 1e-12));
      if (inside) {
        EXPECT_FALSE(moved);
        EXPECT_EQ(offset, original);
      }
      Eigen::Vector2d again = offset;
      EXPECT_FALSE(clampToSteppingRegion(p, foot, again));  // idempotent
    }
  }
  SteppingRegionParameters bad;
  bad.min_forward = 0.3;
  EXPECT_EQ(validate(bad), RegionError::kBadForwardLimits);
  bad = SteppingRegionParameters{};
  bad.side_by_side_min_width = 0.5;
  EXPECT_EQ(validate(bad), RegionError::kBadKeepOut);
  bad = SteppingRegionParameters{};
  bad.crossing_clearance = 0.3;
  EXPECT_EQ(validate(bad), RegionError::kBadKeepOut);
}

// The clamp is the Euclidean projection onto the (non-convex) extended region: no admissible point of a fine grid
// is nearer to the planned footstep than the clamped one (up to the grid's half-diagonal).
void expectClampIsTheNearestAdmissiblePoint(const SteppingRegionParameters& p, std::uint64_t seed, double spread) {
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-spread, spread);
  ASSERT_EQ(validate(p), RegionError::kNone);
  constexpr double kStep = 0.002;
  const double slack = kStep * std::sqrt(0.5) + 1e-12;
  for (int i = 0; i < 200; ++i) {
    const Foot foot = i % 2 == 0 ? Foot::kLeft : Foot::kRight;
    // One draw per statement, y first (GCC's former order, as above).
    const double planned_y = u(rng);
    const double planned_x = u(rng);
    const Eigen::Vector2d planned(planned_x, planned_y);
    Eigen::Vector2d clamped = planned;
    clampToSteppingRegion(p, foot, clamped);
    EXPECT_TRUE(inSteppingRegion(p, foot, clamped, 1e-12)) << "clamped " << clamped.transpose();
    const double d_clamp = (clamped - planned).norm();
    double d_best = 1e9;
    for (double x = p.min_forward; x <= p.max_forward + 1e-12; x += kStep) {
      for (double y = -0.45; y <= 0.45 + 1e-12; y += kStep) {
        const Eigen::Vector2d c(x, y);
        if (inSteppingRegion(p, foot, c, 0.0)) d_best = std::min(d_best, (c - planned).norm());
      }
    }
    EXPECT_LE(d_clamp, d_best + slack) << "planned " << planned.transpose() << " clamped " << clamped.transpose();
  }
}

TEST(SteppingRegion, ExtendedClampIsTheNearestAdmissiblePoint) {
  SteppingRegionParameters p;
  p.type = SteppingRegionType::kExtended;
  expectClampIsTheNearestAdmissiblePoint(p, 4242, 0.6);
}

// pat.cfg's keep-out: a trapezoid whose fore-aft half-length grows with the crossing (0.06 + 0.83 c), from the
// legs' capsules. Planned footsteps near the stance foot, where the keep-out is.
SteppingRegionParameters trapezoidRegion() {
  SteppingRegionParameters p;
  p.type = SteppingRegionType::kExtended;
  p.max_crossing = 0.12;
  p.side_by_side_min_width = 0.03;
  p.crossing_clearance = 0.06;
  p.crossing_clearance_slope = 0.83;
  return p;
}

TEST(SteppingRegion, TrapezoidKeepOutClampIsTheNearestAdmissiblePoint) {
  expectClampIsTheNearestAdmissiblePoint(trapezoidRegion(), 777, 0.2);
}

// Hand-computed projections out of the trapezoid, and the rectangle as its zero-slope case.
TEST(SteppingRegion, TrapezoidKeepOutAsksMoreForeAftTheDeeperTheCrossing) {
  const SteppingRegionParameters p = trapezoidRegion();
  // A left swing landing 10 cm across (own side -0.10), 5 cm ahead: inside the keep-out (half-length
  // 0.06 + 0.083 = 0.143). The nearest edge is the slanted one: move along its normal (k, 1)/|(k, 1)| in
  // (own side, x) by the distance (0.143 - 0.05) / sqrt(1 + k^2).
  Eigen::Vector2d offset(0.05, -0.10);
  EXPECT_FALSE(inSteppingRegion(p, Foot::kLeft, offset));
  EXPECT_TRUE(clampToSteppingRegion(p, Foot::kLeft, offset));
  const double k = 0.83;
  const double d = (0.06 + k * 0.10 - 0.05) / std::sqrt(1.0 + k * k);
  EXPECT_NEAR(offset.x(), 0.05 + d / std::sqrt(1.0 + k * k), 1e-12);
  EXPECT_NEAR(offset.y(), -0.10 + d * k / std::sqrt(1.0 + k * k), 1e-12);
  // On the edge: the half-length there equals the new fore-aft offset.
  EXPECT_NEAR(std::abs(offset.x()), 0.06 - k * offset.y(), 1e-12);
  // The same for a right swing, behind the stance foot (mirrored: own side is -y).
  Eigen::Vector2d mirrored(-0.05, 0.10);
  EXPECT_TRUE(clampToSteppingRegion(p, Foot::kRight, mirrored));
  EXPECT_NEAR(mirrored.x(), -offset.x(), 1e-12);
  EXPECT_NEAR(mirrored.y(), -offset.y(), 1e-12);
  // Close beside the stance foot (own side 0.02, level): out across the lateral edge, the nearer one.
  Eigen::Vector2d beside(0.0, 0.02);
  EXPECT_TRUE(clampToSteppingRegion(p, Foot::kLeft, beside));
  EXPECT_DOUBLE_EQ(beside.y(), 0.03);
  EXPECT_DOUBLE_EQ(beside.x(), 0.0);
  // Outside the keep-out nothing moves: 3 cm crossed needs 0.06 + 0.0249 fore-aft; 9 cm is enough.
  Eigen::Vector2d clear(0.09, -0.03);
  EXPECT_TRUE(inSteppingRegion(p, Foot::kLeft, clear));
  EXPECT_FALSE(clampToSteppingRegion(p, Foot::kLeft, clear));
  // Slope 0 is the rectangle: a level crossing goes straight to +-crossing_clearance.
  SteppingRegionParameters rectangle = p;
  rectangle.crossing_clearance_slope = 0.0;
  Eigen::Vector2d level(0.01, -0.10);
  EXPECT_TRUE(clampToSteppingRegion(rectangle, Foot::kLeft, level));
  EXPECT_DOUBLE_EQ(level.x(), 0.06);
  EXPECT_DOUBLE_EQ(level.y(), -0.10);
}

TEST(SteppingRegion, TrapezoidKeepOutMustFitTheBox) {
  SteppingRegionParameters p = trapezoidRegion();
  ASSERT_EQ(validate(p), RegionError::kNone);
  p.crossing_clearance_slope = -0.1;
  EXPECT_EQ(validate(p), RegionError::kBadKeepOut);
  p = trapezoidRegion();
  p.crossing_clearance_slope = 2.5;  // negative half-length at the lateral edge: 0.06 - 2.5 * 0.03
  EXPECT_EQ(validate(p), RegionError::kBadKeepOut);
  p = trapezoidRegion();
  p.max_crossing = 0.3;  // 0.06 + 0.83 * 0.3 = 0.309 > max_forward 0.26
  EXPECT_EQ(validate(p), RegionError::kBadKeepOut);
  p = trapezoidRegion();
  p.crossing_clearance_slope = std::nan("");
  EXPECT_EQ(validate(p), RegionError::kNonFinite);
}

// A crossing footstep beside the stance foot is moved ahead of or behind it by the crossing clearance.
TEST(SteppingRegion, CrossingStepsLandAheadOrBehindTheStanceFoot) {
  SteppingRegionParameters p;
  p.type = SteppingRegionType::kExtended;
  Eigen::Vector2d offset(-0.01, -0.10);  // a left swing crossing 10 cm to the right, 1 cm behind
  EXPECT_TRUE(clampToSteppingRegion(p, Foot::kLeft, offset));
  EXPECT_DOUBLE_EQ(offset.x(), -p.crossing_clearance);
  EXPECT_DOUBLE_EQ(offset.y(), -0.10);
  offset = Eigen::Vector2d(0.0, 0.10);  // a right swing crossing to the left, level with the stance foot: forward
  EXPECT_TRUE(clampToSteppingRegion(p, Foot::kRight, offset));
  EXPECT_DOUBLE_EQ(offset.x(), p.crossing_clearance);
  offset = Eigen::Vector2d(0.0, 0.07);  // a left swing slightly too close side by side: pushed out laterally
  EXPECT_TRUE(clampToSteppingRegion(p, Foot::kLeft, offset));
  EXPECT_DOUBLE_EQ(offset.x(), 0.0);
  EXPECT_DOUBLE_EQ(offset.y(), p.side_by_side_min_width);
  SteppingRegionParameters conservative;
  offset = Eigen::Vector2d(0.0, 0.10);  // the baseline never crosses: back to its own side
  EXPECT_TRUE(clampToSteppingRegion(conservative, Foot::kRight, offset));
  EXPECT_DOUBLE_EQ(offset.y(), -conservative.conservative_min_width);
}

struct ClosedLoopResult {
  double max_speed = 0.0;
  double max_distance = 0.0;             // |CoM - reference| over the run
  Eigen::Vector2d final_error = Eigen::Vector2d::Zero();   // mean over the last steps of (CoM - reference) at switch
  Eigen::Vector2d mean_velocity = Eigen::Vector2d::Zero(); // over the last steps
};

// LIP simulation at 1 ms (RK4, independent of the planner's closed form) with velocity noise on the plant and
// position/velocity noise on the measurement the planner sees. The foot lands where the planner put it.
ClosedLoopResult runClosedLoop(const TvrParameters& p, const Eigen::Vector2d& command, std::uint64_t seed,
                               int steps, Eigen::Vector2d initial_velocity) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> plant(0.0, 0.01);      // m/s per sqrt(s)-ish kick each ms
  // Measurement noise of a motion-capture velocity (the planner is sensitive to it: about 0.47 m of footstep per
  // m/s of velocity error, and a footstep error of 1 cm grows to ~9 cm/s in one step; see planning/README.md).
  std::normal_distribution<double> measure_x(0.0, 0.002); // m
  std::normal_distribution<double> measure_v(0.0, 0.01);  // m/s
  TvrPlanner planner;
  EXPECT_EQ(planner.setParameters(p), TvrError::kNone);
  const double omega = std::sqrt(kG / kHeight);
  const double step_time = 0.3;
  const double swing = 0.228;
  const double plan_at = step_time - 0.5 * swing;  // mid-swing, measured from the switch
  const double dt = 0.001;
  // The right foot has just landed; on the nominal orbit the CoM would be midway moving right at about 0.25 m/s
  // (callers add their disturbance to that).
  LipState s{Eigen::Vector2d(0.0, 0.0), initial_velocity};
  Eigen::Vector2d stance(0.0, -0.09);  // right foot stands, left swings first
  Foot swing_foot = Foot::kLeft;
  double time = 0.0;
  Eigen::Vector2d reference(0.0, 0.0);  // moves with the command
  ClosedLoopResult result;
  Eigen::Vector2d start_position = Eigen::Vector2d::Zero();
  const int tail = 20;
  for (int k = 0; k < steps; ++k) {
    Eigen::Vector2d planned = stance;
    // Commands are ramped in over 2 s as a command filter would (a step from rest to full speed asks TVR for
    // footsteps beyond the step limits).
    const double ramp = std::min(1.0, time / 2.0);
    for (int i = 0; i < static_cast<int>(std::lround(step_time / dt)); ++i) {
      if (i == static_cast<int>(std::lround(plan_at / dt))) {
        TvrInput in;
        // One draw per statement, y first (GCC's former order, as above).
        const double error_y = measure_x(rng);
        const double error_x = measure_x(rng);
        in.com_position = s.position + Eigen::Vector2d(error_x, error_y);
        const double error_vy = measure_v(rng);
        const double error_vx = measure_v(rng);
        in.com_velocity = s.velocity + Eigen::Vector2d(error_vx, error_vy);
        in.com_height = kHeight;
        in.stance_foot = stance;
        in.swing_foot = swing_foot;
        in.time_to_switch = step_time - plan_at;
        in.step_duration = step_time;
        in.reference_position = reference;
        in.commanded_velocity = ramp * command;
        TvrOutput out;
        EXPECT_EQ(planner.plan(in, out, 1), TvrStatus::kOk);
        planned = out.steps[0].position;
      }
      s = integrateLip(s, stance, omega, dt, 1);
      const double disturbance_y = plant(rng);
      const double disturbance_x = plant(rng);
      s.velocity += std::sqrt(dt) * Eigen::Vector2d(disturbance_x, disturbance_y);
      reference += ramp * command * dt;
      time += dt;
      result.max_speed = std::max(result.max_speed, s.velocity.norm());
      result.max_distance = std::max(result.max_distance, (s.position - reference).norm());
    }
    stance = planned;  // touchdown: the pivot switches
    swing_foot = gait::otherFoot(swing_foot);
    if (k == steps - tail) start_position = s.position;
    if (k >= steps - tail) result.final_error += (s.position - reference) / tail;
  }
  result.mean_velocity = (s.position - start_position) / ((tail - 1) * step_time);
  return result;
}

TEST(TvrPlanner, ClosedLoopLipConvergesToTheCommandedPosition) {
  for (SteppingRegionType type : {SteppingRegionType::kConservative, SteppingRegionType::kExtended}) {
    TvrParameters p;
    p.region.type = type;
    for (std::uint64_t seed = 1000; seed < 1005; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed) + " region " + std::to_string(static_cast<int>(type)));
    const ClosedLoopResult r = runClosedLoop(p, Eigen::Vector2d::Zero(), seed, 100, Eigen::Vector2d(0.15, -0.15));
    EXPECT_LT(r.max_speed, 1.5);
    EXPECT_LT(r.max_distance, 0.4);
    EXPECT_LT(r.final_error.norm(), 0.03) << r.final_error.transpose();
    EXPECT_LT(r.mean_velocity.norm(), 0.03) << r.mean_velocity.transpose();
    }
  }
}

TEST(TvrPlanner, ClosedLoopLipConvergesToTheCommandedVelocity) {
  for (const Eigen::Vector2d& command : {Eigen::Vector2d(0.3, 0.0), Eigen::Vector2d(-0.2, 0.1),
                                         Eigen::Vector2d(0.4, -0.1)}) {
    TvrParameters p;
    for (std::uint64_t seed = 2000; seed < 2005; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const ClosedLoopResult r = runClosedLoop(p, command, seed, 100, Eigen::Vector2d(0.0, -0.25));
    EXPECT_LT((r.mean_velocity - command).norm(), 0.03)
        << "command " << command.transpose() << " got " << r.mean_velocity.transpose();
    EXPECT_LT(r.max_distance, 0.4);
    EXPECT_LT(r.final_error.norm(), 0.05) << r.final_error.transpose();
    }
  }
}

TEST(TvrPlanner, InvalidInputGivesASafeFootstepAndParametersAreValidated) {
  TvrPlanner planner;
  TvrInput in;
  in.stance_foot = Eigen::Vector2d(0.0, 0.09);
  in.swing_foot = Foot::kRight;
  in.com_velocity.x() = std::nan("");
  TvrOutput out;
  EXPECT_EQ(planner.plan(in, out), TvrStatus::kInvalidInput);
  EXPECT_TRUE(out.steps[0].position.allFinite());
  EXPECT_LT(out.steps[0].position.y(), in.stance_foot.y());  // a right foot goes to the right
  in.com_velocity.x() = 0.0;
  in.com_height = 0.0;
  EXPECT_EQ(planner.plan(in, out), TvrStatus::kInvalidInput);
  TvrParameters p;
  p.kappa.x() = 0.2;
  EXPECT_EQ(planner.setParameters(p), TvrError::kBadKappa);
  p = TvrParameters{};
  p.reversal_time = 0.0;
  EXPECT_EQ(planner.setParameters(p), TvrError::kBadReversalTime);
  p = TvrParameters{};
  p.region.max_outward = 0.05;
  EXPECT_EQ(planner.setParameters(p), TvrError::kBadRegion);
}

TEST(TvrPlanner, PlanAllocatesNothing) {
  if (!test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable (sanitizer build)";
  TvrPlanner planner;
  TvrInput in;
  in.com_velocity = Eigen::Vector2d(0.1, 0.2);
  TvrOutput out;
  Eigen::internal::set_is_malloc_allowed(false);
  test::AllocationScope scope;
  for (int i = 0; i < 100; ++i) {
    in.swing_foot = i % 2 == 0 ? Foot::kLeft : Foot::kRight;
    planner.plan(in, out);
  }
  const std::size_t allocations = scope.allocations();
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace rmpwbc::planning

// The walking command's shaper (firmware/control/velocity_command.hpp): every rule of its header, the ramp to zero
// after a timeout to the tick, bit-identical repeated runs, and no allocation.
#include "firmware/control/velocity_command.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "test/support/allocation_counter.hpp"

namespace rmpwbc::control {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kDt = 0.002;

VelocityCommandLimits limits() {
  VelocityCommandLimits l;
  l.max_vx_forward = 0.3;
  l.max_vx_backward = 0.2;
  l.max_vy = 0.15;
  l.max_yaw_rate = 0.5;
  l.deadband_linear = 0.02;
  l.deadband_yaw = 0.05;
  l.max_linear_accel = 0.7;  // 0.0014 m/s per tick: 0.3 m/s takes 214.3 ticks (no integer boundary to round at)
  l.max_yaw_accel = 1.3;     // 0.0026 rad/s per tick
  return l;
}

VelocityCommandInput request(double vx, double vy, double wz, double valid_until = kInf) {
  return VelocityCommandInput{vx, vy, wz, valid_until};
}

ShapedVelocityCommand target(const VelocityCommandInput& in, double now = 0.0) {
  VelocityCommandStatus s;
  return velocityCommandTarget(limits(), in, now, s);
}

TEST(VelocityCommandLimits, DefaultsAndTheTestLimitsAreValid) {
  EXPECT_EQ(VelocityCommandLimits{}.validate(), nullptr);
  EXPECT_EQ(limits().validate(), nullptr);
}

TEST(VelocityCommandLimits, RefusesNegativeNonFiniteAndZeroAcceleration) {
  const auto bad = [](auto change) {
    VelocityCommandLimits l = limits();
    change(l);
    return l.validate();
  };
  EXPECT_NE(bad([](auto& l) { l.max_vx_forward = -0.1; }), nullptr);
  EXPECT_NE(bad([](auto& l) { l.max_vx_backward = kNan; }), nullptr);
  EXPECT_NE(bad([](auto& l) { l.max_vy = kInf; }), nullptr);
  EXPECT_NE(bad([](auto& l) { l.max_yaw_rate = 11.0; }), nullptr);
  EXPECT_NE(bad([](auto& l) { l.deadband_linear = -1e-9; }), nullptr);
  EXPECT_NE(bad([](auto& l) { l.deadband_yaw = kNan; }), nullptr);
  EXPECT_NE(bad([](auto& l) { l.max_linear_accel = 0.0; }), nullptr);
  EXPECT_NE(bad([](auto& l) { l.max_yaw_accel = 0.0; }), nullptr);
  EXPECT_NE(bad([](auto& l) { l.max_yaw_accel = -2.0; }), nullptr);
  // A zero maximum disables an axis: allowed.
  EXPECT_EQ(bad([](auto& l) { l.max_vy = 0.0; }), nullptr);
  const char* why = bad([](auto& l) { l.max_linear_accel = 0.0; });
  ASSERT_NE(why, nullptr);
  EXPECT_NE(std::strstr(why, "max_linear_accel"), nullptr) << why;
}

TEST(VelocityCommandShaper, SetLimitsKeepsTheOldOnesWhenInvalid) {
  VelocityCommandShaper shaper;
  ASSERT_EQ(shaper.setLimits(limits()), nullptr);
  VelocityCommandLimits bad = limits();
  bad.max_vx_forward = kNan;
  EXPECT_NE(shaper.setLimits(bad), nullptr);
  EXPECT_EQ(shaper.limits().max_vx_forward, 0.3);
}

TEST(VelocityCommandTarget, ClampsForwardAndBackwardSeparately) {
  VelocityCommandStatus s;
  EXPECT_EQ(velocityCommandTarget(limits(), request(0.8, 0, 0), 0.0, s).target_vx, 0.3);
  EXPECT_EQ(s.clamped_axes, kAxisVx);
  EXPECT_EQ(velocityCommandTarget(limits(), request(-0.8, 0, 0), 0.0, s).target_vx, -0.2);
  EXPECT_EQ(s.clamped_axes, kAxisVx);
  // Backward 0.21 - 0.02 = 0.19: inside the backward limit, not clamped.
  EXPECT_DOUBLE_EQ(velocityCommandTarget(limits(), request(-0.21, 0, 0), 0.0, s).target_vx, -0.19);
  EXPECT_EQ(s.clamped_axes, 0);
}

TEST(VelocityCommandTarget, ClampsSidewaysAndYawSymmetrically) {
  VelocityCommandStatus s;
  ShapedVelocityCommand t = velocityCommandTarget(limits(), request(0, 1.0, -3.0), 0.0, s);
  EXPECT_EQ(t.target_vy, 0.15);
  EXPECT_EQ(t.target_yaw_rate, -0.5);
  EXPECT_EQ(s.clamped_axes, kAxisVy | kAxisYaw);
  t = velocityCommandTarget(limits(), request(0, -1.0, 3.0), 0.0, s);
  EXPECT_EQ(t.target_vy, -0.15);
  EXPECT_EQ(t.target_yaw_rate, 0.5);
}

TEST(VelocityCommandTarget, TheMaximumIsReachableBecauseTheDeadbandComesFirst) {
  // Exactly max + band gives exactly the maximum, unclamped; anything beyond gives it clamped.
  VelocityCommandStatus s;
  EXPECT_DOUBLE_EQ(velocityCommandTarget(limits(), request(0.32, 0, 0), 0.0, s).target_vx, 0.3);
  EXPECT_EQ(velocityCommandTarget(limits(), request(0.5, 0, 0), 0.0, s).target_vx, 0.3);
}

TEST(VelocityCommandTarget, DeadbandIsZeroInsideAndContinuousOutside) {
  VelocityCommandStatus s;
  ShapedVelocityCommand t = velocityCommandTarget(limits(), request(0.015, -0.02, 0.049), 0.0, s);
  EXPECT_EQ(t.target_vx, 0.0);
  EXPECT_EQ(t.target_vy, 0.0);
  EXPECT_EQ(t.target_yaw_rate, 0.0);
  EXPECT_EQ(s.deadband_axes, kAxisVx | kAxisVy | kAxisYaw);
  // A zero request is not "in the deadband" (nothing was suppressed).
  velocityCommandTarget(limits(), request(0, 0, 0), 0.0, s);
  EXPECT_EQ(s.deadband_axes, 0);
  // Just outside the band: the band is subtracted, so the target starts from zero.
  for (double eps : {1e-9, 1e-6, 1e-3}) {
    t = target(request(0.02 + eps, -(0.02 + eps), 0.05 + eps));
    EXPECT_NEAR(t.target_vx, eps, 1e-15);
    EXPECT_NEAR(t.target_vy, -eps, 1e-15);
    EXPECT_NEAR(t.target_yaw_rate, eps, 1e-15);
  }
  // Continuity: a fine sweep across the band never jumps more than the sweep's step.
  double previous = target(request(-0.1, 0, 0)).target_vx;
  for (int i = 1; i <= 2000; ++i) {
    const double v = -0.1 + 1e-4 * i;
    const double now = target(request(v, 0, 0)).target_vx;
    EXPECT_LE(std::fabs(now - previous), 1e-4 + 1e-12) << "at " << v;
    previous = now;
  }
}

TEST(VelocityCommandTarget, StaleAfterValidUntilAndValidUpToIt) {
  VelocityCommandStatus s;
  EXPECT_EQ(velocityCommandTarget(limits(), request(0.2, 0, 0, 1.0), 1.0, s).target_vx, 0.2 - 0.02);
  EXPECT_FALSE(s.stale);
  EXPECT_EQ(velocityCommandTarget(limits(), request(0.2, 0, 0, 1.0), std::nextafter(1.0, 2.0), s).target_vx, 0.0);
  EXPECT_TRUE(s.stale);
  EXPECT_FALSE(s.rejected);
  // +infinity: valid until replaced.
  velocityCommandTarget(limits(), request(0.2, 0, 0, kInf), 1e9, s);
  EXPECT_FALSE(s.stale);
  // A NaN clock cannot prove freshness.
  velocityCommandTarget(limits(), request(0.2, 0, 0, kInf), kNan, s);
  EXPECT_TRUE(s.stale);
}

TEST(VelocityCommandTarget, NonFiniteRequestsAreRejectedAsStale) {
  for (const VelocityCommandInput& in : {request(kNan, 0, 0), request(0, kInf, 0), request(0, 0, -kInf),
                                         request(0.1, 0, 0, kNan), request(0.1, 0, 0, -kInf)}) {
    VelocityCommandStatus s;
    const ShapedVelocityCommand t = velocityCommandTarget(limits(), in, 0.0, s);
    EXPECT_TRUE(s.rejected);
    EXPECT_TRUE(s.stale);
    EXPECT_EQ(t.target_vx, 0.0);
    EXPECT_EQ(t.target_vy, 0.0);
    EXPECT_EQ(t.target_yaw_rate, 0.0);
  }
}

TEST(VelocityCommandShaper, AStepOfTheRequestIsARampAtTheAccelerationLimit) {
  VelocityCommandShaper shaper;
  ASSERT_EQ(shaper.setLimits(limits()), nullptr);
  const double step = 0.7 * kDt;
  const VelocityCommandInput in = request(0.5, 0, 0);  // clamped to 0.3
  double previous = 0.0;
  int ticks = 0;
  while (shaper.output().vx != 0.3 && ticks < 10000) {
    const auto& out = shaper.update(in, ticks * kDt, kDt);
    ++ticks;
    EXPECT_LE(out.vx - previous, step * (1 + 1e-12));
    EXPECT_GE(out.vx, previous);
    if (out.vx != 0.3) {
      EXPECT_TRUE(shaper.status().ramping);
    }
    previous = out.vx;
  }
  EXPECT_EQ(ticks, static_cast<int>(std::ceil(0.3 / step)));  // 215
  EXPECT_FALSE(shaper.status().ramping);
  EXPECT_EQ(shaper.status().clamped_axes, kAxisVx);
  // Held on target afterwards.
  shaper.update(in, ticks * kDt, kDt);
  EXPECT_EQ(shaper.output().vx, 0.3);
}

TEST(VelocityCommandShaper, TheLinearLimitIsOnTheVector) {
  VelocityCommandShaper shaper;
  ASSERT_EQ(shaper.setLimits(limits()), nullptr);
  const auto& out = shaper.update(request(0.3, 0.15, 0), 0.0, kDt);
  EXPECT_NEAR(std::hypot(out.vx, out.vy), 0.7 * kDt, 1e-15);
  // Straight toward the target: the direction of (0.28, 0.13).
  EXPECT_NEAR(out.vy / out.vx, 0.13 / 0.28, 1e-12);
}

TEST(VelocityCommandShaper, YawRampsOnItsOwnLimitInExactSteps) {
  VelocityCommandShaper shaper;
  ASSERT_EQ(shaper.setLimits(limits()), nullptr);
  for (int k = 1; k <= 10; ++k) {
    shaper.update(request(0, 0, -0.5), k * kDt, kDt);
    EXPECT_DOUBLE_EQ(shaper.output().yaw_rate, -k * 1.3 * kDt);
  }
  EXPECT_EQ(shaper.output().vx, 0.0);
}

// A request valid until 1.0 s, then silence: the output stays at the target to 1.0 s, starts down on the first
// tick after it and reaches zero exactly ceil(v / (a dt)) ticks later, never faster.
TEST(VelocityCommandShaper, RampsToZeroAfterTheTimeoutToTheTick) {
  VelocityCommandShaper shaper;
  ASSERT_EQ(shaper.setLimits(limits()), nullptr);
  const VelocityCommandInput in = request(0.32, 0, 0.55, 1.0);  // targets 0.3 m/s and 0.5 rad/s
  int k = 0;
  for (; k * kDt <= 1.0; ++k) shaper.update(in, k * kDt, kDt);
  ASSERT_EQ(shaper.output().vx, 0.3);
  ASSERT_EQ(shaper.output().yaw_rate, 0.5);
  // k * kDt is now past 1.0 (the first stale tick).
  const int first_stale = k;
  int vx_zero_at = -1, wz_zero_at = -1;
  double previous = 0.3;
  for (; k < first_stale + 1000; ++k) {
    const auto& out = shaper.update(in, k * kDt, kDt);
    EXPECT_TRUE(shaper.status().stale);
    EXPECT_GE(previous - out.vx, 0.0);
    EXPECT_LE(previous - out.vx, 0.7 * kDt * (1 + 1e-12));
    previous = out.vx;
    if (out.vx == 0.0 && vx_zero_at < 0) vx_zero_at = k - first_stale + 1;
    if (out.yaw_rate == 0.0 && wz_zero_at < 0) wz_zero_at = k - first_stale + 1;
  }
  EXPECT_EQ(vx_zero_at, static_cast<int>(std::ceil(0.3 / (0.7 * kDt))));  // 215 ticks: 0.43 s
  EXPECT_EQ(wz_zero_at, static_cast<int>(std::ceil(0.5 / (1.3 * kDt))));  // 193 ticks
  EXPECT_EQ(shaper.status().stale_ticks, 1000u);
  EXPECT_FALSE(shaper.status().ramping);
}

TEST(VelocityCommandShaper, RejectedRequestsRampToZeroAndAreCounted) {
  VelocityCommandShaper shaper;
  ASSERT_EQ(shaper.setLimits(limits()), nullptr);
  for (int k = 0; k < 400; ++k) shaper.update(request(0.3, 0, 0), k * kDt, kDt);
  ASSERT_EQ(shaper.output().vx, 0.3 - 0.02);
  shaper.update(request(kNan, 0, 0), 400 * kDt, kDt);
  EXPECT_TRUE(shaper.status().rejected);
  EXPECT_EQ(shaper.status().rejected_inputs, 1u);
  EXPECT_NEAR(shaper.output().vx, 0.28 - 0.7 * kDt, 1e-15);  // one step down, not a jump
  shaper.update(request(0.1, kInf, 0), 401 * kDt, kDt);
  EXPECT_EQ(shaper.status().rejected_inputs, 2u);
}

TEST(VelocityCommandShaper, ABadTimeStepHoldsTheOutput) {
  VelocityCommandShaper shaper;
  ASSERT_EQ(shaper.setLimits(limits()), nullptr);
  shaper.update(request(0.3, 0, 0), 0.0, kDt);
  const double held = shaper.output().vx;
  for (double dt : {0.0, -kDt, kNan, kInf}) shaper.update(request(0.3, 0, 0), 0.0, dt);
  EXPECT_EQ(shaper.output().vx, held);
  EXPECT_EQ(shaper.status().rejected_time_steps, 4u);
}

TEST(VelocityCommandShaper, ResetClearsOutputAndCounters) {
  VelocityCommandShaper shaper;
  ASSERT_EQ(shaper.setLimits(limits()), nullptr);
  shaper.update(request(kNan, 0, 0), 0.0, kDt);
  shaper.update(request(0.3, 0.1, 0.3), 0.0, kDt);
  shaper.reset();
  EXPECT_EQ(shaper.output().vx, 0.0);
  EXPECT_EQ(shaper.output().yaw_rate, 0.0);
  EXPECT_EQ(shaper.status().rejected_inputs, 0u);
  EXPECT_EQ(shaper.limits().max_vx_forward, 0.3);  // the limits stay
}

// A seeded random command sequence (sticks moving, timeouts, NaN): repeated runs give the same bits, and the output
// never moves faster than the limits allow.
std::vector<ShapedVelocityCommand> randomRun(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> speed(-1.0, 1.0);
  std::uniform_int_distribution<int> event(0, 99);
  VelocityCommandShaper shaper;
  shaper.setLimits(limits());
  std::vector<ShapedVelocityCommand> out;
  VelocityCommandInput in{};
  for (int k = 0; k < 20000; ++k) {
    const double now = k * kDt;
    const int e = event(rng);
    if (e < 3) {
      const double vx = speed(rng);
      const double vy = speed(rng);
      const double wz = speed(rng);
      const double lifetime = 0.5 * (speed(rng) + 1.0);
      in = request(vx, vy, wz, now + lifetime);
    } else if (e == 3) {
      in = request(kNan, 0.0, 0.0, now + 1.0);
    }
    out.push_back(shaper.update(in, now, kDt));
  }
  return out;
}

TEST(VelocityCommandShaper, RepeatedRunsAreBitIdenticalAndNeverStep) {
  const std::uint64_t seed = 26;
  SCOPED_TRACE(testing::Message() << "seed " << seed);
  const auto a = randomRun(seed);
  const auto b = randomRun(seed);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(ShapedVelocityCommand)), 0);
  for (std::size_t k = 1; k < a.size(); ++k) {
    EXPECT_LE(std::hypot(a[k].vx - a[k - 1].vx, a[k].vy - a[k - 1].vy), 0.7 * kDt * (1 + 1e-12)) << "tick " << k;
    EXPECT_LE(std::fabs(a[k].yaw_rate - a[k - 1].yaw_rate), 1.3 * kDt * (1 + 1e-12)) << "tick " << k;
    EXPECT_LE(a[k].vx, 0.3);
    EXPECT_GE(a[k].vx, -0.2);
    EXPECT_LE(std::fabs(a[k].vy), 0.15);
    EXPECT_LE(std::fabs(a[k].yaw_rate), 0.5);
  }
}

TEST(VelocityCommandShaper, UpdateDoesNotAllocate) {
  if (!test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable (sanitizer build)";
  VelocityCommandShaper shaper;
  ASSERT_EQ(shaper.setLimits(limits()), nullptr);
  test::AllocationScope scope;
  for (int k = 0; k < 1000; ++k) shaper.update(request(k % 7 == 0 ? kNan : 0.3, 0.1, 0.2, 1.0), k * kDt, kDt);
  EXPECT_EQ(scope.allocations(), 0u);
}

}  // namespace
}  // namespace rmpwbc::control

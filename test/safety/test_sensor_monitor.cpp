// The sensor monitor: each untrusted input raises its fault bit and is replaced by the last good value, so no NaN
// or stale value reaches the estimator; healthy noisy samples raise nothing. No allocation.
#include "firmware/safety/sensor_monitor.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

#include "test/support/allocation_counter.hpp"

namespace rmpwbc::safety {
namespace {

constexpr int kJoints = 6;
using Frame = io::SensorFrame<kJoints>;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A healthy, noisy frame at tick k (seeded): like the simulator's IMU, every sample differs in its last bits.
Frame healthy(int k, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, 0.003);
  Frame f;
  f.timestamp_ns = 2'000'000LL * k;
  f.imu.valid = true;
  f.imu.timestamp_ns = f.timestamp_ns - 2'000'000;
  f.imu.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.01 + noise(rng), Eigen::Vector3d::UnitX()));
  // One draw per statement (test/lint/check_random_draws.sh), in GCC's former order for the arguments of
  // Eigen::Vector3d(x, y, z): z first.
  f.imu.angular_velocity.z() = noise(rng);
  f.imu.angular_velocity.y() = noise(rng);
  f.imu.angular_velocity.x() = noise(rng);
  f.imu.linear_acceleration.z() = 9.81 + noise(rng);
  f.imu.linear_acceleration.y() = noise(rng);
  f.imu.linear_acceleration.x() = noise(rng);
  f.mocap.valid = true;
  f.mocap.position = Eigen::Vector3d(0.0, 0.0, 0.45);
  for (int j = 0; j < kJoints; ++j) f.joint_position[j] = 0.1 * j + noise(rng);
  return f;
}

TEST(SensorMonitor, HealthyNoisySamplesRaiseNothing) {
  std::mt19937_64 rng(7);
  SensorMonitor<kJoints> m;
  for (int k = 0; k < 1000; ++k) {
    Frame f = healthy(k, rng);
    const Frame before = f;
    m.check(f);
    ASSERT_EQ(f.fault_flags, 0u) << "tick " << k << " (seed 7)";
    EXPECT_EQ(f.imu.angular_velocity, before.imu.angular_velocity);
  }
}

TEST(SensorMonitor, EachBadImuIsFlaggedAndTheLastGoodSampleHeld) {
  struct Case {
    const char* name;
    void (*spoil)(Frame&);
    std::uint32_t bit;
  };
  const Case cases[] = {
      {"silent", [](Frame& f) { f.imu.valid = false; }, io::kFaultImuStale},
      {"older timestamp", [](Frame& f) { f.imu.timestamp_ns -= 10'000'000; }, io::kFaultImuStale},
      {"nan rate", [](Frame& f) { f.imu.angular_velocity.y() = kNaN; }, io::kFaultImuInvalid},
      {"inf accel", [](Frame& f) { f.imu.linear_acceleration.x() = std::numeric_limits<double>::infinity(); },
       io::kFaultImuInvalid},
      {"nan quaternion", [](Frame& f) { f.imu.orientation.w() = kNaN; }, io::kFaultImuInvalid},
      {"non-unit quaternion", [](Frame& f) { f.imu.orientation.coeffs() *= 1.01; }, io::kFaultImuInvalid},
      {"rate beyond range", [](Frame& f) { f.imu.angular_velocity.z() = 25.0; }, io::kFaultImuInvalid},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    std::mt19937_64 rng(11);
    SensorMonitor<kJoints> m;
    Frame good = healthy(0, rng);
    m.check(good);
    Frame bad = healthy(1, rng);
    c.spoil(bad);
    m.check(bad);
    EXPECT_EQ(bad.fault_flags & c.bit, c.bit);
    EXPECT_EQ(bad.imu.angular_velocity, good.imu.angular_velocity);  // held
    EXPECT_TRUE(bad.imu.orientation.coeffs().allFinite());
  }
}

TEST(SensorMonitor, AFrozenImuIsFlaggedAfterItsTicks) {
  std::mt19937_64 rng(3);
  SensorMonitor<kJoints> m;
  Frame first = healthy(0, rng);
  m.check(first);
  const io::ImuSample stuck = first.imu;
  const int n = SensorMonitorLimits{}.frozen_ticks;
  for (int k = 1; k <= n; ++k) {
    Frame f = healthy(k, rng);
    f.imu = stuck;  // the driver re-delivers its last packet
    m.check(f);
    EXPECT_EQ((f.fault_flags & io::kFaultImuFrozen) != 0, k >= n) << "tick " << k;
  }
  // A fresh sample clears it.
  Frame fresh = healthy(n + 1, rng);
  m.check(fresh);
  EXPECT_EQ(fresh.fault_flags, 0u);
}

TEST(SensorMonitor, NonFiniteJointsAndMocapAreFlaggedAndNeverPassed) {
  std::mt19937_64 rng(5);
  SensorMonitor<kJoints> m;
  Frame good = healthy(0, rng);
  m.check(good);
  Frame bad = healthy(1, rng);
  bad.joint_velocity[3] = kNaN;
  bad.mocap.velocity.x() = kNaN;
  m.check(bad);
  EXPECT_EQ(bad.fault_flags & io::kFaultJointInvalid, io::kFaultJointInvalid);
  EXPECT_EQ(bad.joint_fault[3] & io::kFaultJointInvalid, io::kFaultJointInvalid);
  EXPECT_EQ(bad.joint_position[3], good.joint_position[3]);
  EXPECT_TRUE(bad.joint_velocity.allFinite());
  EXPECT_EQ(bad.fault_flags & io::kFaultMocapInvalid, io::kFaultMocapInvalid);
  EXPECT_FALSE(bad.mocap.valid);  // the controller falls back to its estimate
  Frame lost = healthy(2, rng);
  lost.mocap.valid = false;
  m.check(lost);
  EXPECT_EQ(lost.fault_flags, static_cast<std::uint32_t>(io::kFaultMocapStale));
}

// Joint 2 reads its motor's full-scale velocity (+16.5 rad/s, flagged saturated by the driver) from tick 1 on, at
// 500 Hz, while its position moves at `speed`; returns the first tick flagged implausible (-1: none in 40 ticks).
int firstImplausibleTick(double speed, int saturated_ticks = 40) {
  std::mt19937_64 rng(3);
  SensorMonitor<kJoints> m;
  for (int k = 0; k < 41; ++k) {
    Frame f = healthy(k, rng);
    const bool saturated = k >= 1 && k <= saturated_ticks;
    f.joint_position[2] = 0.2 + speed * 0.002 * std::max(0, k - 1);
    if (saturated) {
      f.joint_velocity[2] = 16.5;
      f.joint_fault[2] |= io::kFaultJointVelocitySaturated;
      f.fault_flags |= io::kFaultJointVelocitySaturated;
    }
    m.check(f);
    for (int j = 0; j < kJoints; ++j) {
      if (j == 2) continue;
      EXPECT_EQ(f.joint_fault[j] & io::kFaultJointVelocityImplausible, 0u) << "joint " << j;
    }
    if ((f.joint_fault[2] & io::kFaultJointVelocityImplausible) != 0) {
      EXPECT_NE(f.fault_flags & io::kFaultJointVelocityImplausible, 0u);
      return k;
    }
  }
  return -1;
}

TEST(SensorMonitor, ASaturatedVelocityThePositionFollowsIsNoFault) {
  EXPECT_EQ(firstImplausibleTick(16.5), -1);  // exactly at full scale
  EXPECT_EQ(firstImplausibleTick(30.0), -1);  // faster than the reply can say: "at least" holds
  EXPECT_EQ(firstImplausibleTick(8.5), -1);   // just over half: the filter-lag allowance
}

TEST(SensorMonitor, ASaturatedVelocityWithoutTheTravelIsFlaggedAfterTheWindow) {
  // Standing still: judged at 10 ms (tick 1 starts the run; 5 ticks of 2 ms later the window is full).
  EXPECT_EQ(firstImplausibleTick(0.0), 6);
  EXPECT_EQ(firstImplausibleTick(7.5), 6);    // under half the implied travel
  EXPECT_EQ(firstImplausibleTick(-16.5), 6);  // moving the other way
  // A saturated run shorter than the window is never judged.
  EXPECT_EQ(firstImplausibleTick(0.0, 4), -1);
}

TEST(SensorMonitor, ASaturatedRunStartsAfreshAfterAnUnsaturatedReading) {
  std::mt19937_64 rng(5);
  SensorMonitor<kJoints> m;
  // Saturated for 4 ticks, one unsaturated reading, then saturated again with the joint still: the second run is
  // judged on its own 10 ms, not on the first run's.
  for (int k = 0; k < 12; ++k) {
    Frame f = healthy(k, rng);
    if (k != 4) {
      f.joint_velocity[0] = -50.0;
      f.joint_fault[0] |= io::kFaultJointVelocitySaturated;
    }
    m.check(f);
    const bool flagged = (f.joint_fault[0] & io::kFaultJointVelocityImplausible) != 0;
    EXPECT_EQ(flagged, k >= 10) << "tick " << k;
  }
}

TEST(SensorMonitor, CheckAllocatesNothing) {
  if (!test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable under sanitizers";
  std::mt19937_64 rng(1);
  std::array<Frame, 64> frames{};
  for (int k = 0; k < 64; ++k) frames[static_cast<std::size_t>(k)] = healthy(k, rng);
  frames[10].imu.angular_velocity.x() = kNaN;
  frames[20].joint_position[0] = kNaN;
  SensorMonitor<kJoints> m;
  Eigen::internal::set_is_malloc_allowed(false);
  test::AllocationScope scope;
  for (Frame& f : frames) m.check(f);
  EXPECT_EQ(scope.allocations(), 0u);
  Eigen::internal::set_is_malloc_allowed(true);
}

}  // namespace
}  // namespace rmpwbc::safety

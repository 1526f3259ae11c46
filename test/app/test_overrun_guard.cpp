// The control loop's deadline check (firmware/app/overrun_guard.hpp): which late ticks are tolerated and which are
// a fault, on synthetic wakes and on the real timer stalled by a sleep longer than its period.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "firmware/app/overrun_guard.hpp"
#include "hal/rt/periodic_timer.hpp"

namespace rmpwbc::app {
namespace {

TEST(OverrunGuard, OnTimeTicksResetTheRunAndSingleLateTicksAreTolerated) {
  OverrunGuard g;  // 5 and 5
  for (int k = 0; k < 100; ++k) {
    EXPECT_EQ(g.update(false, 0), OverrunVerdict::kOnTime);
    EXPECT_EQ(g.update(true, 5), OverrunVerdict::kTolerated) << "a 5-deadline gap is within the limit";
  }
  EXPECT_EQ(g.overruns(), 100u);
  EXPECT_EQ(g.worstGap(), 5u);
  EXPECT_EQ(g.consecutiveOverruns(), 1u);
}

TEST(OverrunGuard, AGapBeyondTheLimitIsAFault) {
  OverrunGuard g;
  EXPECT_EQ(g.update(true, 6), OverrunVerdict::kGapTooLong);
  OverrunGuard strict(OverrunLimits{0, 5});
  EXPECT_EQ(strict.update(true, 0), OverrunVerdict::kTolerated) << "late, but no deadline skipped";
  EXPECT_EQ(strict.update(true, 1), OverrunVerdict::kGapTooLong);
}

TEST(OverrunGuard, PersistentOverrunsAreAFaultOnTheFirstTickBeyondTheLimit) {
  OverrunGuard g;
  for (int k = 1; k <= 5; ++k) EXPECT_EQ(g.update(true, 0), OverrunVerdict::kTolerated) << "late tick " << k;
  EXPECT_EQ(g.update(true, 0), OverrunVerdict::kPersistentOverrun);
  EXPECT_EQ(g.consecutiveOverruns(), 6u);
  EXPECT_EQ(g.update(false, 0), OverrunVerdict::kOnTime);
  EXPECT_EQ(g.update(true, 0), OverrunVerdict::kTolerated) << "an on-time tick starts a new run";
}

// The real clock: a 30 ms stall in a 2 ms loop is seen at the next wake as an overrun with the whole periods that
// passed skipped (not run in a burst), and the guard calls it a fault. The lower bound is exact arithmetic (at
// least 30 ms passed after the deadline minus one period); a loaded machine can only make the gap longer.
TEST(OverrunGuard, TheTimerReportsAStallAndTheGuardTripsOnIt) {
  hal::rt::PeriodicTimer timer{std::chrono::milliseconds(2)};
  timer.start();
  (void)timer.waitNext();
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  const hal::rt::PeriodicTimer::Wake wake = timer.waitNext();
  EXPECT_TRUE(wake.overrun);
  EXPECT_GE(wake.missed, 13u);
  OverrunGuard g;
  EXPECT_EQ(g.update(wake.overrun, wake.missed), OverrunVerdict::kGapTooLong);
  EXPECT_EQ(timer.overruns(), 1u);
  EXPECT_EQ(timer.missedDeadlines(), wake.missed);
}

}  // namespace
}  // namespace rmpwbc::app

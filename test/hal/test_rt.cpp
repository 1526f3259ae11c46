// Real-time set-up (degrades with a message), the periodic tick (absolute deadlines, overrun counting) and the
// execution-time histogram (percentiles against exact order statistics, no allocation).
#include <gtest/gtest.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <random>
#include <vector>

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include "hal/rt/execution_histogram.hpp"
#include "hal/rt/periodic_timer.hpp"
#include "hal/rt/realtime_setup.hpp"
#include "hal/rt/tick_statistics.hpp"
#include "firmware/control/loop_runner.hpp"
#include "firmware/io/command_frame.hpp"
#include "firmware/io/sensor_frame.hpp"
#include "test/support/allocation_counter.hpp"

namespace {

using namespace rmpwbc::hal::rt;

void busyWaitNs(std::int64_t ns) {
  const std::int64_t end = MonotonicClock::nowNs() + ns;
  while (MonotonicClock::nowNs() < end) {
  }
}

TEST(ExecutionHistogram, PercentilesMatchExactOrderStatisticsToOneBin) {
  std::mt19937_64 rng(5);
  std::lognormal_distribution<double> dist(std::log(40'000.0), 0.5);  // around 40 us
  ExecutionHistogram<> h;
  std::vector<std::int64_t> samples;
  for (int i = 0; i < 20000; ++i) {
    const auto ns = static_cast<std::int64_t>(dist(rng));
    samples.push_back(ns);
    h.record(ns);
  }
  std::sort(samples.begin(), samples.end());
  for (double q : {0.5, 0.9, 0.99}) {
    const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(samples.size())));
    const std::int64_t exact = samples[rank - 1];
    const std::int64_t estimate = h.percentileNs(q);
    EXPECT_GE(estimate, exact) << q;          // never optimistic
    EXPECT_LE(estimate, exact + 1000) << q;   // by at most one 1 us bin
  }
  EXPECT_EQ(h.maxNs(), samples.back());
  EXPECT_EQ(h.minNs(), samples.front());
  EXPECT_EQ(h.count(), 20000u);
}

TEST(ExecutionHistogram, OverflowKeepsTheExactMaximum) {
  ExecutionHistogram<100, 1000> h;  // 100 us ceiling
  for (int i = 0; i < 98; ++i) h.record(10'000);
  h.record(500'000);
  h.record(2'000'000);
  EXPECT_EQ(h.overflow(), 2u);
  EXPECT_EQ(h.p50Ns(), 11'000);  // the upper edge of the [10, 11) us bin
  EXPECT_EQ(h.p99Ns(), 2'000'000);
  EXPECT_EQ(h.maxNs(), 2'000'000);
  h.reset();
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.p99Ns(), 0);
}

TEST(ExecutionHistogram, RecordAllocatesNothing) {
  if (!rmpwbc::test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable";
  static ExecutionHistogram<> h;
  rmpwbc::test::AllocationScope scope;
  for (int i = 0; i < 10000; ++i) h.record(i * 37);
  EXPECT_EQ(scope.allocations(), 0u);
}

TEST(PeriodicTimer, WakesOnTheGridAndCountsOverruns) {
  constexpr std::int64_t kPeriod = 2'000'000;  // 2 ms, the robot's period
  PeriodicTimer timer(std::chrono::nanoseconds{kPeriod});
  timer.start();
  PeriodicTimer::Wake first = timer.waitNext();
  std::int64_t last = first.scheduled_ns;
  for (int i = 0; i < 10; ++i) {
    const PeriodicTimer::Wake w = timer.waitNext();
    EXPECT_GE(w.woke_ns, w.scheduled_ns);
    if (!w.overrun) {
      EXPECT_EQ(w.scheduled_ns - last, kPeriod);  // absolute deadlines: no drift
    }
    last = w.scheduled_ns;
  }
  // A tick that takes 2.5 periods: the next wake is an overrun that skips the deadlines that passed entirely.
  const std::uint64_t overruns_before = timer.overruns();
  busyWaitNs(5 * kPeriod / 2);
  const PeriodicTimer::Wake late = timer.waitNext();
  EXPECT_TRUE(late.overrun);
  // At least 1.5 periods passed after the missed deadline; no upper bound: a loaded machine may preempt us.
  EXPECT_GE(late.missed, 1u);
  EXPECT_EQ((late.scheduled_ns - last) % kPeriod, 0);
  EXPECT_EQ(timer.overruns(), overruns_before + 1);
  EXPECT_GE(timer.missedDeadlines(), late.missed);
  EXPECT_EQ(timer.ticks(), 12u);
}

TEST(RealtimeSetup, PermissionProblemsGiveAClearMessageAndDegrade) {
  RealtimeSettings settings;
  settings.fifo_priority = 80;
  const std::string sched = describeFailure(RealtimeStep::kScheduler, EPERM, settings);
  EXPECT_NE(sched.find("not permitted"), std::string::npos) << sched;
  EXPECT_NE(sched.find("CAP_SYS_NICE"), std::string::npos) << sched;
  EXPECT_NE(sched.find("rtprio"), std::string::npos) << sched;
  EXPECT_NE(sched.find("WITHOUT real-time"), std::string::npos) << sched;
  const std::string lock = describeFailure(RealtimeStep::kLockMemory, ENOMEM, settings);
  EXPECT_NE(lock.find("memlock"), std::string::npos) << lock;
  settings.require = true;
  EXPECT_NE(describeFailure(RealtimeStep::kScheduler, EPERM, settings).find("refusing"), std::string::npos);
  settings.cpu = 4096;
  EXPECT_NE(describeFailure(RealtimeStep::kAffinity, EINVAL, settings).find("CPU 4096"), std::string::npos);
}

TEST(RealtimeSetup, AppliesWhatIsPermittedAndReportsEveryStep) {
  // Remember the thread's scheduling and affinity to restore them: this is a shared test machine.
  int policy = 0;
  sched_param param{};
  ASSERT_EQ(pthread_getschedparam(pthread_self(), &policy, &param), 0);
  cpu_set_t mask;
  ASSERT_EQ(pthread_getaffinity_np(pthread_self(), sizeof(mask), &mask), 0);

  RealtimeSettings settings;
  settings.lock_memory = false;  // would lock the whole test process's memory
  settings.fifo_priority = 1;    // the lowest real-time priority, held for microseconds
  settings.cpu = 0;
  settings.prefault_stack_bytes = 64 * 1024;
  const RealtimeReport report = configureRealtime(settings);
  ASSERT_EQ(report.steps.size(), 3u);
  for (const auto& step : report.steps) {
    EXPECT_FALSE(step.message.empty());
    if (!step.ok) {
      EXPECT_NE(step.message.find("failed"), std::string::npos) << step.message;
    }
  }
  EXPECT_EQ(report.acceptable(settings), true);  // not required: degraded is acceptable
  std::printf("%s", report.summary().c_str());

  ASSERT_EQ(pthread_setschedparam(pthread_self(), policy, &param), 0);
  ASSERT_EQ(pthread_setaffinity_np(pthread_self(), sizeof(mask), &mask), 0);

  // An impossible CPU fails with a message and, when required, is not acceptable.
  RealtimeSettings impossible;
  impossible.lock_memory = false;
  impossible.fifo_priority = 0;
  impossible.cpu = 100000;
  impossible.prefault_stack_bytes = 0;
  impossible.require = true;
  const RealtimeReport bad = configureRealtime(impossible);
  ASSERT_EQ(bad.steps.size(), 1u);
  EXPECT_FALSE(bad.steps[0].ok);
  EXPECT_FALSE(bad.acceptable(impossible));
  EXPECT_NE(bad.summary().find("[FAIL]"), std::string::npos);
}

// The robot's loop shape: periodic timer -> loop runner on the monotonic clock -> statistics observer.
struct IdleHardware {
  bool read(rmpwbc::io::SensorFrame<2>& /*s*/) { return true; }
  bool write(const rmpwbc::io::CommandFrame<2>& /*c*/) { return true; }
};
struct BusyController {
  bool update(const rmpwbc::io::SensorFrame<2>& /*s*/, rmpwbc::io::CommandFrame<2>& c) {
    busyWaitNs(50'000);  // 50 us of "work"
    c.joints[0].tau_ff += 1.0;
    return true;
  }
};

TEST(TickStatistics, TheRobotLoopRecordsPhaseTimesAndWakeLatency) {
  static TickStatistics stats;  // large: keep it off the stack
  stats = TickStatistics{};
  IdleHardware hw;
  BusyController controller;
  rmpwbc::control::LoopRunner<2, IdleHardware, BusyController, MonotonicClock, TickStatisticsRef> runner(
      hw, controller, {}, {&stats});
  PeriodicTimer timer(std::chrono::milliseconds{1});
  timer.start();
  for (int i = 0; i < 50; ++i) {
    const PeriodicTimer::Wake wake = timer.waitNext();
    stats.recordWake(wake);
    runner.tick(wake.scheduled_ns);
  }
  EXPECT_EQ(stats.total.count(), 50u);
  EXPECT_EQ(stats.wake_latency.count(), 50u);
  EXPECT_GE(stats.update.p50Ns(), 50'000);
  EXPECT_GE(stats.total.maxNs(), stats.update.maxNs());
  EXPECT_GE(stats.wake_latency.minNs(), 0);
  EXPECT_EQ(runner.counters().ticks, 50u);
  std::printf("update p50 %lld ns, p99 %lld ns, max %lld ns; wake latency p99 %lld ns; overruns %llu\n",
              static_cast<long long>(stats.update.p50Ns()), static_cast<long long>(stats.update.p99Ns()),
              static_cast<long long>(stats.update.maxNs()), static_cast<long long>(stats.wake_latency.p99Ns()),
              static_cast<unsigned long long>(stats.overruns));
}

}  // namespace

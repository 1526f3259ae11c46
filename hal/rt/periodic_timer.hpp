// The robot's control clock: wake at absolute multiples of the period on CLOCK_MONOTONIC with
// clock_nanosleep(TIMER_ABSTIME), so that the tick does not drift with the time spent in it. When waitNext() is
// called after its deadline has passed, the previous tick overran: the tick runs at once, and any deadlines
// that passed entirely are skipped (never run in a burst, which would hand the motors a run of stale-timed
// commands) and counted.
//
// waitNext() is one system call (plus one clock read), no allocation.
#pragma once

#include <chrono>
#include <cstdint>
#include <ctime>

namespace rmpwbc::hal::rt {

// A Clock for the loop runner (firmware/control/loop_runner.hpp): nanoseconds on CLOCK_MONOTONIC.
struct MonotonicClock {
  static std::int64_t nowNs();
};

class PeriodicTimer {
 public:
  struct Wake {
    std::int64_t scheduled_ns = 0;  // the deadline this tick belongs to
    std::int64_t woke_ns = 0;       // when we actually woke (latency = woke - scheduled)
    std::uint32_t missed = 0;       // deadlines skipped entirely before this one
    bool overrun = false;           // the previous tick ran past this tick's deadline
  };

  explicit PeriodicTimer(std::chrono::nanoseconds period);

  // Sets the first deadline one period from now.
  void start();
  // Sleeps until the next deadline and returns it.
  Wake waitNext();

  [[nodiscard]] std::int64_t periodNs() const { return period_ns_; }
  [[nodiscard]] std::uint64_t ticks() const { return ticks_; }
  [[nodiscard]] std::uint64_t overruns() const { return overruns_; }          // ticks that started late
  [[nodiscard]] std::uint64_t missedDeadlines() const { return missed_; }     // deadlines skipped in total

 private:
  std::int64_t period_ns_;
  std::int64_t next_ns_ = 0;
  std::uint64_t ticks_ = 0;
  std::uint64_t overruns_ = 0;
  std::uint64_t missed_ = 0;
};

}  // namespace rmpwbc::hal::rt

#include "hal/rt/periodic_timer.hpp"

#include <cerrno>

namespace rmpwbc::hal::rt {
namespace {

constexpr std::int64_t kNsPerSecond = 1'000'000'000;

timespec toTimespec(std::int64_t ns) {
  timespec t{};
  t.tv_sec = static_cast<time_t>(ns / kNsPerSecond);
  t.tv_nsec = static_cast<long>(ns % kNsPerSecond);
  return t;
}

}  // namespace

std::int64_t MonotonicClock::nowNs() {
  timespec t{};
  ::clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * kNsPerSecond + t.tv_nsec;
}

PeriodicTimer::PeriodicTimer(std::chrono::nanoseconds period)
    : period_ns_(period.count() > 0 ? period.count() : 1) {}

void PeriodicTimer::start() {
  next_ns_ = MonotonicClock::nowNs() + period_ns_;
  ticks_ = 0;
  overruns_ = 0;
  missed_ = 0;
}

PeriodicTimer::Wake PeriodicTimer::waitNext() {
  if (next_ns_ == 0) start();
  Wake wake;
  std::int64_t now = MonotonicClock::nowNs();
  if (now > next_ns_) {
    // The previous tick ran past this deadline: an overrun. Whole periods already gone are skipped, so we run
    // at once for the latest deadline not after now.
    const auto skipped = static_cast<std::uint32_t>((now - next_ns_) / period_ns_);
    next_ns_ += static_cast<std::int64_t>(skipped) * period_ns_;
    wake.missed = skipped;
    wake.overrun = true;
    ++overruns_;
    missed_ += skipped;
  }
  const timespec deadline = toTimespec(next_ns_);
  while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) == EINTR) {
  }
  now = MonotonicClock::nowNs();
  wake.scheduled_ns = next_ns_;
  wake.woke_ns = now;
  next_ns_ += period_ns_;
  ++ticks_;
  return wake;
}

}  // namespace rmpwbc::hal::rt

// The control loop's deadline check. hal::rt::PeriodicTimer reports every tick that started after its deadline
// (an overrun: the tick before it ran too long, or the thread was not scheduled) and how many deadlines passed
// entirely (skipped, never run in a burst). One late tick is harmless: it is counted and logged (`overrun`,
// `missed_deadlines` in the tick log, `overruns` in pat-ctl status). What is not harmless is a gap: while no tick
// runs, the MIT-mode motors keep executing the last command they got (stiffness and feed-forward included) on a
// robot whose state nobody watches. So a single gap of more than `max_missed_deadlines` periods, or more than
// `max_consecutive_overruns` late ticks in a row (a tick that no longer fits its period), is a fault: the
// lifecycle damps (PatRobot::run). Both default to 5 ticks (10 ms at 500 Hz), the tolerance the supervisor gives
// a silent sensor (SafetyLimits::max_sensor_fault_ticks) and the robot a silent motor (can.max_stale_ticks).
//
// update() is arithmetic only: no allocation, no system call.
#pragma once

#include <cstdint>

namespace rmpwbc::app {

struct OverrunLimits {
  std::uint32_t max_missed_deadlines = 5;     // deadlines skipped in one gap
  std::uint32_t max_consecutive_overruns = 5;  // late ticks in a row
};

enum class OverrunVerdict : std::uint8_t {
  kOnTime,             // the tick started before its deadline
  kTolerated,          // late, within the limits (counted)
  kGapTooLong,         // more than max_missed_deadlines deadlines skipped at once
  kPersistentOverrun,  // more than max_consecutive_overruns late ticks in a row
};

constexpr const char* toString(OverrunVerdict v) {
  switch (v) {
    case OverrunVerdict::kOnTime: return "on time";
    case OverrunVerdict::kTolerated: return "late (tolerated)";
    case OverrunVerdict::kGapTooLong: return "deadlines missed";
    case OverrunVerdict::kPersistentOverrun: return "consecutive overruns";
  }
  return "unknown";
}

class OverrunGuard {
 public:
  explicit OverrunGuard(const OverrunLimits& limits = {}) : limits_(limits) {}

  // One wake of the timer: `overrun` and `missed` as PeriodicTimer::Wake reports them.
  OverrunVerdict update(bool overrun, std::uint32_t missed) {
    if (!overrun) {
      consecutive_ = 0;
      return OverrunVerdict::kOnTime;
    }
    ++consecutive_;
    ++overruns_;
    if (missed > worst_gap_) worst_gap_ = missed;
    if (missed > limits_.max_missed_deadlines) return OverrunVerdict::kGapTooLong;
    if (consecutive_ > limits_.max_consecutive_overruns) return OverrunVerdict::kPersistentOverrun;
    return OverrunVerdict::kTolerated;
  }
  void reset() { consecutive_ = 0; }

  [[nodiscard]] const OverrunLimits& limits() const { return limits_; }
  [[nodiscard]] std::uint32_t consecutiveOverruns() const { return consecutive_; }
  [[nodiscard]] std::uint64_t overruns() const { return overruns_; }
  [[nodiscard]] std::uint32_t worstGap() const { return worst_gap_; }  // most deadlines skipped at once

 private:
  OverrunLimits limits_;
  std::uint32_t consecutive_ = 0;
  std::uint64_t overruns_ = 0;
  std::uint32_t worst_gap_ = 0;
};

}  // namespace rmpwbc::app

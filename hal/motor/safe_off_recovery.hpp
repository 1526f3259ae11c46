// The defined recovery of a motor bus that failed while the motors may be in motor mode: MIT-mode motors have
// no command timeout (data sheet: they keep executing the last command they received), so one off sequence
// sent into a bus that is still off leaves them running. Instead the sequence is retried until every motor has
// answered it:
//
//   start()   after the fault: every motor counts as "not confirmed off".
//   update()  once per control tick, after the tick's read(): a motor whose last attempt was accepted whole
//             (zero torque and exit) and that has since sent one reply per frame is confirmed off (a motor
//             answers each frame it receives with one reply, in order: the second is the exit's). Then, if some
//             motor is unconfirmed and the retry period has passed since the last attempt, a new attempt:
//             stale queued replies are drained and the sequence is sent to each unconfirmed motor.
//
// Why a bounded rate (the period is the robot configuration's can.safe_off_retry_ms, 100 ms shipped) and not
// every tick: while the controller is bus-off nothing leaves the transmit queue, and SocketCAN's answer to more
// frames is a full queue (ENOBUFS) or a down interface (ENETDOWN); frames sent every 2 ms would only fill it
// with stale commands ahead of the off sequence once the bus returns. The kernel's automatic restart is also
// set in steps of about 100 ms (ip link ... restart-ms), so a faster retry would not find the bus back sooner,
// and one attempt (2 frames per motor, 12 on Pat: about 1.5 ms of a 1 Mbit/s bus) every 100 ms is 1.5 % of the
// bus. The cost is that after the bus returns the motors run their last command at most one period longer.
//
// The fault itself stays the caller's (the lifecycle keeps it latched); this class only decides and counts.
// No allocation, no waiting: update() makes at most 2 sends per motor plus one bounded drain.
#pragma once

#include <array>
#include <cstdint>

#include "hal/motor/motor_bus.hpp"

namespace rmpwbc::hal::motor {

enum class SafeOffPhase : std::uint8_t {
  kIdle = 0,   // no bus fault to recover from (or the recovery was abandoned)
  kRetrying,   // some motor has not confirmed the off sequence yet
  kConfirmed,  // every motor answered the exit
  kAbandoned,  // ended by the operator or a shutdown before every motor answered: their state is unknown
};

inline const char* toString(SafeOffPhase phase) {
  switch (phase) {
    case SafeOffPhase::kIdle: return "idle";
    case SafeOffPhase::kRetrying: return "retrying";
    case SafeOffPhase::kConfirmed: return "confirmed";
    case SafeOffPhase::kAbandoned: return "abandoned";
  }
  return "unknown";
}

template <int kJoints>
class SafeOffRecovery {
 public:
  using Phase = SafeOffPhase;

  explicit SafeOffRecovery(std::int64_t retry_period_ticks = 50) : retry_period_ticks_(retry_period_ticks) {}

  void setRetryPeriodTicks(std::int64_t ticks) { retry_period_ticks_ = ticks < 1 ? 1 : ticks; }

  void start() {
    phase_ = Phase::kRetrying;
    attempts_ = 0;
    ticks_since_attempt_ = retry_period_ticks_;  // the first attempt at once
    confirmed_.fill(false);
    awaited_.fill(0);
  }

  // Ends the recovery without confirmation (operator off, shutdown): the counters stay for the report.
  void abandon() {
    if (phase_ == Phase::kRetrying) phase_ = Phase::kAbandoned;
  }

  Phase update(MotorBus<kJoints>& bus) {
    if (phase_ != Phase::kRetrying) return phase_;
    const auto& replies = bus.diagnostics().replies;
    for (std::size_t j = 0; j < confirmed_.size(); ++j) {
      if (confirmed_[j] || awaited_[j] == 0) continue;
      if (replies[j] - replies_at_attempt_[j] >= awaited_[j]) confirmed_[j] = true;
    }
    if (confirmedCount() == kJoints) {
      phase_ = Phase::kConfirmed;
      return phase_;
    }
    if (++ticks_since_attempt_ < retry_period_ticks_) return phase_;
    ticks_since_attempt_ = 0;
    ++attempts_;
    // Replies still queued answer frames from before this attempt (the last commands before the fault).
    bus.drainReplies();
    for (std::size_t j = 0; j < confirmed_.size(); ++j) {
      if (confirmed_[j]) continue;
      replies_at_attempt_[j] = replies[j];
      // Only an attempt whose exit frame went out can be confirmed: both frames accepted, two replies awaited.
      awaited_[j] = bus.sendSafeOff(static_cast<int>(j)) == 2 ? 2u : 0u;
    }
    return phase_;
  }

  [[nodiscard]] Phase phase() const { return phase_; }
  [[nodiscard]] bool retrying() const { return phase_ == Phase::kRetrying; }
  [[nodiscard]] std::uint32_t attempts() const { return attempts_; }
  [[nodiscard]] bool confirmed(int joint) const { return confirmed_[static_cast<std::size_t>(joint)]; }
  [[nodiscard]] int confirmedCount() const {
    int n = 0;
    for (bool c : confirmed_) n += c ? 1 : 0;
    return n;
  }

 private:
  std::int64_t retry_period_ticks_;
  Phase phase_ = Phase::kIdle;
  std::uint32_t attempts_ = 0;
  std::int64_t ticks_since_attempt_ = 0;
  std::array<bool, static_cast<std::size_t>(kJoints)> confirmed_{};
  std::array<std::uint64_t, static_cast<std::size_t>(kJoints)> replies_at_attempt_{};
  std::array<std::uint64_t, static_cast<std::size_t>(kJoints)> awaited_{};
};

}  // namespace rmpwbc::hal::motor

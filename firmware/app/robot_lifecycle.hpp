// The robot program's lifecycle, as an explicit state machine whose state and last transition reason are always
// visible (pat-ctl status):
//
//   OFF --hold--> CONNECT --all motors answered--> ENABLE --motor mode, zero torque--> HOLD --step--> STEP
//   HOLD/STEP --stop--> STOP (joint damping, then exit motor mode) --> OFF
//   any state with the motors enabled, on a fault or `damp` --> DAMPING (joint damping, zero feed-forward) --> OFF
//   CONNECT/ENABLE failures --> OFF
//
// The reason of the transition into DAMPING (or into OFF from CONNECT) is latched: it stays visible in OFF until
// the next `hold`. This class only decides; the program (pat_robot.cpp) does what each state means on the bus.
// No allocation: the reason is a fixed buffer.
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>

namespace rmpwbc::app {

enum class LifecycleState : std::uint8_t { kOff = 0, kConnect, kEnable, kHold, kStep, kStop, kDamping };

inline const char* toString(LifecycleState s) {
  switch (s) {
    case LifecycleState::kOff: return "OFF";
    case LifecycleState::kConnect: return "CONNECT";
    case LifecycleState::kEnable: return "ENABLE";
    case LifecycleState::kHold: return "HOLD";
    case LifecycleState::kStep: return "STEP";
    case LifecycleState::kStop: return "STOP";
    case LifecycleState::kDamping: return "DAMPING";
  }
  return "UNKNOWN";
}

enum class OperatorCommand : std::uint8_t { kNone = 0, kHold, kStep, kStop, kDamp, kOff, kZero, kWalk };

inline const char* toString(OperatorCommand c) {
  switch (c) {
    case OperatorCommand::kNone: return "none";
    case OperatorCommand::kHold: return "hold";
    case OperatorCommand::kStep: return "step";
    case OperatorCommand::kStop: return "stop";
    case OperatorCommand::kDamp: return "damp";
    case OperatorCommand::kOff: return "off";
    case OperatorCommand::kZero: return "zero";
    case OperatorCommand::kWalk: return "walk";
  }
  return "unknown";
}

// Whether the motors are (or may be) in motor mode in a state: the states a fault must bring down by damping.
constexpr bool motorsEnabled(LifecycleState s) {
  return s == LifecycleState::kEnable || s == LifecycleState::kHold || s == LifecycleState::kStep ||
         s == LifecycleState::kStop || s == LifecycleState::kDamping;
}

inline constexpr std::size_t kLifecycleReasonSize = 96;

// One transition, for the log: the last kLifecycleHistory of them are kept.
struct LifecycleTransition {
  std::uint32_t number = 0;  // 1, 2, ...
  LifecycleState from = LifecycleState::kOff;
  LifecycleState to = LifecycleState::kOff;
  std::int64_t tick = 0;
  std::array<char, kLifecycleReasonSize> reason{};
};
inline constexpr std::size_t kLifecycleHistory = 8;

class RobotLifecycle {
 public:
  static constexpr std::size_t kReasonSize = kLifecycleReasonSize;

  [[nodiscard]] LifecycleState state() const { return state_; }
  [[nodiscard]] const char* reason() const { return reason_.data(); }
  [[nodiscard]] bool faultLatched() const { return fault_latched_; }
  [[nodiscard]] std::int64_t enteredAtTick() const { return entered_tick_; }
  [[nodiscard]] std::uint32_t transitions() const { return transitions_; }
  [[nodiscard]] const std::array<LifecycleTransition, kLifecycleHistory>& history() const { return history_; }

  // An operator command; returns nullptr when taken, or why it was refused (a static sentence). `origin` names who
  // gave it in the transition's reason ("operator: step", "gamepad: stop"): "operator" for pat-ctl.
  const char* request(OperatorCommand command, std::int64_t tick, bool hold_ramp_done, const char* origin = "operator") {
    std::array<char, kReasonSize> why{};
    std::snprintf(why.data(), why.size(), "%s: %s", origin, toString(command));
    switch (command) {
      case OperatorCommand::kHold:
        if (state_ != LifecycleState::kOff) return "hold is only accepted in OFF";
        fault_latched_ = false;
        enter(LifecycleState::kConnect, tick, why.data());
        return nullptr;
      case OperatorCommand::kStep:
        // In STEP: back to stepping in place (the program drops the walking command); no transition.
        if (state_ == LifecycleState::kStep) return nullptr;
        if (state_ != LifecycleState::kHold) return "step is only accepted in HOLD (or in STEP: back to stepping in place)";
        if (!hold_ramp_done) return "the hold ramp has not reached the stepping posture yet";
        enter(LifecycleState::kStep, tick, why.data());
        return nullptr;
      case OperatorCommand::kStop:
        if (state_ != LifecycleState::kHold && state_ != LifecycleState::kStep) return "stop is only accepted in HOLD or STEP";
        enter(LifecycleState::kStop, tick, why.data());
        return nullptr;
      case OperatorCommand::kDamp:
        if (!motorsEnabled(state_) || state_ == LifecycleState::kDamping) return "the motors are not enabled";
        fault(tick, why.data());
        return nullptr;
      case OperatorCommand::kOff:
        if (state_ == LifecycleState::kOff) return "already OFF";
        enter(LifecycleState::kOff, tick, why.data());
        return nullptr;
      case OperatorCommand::kZero:
        return state_ == LifecycleState::kOff ? nullptr : "set-zero is refused outside OFF";
      case OperatorCommand::kWalk:
        // The walking velocity itself is the program's (velocity_command_source.hpp); here only where it may be.
        return state_ == LifecycleState::kStep ? nullptr : "walk is only accepted in STEP";
      case OperatorCommand::kNone: return "no command";
    }
    return "unknown command";
  }

  // A fault: DAMPING while the motors are enabled (OFF otherwise), with the reason latched. A later fault while
  // damping keeps the first reason (it is the cause; the rest are consequences).
  void fault(std::int64_t tick, const char* reason) {
    if (state_ == LifecycleState::kDamping) return;
    fault_latched_ = true;
    enter(motorsEnabled(state_) ? LifecycleState::kDamping : LifecycleState::kOff, tick, reason);
  }

  // The program's own progress: CONNECT -> ENABLE -> HOLD, STOP/DAMPING -> OFF. Keeps a latched reason.
  void advance(LifecycleState next, std::int64_t tick, const char* reason) {
    enter(next, tick, fault_latched_ && (next == LifecycleState::kOff || next == LifecycleState::kDamping) ? reason_.data()
                                                                                                         : reason);
  }

  // The program's progress out of a fault with what it did about it: `detail` is appended to the latched cause
  // ("bus error; all 6 motors confirmed off after 6 attempts"): the cause stays first, the outcome is visible.
  void advanceWithDetail(LifecycleState next, std::int64_t tick, const char* detail) {
    std::array<char, kReasonSize> text{};
    // A cause and detail longer than the buffer are cut (the cause first, so it survives).
    if (std::snprintf(text.data(), text.size(), "%s; %s", reason_.data(), detail) < 0) text[0] = '\0';
    enter(next, tick, text.data());
  }

  // CONNECT/ENABLE failed: OFF with the reason latched.
  void failStartup(std::int64_t tick, const char* reason) {
    fault_latched_ = true;
    enter(LifecycleState::kOff, tick, reason);
  }

 private:
  void enter(LifecycleState next, std::int64_t tick, const char* reason) {
    LifecycleTransition& t = history_[transitions_ % kLifecycleHistory];
    t.number = transitions_ + 1;
    t.from = state_;
    t.to = next;
    t.tick = tick;
    std::snprintf(t.reason.data(), t.reason.size(), "%s", reason);
    if (reason != reason_.data()) std::snprintf(reason_.data(), reason_.size(), "%s", reason);
    state_ = next;
    entered_tick_ = tick;
    ++transitions_;
  }

  LifecycleState state_ = LifecycleState::kOff;
  std::array<char, kReasonSize> reason_{"start-up"};
  bool fault_latched_ = false;
  std::int64_t entered_tick_ = 0;
  std::uint32_t transitions_ = 0;
  std::array<LifecycleTransition, kLifecycleHistory> history_{};
};

}  // namespace rmpwbc::app

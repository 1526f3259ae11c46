// Who commands Pat's walking velocity, decided on the control thread in STEP: nobody (stepping in place), the
// operator's `pat-ctl walk`, or the gamepad while its dead-man is held (gamepad_teleop.hpp). The request it keeps is
// what the controller is handed (control::VelocityCommandInput, valid_until on the controller's clock), and
// update() says on which ticks it changed, so the controller gets it once per change.
//
// The rules, and why:
//   * the pad takes the command whenever it starts commanding, also from a running pat-ctl walk: the person with
//     the enabling button in hand is the one watching the robot;
//   * while it commands, pat-ctl walk is refused (the operator at the terminal is told who has the command);
//   * the pad stopping (released, lost) is zero velocity at once: a fresh request {0, 0, 0, valid until
//     replaced}, not a wait for its timeout;
//   * a pat-ctl walk with --for expires by itself: the controller's shaper sees valid_until pass and ramps to zero;
//     here the source only goes back to none, with no new request (the one handed over already says when it ends);
//   * pat-ctl walk 0 0 0, pat-ctl step, the pad's step button, leaving STEP: zero, source none.
// Pure: no allocation, no system call.
#pragma once

#include <cstdint>

#include "firmware/app/gamepad_teleop.hpp"
#include "firmware/control/velocity_command.hpp"

namespace rmpwbc::app {

enum class CommandSource : std::uint8_t { kNone, kPatCtl, kGamepad };
const char* toString(CommandSource s);

enum class SourceEvent : std::uint8_t {
  kNone,
  kPadTookOver,     // the pad started commanding (from none)
  kPadTookFromCtl,  // the pad started commanding while a pat-ctl walk ran
  kPadStopped,      // the pad stopped commanding: zero velocity
  kCtlExpired,      // a pat-ctl walk's --for ran out
};

class VelocityCommandSource {
 public:
  // Zero request, no source (a new STEP, or leaving it); not a change to hand to the controller.
  void reset();
  // pat-ctl walk: takes `request` (valid_until on the controller's clock) unless the pad commands. Returns nullptr,
  // or why it was refused. An all-zero request is stepping in place: source none.
  const char* walk(const control::VelocityCommandInput& request, bool pad_commanding);
  // pat-ctl step or the pad's step button: zero velocity, source none.
  void stepInPlace();
  // Once per STEP tick after the operator's command and the pad: `pad_valid_until` is the pad's valid_until_tick on
  // the controller's clock, `now` the controller's time. Returns true when the request changed this tick.
  bool update(const GamepadTeleopOutput& pad, double pad_valid_until, double now);

  [[nodiscard]] const control::VelocityCommandInput& request() const { return request_; }
  [[nodiscard]] CommandSource source() const { return source_; }
  [[nodiscard]] SourceEvent event() const { return event_; }  // of the last update()

 private:
  void set(const control::VelocityCommandInput& request);

  control::VelocityCommandInput request_{0.0, 0.0, 0.0, 0.0};
  CommandSource source_ = CommandSource::kNone;
  SourceEvent event_ = SourceEvent::kNone;
  bool changed_ = false;  // since the last update()
};

}  // namespace rmpwbc::app

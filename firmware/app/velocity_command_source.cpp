#include "firmware/app/velocity_command_source.hpp"

#include <limits>

namespace rmpwbc::app {
namespace {

constexpr double kForever = std::numeric_limits<double>::infinity();

bool same(const control::VelocityCommandInput& a, const control::VelocityCommandInput& b) {
  return a.vx == b.vx && a.vy == b.vy && a.yaw_rate == b.yaw_rate && a.valid_until == b.valid_until;
}

}  // namespace

const char* toString(CommandSource s) {
  switch (s) {
    case CommandSource::kNone: return "none";
    case CommandSource::kPatCtl: return "pat-ctl";
    case CommandSource::kGamepad: return "gamepad";
  }
  return "unknown";
}

void VelocityCommandSource::reset() {
  request_ = control::VelocityCommandInput{0.0, 0.0, 0.0, kForever};
  source_ = CommandSource::kNone;
  event_ = SourceEvent::kNone;
  // Nothing to hand over: a controller starting STEP steps in place by itself, and one leaving it stops. (An
  // in-process run that never commands a velocity must see the same calls as a firmware run that never does.)
  changed_ = false;
}

void VelocityCommandSource::set(const control::VelocityCommandInput& request) {
  if (!same(request, request_)) changed_ = true;
  request_ = request;
}

const char* VelocityCommandSource::walk(const control::VelocityCommandInput& request, bool pad_commanding) {
  if (pad_commanding) return "the gamepad has the command (its dead-man is held)";
  set(request);
  const bool zero = request.vx == 0.0 && request.vy == 0.0 && request.yaw_rate == 0.0;
  source_ = zero ? CommandSource::kNone : CommandSource::kPatCtl;
  return nullptr;
}

void VelocityCommandSource::stepInPlace() {
  set(control::VelocityCommandInput{0.0, 0.0, 0.0, kForever});
  source_ = CommandSource::kNone;
}

bool VelocityCommandSource::update(const GamepadTeleopOutput& pad, double pad_valid_until, double now) {
  event_ = SourceEvent::kNone;
  if (pad.commanding) {
    if (source_ != CommandSource::kGamepad) event_ = source_ == CommandSource::kPatCtl ? SourceEvent::kPadTookFromCtl
                                                                                       : SourceEvent::kPadTookOver;
    source_ = CommandSource::kGamepad;
    set(control::VelocityCommandInput{pad.vx, pad.vy, pad.wz, pad_valid_until});
  } else if (source_ == CommandSource::kGamepad) {
    event_ = SourceEvent::kPadStopped;
    stepInPlace();
  } else if (source_ == CommandSource::kPatCtl && now > request_.valid_until) {
    // The controller's shaper has seen the same: no new request, only the source goes.
    event_ = SourceEvent::kCtlExpired;
    source_ = CommandSource::kNone;
  }
  const bool changed = changed_;
  changed_ = false;
  return changed;
}

}  // namespace rmpwbc::app

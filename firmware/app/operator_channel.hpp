// The operator's channel to pat-firmware: a UNIX-domain datagram socket on the robot computer. pat-ctl sends one
// command word per datagram and gets one text reply:
//   status            -> "key: value" lines (lifecycle state, reason, timing, bus and sensor statistics)
//   hold|step|stop|damp|off|zero <joint>|walk <vx> <vy> <wz> [--for <s>]
//                     -> "queued <n>": the command is in the control thread's queue; it is taken on its next tick
//   result <n>        -> "pending", "accepted", "applied ..." (walk: what the controller will follow) or
//                        "refused: <why>"
// Anything else -> "error: <why>". The protocol is text so that `socat` works as well as pat-ctl.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "firmware/app/robot_lifecycle.hpp"

namespace rmpwbc::app {

// What the non-real-time side hands the control thread (through a lock-free ring).
struct OperatorMessage {
  std::uint32_t sequence = 0;
  OperatorCommand command = OperatorCommand::kNone;
  int joint = -1;  // kZero only
  // kWalk only: body-frame request (m/s forward, m/s left, rad/s counter-clockwise) and how long it holds (s;
  // +infinity: until replaced by another walk, step, stop or damp).
  double vx = 0.0, vy = 0.0, wz = 0.0;
  double duration = 0.0;
};

// What the control thread hands back on the tick that takes command `sequence` (through its own lock-free ring, so
// that `result <n>` is answered as soon as the tick has run, however far behind the log is).
struct CommandResult {
  std::uint32_t sequence = 0;
  OperatorCommand command = OperatorCommand::kNone;
  std::array<char, 128> text{};  // "accepted", "applied ..." (walk) or "refused: <why>"
};

// The largest magnitude `walk` takes before it is a usage error rather than a request to clamp (m/s, rad/s):
// a speed no legged robot of this size walks at is a typo.
inline constexpr double kWalkLargestRequest = 10.0;
// The longest `--for` (s).
inline constexpr double kWalkLongestDuration = 3600.0;

// Parses a command datagram ("hold", "zero 3", ...). Returns false with `error` set for anything else.
bool parseOperatorCommand(const std::string& text, OperatorMessage& message, std::string& error);

// Client side (pat-ctl and tests): sends `request` to the socket at `path` and waits up to `timeout_ms` for the
// reply. Returns false with `reply` holding the reason on failure.
bool operatorRequest(const std::string& path, const std::string& request, int timeout_ms, std::string& reply);

}  // namespace rmpwbc::app

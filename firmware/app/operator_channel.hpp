// The operator's channel to pat-firmware: a UNIX-domain datagram socket on the robot computer. pat-ctl sends one
// command word per datagram and gets one text reply:
//   status            -> "key: value" lines (lifecycle state, reason, timing, bus and sensor statistics)
//   hold|step|stop|damp|off|zero <joint>
//                     -> "queued <n>": the command is in the control thread's queue; it is taken on its next tick
//   result <n>        -> "pending", "accepted" or "refused: <why>"
// Anything else -> "error: <why>". The protocol is text so that `socat` works as well as pat-ctl.
#pragma once

#include <cstdint>
#include <string>

#include "firmware/app/robot_lifecycle.hpp"

namespace rmpwbc::app {

// What the non-real-time side hands the control thread (through a lock-free ring).
struct OperatorMessage {
  std::uint32_t sequence = 0;
  OperatorCommand command = OperatorCommand::kNone;
  int joint = -1;  // kZero only
};

// Parses a command datagram ("hold", "zero 3", ...). Returns false with `error` set for anything else.
bool parseOperatorCommand(const std::string& text, OperatorMessage& message, std::string& error);

// Client side (pat-ctl and tests): sends `request` to the socket at `path` and waits up to `timeout_ms` for the
// reply. Returns false with `reply` holding the reason on failure.
bool operatorRequest(const std::string& path, const std::string& request, int timeout_ms, std::string& reply);

}  // namespace rmpwbc::app

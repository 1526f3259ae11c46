// pat-ctl: the operator's command-line client for pat-firmware. See --help.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>

#include "firmware/app/operator_channel.hpp"

namespace {

constexpr const char* kUsage =
    "usage: pat-ctl [--socket <path>] [--timeout <ms>] <command>\n"
    "commands:\n"
    "  status        lifecycle state, latched reason, tick timing, bus and sensor statistics\n"
    "  hold          OFF -> CONNECT -> ENABLE -> HOLD: motors on, joints ramp to the stepping posture (robot held)\n"
    "  step          HOLD -> STEP: the locomotion controller steps in place (in STEP: back to stepping in place)\n"
    "  walk VX VY WZ [--for SECONDS]\n"
    "                STEP only: walk at VX m/s forward, VY m/s left, turning WZ rad/s counter-clockwise (body\n"
    "                frame), clamped to the robot configuration's [walk] limits; answers with what the controller\n"
    "                will follow. Holds until replaced by another walk, step, stop or damp, or for SECONDS.\n"
    "                walk 0 0 0 returns to stepping in place. Refused while the gamepad's dead-man is held.\n"
    "  stop          HOLD/STEP -> STOP: joint damping, then motors off\n"
    "  damp          any enabled state -> DAMPING (latched as the reason), then motors off\n"
    "  off           motors off now (exit motor mode)\n"
    "  zero <joint>  set the current position of joint 0..5 as its zero (OFF only)\n"
    "options:\n"
    "  --socket <path>  pat-firmware's operator socket (default /run/pat/operator.sock)\n"
    "  --timeout <ms>   how long to wait for the command's outcome (default 3000)\n"
    "Exit codes: 0 accepted (or status printed), 1 refused or no answer, 2 usage error.\n";

[[noreturn]] void usageError(const std::string& message) {
  std::fprintf(stderr, "pat-ctl: %s\n(run pat-ctl --help for usage)\n", message.c_str());
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  std::string socket = "/run/pat/operator.sock";
  int timeout_ms = 3000;
  std::string command;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (!command.empty()) {
      // After the command word everything is its arguments ("walk 0.2 -0.1 0 --for 2": negative numbers, --for).
      command += " " + a;
    } else if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "--socket") {
      if (i + 1 >= argc) usageError("--socket needs a path");
      socket = argv[++i];
    } else if (a == "--timeout") {
      if (i + 1 >= argc) usageError("--timeout needs milliseconds");
      char* end = nullptr;
      const long v = std::strtol(argv[++i], &end, 10);
      if (end == argv[i] || *end != '\0' || v < 1 || v > 600000) usageError("--timeout needs 1..600000 ms");
      timeout_ms = static_cast<int>(v);
    } else if (!a.empty() && a[0] == '-') {
      usageError("unknown option '" + a + "'");
    } else {
      command += command.empty() ? a : " " + a;
    }
  }
  if (command.empty()) usageError("no command given");
  rmpwbc::app::OperatorMessage message;
  if (command != "status") {
    std::string error;
    if (!rmpwbc::app::parseOperatorCommand(command, message, error)) usageError(error);
  }
  std::string reply;
  if (!rmpwbc::app::operatorRequest(socket, command, timeout_ms, reply)) {
    std::fprintf(stderr, "pat-ctl: %s\n", reply.c_str());
    return 1;
  }
  if (command == "status") {
    std::fputs(reply.c_str(), stdout);
    return 0;
  }
  if (reply.rfind("queued ", 0) != 0) {
    std::fprintf(stderr, "pat-ctl: %s\n", reply.c_str());
    return 1;
  }
  // The control thread takes the command on its next tick; ask for the outcome until it is known.
  const std::string sequence = reply.substr(7);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (std::chrono::steady_clock::now() < deadline) {
    if (!rmpwbc::app::operatorRequest(socket, "result " + sequence, timeout_ms, reply)) break;
    if (reply != "pending") {
      // walk answers with what it applied: "walk: applied vx 0.30 ..." (the numbers are in the answer).
      const std::string shown = message.command == rmpwbc::app::OperatorCommand::kWalk ? "walk" : command;
      std::printf("%s: %s\n", shown.c_str(), reply.c_str());
      return reply == "accepted" || reply.rfind("applied", 0) == 0 ? 0 : 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::fprintf(stderr, "pat-ctl: %s: no outcome within %d ms (%s)\n", command.c_str(), timeout_ms, reply.c_str());
  return 1;
}

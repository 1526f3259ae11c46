// pat-firmware: the program that runs Pat. See --help and docs/firmware.md.
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "firmware/app/pat_robot.hpp"
#include "firmware/app/robot_config.hpp"
#include "firmware/config/config_file.hpp"

namespace {

constexpr const char* kUsage =
    "usage: pat-firmware --config <robot.cfg> [--check]\n"
    "  --config <file>  the robot configuration (CAN bus, motor ids and directions, IMU, motion capture,\n"
    "                   real-time settings, log, operator socket, the controller's pat.cfg); every key required\n"
    "  --check          validate the configuration files and exit (0: valid)\n"
    "  --help           this text\n"
    "Starts in OFF and waits for the operator (pat-ctl hold | step | stop | damp | off | status).\n"
    "SIGINT/SIGTERM: joint damping, then exit motor mode, then exit 0.\n"
    "Exit codes: 0 clean shutdown or valid configuration, 1 start-up failure, 2 usage error.\n";

std::atomic<int> g_stop{0};

void onSignal(int signal_number) { g_stop.store(signal_number); }

[[noreturn]] void usageError(const std::string& message) {
  std::fprintf(stderr, "pat-firmware: %s\n(run pat-firmware --help for usage)\n", message.c_str());
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  std::string config_path;
  bool check_only = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "--config") {
      if (i + 1 >= argc) usageError("--config needs a file");
      if (!config_path.empty()) usageError("--config given twice");
      config_path = argv[++i];
    } else if (a == "--check") {
      check_only = true;
    } else {
      usageError("unknown argument '" + a + "'");
    }
  }
  if (config_path.empty()) usageError("--config <robot.cfg> is required");

  try {
    rmpwbc::app::RobotConfig config = rmpwbc::app::loadRobotConfig(config_path);
    auto robot = std::make_unique<rmpwbc::app::PatRobot>(config);
    if (check_only) {
      std::printf("pat-firmware: %s and %s are valid\n", config_path.c_str(), config.controller_config.c_str());
      return 0;
    }
    struct sigaction action {};
    action.sa_handler = onSignal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    std::signal(SIGPIPE, SIG_IGN);

    std::string report;
    if (const std::string error = robot->startUp(report); !error.empty()) {
      std::fprintf(stderr, "pat-firmware: refusing to start: %s\n", error.c_str());
      return 1;
    }
    std::printf("pat-firmware: started (%s, %s); operator socket %s\n%s\n",
                config.loop_mode == rmpwbc::app::LoopMode::kLockstep ? "lockstep" : "realtime",
                config.can_kind == rmpwbc::app::CanKind::kUnix ? ("unix:" + config.can_target).c_str()
                                                               : ("socketcan:" + config.can_target).c_str(),
                config.operator_socket.c_str(), report.c_str());
    std::fflush(stdout);
    const int code = robot->run(g_stop);
    // Whether the motors are off the status says (state, safe_off): after a bus fault they may not be confirmed.
    std::printf("pat-firmware: signal %d, stopped; final status:\n%s", g_stop.load(), robot->statusText().c_str());
    return code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pat-firmware: refusing to start: %s\n", e.what());
    return 1;
  }
}

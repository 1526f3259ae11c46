#include "sim_host/cli/pat_motor_emulator/motor_emulator_options.hpp"

#include <cmath>
#include <cstdlib>

#include "hal/motor/joint_mapping.hpp"

namespace rmpwbc::sim::app {

const char* const kMotorEmulatorUsage =
    "usage: pat-motor-emulator --interface <can interface> [options]\n"
    "Pat's six emulated MIT-mode motor controllers (ids 1..6, joint mapping of hal/motor/joint_mapping.hpp) on a\n"
    "SocketCAN interface. Each joint is a rigid inertia without gravity, integrated at the physics rate; every\n"
    "command frame is answered at once, as the real motors do. Counters are printed on exit (SIGTERM, SIGINT or\n"
    "--duration).\n"
    "options:\n"
    "  --interface <name>     CAN interface, e.g. vcan0 (required)\n"
    "  --silent-motor <id>    this motor takes commands but never replies (repeatable)\n"
    "  --error-code <id>:<n>  this motor reports error code n (1..255) in 8-byte replies (implies --status-replies)\n"
    "  --status-replies       answer with 8-byte replies (temperature and error code)\n"
    "  --inertia <kg m^2>     each joint's inertia, joint side (default 0.02)\n"
    "  --physics-rate <Hz>    joint integration rate (default 40000, the motors' control rate)\n"
    "  --duration <s>         exit after this long (default 0: run until SIGTERM or SIGINT)\n"
    "  --imu-pty <path>       also emulate the IMU: MIP packets of a robot standing still, on a pseudo-terminal\n"
    "                         linked at <path> (pat-firmware's imu.device on a bench without an IMU)\n"
    "  --imu-rate <Hz>        IMU packet rate (default 500)\n"
    "  --priority <1..99>     run under SCHED_FIFO at this priority, memory locked (default: normal scheduling);\n"
    "                         on a machine shared with the firmware, above the firmware's control thread\n"
    "  --help                 this text\n"
    "exit code: 0 after a clean stop, 1 when the interface cannot be opened, 2 on bad input\n";

namespace {

bool parseNumber(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(value);
}

bool parseInteger(const std::string& text, long min, long max, long& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  value = std::strtol(text.c_str(), &end, 10);
  return end == text.c_str() + text.size() && value >= min && value <= max;
}

bool isPatMotor(long id) {
  for (const auto& joint : hal::motor::patJointMapping()) {
    if (joint.motor_id == id) return true;
  }
  return false;
}

}  // namespace

MotorEmulatorParse parseMotorEmulatorOptions(const std::vector<std::string>& arguments) {
  MotorEmulatorParse parse;
  auto& options = parse.options;
  for (std::size_t i = 0; i < arguments.size(); ++i) {
    const std::string& flag = arguments[i];
    if (flag == "--help" || flag == "-h") {
      options.help = true;
      continue;
    }
    if (flag == "--status-replies") {
      options.status_replies = true;
      continue;
    }
    static const char* const kValueFlags[] = {"--interface", "--silent-motor", "--error-code", "--inertia",
                                              "--physics-rate", "--duration", "--imu-pty", "--imu-rate", "--priority"};
    bool known = false;
    for (const char* name : kValueFlags) known = known || flag == name;
    if (!known) {
      parse.error = flag.rfind("-", 0) == 0 ? "unknown option '" + flag + "'" : "unexpected argument '" + flag + "'";
      return parse;
    }
    if (i + 1 >= arguments.size()) {
      parse.error = flag + " needs a value";
      return parse;
    }
    const std::string& value = arguments[++i];
    long integer = 0;
    double number = 0.0;
    if (flag == "--interface") {
      options.interface_name = value;
    } else if (flag == "--silent-motor") {
      if (!parseInteger(value, 1, 255, integer) || !isPatMotor(integer)) {
        parse.error = "--silent-motor: '" + value + "' is not one of Pat's motor ids (1..6)";
        return parse;
      }
      options.silent_motors.push_back(static_cast<std::uint16_t>(integer));
    } else if (flag == "--error-code") {
      const auto colon = value.find(':');
      long code = 0;
      if (colon == std::string::npos || !parseInteger(value.substr(0, colon), 1, 255, integer) ||
          !isPatMotor(integer) || !parseInteger(value.substr(colon + 1), 1, 255, code)) {
        parse.error = "--error-code: '" + value + "' is not <motor id 1..6>:<code 1..255>";
        return parse;
      }
      options.error_codes.push_back({static_cast<std::uint16_t>(integer), static_cast<std::uint8_t>(code)});
      options.status_replies = true;
    } else if (flag == "--inertia") {
      if (!parseNumber(value, number) || number <= 0.0 || number > 100.0) {
        parse.error = "--inertia: '" + value + "' is not an inertia in (0, 100] kg m^2";
        return parse;
      }
      options.inertia = number;
    } else if (flag == "--physics-rate") {
      if (!parseNumber(value, number) || number < 100.0 || number > 1e6) {
        parse.error = "--physics-rate: '" + value + "' is not a rate in [100, 1e6] Hz";
        return parse;
      }
      options.physics_rate = number;
    } else if (flag == "--imu-pty") {
      if (value.empty() || value[0] != '/') {
        parse.error = "--imu-pty: '" + value + "' is not an absolute path";
        return parse;
      }
      options.imu_pty = value;
    } else if (flag == "--imu-rate") {
      if (!parseNumber(value, number) || number < 1.0 || number > 10000.0) {
        parse.error = "--imu-rate: '" + value + "' is not a rate in [1, 10000] Hz";
        return parse;
      }
      options.imu_rate = number;
    } else if (flag == "--priority") {
      if (!parseInteger(value, 1, 99, integer)) {
        parse.error = "--priority: '" + value + "' is not a SCHED_FIFO priority 1..99";
        return parse;
      }
      options.priority = static_cast<int>(integer);
    } else if (flag == "--duration") {
      if (!parseNumber(value, number) || number < 0.0 || number > 1e7) {
        parse.error = "--duration: '" + value + "' is not a duration >= 0 s";
        return parse;
      }
      options.duration = number;
    }
  }
  if (!options.help && options.interface_name.empty()) parse.error = "--interface <name> is required";
  return parse;
}

}  // namespace rmpwbc::sim::app

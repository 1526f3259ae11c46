#include "firmware/app/robot_config.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>
#include <sys/stat.h>

#include "firmware/config/config_file.hpp"
#include "firmware/log/mcap_writer.hpp"
#include "hal/gamepad/input_event_codes.hpp"
#include "firmware/telemetry/listen_address.hpp"
#include "firmware/telemetry/telemetry_channel.hpp"
#include "firmware/telemetry/telemetry_server.hpp"
#include "hal/imu/mip_imu_parser.hpp"
#include "hal/imu/serial_imu_port.hpp"

namespace rmpwbc::app {
namespace {

using config::ConfigError;
using config::ConfigFile;

// Every key is required: a robot that starts on a default the operator never chose is the failure this file
// exists to prevent. Each getter names the expected value in the "missing" message.
class Required {
 public:
  explicit Required(ConfigFile& file) : f_(file) {}

  double number(const std::string& key, double min, double max) {
    need(key, "a number in [" + num(min) + ", " + num(max) + "]");
    return f_.getDouble(key, 0.0, min, max);
  }
  int integer(const std::string& key, int min, int max) {
    need(key, "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    return f_.getInt(key, 0, min, max);
  }
  bool boolean(const std::string& key) {
    need(key, "true or false");
    return f_.getBool(key, false);
  }
  std::string choice(const std::string& key, std::initializer_list<const char*> choices) {
    std::string allowed;
    for (const char* c : choices) allowed += allowed.empty() ? c : std::string(" | ") + c;
    need(key, "one of " + allowed);
    return f_.getChoice(key, "", choices);
  }
  std::string text(const std::string& key, const char* what) {
    need(key, what);
    return f_.getString(key, "");
  }

 private:
  static std::string num(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }
  void need(const std::string& key, const std::string& expected) const {
    if (!f_.has(key)) throw ConfigError(f_.origin() + ": missing key '" + key + "' (expected " + expected + ")");
  }
  ConfigFile& f_;
};

// "socketcan:can0" or "unix:/run/pat/can0".
void parseCan(const std::string& value, const std::string& origin, RobotConfig& c) {
  const auto colon = value.find(':');
  const std::string kind = colon == std::string::npos ? value : value.substr(0, colon);
  const std::string target = colon == std::string::npos ? "" : value.substr(colon + 1);
  const std::string where = origin + ": can.bus: '" + value + "' ";
  if (kind == "socketcan") {
    c.can_kind = CanKind::kSocketCan;
    if (target.empty() || target.size() > 15) throw ConfigError(where + "needs an interface name of 1..15 characters");
  } else if (kind == "unix") {
    c.can_kind = CanKind::kUnix;
    if (target.empty() || target[0] != '/' || target.size() > 107) {
      throw ConfigError(where + "needs an absolute socket path of at most 107 characters");
    }
  } else {
    throw ConfigError(where + "is not socketcan:<interface> or unix:<path>");
  }
  c.can_target = target;
}

// gamepad.device: none | /path | name:<device name>.
void parseGamepadDevice(const std::string& value, const std::string& origin, GamepadConfig& g) {
  const std::string where = origin + ": gamepad.device: '" + value + "' ";
  if (value == "none") {
    g.kind = GamepadDeviceKind::kNone;
    g.target.clear();
  } else if (value.rfind("name:", 0) == 0) {
    g.kind = GamepadDeviceKind::kName;
    g.target = value.substr(5);
    // EVIOCGNAME names are at most 255 bytes; leading blanks after the colon are the kernel's name, not ours.
    while (!g.target.empty() && g.target.front() == ' ') g.target.erase(g.target.begin());
    if (g.target.empty() || g.target.size() > 255) throw ConfigError(where + "needs a device name of 1..255 characters after name:");
  } else if (!value.empty() && value[0] == '/') {
    g.kind = GamepadDeviceKind::kPath;
    g.target = value;
    if (value.size() > 4095) throw ConfigError(where + "is longer than a path can be");
  } else {
    throw ConfigError(where + "is not none, an absolute path (/dev/input/eventN) or name:<device name>");
  }
}

int gamepadCode(const std::string& key, const std::string& value, const std::string& origin, hal::gamepad::CodeKind kind) {
  const int code = hal::gamepad::parseEventCode(value, kind);
  if (code < 0) {
    throw ConfigError(origin + ": " + key + ": '" + value + "' is not " +
                      (kind == hal::gamepad::CodeKind::kAxis ? "an absolute axis (ABS_X, ABS_Y, ABS_RX, ... or 0..63)"
                                                             : "a button (BTN_SOUTH, BTN_TL, ... or 0..767)"));
  }
  return code;
}

// "BTN_SELECT, BTN_MODE" (1..4 buttons) or "none".
std::array<int, kGamepadButtonsPerAction> gamepadButtons(const std::string& key, const std::string& value,
                                                         const std::string& origin) {
  std::array<int, kGamepadButtonsPerAction> out{kNoButton, kNoButton, kNoButton, kNoButton};
  if (value == "none") return out;
  std::size_t n = 0, start = 0;
  while (start <= value.size()) {
    const std::size_t comma = value.find(',', start);
    std::string item = value.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    while (!item.empty() && item.front() == ' ') item.erase(item.begin());
    while (!item.empty() && item.back() == ' ') item.pop_back();
    if (n == out.size()) throw ConfigError(origin + ": " + key + ": at most 4 buttons");
    out[n++] = gamepadCode(key, item, origin, hal::gamepad::CodeKind::kButton);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

RobotConfig parseRobotConfig(const std::string& text, const std::string& origin) {
  ConfigFile f = ConfigFile::parse(text, origin);
  Required r(f);
  RobotConfig c;
  c.origin = origin;

  parseCan(r.text("can.bus", "socketcan:<interface> or unix:<path>"), origin, c);
  // Ranges: at 1 Mbit/s six replies take about 0.8 ms, so 50 us per reply is the least that can work; a lockstep
  // simulator may need up to a second per tick on a loaded machine.
  c.reply_timeout_us = r.integer("can.reply_timeout_us", 50, 1'000'000);
  c.connect_timeout_ms = r.integer("can.connect_timeout_ms", 1, 10'000);
  c.max_stale_ticks = r.integer("can.max_stale_ticks", 1, 50);
  // After a bus fault the off sequence is retried every this many ms until every motor answered it. At least one
  // control period's worth of margin above a tick (10 ms: five ticks; faster only fills a bus-off controller's
  // transmit queue, ENOBUFS), at most 1 s (how long a motor may run its last command after the bus is back).
  c.safe_off_retry_ms = r.integer("can.safe_off_retry_ms", 10, 1000);

  for (std::size_t j = 0; j < c.joints.size(); ++j) {
    hal::motor::JointMotorMap& m = c.joints[j];
    const std::string base = std::string("motors.") + m.joint_name + ".";
    m.motor_id = static_cast<std::uint16_t>(r.integer(base + "id", 1, 255));
    const int direction = r.integer(base + "direction", -1, 1);
    if (direction == 0) throw ConfigError(origin + ": " + base + "direction: must be +1 or -1");
    m.direction = direction;
    // Within the motor's +-12.5 rad position range (data sheet); a larger offset could not be represented.
    m.zero_offset = r.number(base + "zero_offset", -12.5, 12.5);
  }
  int bad_joint = -1;
  if (const auto e = hal::motor::validateMapping(c.joints, bad_joint); e != hal::motor::MappingError::kNone) {
    throw ConfigError(origin + ": motors." + c.joints[static_cast<std::size_t>(bad_joint)].joint_name + ": " +
                      hal::motor::toString(e));
  }

  c.imu_device = r.text("imu.device", "a serial device path");
  c.imu_baud = r.integer("imu.baud", 115200, 921600);
  if (!hal::imu::isSupportedBaudRate(c.imu_baud)) {
    throw ConfigError(origin + ": imu.baud: " + std::to_string(c.imu_baud) +
                      " is not one of 115200, 230400, 460800, 921600 (the 3DM-GX5's rates)");
  }
  // The supervisor tolerates 5 faulty ticks (10 ms); an IMU silent for longer than 100 ms is gone.
  c.imu_stale_ms = r.integer("imu.stale_ms", 2, 100);

  c.mocap_address = r.text("mocap.address", "an IPv4 address");
  c.mocap_port = r.integer("mocap.port", 1, 65535);
  c.mocap_body_id = r.integer("mocap.body_id", 0, 65535);
  c.mocap_stale_ms = r.integer("mocap.stale_ms", 2, 1000);
  c.mocap_required = r.boolean("mocap.required");

  c.control_priority = r.integer("realtime.control_priority", 1, 99);
  c.control_cpu = r.integer("realtime.control_cpu", -1, 1023);
  c.mpc_priority = r.integer("realtime.mpc_priority", 1, 99);
  c.mpc_cpu = r.integer("realtime.mpc_cpu", -1, 1023);
  c.realtime_required = r.boolean("realtime.required");
  c.mpc_thread = r.boolean("realtime.mpc_thread");
  c.max_missed_deadlines = r.integer("realtime.max_missed_deadlines", 1, 1'000'000);
  c.max_consecutive_overruns = r.integer("realtime.max_consecutive_overruns", 1, 1'000'000);
  if (c.mpc_priority >= c.control_priority) {
    throw ConfigError(origin + ": realtime.mpc_priority: must be below realtime.control_priority (" +
                      std::to_string(c.control_priority) + "): the MPC must never preempt the control tick");
  }

  c.loop_mode = r.choice("loop.mode", {"realtime", "lockstep"}) == "lockstep" ? LoopMode::kLockstep
                                                                             : LoopMode::kRealtime;
  c.period_us = r.integer("loop.period_us", 2000, 2000);  // the controller's estimator and gait assume 500 Hz
  c.lockstep_timeout_ms = r.integer("loop.lockstep_timeout_ms", 10, 60'000);

  // Gains within what the AK80-9's MIT ranges hold at the joint (kp 0..500, kd 0..5 N m s/rad at the motor).
  c.hold_duration = r.number("hold.duration", 0.2, 30.0);
  c.hold_kp = r.number("hold.kp", 0.0, 200.0);
  c.hold_kd = r.number("hold.kd", 0.0, 5.0);
  for (std::size_t j = 0; j < c.joints.size(); ++j) {
    // Pat's joint ranges lie within +-3 rad (URDF limits); a posture beyond that is a typo.
    c.hold_posture[j] = r.number(std::string("hold.posture.") + c.joints[j].joint_name, -3.0, 3.0);
  }
  c.step_start_delay = r.number("step.start_delay", 0.0, 10.0);
  c.damping_kd = r.number("stop.damping_kd", 0.1, 5.0);
  c.damping_duration = r.number("stop.damping_duration", 0.0, 10.0);


  GamepadConfig& g = c.gamepad;
  parseGamepadDevice(r.text("gamepad.device", "none, /dev/input/eventN or name:<device name>"), origin, g);
  g.grab = r.boolean("gamepad.grab");
  // The reader reports every 10 ms: 20 ms is the least that is not a false alarm; beyond 5 s a stalled reader
  // would let the robot walk on its last command far too long.
  g.timeout_ms = r.integer("gamepad.timeout_ms", 20, 5000);
  g.silence_ms = r.integer("gamepad.silence_ms", 0, 60000);
  if (g.silence_ms > 0 && g.silence_ms < 50) {
    throw ConfigError(origin + ": gamepad.silence_ms: " + std::to_string(g.silence_ms) +
                      " is below 50 ms: a pad reports every 4-16 ms only while something changes (0 turns it off)");
  }
  const char* roles[kGamepadAxes] = {"vx", "vy", "wz"};
  for (int a = 0; a < kGamepadAxes; ++a) {
    GamepadAxisConfig& axis = g.axes[static_cast<std::size_t>(a)];
    const std::string base = std::string("gamepad.") + roles[a] + ".";
    axis.code = gamepadCode(base + "axis", r.text(base + "axis", "an absolute axis (ABS_X, ABS_Y, ABS_RX, ...)"), origin,
                            hal::gamepad::CodeKind::kAxis);
    axis.invert = r.boolean(base + "invert");
    axis.scale = r.number(base + "scale", 0.0, 1.0);
    for (int b = 0; b < a; ++b) {
      if (g.axes[static_cast<std::size_t>(b)].code == axis.code) {
        throw ConfigError(origin + ": " + base + "axis: the same axis as gamepad." + roles[b] + ".axis");
      }
    }
  }
  g.deadman = gamepadCode("gamepad.deadman", r.text("gamepad.deadman", "a button (BTN_TL, ...)"), origin,
                          hal::gamepad::CodeKind::kButton);
  g.step = gamepadButtons("gamepad.step", r.text("gamepad.step", "buttons (BTN_SOUTH, ...) or none"), origin);
  g.stop = gamepadButtons("gamepad.stop", r.text("gamepad.stop", "buttons (BTN_EAST, ...) or none"), origin);
  g.damp = gamepadButtons("gamepad.damp", r.text("gamepad.damp", "buttons (BTN_SELECT, BTN_MODE, ...) or none"), origin);
  // One button, one meaning: a dead-man that also damps, or a step that also stops, is a wiring mistake.
  {
    std::vector<std::pair<int, std::string>> used{{g.deadman, "gamepad.deadman"}};
    for (const auto& [list, key] : {std::pair{&g.step, "gamepad.step"}, std::pair{&g.stop, "gamepad.stop"},
                                    std::pair{&g.damp, "gamepad.damp"}}) {
      for (int code : *list) {
        if (code == kNoButton) continue;
        for (const auto& [other, other_key] : used) {
          if (other == code) {
            throw ConfigError(origin + ": " + key + ": " + hal::gamepad::eventCodeName(code, hal::gamepad::CodeKind::kButton) +
                              " is already " + other_key);
          }
        }
        used.emplace_back(code, key);
      }
    }
  }
  const std::string loss = r.choice("gamepad.on_loss", {"step", "stop", "damp"});
  g.on_loss = loss == "stop" ? GamepadLossReaction::kStop : loss == "damp" ? GamepadLossReaction::kDamp
                                                                            : GamepadLossReaction::kStep;

  c.log_path = r.text("log.path", "a file path, or none");
  c.log_every_ticks = r.integer("log.every_ticks", 1, 500);
  // The MCAP writer's bounds (firmware/log/mcap_writer.hpp says why): 4 KiB .. 64 MiB, 10 ms .. 1 s.
  c.log_chunk_bytes = r.integer("log.chunk_bytes", static_cast<int>(log::kMinChunkBytes),
                                static_cast<int>(log::kMaxChunkBytes));
  c.log_chunk_seconds = r.number("log.chunk_seconds", log::kMinChunkSeconds, log::kMaxChunkSeconds);
  c.log_compression = r.choice("log.compression", {"none", "zstd"});
  // The live view: bind loopback unless told otherwise; a port of 0 lets the kernel choose (printed at start);
  // each client costs up to about 1.2 MiB (firmware/telemetry/telemetry_server.hpp), hence at most 32; a channel's
  // rate is per second of robot time, at most one message per tick (500 Hz), 0 leaves the channel out.
  c.live_enabled = r.boolean("live.enabled");
  c.live_address = r.text("live.address", "an IPv4 address (127.0.0.1: this computer only)");
  if (const std::string e = telemetry::checkIpv4Address(c.live_address); !e.empty()) {
    throw ConfigError(origin + ": live.address: " + e);
  }
  c.live_port = r.integer("live.port", 0, 65535);
  c.live_max_clients = r.integer("live.max_clients", 1, telemetry::kMaxLiveClients);
  for (const FirmwareChannelInfo& channel : firmwareChannels()) {
    c.live_rate_hz[static_cast<std::size_t>(channel.channel)] =
        r.number(std::string("live.rate.") + channel.rate_key, 0.0, telemetry::kMaxChannelRateHz);
  }
  c.operator_socket = r.text("operator.socket", "an absolute socket path");
  if (c.operator_socket.empty() || c.operator_socket[0] != '/' || c.operator_socket.size() > 107) {
    throw ConfigError(origin + ": operator.socket: needs an absolute path of at most 107 characters");
  }
  c.controller_config = r.text("controller.config", "the controller configuration file (pat.cfg)");
  if (!c.controller_config.empty() && c.controller_config[0] != '/') {
    c.controller_config = (std::filesystem::path(origin).parent_path() / c.controller_config).lexically_normal().string();
  }
  f.requireAllConsumed();
  return c;
}

RobotConfig loadRobotConfig(const std::string& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) throw ConfigError(path + ": cannot open the robot configuration file");
  if (!S_ISREG(info.st_mode)) throw ConfigError(path + ": not a regular file");
  if (info.st_size == 0) throw ConfigError(path + ": the robot configuration file is empty");
  // A robot configuration is a few kilobytes; a megabyte is a wrong file, not a configuration.
  if (info.st_size > (1 << 20)) throw ConfigError(path + ": larger than 1 MiB: not a robot configuration");
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the robot configuration file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parseRobotConfig(buffer.str(), path);
}

}  // namespace rmpwbc::app

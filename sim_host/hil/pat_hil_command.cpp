// `pat-sim hil` command line: strict parsing (every option checked, unknown ones are errors) and the summary.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "sim_host/hil/pat_hil_server.hpp"

namespace rmpwbc::sim {
namespace {

constexpr const char* kHilUsage =
    "usage: pat-sim hil [options]\n"
    "Serves Pat's ODE world to a running pat-firmware (start it first with a robot configuration whose can.bus,\n"
    "imu.device, mocap.port and operator.socket match these options) and plays the operator: hold, step, stop.\n"
    "  --mode <lockstep|realtime>  lockstep (default): deterministic, one control period per SYNC frame\n"
    "  --pace <factor>             lockstep at most <factor> times real time (1: real time; default 0: as fast\n"
    "                              as pat-firmware answers)\n"
    "  --can <path>                CAN socket to listen on (default /tmp/pat-hil/can0)\n"
    "  --imu <path>                where to link the IMU pseudo-terminal (default /tmp/pat-hil/imu)\n"
    "  --mocap-port <port>         UDP port on 127.0.0.1 for the mocap packets (default 24601)\n"
    "  --operator <path>           pat-firmware's operator socket (default /tmp/pat-hil/operator.sock)\n"
    "  --hold-time <s>             simulated time in HOLD before `step` (default 1.5)\n"
    "  --no-step                   never send `step`: the robot stays held in HOLD, the bus is read back from the\n"
    "                              end of --hold-time and `stop` comes --duration later\n"
    "  --duration <s>              simulated time after `step` (default 10)\n"
    "  --seed <n>                  sensor-noise seed (default 1)\n"
    "  --push-force <N> --push-direction <deg> --push-start <s> --push-duration <s>\n"
    "                              one push on the base, times after `step` (defaults 0, 90, 2.462, 0.02)\n"
    "  --fault <what>@<s>          from that time (repeatable): motor:<id> silent, motors (all) silent,\n"
    "                              frames:<id> corrupt/short/unknown-id frames, late:<id> replies late every 2nd\n"
    "                              period, encoder-slip:<id> position +3 rad, full-scale:<id> every reply field at\n"
    "                              full scale, torque-limit:<id> torque at full scale, error-code:<id> 8-byte reply\n"
    "                              with error code 3, velocity-full-scale:<id> velocity at full scale, bus-off\n"
    "                              (one error frame), bus-off-for:<ms> (off that long: frames lost, no replies),\n"
    "                              can-closed (the CAN end closed),\n"
    "                              imu silent, imu-checksum, imu-frozen, imu-nan (gyro x), imu-accel-bias\n"
    "                              (+150 m/s^2 x), mocap silent, mocap-nan\n"
    "  --absent-motor <id>         a motor that never answers (pat-firmware must refuse to start)\n"
    "  --gamepad <path>            the operator's pad: a FIFO created here that pat-firmware reads (gamepad.device)\n"
    "  --script <file>             the operator's actions at simulated times after `step`: `<s> ctl <pat-ctl\n"
    "                              command>`, `<s> pad CODE=value ...` (one report), `<s> pad garbage <bytes>`,\n"
    "                              `<s> pad unplug` (sim_host/hil/hil_operator_script.hpp)\n"
    "  --out <folder>              write hil.csv (true state per tick) and hil.json\n"
    "  --timeout <s>               how long to wait for pat-firmware (default 20)\n"
    "Exit codes: 0 the robot stepped without falling or colliding and pat-firmware stayed in STEP, 1 otherwise,\n"
    "2 bad input.\n";

[[noreturn]] void fail(const std::string& message) {
  std::fprintf(stderr, "pat-sim hil: %s\n(run pat-sim hil --help for usage)\n", message.c_str());
  std::exit(2);
}

double number(const std::string& flag, const std::string& text, double min, double max) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  // Decimal only: strtod would also read hex ("0x10") and "inf".
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v) ||
      text.find_first_of("xXpP") != std::string::npos) {
    fail(flag + " needs a decimal number, got '" + text + "'");
  }
  if (v < min || v > max) fail(flag + " must lie in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  return v;
}

long long integer(const std::string& flag, const std::string& text, long long min, long long max) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos || text.size() > 18) {
    fail(flag + " needs a non-negative decimal integer, got '" + text + "'");
  }
  const long long v = std::stoll(text);
  if (v < min || v > max) fail(flag + " must lie in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  return v;
}

HilFault parseFault(const std::string& text) {
  const auto at = text.find('@');
  if (at == std::string::npos) fail("--fault needs <what>@<time>, got '" + text + "'");
  HilFault f;
  const std::string what = text.substr(0, at);
  f.time = number("--fault", text.substr(at + 1), 0.0, 3600.0);
  const struct {
    const char* name;
    HilFaultKind kind;
  } plain[] = {{"imu", HilFaultKind::kStopImu},          {"imu-checksum", HilFaultKind::kImuBadChecksum},
               {"imu-frozen", HilFaultKind::kImuFrozen},  {"imu-nan", HilFaultKind::kImuNan},
               {"imu-accel-bias", HilFaultKind::kImuAccelBias},
               {"mocap", HilFaultKind::kStopMocap},      {"mocap-nan", HilFaultKind::kMocapNan},
               {"motors", HilFaultKind::kSilenceAllMotors}, {"bus-off", HilFaultKind::kBusOff},
               {"can-closed", HilFaultKind::kCanClosed}};
  const struct {
    const char* prefix;
    HilFaultKind kind;
  } per_motor[] = {{"motor:", HilFaultKind::kSilenceMotor},
                   {"frames:", HilFaultKind::kBadFrames},
                   {"late:", HilFaultKind::kLateReplies},
                   {"encoder-slip:", HilFaultKind::kEncoderSlip},
                   {"full-scale:", HilFaultKind::kFullScale},
                   {"torque-limit:", HilFaultKind::kTorqueAtLimit},
                   {"error-code:", HilFaultKind::kErrorCode},
                   {"velocity-full-scale:", HilFaultKind::kVelocityFullScale}};
  const std::string bus_off_for = "bus-off-for:";
  if (what.rfind(bus_off_for, 0) == 0) {
    f.kind = HilFaultKind::kBusOffFor;
    f.duration_ms = static_cast<int>(integer("--fault", what.substr(bus_off_for.size()), 1, 60'000));
    return f;
  }
  for (const auto& p : plain) {
    if (what == p.name) {
      f.kind = p.kind;
      return f;
    }
  }
  for (const auto& p : per_motor) {
    const std::string prefix = p.prefix;
    if (what.rfind(prefix, 0) == 0) {
      f.kind = p.kind;
      f.motor_id = static_cast<int>(integer("--fault", what.substr(prefix.size()), 1, 255));
      return f;
    }
  }
  fail("--fault: unknown fault '" + what +
       "' (motor:<id>, motors, frames:<id>, late:<id>, encoder-slip:<id>, full-scale:<id>, torque-limit:<id>, "
       "error-code:<id>, velocity-full-scale:<id>, bus-off, bus-off-for:<ms>, can-closed, imu, imu-checksum, imu-frozen, imu-nan, imu-accel-bias, mocap, "
       "mocap-nan)");
  return f;
}

}  // namespace

int runHilCommand(int argc, char** argv) {
  HilOptions o;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) fail(a + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kHilUsage, stdout);
      return 0;
    } else if (a == "--mode") {
      const std::string v = value();
      if (v != "lockstep" && v != "realtime") fail("--mode must be lockstep or realtime, got '" + v + "'");
      o.lockstep = v == "lockstep";
    } else if (a == "--pace") {
      o.pace = number(a, value(), 0.0, 1000.0);
    } else if (a == "--can") {
      o.can_socket = value();
    } else if (a == "--imu") {
      o.imu_link = value();
    } else if (a == "--mocap-port") {
      o.mocap_port = static_cast<int>(integer(a, value(), 1, 65535));
    } else if (a == "--operator") {
      o.operator_socket = value();
    } else if (a == "--no-step") {
      o.step = false;
    } else if (a == "--hold-time") {
      o.hold_time = number(a, value(), 0.0, 600.0);
    } else if (a == "--duration") {
      o.duration = number(a, value(), 0.002, 3600.0);
    } else if (a == "--seed") {
      o.seed = static_cast<std::uint64_t>(integer(a, value(), 0, 999'999'999'999'999'999LL));
    } else if (a == "--push-force") {
      o.push_force = number(a, value(), -1e4, 1e4);
    } else if (a == "--push-direction") {
      o.push_direction_deg = number(a, value(), -360.0, 360.0);
    } else if (a == "--push-start") {
      o.push_start = number(a, value(), 0.0, 3600.0);
    } else if (a == "--push-duration") {
      o.push_duration = number(a, value(), 0.0, 10.0);
    } else if (a == "--fault") {
      o.faults.push_back(parseFault(value()));
    } else if (a == "--absent-motor") {
      o.absent_motors.push_back(static_cast<int>(integer(a, value(), 1, 255)));
    } else if (a == "--gamepad") {
      o.gamepad_fifo = value();
      if (o.gamepad_fifo.empty() || o.gamepad_fifo[0] != '/') fail("--gamepad needs an absolute path");
    } else if (a == "--script") {
      const std::string path = value();
      try {
        o.script = loadHilScript(path);
      } catch (const std::exception& e) {
        fail(std::string("--script: ") + e.what());
      }
    } else if (a == "--out") {
      o.out = value();
      if (o.out.empty()) fail("--out needs a folder");
    } else if (a == "--timeout") {
      o.connect_timeout = number(a, value(), 0.1, 600.0);
    } else {
      fail("unknown option '" + a + "'");
    }
  }
  if (!o.step && (!o.faults.empty() || o.push_force != 0.0)) {
    fail("--fault and --push-force act after `step`: they cannot be combined with --no-step");
  }
  for (const HilAction& a : o.script) {
    if (a.kind != HilActionKind::kOperator && o.gamepad_fifo.empty()) {
      fail("--script line " + std::to_string(a.line) + " drives the pad: it needs --gamepad <path>");
    }
  }
  if (!o.step && !o.script.empty()) fail("--script acts after `step`: it cannot be combined with --no-step");
  if (o.push_force != 0.0 && o.push_start + o.push_duration > o.duration) {
    fail("the push (--push-start + --push-duration) ends after the run (--duration)");
  }
  try {
    const HilResult r = runHilServer(o);
    const bool firmware_stepping = r.final_status.find("state: STEP") != std::string::npos;
    std::printf("hil (%s): %s after %.3f s simulated (%llu ticks in all, %llu CAN frames from pat-firmware)\n",
                o.lockstep ? "lockstep" : "realtime",
                r.fallen ? "FELL" : r.self_collisions > 0 ? "COLLIDED"
                : !r.stepped ? "NOT STEPPED" : !r.completed || !firmware_stepping ? "FIRMWARE STOPPED" : "stepping",
                r.simulated_time, static_cast<unsigned long long>(r.ticks), static_cast<unsigned long long>(r.frames));
    if (!r.error.empty()) std::printf("  error: %s\n", r.error.c_str());
    if (o.push_force != 0.0) {
      std::printf("  push %.1f N at %.1f deg for %.3f s from t = %.3f s\n", o.push_force, o.push_direction_deg,
                  o.push_duration, o.push_start);
    }
    if (r.fallen) std::printf("  fell (base below 0.25 m) at %.3f s\n", r.fall_time);
    std::printf("  leg self-collisions %llu (deepest %.4f m, min clearance %.4f m)\n",
                static_cast<unsigned long long>(r.self_collisions), r.max_penetration, r.min_capsule_clearance);
    std::printf("  pat-firmware at the end:\n");
    std::size_t start = 0;
    for (int line = 0; line < 4 && start < r.final_status.size(); ++line) {
      const std::size_t end = r.final_status.find('\n', start);
      std::printf("    %s\n", r.final_status.substr(start, end - start).c_str());
      if (end == std::string::npos) break;
      start = end + 1;
    }
    std::printf("  on the bus after the run: damping commands %llu, zero-torque %llu, other %llu; exit motor mode per "
                "motor:", static_cast<unsigned long long>(r.damping_commands),
                static_cast<unsigned long long>(r.zero_torque_commands), static_cast<unsigned long long>(r.other_commands));
    for (std::uint32_t e : r.exits) std::printf(" %u", e);
    std::printf("; commands after exit %llu\n", static_cast<unsigned long long>(r.commands_after_exit));
    if (r.bus_back_time >= 0.0 || r.frames_lost > 0) {
      std::printf("  bus off: %llu frames from pat-firmware lost; back at %.3f s; motor mode at the end:",
                  static_cast<unsigned long long>(r.frames_lost), r.bus_back_time);
      for (bool on : r.motor_mode_at_end) std::printf(" %d", on ? 1 : 0);
      std::printf("\n");
    }
    for (const std::string& line : r.script_log) std::printf("  %s\n", line.c_str());
    if (r.script_not_done > 0) std::printf("  script: %zu actions not done (after the run's end)\n", r.script_not_done);
    if (!o.out.empty()) std::printf("  wrote %s/hil.{csv,json}\n", o.out.c_str());
    return r.success() && firmware_stepping ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pat-sim hil: %s\n", e.what());
    return 2;
  }
}

}  // namespace rmpwbc::sim

// Command line of pat-motor-emulator (Pat's six emulated MIT-mode motor controllers on a real CAN interface).
// Parsed apart from main() so the test checks every flag and every kind of bad input.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rmpwbc::sim::app {

struct MotorEmulatorOptions {
  std::string interface_name;              // --interface (required), e.g. vcan0
  std::vector<std::uint16_t> silent_motors;  // --silent-motor <id>: takes commands, never replies
  struct ErrorCode {
    std::uint16_t motor_id = 0;
    std::uint8_t code = 0;
  };
  std::vector<ErrorCode> error_codes;      // --error-code <id>:<code>: reported in 8-byte replies
  bool status_replies = false;             // --status-replies: 8-byte replies (temperature, error code)
  double inertia = 0.02;                   // --inertia <kg m^2>: each joint's rigid inertia, joint side
  double physics_rate = 40000.0;           // --physics-rate <Hz>: joint integration (the motors' control rate)
  double duration = 0.0;                   // --duration <s>: exit after this long; 0 = until SIGTERM/SIGINT
  std::string imu_pty;                     // --imu-pty <path>: also an IMU (MIP packets) on a pty linked here
  double imu_rate = 500.0;                 // --imu-rate <Hz>
  int priority = 0;                        // --priority <1..99>: SCHED_FIFO (the motors are separate hardware
                                           // on the robot: on one shared CPU they must not starve)
  bool help = false;
};

struct MotorEmulatorParse {
  MotorEmulatorOptions options;
  std::string error;  // empty when the command line was good
  [[nodiscard]] bool ok() const { return error.empty(); }
};

MotorEmulatorParse parseMotorEmulatorOptions(const std::vector<std::string>& arguments);

extern const char* const kMotorEmulatorUsage;

}  // namespace rmpwbc::sim::app

// What the host must know about each motor type it talks to in MIT mode: the protocol's scaling ranges (both
// ends must agree on them, or every value is wrong) and the physical constants the emulator uses.
//
// All values are on the motor's output shaft (after its internal planetary gear), as the motor controller
// reports and takes them. Source: the robots' data sheet
// supplied with the paper (not in this repository; docs/robots.md lists what it says).
#pragma once

#include <cstdint>

namespace rmpwbc::hal::motor {

enum class MotorType : std::uint8_t {
  kAk80_9 = 0,     // T-motor AK80-9, V2 firmware ranges (velocity +-25.64 rad/s)
  kAk60_6,         // T-motor AK60-6 (velocity +-50 rad/s)
  kMiniCheetah,    // the MIT Mini Cheetah actuator and motor controller
  kAk80_9V1,       // AK80-9 on V1.1 firmware: velocity +-22.5 rad/s, otherwise as kAk80_9
  kAk60_6V1,       // AK60-6 on the firmware with velocity +-45 rad/s, otherwise as kAk60_6
};

inline constexpr int kMotorTypeCount = 5;

// The linear scaling range of each field of the MIT-mode frames.
struct MitRanges {
  double p_min, p_max;     // rad
  double v_min, v_max;     // rad/s
  double kp_min, kp_max;   // N m/rad
  double kd_min, kd_max;   // N m s/rad
  double t_min, t_max;     // N m
};

struct MotorSpec {
  const char* name;
  MitRanges ranges;
  double gear_ratio;           // internal planetary reduction, rotor to output shaft
  double torque_constant;      // N m/A on the rotor (Kt); also the back-EMF constant Ke in V s/rad (SI units)
  double winding_resistance;   // ohm (phase-to-phase resistance as the data sheet gives it)
  double peak_motor_torque;    // N m on the rotor

  // Peak torque on the output shaft (rotor peak times the gear).
  [[nodiscard]] constexpr double peakOutputTorque() const { return peak_motor_torque * gear_ratio; }
  // Peak current the controller allows (the rotor peak torque through Kt).
  [[nodiscard]] constexpr double peakCurrent() const { return peak_motor_torque / torque_constant; }
};

// The specification of a motor type. Never fails for a valid enum value.
const MotorSpec& motorSpec(MotorType type);
const char* toString(MotorType type);

// The ranges alone (the codec needs only these).
inline const MitRanges& mitRanges(MotorType type) { return motorSpec(type).ranges; }

}  // namespace rmpwbc::hal::motor

// Fault injection in Pat's closed loop (controller + ODE world + MIT-CAN motor path), one fault class at a time:
// Pat steps in place, the fault starts at `inject_at` and stays, and the run continues for `observe_for`. What is
// recorded is what a reviewer of a fault report wants: was it detected (and how long after it began), by which
// supervisor reason, what state the supervisor ended in, did the robot fall, were the last commands a safe
// state (damping only or off), and was the fault in the run's log (the per-tick safety-state column).
//
// Where the fault enters: motor and bus faults through the emulated motors and the in-process CAN bus (the same
// driver code as on the robot); sensor faults through the simulator's sensor hook (what a broken IMU, cable or
// driver would hand the controller); the QP failing through the whole-body controller's QP settings. Used by `pat-sim faults` (the table in docs/faults-and-bad-input.md) and its test.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "firmware/control/locomotion_config.hpp"
#include "firmware/safety/safety_supervisor.hpp"

namespace rmpwbc::sim {

enum class FaultClass {
  kOneMotorSilent,
  kAllMotorsSilent,
  kLateReplies,
  kMotorErrorCode,
  kBusOff,
  kCorruptAndForeignFrames,
  kImuSilent,
  kImuGarbage,
  kImuFrozen,
  kMocapLost,
  kNanJointVelocity,
  kNanImuRate,
  kNanMocap,
  kEstimatorDivergence,
  kQpFailing,
  kJointPositionLimit,
  kJointVelocityLimit,
  kJointVelocityImplausible,
  kTorqueSaturation,
};

struct FaultClassInfo {
  FaultClass fault;
  const char* name;         // command-line name, e.g. "one-motor-silent"
  const char* injection;    // what is done to the robot
  bool must_stop;           // the defined reaction is a safety stop (else: keep walking, degraded)
  safety::FaultReason expected_reason;  // the supervisor reason a stop must give (kNone when must_stop is false)
  // The same fault class injected through the firmware: pat-sim hil against pat-firmware, the ctest of
  // test/hil/hil_scenarios.sh (label hil) that checks its lifecycle reaction, with what differs there; or why the
  // class cannot be injected from outside the firmware.
  const char* firmware_test = nullptr;
};

// Every fault class, in table order.
const std::vector<FaultClassInfo>& faultClasses();
// Throws std::invalid_argument for an unknown name.
const FaultClassInfo& faultClassByName(const std::string& name);

// The step-in-place command's time in every fault run (s).
inline constexpr double kFaultRunStepCommandTime = 0.1;

struct FaultRunOptions {
  std::uint64_t seed = 1;
  // s; 0: from the gait schedule (leftSwingInjectionTime, rounded up to a control tick). The rows' expected
  // reactions are those of a fault that starts in the left swing: which leg is loaded decides what a fault does
  // first. With the left foot loaded (right swing or dual support, e.g. 1.8 or 2.31 s) the slipped left knee
  // encoder first lifts the estimated stance foot (stance foot lifted) and the 200 rad/s abduction velocity first
  // shows in the leg-kinematics velocity (estimator divergence): stops too, under another reason.
  double inject_at = 0.0;
  double observe_for = 3.0;  // s after the injection: longer than the supervisor's 2 s damping, so "off" is seen
};

// A quarter into the second left swing of the configuration's gait schedule after the step command at
// kFaultRunStepCommandTime (weight shift, then cycles of dual support, unload, swing, load per foot): 2.10 s with
// pat.cfg (left swing 2.039-2.285 s).
double leftSwingInjectionTime(const control::LocomotionConfig& config);

struct FaultRunResult {
  FaultClassInfo info;
  double inject_at = 0.0;           // s, when the fault started
  bool detected = false;            // the supervisor left kRunning
  double detection_delay = -1.0;    // s from injection to the stop (-1: no stop)
  safety::FaultReason reason = safety::FaultReason::kNone;
  safety::SafetyState final_state = safety::SafetyState::kRunning;
  bool fell = false;                // base below 0.25 m during the run
  double fall_time = -1.0;
  bool motors_safe = false;         // final commands: no stiffness, no torque; damping only or off
  bool logged = false;              // the stop is in the run's per-tick safety-state log
  std::uint32_t sensor_flags = 0;   // every sensor fault bit the controller's checks raised during the run
  double simulated_time = 0.0;
  // The defined reaction happened: a stop with the expected reason and safe motors, or (for degrading faults) no
  // stop and no fall.
  [[nodiscard]] bool asDefined() const;
};

FaultRunResult runFaultScenario(FaultClass fault, const FaultRunOptions& options = {});

// The Markdown table of docs/faults-and-bad-input.md (one row per result).
std::string formatFaultTable(const std::vector<FaultRunResult>& results, const FaultRunOptions& options);

}  // namespace rmpwbc::sim

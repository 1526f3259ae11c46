// pat-firmware's program: the thin I/O module around the controller. It owns the CAN transport and the motor
// driver, the IMU and motion-capture ports, the locomotion controller (the same code the simulator runs), the
// MPC thread, the non-real-time service (log, operator socket) and the lifecycle, and runs the 500 Hz loop:
//
//   wait (absolute clock_nanosleep; lockstep: as soon as the simulator answered)
//   read   motors (MotorBus), IMU (MIP over serial), mocap (UDP); staleness -> fault flags
//   act    operator command, the gamepad's snapshot (gamepad_teleop.hpp), lifecycle (robot_lifecycle.hpp): HOLD
//          ramp, STEP controller with the walking command (velocity_command_source.hpp), damping
//   write  motors
//   hand-offs: MPC request to its thread, the tick's record to the service
//
// After start-up the loop allocates nothing (it counts its own heap allocations and reports them) and its only
// system calls are the bus's, the ports' non-blocking reads and the timer's sleep.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "firmware/app/gamepad_service.hpp"
#include "firmware/app/gamepad_teleop.hpp"
#include "firmware/app/hold_ramp.hpp"
#include "firmware/app/mpc_worker.hpp"
#include "firmware/app/nonrealtime_service.hpp"
#include "firmware/app/overrun_guard.hpp"
#include "firmware/app/robot_config.hpp"
#include "firmware/app/robot_lifecycle.hpp"
#include "firmware/app/teleop_event_log.hpp"
#include "firmware/app/velocity_command_source.hpp"
#include "firmware/control/pat_locomotion_controller.hpp"
#include "firmware/control/velocity_command.hpp"
#include "hal/can/lockstep_transport.hpp"
#include "hal/imu/serial_imu_port.hpp"
#include "hal/mocap/udp_mocap_port.hpp"
#include "hal/socketcan/socketcan_transport.hpp"
#include "hal/unixcan/unix_can_transport.hpp"
#include "hal/motor/motor_bus.hpp"
#include "hal/motor/safe_off_recovery.hpp"
#include "rmpwbc/robots/pat_model.hpp"

namespace rmpwbc::app {

class PatRobot {
 public:
  using Robot = robots::Pat;
  using Controller = control::PatLocomotionController;
  static constexpr int kJoints = Robot::kNumJoints;
  static constexpr int kMpcHorizon = mpc::kDefaultHorizon;

  // Start-up: reads the controller configuration the robot configuration names and builds everything. Throws
  // (config::ConfigError, std::runtime_error) with a message naming the file and the problem.
  explicit PatRobot(RobotConfig config);
  ~PatRobot();

  // Start-up: opens the IMU, the mocap port, the operator socket and the log; starts the service and the MPC
  // thread; applies the real-time settings to the calling thread (the control thread). Returns an error
  // sentence (refuse to start), or empty. `report` receives the real-time set-up lines.
  std::string startUp(std::string& report);

  // The control loop on the calling thread until `stop_signal` becomes non-zero and the robot is safely off.
  // Returns the exit code (0 after a clean shutdown).
  int run(const std::atomic<int>& stop_signal);

  [[nodiscard]] std::string statusText() { return service_.statusText(); }

 private:
  void tick(std::int64_t now_ns, bool shutdown);
  void checkDeadline(bool overrun, std::uint32_t missed);
  void readSensors(std::int64_t now_ns);
  void takeOperatorCommand();
  void takeWalkCommand(const OperatorMessage& m, const char*& refusal);
  void takeGamepad();
  void handVelocityCommand();
  void enterState();
  void actConnect();
  void actEnable();
  void actHold();
  void actStep();
  void actDamping(bool is_stop);
  void actSafeOff();
  void abandonSafeOff(const char* why);
  void setDampingCommands();
  void goOff(const char* reason);
  void closeBus();
  void exchangeMpc();
  void publishRecord();
  [[nodiscard]] bool busActive() const;
  [[nodiscard]] double secondsInState() const;
  [[nodiscard]] double controllerTime() const;

  RobotConfig config_;
  control::LocomotionConfig controller_config_;
  std::unique_ptr<Controller> controller_;
  MpcWorker<kMpcHorizon> mpc_;
  std::unique_ptr<hal::can::CanTransport> transport_;
  hal::unixcan::UnixCanTransport* unix_ = nullptr;          // the one of these two that transport_ is
  hal::socketcan::SocketCanTransport* socketcan_ = nullptr;
  std::unique_ptr<hal::can::LockstepTransport> lockstep_;
  std::unique_ptr<hal::motor::MotorBus<kJoints>> bus_;
  hal::imu::SerialImuPort imu_;
  hal::mocap::UdpMocapPort mocap_;
  std::unique_ptr<RecordRing> records_;
  std::unique_ptr<CommandRing> commands_;
  std::unique_ptr<CommandResultRing> results_;
  NonRealtimeService service_;
  RobotLifecycle lifecycle_;
  OverrunGuard overrun_guard_;  // real-time mode: a gap or persistent overruns with the motors stiff -> DAMPING
  HoldRamp<kJoints> ramp_;
  hal::motor::SafeOffRecovery<kJoints> safe_off_;  // after a bus fault: the off sequence until every motor answered
  GamepadService gamepad_;                 // the pad's reader thread (gamepad.device = none: never started)
  GamepadTeleop teleop_;                   // what the pad means, per tick, on this thread
  VelocityCommandSource velocity_source_;  // who commands the walking velocity (STEP)
  TeleopEventLog teleop_events_;
  std::uint64_t velocity_requests_ = 0;

  io::SensorFrame<kJoints> sensors_{};
  io::CommandFrame<kJoints> commands_out_{};
  TickLogRecord record_{};
  CommandResult command_result_{};  // the operator command taken this tick (kNone: none) and its outcome
  std::int64_t tick_ = 0;
  std::int64_t now_ns_ = 0;
  std::int64_t state_entry_tick_ = 0;
  std::uint32_t seen_transitions_ = 0;
  bool step_commanded_ = false;
  std::uint32_t controller_fault_flags_ = 0;  // the controller's checked frame's bits, on a tick it ran (tick log)
  bool bus_open_ = false;
  bool shutting_down_ = false;
  std::uint64_t allocations_at_start_ = 0;
  std::array<char, RobotLifecycle::kReasonSize> reason_buffer_{};
};

}  // namespace rmpwbc::app

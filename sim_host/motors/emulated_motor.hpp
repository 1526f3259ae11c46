// One emulated MIT-mode motor controller (T-motor AK series / Mini Cheetah), as the simulator's actuator model.
//
// It behaves on the bus as the real controller does: it takes 8-byte command frames and the three special
// frames addressed to its id, answers every frame it takes with a quantized reply (position 16 bit, velocity and
// torque 12 bit, optionally the 8-byte variant with temperature and error code), honours enter/exit motor mode
// and set-zero, and remembers its last command across a disable (when re-enabled it resumes that command until
// a new one arrives: the data sheet's quirk, reproduced on purpose so the driver's guard against it is tested).
//
// Physics (all on the motor's output shaft unless said otherwise), evaluated at the motor's own control rate and
// held in between (zero-order hold):
//   tau_cmd = kp (p_des - p) + kd (v_des - v) + t_ff                         the MIT-mode PD law
//   i_cmd   = tau_cmd / (Kt N)                                               N: internal gear, Kt on the rotor
//   i       in [(-V - Ke w)/R, (V - Ke w)/R],  w = N v  (rotor speed)         supply limit with back-EMF, Ke = Kt
//   |i|     <= i_peak = tau_peak_rotor / Kt                                  the controller's current limit
//   tau     = Kt N i                                                          what the motor applies and reports
// and on the joint (after the external belt of ratio r and direction s):
//   tau_joint = s r tau - b qd - f tanh(qd / v_f)      viscous b = 0.01 N m s/rad, dry f = 0.2 N m
//
// Simplifications (documented in hal/README.md): the terminal voltage bound treats the motor as a DC machine
// (no inductance, no FOC voltage-vector/hexagon limit, no field weakening, no current-loop dynamics: the
// current reaches its command within one control period); losses in the gear and belt other than the joint
// friction are ignored; the dry friction is regularised with tanh over v_f (default 0.05 rad/s) so that an
// explicit physics step does not chatter; temperature is constant.
#pragma once

#include <cstdint>

#include "hal/can/can_frame.hpp"
#include "hal/motor/joint_mapping.hpp"
#include "hal/motor/mit_protocol.hpp"
#include "hal/motor/motor_spec.hpp"

namespace rmpwbc::sim::motors {

struct EmulatedMotorSettings {
  double supply_voltage = 24.0;            // V (Pat's battery)
  double control_period = 1.0 / 40000.0;   // s; the Mini Cheetah controller closes its loops at 40 kHz
  double joint_viscous_damping = 0.01;     // N m s/rad on the joint
  double joint_dry_friction = 0.2;         // N m on the joint
  double dry_friction_velocity = 0.05;     // rad/s, tanh regularisation of the dry friction
  double set_zero_busy_time = 1.5;         // s the controller is unresponsive after set-zero (data sheet)
  bool reply_with_status = false;          // answer with the 8-byte variant (temperature + error code)
  std::uint8_t temperature = 30;           // deg C reported in 8-byte replies
};

class EmulatedMotor {
 public:
  EmulatedMotor() = default;
  EmulatedMotor(const hal::motor::JointMotorMap& mapping, const EmulatedMotorSettings& settings);

  // Takes one frame addressed to this motor (id already matched). Malformed frames are ignored (and counted),
  // as a real controller ignores what it cannot parse.
  void handleFrame(const hal::can::CanFrame& frame);

  // Advances the motor by dt with the joint's state over that step (joint side) and returns the joint torque
  // to apply during the step: motor torque through the belt, minus joint damping and dry friction.
  double step(double q_joint, double qd_joint, double dt);

  // The encoder reading at an instant between steps (no torque update): a reply sent after the last physics
  // step of an interval must carry the state at its end, not the state that step started from.
  void sense(double q_joint, double qd_joint);

  // Builds the next pending reply (one per frame taken) from the last state seen by step() or sense(). False if
  // none pending, or the motor is silent (not responding, or busy zeroing).
  bool popReply(hal::can::CanFrame& frame);

  // Fault injection.
  void setResponding(bool responding) { responding_ = responding; }
  void setErrorCode(std::uint8_t code) { error_code_ = code; }

  // Observation, for tests and logs.
  [[nodiscard]] bool motorMode() const { return motor_mode_; }
  [[nodiscard]] bool busy() const { return busy_time_left_ > 0.0; }
  [[nodiscard]] const hal::motor::MitCommand& lastCommand() const { return command_; }
  [[nodiscard]] double outputTorque() const { return output_torque_; }     // N m, motor output shaft
  [[nodiscard]] double motorPosition() const { return position_; }         // rad, output shaft, unwrapped
  [[nodiscard]] double motorVelocity() const { return velocity_; }         // rad/s, output shaft
  [[nodiscard]] double zeroPosition() const { return zero_position_; }
  [[nodiscard]] std::uint64_t framesTaken() const { return frames_taken_; }
  [[nodiscard]] std::uint64_t framesIgnored() const { return frames_ignored_; }
  [[nodiscard]] const hal::motor::JointMotorMap& mapping() const { return mapping_; }
  [[nodiscard]] const hal::motor::MotorSpec& spec() const { return *spec_; }
  [[nodiscard]] const EmulatedMotorSettings& settings() const { return settings_; }

  // The saturated output torque for a commanded output torque at output speed v (the torque-speed model).
  [[nodiscard]] double saturate(double torque_command, double output_velocity) const;
  // The position the motor reports: relative to its zero and wrapped into the protocol's range.
  [[nodiscard]] double reportedPosition() const;

 private:
  void updateTorque();

  hal::motor::JointMotorMap mapping_{};
  const hal::motor::MotorSpec* spec_ = &hal::motor::motorSpec(hal::motor::MotorType::kAk80_9);
  EmulatedMotorSettings settings_{};
  hal::motor::MitCommand command_{};   // the last command taken in motor mode (remembered across a disable)
  bool motor_mode_ = false;
  bool responding_ = true;
  bool stepped_ = false;
  std::uint8_t error_code_ = 0;
  double position_ = 0.0;               // output shaft, before the motor's own zero
  double velocity_ = 0.0;
  double zero_position_ = 0.0;          // output-shaft position taken as zero by set-zero
  double output_torque_ = 0.0;
  double time_since_update_ = 0.0;
  double busy_time_left_ = 0.0;
  std::uint32_t pending_replies_ = 0;
  std::uint64_t frames_taken_ = 0;
  std::uint64_t frames_ignored_ = 0;
};

}  // namespace rmpwbc::sim::motors

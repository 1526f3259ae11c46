#include "sim_host/motors/emulated_motor.hpp"

#include <algorithm>
#include <cmath>

namespace rmpwbc::sim::motors {

namespace hm = rmpwbc::hal::motor;

EmulatedMotor::EmulatedMotor(const hm::JointMotorMap& mapping, const EmulatedMotorSettings& settings)
    : mapping_(mapping), spec_(&hm::motorSpec(mapping.type)), settings_(settings) {}

void EmulatedMotor::handleFrame(const hal::can::CanFrame& frame) {
  if (busy()) {
    ++frames_ignored_;  // zeroing: the controller does not listen
    return;
  }
  const hm::SpecialCommand special = hm::classifySpecial(frame);
  switch (special) {
    case hm::SpecialCommand::kEnterMotorMode:
      motor_mode_ = true;  // resumes command_, whatever it was: the quirk
      break;
    case hm::SpecialCommand::kExitMotorMode:
      motor_mode_ = false;
      break;
    case hm::SpecialCommand::kSetZero:
      zero_position_ = position_;
      busy_time_left_ = settings_.set_zero_busy_time;
      break;
    case hm::SpecialCommand::kNone: {
      hm::MitCommand decoded;
      if (hm::unpackCommand(frame, spec_->ranges, decoded) != hm::CodecError::kNone) {
        ++frames_ignored_;
        return;
      }
      if (motor_mode_) command_ = decoded;  // in rest mode commands are answered but not taken
      break;
    }
  }
  ++frames_taken_;
  if (special != hm::SpecialCommand::kSetZero) ++pending_replies_;
  // A torque update happens at the next control instant, i.e. at the next step() (zero-order hold).
}

double EmulatedMotor::saturate(double torque_command, double output_velocity) const {
  const double n = spec_->gear_ratio;
  const double kt = spec_->torque_constant;
  const double ke = kt;  // SI units: back-EMF constant (V s/rad) equals torque constant (N m/A)
  const double r = spec_->winding_resistance;
  const double v = settings_.supply_voltage;
  const double rotor_speed = n * output_velocity;
  // Terminal voltage R i + Ke w must stay within the supply: i in [(-V - Ke w)/R, (V - Ke w)/R].
  const double i_supply_max = (v - ke * rotor_speed) / r;
  const double i_supply_min = (-v - ke * rotor_speed) / r;
  const double i_peak = spec_->peakCurrent();
  const double i_max = std::min(i_peak, i_supply_max);
  const double i_min = std::max(-i_peak, i_supply_min);
  const double i_cmd = torque_command / (kt * n);
  // Past the no-load speed the window lies entirely on one side of zero: the supply can only brake.
  const double i = i_min <= i_max ? std::clamp(i_cmd, i_min, i_max) : (i_cmd > 0 ? i_max : i_min);
  return i * kt * n;
}

double EmulatedMotor::reportedPosition() const {
  const double p = position_ - zero_position_;
  const double span = spec_->ranges.p_max - spec_->ranges.p_min;
  // Wrap into [p_min, p_max): the motor's multi-turn count is not sent (data sheet: positions wrap at 12.5 rad).
  return p - span * std::floor((p - spec_->ranges.p_min) / span);
}

void EmulatedMotor::updateTorque() {
  if (!motor_mode_ || busy()) {
    output_torque_ = 0.0;
    return;
  }
  const double p = position_ - zero_position_;  // the controller servos its unwrapped multi-turn position
  const double tau = command_.kp * (command_.p_des - p) + command_.kd * (command_.v_des - velocity_) +
                     command_.t_ff;
  output_torque_ = saturate(tau, velocity_);
}

void EmulatedMotor::sense(double q_joint, double qd_joint) {
  // The emulated encoder reads the motor-side angle of the same mapping the host uses, so host and emulator
  // agree on the joint angle until a set-zero moves the motor's own zero (as on the robot).
  position_ = hm::motorPositionFromJoint(mapping_, q_joint);
  velocity_ = hm::motorVelocityFromJoint(mapping_, qd_joint);
}

double EmulatedMotor::step(double q_joint, double qd_joint, double dt) {
  sense(q_joint, qd_joint);
  time_since_update_ += dt;
  if (!stepped_ || time_since_update_ >= settings_.control_period) {
    updateTorque();
    time_since_update_ = stepped_ ? std::fmod(time_since_update_, settings_.control_period) : 0.0;
    stepped_ = true;
  }
  if (busy_time_left_ > 0.0) {
    busy_time_left_ -= dt;
    // A nanosecond of slack so that 1500 steps of 1 ms end a 1.5 s wait despite rounding.
    if (busy_time_left_ <= 1e-9) busy_time_left_ = 0.0;
  }
  const double friction = settings_.joint_viscous_damping * qd_joint +
                          settings_.joint_dry_friction * std::tanh(qd_joint / settings_.dry_friction_velocity);
  return hm::jointTorqueFromMotor(mapping_, output_torque_) - friction;
}

bool EmulatedMotor::popReply(hal::can::CanFrame& frame) {
  if (pending_replies_ == 0) return false;
  if (!responding_ || busy()) {
    pending_replies_ = 0;  // a silent motor's replies are lost, not delayed
    return false;
  }
  --pending_replies_;
  hm::MitReply reply;
  reply.motor_id = static_cast<std::uint8_t>(mapping_.motor_id);
  reply.position = reportedPosition();
  reply.velocity = velocity_;
  reply.torque = output_torque_;
  reply.has_status = settings_.reply_with_status;
  reply.temperature = settings_.temperature;
  reply.error_code = error_code_;
  return hm::packReply(reply, spec_->ranges, frame) == hm::CodecError::kNone;
}

}  // namespace rmpwbc::sim::motors

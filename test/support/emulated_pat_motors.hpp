// Pat's six emulated motor controllers on an in-process bus, at the standing posture, with the joint state moved
// by hand: the far side of the wire for tests of the MotorBus driver and of what is built on it. A test puts its
// driver on `bus.host()` (or on a transport wrapped around it) and calls exchange() once per control tick.
#pragma once

#include <Eigen/Core>

#include "hal/can/in_process_bus.hpp"
#include "hal/motor/joint_mapping.hpp"
#include "sim_host/motors/emulated_motor_set.hpp"

namespace rmpwbc::test {

struct EmulatedPatMotors {
  static constexpr int kJoints = hal::motor::kPatJointCount;
  using Vector = Eigen::Matrix<double, kJoints, 1>;

  explicit EmulatedPatMotors(sim::motors::EmulatedMotorSettings settings = {})
      : motors(bus.device(), hal::motor::patJointMapping(), settings) {}

  // One lockstep exchange: the motors take what reached them, see the joint state, and answer.
  void exchange() {
    motors.processCommands();
    motors.step(q, qd, 2e-3, tau);
    motors.sendReplies();
  }

  [[nodiscard]] int motorsInMotorMode() const {
    int n = 0;
    for (int j = 0; j < kJoints; ++j) n += motors.motor(j).motorMode() ? 1 : 0;
    return n;
  }

  hal::can::InProcessBus bus;
  sim::motors::EmulatedMotorSet<kJoints> motors;
  Vector q = (Vector() << 0.16, -0.46, 1.2, -0.16, -0.46, 1.2).finished();  // the standing posture
  Vector qd = Vector::Zero();
  Vector tau = Vector::Zero();  // what the motors applied in the last exchange
};

}  // namespace rmpwbc::test

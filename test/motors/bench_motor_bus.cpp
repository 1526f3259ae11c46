// Codec and one full bus round trip for Pat's six motors: write (pack + send) -> emulated motors (take, step,
// reply) -> read (receive + unpack + map), as the simulator runs it each tick.
#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include "firmware/io/command_frame.hpp"
#include "firmware/io/sensor_frame.hpp"
#include "hal/can/in_process_bus.hpp"
#include "hal/motor/joint_mapping.hpp"
#include "hal/motor/mit_protocol.hpp"
#include "hal/motor/motor_bus.hpp"
#include "sim_host/motors/emulated_motor_set.hpp"

namespace {

using namespace rmpwbc::hal::motor;

void BM_PackUnpackCommand(benchmark::State& state) {
  const MitRanges& r = mitRanges(MotorType::kAk80_9);
  rmpwbc::hal::can::CanFrame frame;
  MitCommand c{0.3, -1.0, 5.0, 1.5, 0.7};
  for (auto _ : state) {
    benchmark::DoNotOptimize(packCommand(1, c, r, frame));
    benchmark::DoNotOptimize(unpackCommand(frame, r, c));
  }
}
BENCHMARK(BM_PackUnpackCommand);

void BM_SixMotorBusRoundTrip(benchmark::State& state) {
  rmpwbc::hal::can::InProcessBus bus;
  MotorBus<kPatJointCount> driver(bus.host(), patJointMapping());
  rmpwbc::sim::motors::EmulatedMotorSet<kPatJointCount> motors(bus.device(), patJointMapping());
  driver.configure();
  driver.activate();
  rmpwbc::io::SensorFrame<kPatJointCount> sensors;
  rmpwbc::io::CommandFrame<kPatJointCount> commands;
  for (auto& c : commands.joints) c = {0.2, 0.0, 5.0, 1.5, 0.1, true};
  Eigen::Matrix<double, kPatJointCount, 1> q = Eigen::Matrix<double, kPatJointCount, 1>::Constant(0.1);
  Eigen::Matrix<double, kPatJointCount, 1> qd = Eigen::Matrix<double, kPatJointCount, 1>::Zero();
  Eigen::Matrix<double, kPatJointCount, 1> tau;
  for (auto _ : state) {
    driver.write(commands);
    motors.processCommands();
    motors.step(q, qd, 2e-3, tau);
    motors.sendReplies();
    benchmark::DoNotOptimize(driver.read(sensors));
    benchmark::DoNotOptimize(tau.data());
  }
}
BENCHMARK(BM_SixMotorBusRoundTrip);

}  // namespace

BENCHMARK_MAIN();

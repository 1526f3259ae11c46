// pat-motor-emulator's parts: the rigid joint load (a PD hold settles where the driver asked, a constant
// torque gives the analytic motion, time is carried without drift, a stall is skipped not replayed, no
// allocation) and its command line (every flag; bad input named). The program itself runs in the kernel test
// bench (scripts/kernel-test/steps/30-motor-emulator.sh) on vcan.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <filesystem>

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include "firmware/io/command_frame.hpp"
#include "firmware/io/sensor_frame.hpp"
#include "hal/can/in_process_bus.hpp"
#include "hal/motor/joint_mapping.hpp"
#include "hal/motor/motor_bus.hpp"
#include "hal/imu/mip_imu_parser.hpp"
#include "sim_host/cli/pat_motor_emulator/imu_pty_streamer.hpp"
#include "sim_host/cli/pat_motor_emulator/motor_emulator_options.hpp"
#include "sim_host/motors/emulated_motor_set.hpp"
#include "sim_host/motors/rigid_joint_load.hpp"
#include "test/support/allocation_counter.hpp"

namespace {

using namespace rmpwbc::hal::motor;
using rmpwbc::hal::can::InProcessBus;
using rmpwbc::sim::motors::EmulatedMotorSet;
using rmpwbc::sim::motors::EmulatedMotorSettings;
using rmpwbc::sim::motors::RigidJointLoad;
namespace io = rmpwbc::io;
namespace app = rmpwbc::sim::app;

constexpr int kJoints = kPatJointCount;
using Load = RigidJointLoad<kJoints>;

EmulatedMotorSettings frictionless() {
  EmulatedMotorSettings settings;
  settings.joint_viscous_damping = 0.0;
  settings.joint_dry_friction = 0.0;
  return settings;
}

struct Rig {
  explicit Rig(EmulatedMotorSettings settings, double inertia = 0.02, double step = 1.0 / 40000.0)
      : driver(bus.host(), patJointMapping()),
        motors(bus.device(), patJointMapping(), settings),
        load(Load::JointVector::Constant(inertia), step) {}

  // One 2 ms control tick as the firmware runs it against the emulator: write, the motors answer at once,
  // the joints move for the rest of the tick, the next read gets the replies.
  void tick() {
    ASSERT_EQ(driver.write(commands), MotorBusStatus::kOk);
    motors.service();
    load.advance(motors, 2e-3);
    ASSERT_NE(driver.read(sensors), MotorBusStatus::kBusError);
  }

  InProcessBus bus;
  MotorBus<kJoints> driver;
  EmulatedMotorSet<kJoints> motors;
  Load load;
  io::SensorFrame<kJoints> sensors;
  io::CommandFrame<kJoints> commands;
};

TEST(RigidJointLoad, APdHoldThroughTheDriverSettlesOnTheTarget) {
  Rig rig(EmulatedMotorSettings{});
  ASSERT_EQ(rig.driver.configure(), MotorBusStatus::kOk);
  ASSERT_EQ(rig.driver.activate(), MotorBusStatus::kOk);
  rig.motors.service();
  const Load::JointVector target = (Load::JointVector() << 0.1, -0.4, 1.1, -0.1, -0.4, 1.1).finished();
  for (int j = 0; j < kJoints; ++j) {
    rig.commands.joints[static_cast<std::size_t>(j)] = {target[j], 0.0, 40.0, 1.0, 0.0, true};
  }
  for (int tick = 0; tick < 1000; ++tick) rig.tick();  // 2 s
  for (int j = 0; j < kJoints; ++j) {
    // Dry friction 0.2 N m against kp 40 N m/rad leaves at most 5 mrad; the reading adds quantization.
    EXPECT_NEAR(rig.load.position()[j], target[j], 0.006) << j;
    EXPECT_NEAR(rig.sensors.joint_position[j], rig.load.position()[j], 0.001) << j;
    EXPECT_NEAR(rig.load.velocity()[j], 0.0, 1e-3) << j;
  }
}

TEST(RigidJointLoad, AConstantTorqueGivesTheAnalyticMotion) {
  EmulatedMotorSet<kJoints>::Mapping mapping = patJointMapping();
  InProcessBus bus;
  EmulatedMotorSet<kJoints> motors(bus.device(), mapping, frictionless());
  const double inertia = 0.05;
  Load load(Load::JointVector::Constant(inertia), 1.0 / 40000.0);
  // Motor 2 (left hip, ratio 1, direction +1): motor mode, then a pure feed-forward torque.
  rmpwbc::hal::can::CanFrame frame;
  ASSERT_EQ(packSpecial(2, SpecialCommand::kEnterMotorMode, frame), CodecError::kNone);
  ASSERT_EQ(bus.host().send(frame), rmpwbc::hal::can::CanStatus::kOk);
  MitCommand command;
  command.t_ff = 1.0;
  ASSERT_EQ(packCommand(2, command, mitRanges(MotorType::kAk80_9), frame).error, CodecError::kNone);
  ASSERT_EQ(bus.host().send(frame), rmpwbc::hal::can::CanStatus::kOk);
  motors.processCommands();
  const double applied = motors.motor(1).lastCommand().t_ff;  // the quantized torque
  const double duration = 0.5;
  for (int i = 0; i < 250; ++i) load.advance(motors, duration / 250);
  // 20,000 steps of 25 us, give or take the last one to rounding of the carried remainder.
  EXPECT_GE(load.steps(), 19999);
  EXPECT_LE(load.steps(), 20000);
  const double t = static_cast<double>(load.steps()) / 40000.0;
  const double expected = 0.5 * applied / inertia * t * t;
  // Semi-implicit Euler: error a/2 * t * dt, relative dt / t = 5e-5.
  EXPECT_NEAR(load.position()[1], expected, 1e-4 * expected);
  EXPECT_NEAR(load.velocity()[1], applied / inertia * t, 1e-9);
  for (int j : {0, 2, 3, 4, 5}) EXPECT_EQ(load.position()[j], 0.0) << j;  // not in motor mode: no torque
}

TEST(RigidJointLoad, TimeIsCarriedWithoutDriftAndAStallIsSkipped) {
  InProcessBus bus;
  EmulatedMotorSet<kJoints> motors(bus.device(), patJointMapping(), frictionless());
  Load load(Load::JointVector::Constant(0.02), 1e-3);
  for (int i = 0; i < 1000; ++i) load.advance(motors, 0.25e-3);  // four calls per step
  EXPECT_EQ(load.steps(), 250);
  EXPECT_EQ(load.skipped(), 0);
  load.advance(motors, 10.0, 100);  // a 10 s stall: 100 steps run, the rest skipped
  EXPECT_EQ(load.steps(), 350);
  EXPECT_EQ(load.skipped(), 9900);
  load.advance(motors, 1e-3);
  EXPECT_EQ(load.steps(), 351);
}

TEST(RigidJointLoad, AdvanceDoesNotAllocate) {
  if (!rmpwbc::test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable";
  Rig rig(EmulatedMotorSettings{});
  ASSERT_EQ(rig.driver.configure(), MotorBusStatus::kOk);
  ASSERT_EQ(rig.driver.activate(), MotorBusStatus::kOk);
  rmpwbc::test::AllocationScope scope;
  for (int tick = 0; tick < 50; ++tick) rig.tick();
  EXPECT_EQ(scope.allocations(), 0u);
}

TEST(MotorEmulatorOptions, EveryFlagIsRead) {
  const auto parse = app::parseMotorEmulatorOptions({"--interface", "vcan0", "--silent-motor", "3", "--silent-motor",
                                                     "6", "--error-code", "2:17", "--inertia", "0.5",
                                                     "--physics-rate", "10000", "--duration", "2.5",
                                                     "--imu-pty", "/tmp/imu", "--imu-rate", "250", "--priority", "90"});
  ASSERT_TRUE(parse.ok()) << parse.error;
  const auto& o = parse.options;
  EXPECT_EQ(o.interface_name, "vcan0");
  ASSERT_EQ(o.silent_motors.size(), 2u);
  EXPECT_EQ(o.silent_motors[0], 3);
  EXPECT_EQ(o.silent_motors[1], 6);
  ASSERT_EQ(o.error_codes.size(), 1u);
  EXPECT_EQ(o.error_codes[0].motor_id, 2);
  EXPECT_EQ(o.error_codes[0].code, 17);
  EXPECT_TRUE(o.status_replies);  // implied by --error-code
  EXPECT_DOUBLE_EQ(o.inertia, 0.5);
  EXPECT_DOUBLE_EQ(o.physics_rate, 10000.0);
  EXPECT_DOUBLE_EQ(o.duration, 2.5);
  EXPECT_EQ(o.imu_pty, "/tmp/imu");
  EXPECT_DOUBLE_EQ(o.imu_rate, 250.0);
  EXPECT_EQ(o.priority, 90);
  EXPECT_TRUE(app::parseMotorEmulatorOptions({"--help"}).options.help);
}

TEST(MotorEmulatorOptions, BadInputIsNamed) {
  const struct {
    std::vector<std::string> arguments;
    const char* expected;
  } cases[] = {
      {{}, "--interface <name> is required"},
      {{"--interface"}, "--interface needs a value"},
      {{"--interface", "vcan0", "--silent-motor", "7"}, "not one of Pat's motor ids"},
      {{"--interface", "vcan0", "--silent-motor", "2x"}, "not one of Pat's motor ids"},
      {{"--interface", "vcan0", "--error-code", "2"}, "<motor id 1..6>:<code 1..255>"},
      {{"--interface", "vcan0", "--error-code", "2:0"}, "<motor id 1..6>:<code 1..255>"},
      {{"--interface", "vcan0", "--inertia", "-1"}, "not an inertia"},
      {{"--interface", "vcan0", "--inertia", "nan"}, "not an inertia"},
      {{"--interface", "vcan0", "--physics-rate", "10"}, "not a rate"},
      {{"--interface", "vcan0", "--duration", "inf"}, "not a duration"},
      {{"--interface", "vcan0", "--imu-pty", "relative/imu"}, "not an absolute path"},
      {{"--interface", "vcan0", "--imu-rate", "0"}, "not a rate in [1, 10000] Hz"},
      {{"--interface", "vcan0", "--priority", "100"}, "not a SCHED_FIFO priority 1..99"},
      {{"--interface", "vcan0", "--bogus"}, "unknown option '--bogus'"},
      {{"--interface", "vcan0", "stray"}, "unexpected argument 'stray'"},
  };
  for (const auto& c : cases) {
    const auto parse = app::parseMotorEmulatorOptions(c.arguments);
    EXPECT_FALSE(parse.ok()) << c.expected;
    EXPECT_NE(parse.error.find(c.expected), std::string::npos) << parse.error;
  }
}

TEST(ImuPtyStreamer, AReaderOfTheLinkGetsValidPacketsOfARobotStandingStill) {
  const std::filesystem::path link = std::filesystem::temp_directory_path() / "rmpwbc-test-imu-pty";
  app::ImuPtyStreamer imu;
  const std::string error = imu.open(link.string(), 500.0);
  if (!error.empty()) GTEST_SKIP() << "no pseudo-terminals here: " << error;
  ASSERT_TRUE(std::filesystem::is_symlink(link));
  const int fd = ::open(link.c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK);
  ASSERT_GE(fd, 0);
  // 10 ms of calls every 0.5 ms at 500 Hz: 5 packets (the first at once).
  for (std::int64_t t = 1'000'000; t < 11'000'000; t += 500'000) imu.publish(t);
  EXPECT_EQ(imu.packetsWritten(), 5u);
  // A pseudo-terminal may hand the bytes over in pieces (one read returned a single packet on a loaded machine):
  // read until the five packets' bytes are in, or nothing more comes for a second.
  std::uint8_t bytes[4096];
  ssize_t got = 0;
  for (;;) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 1000) <= 0) break;
    const ssize_t n = ::read(fd, bytes + got, sizeof(bytes) - static_cast<std::size_t>(got));
    if (n <= 0) break;
    got += n;
    if (got == static_cast<ssize_t>(sizeof(bytes))) break;
    int packets = 0;
    rmpwbc::hal::imu::MipFramer count;
    for (ssize_t i = 0; i < got; ++i) packets += count.push(bytes[i]) ? 1 : 0;
    if (packets >= 5) break;
  }
  ::close(fd);
  ASSERT_GT(got, 0);
  rmpwbc::hal::imu::MipFramer framer;
  int valid = 0;
  for (ssize_t i = 0; i < got; ++i) {
    if (!framer.push(bytes[i])) continue;
    rmpwbc::io::ImuSample sample;
    ASSERT_EQ(rmpwbc::hal::imu::parseMipImuPacket(framer.packet(), framer.packetSize(), {}, 0, sample),
              rmpwbc::hal::imu::ImuParseError::kNone);
    // Upright and still in the controller's frames: identity attitude, 1 g up, no rotation.
    EXPECT_NEAR(sample.orientation.angularDistance(Eigen::Quaterniond::Identity()), 0.0, 1e-6);
    EXPECT_NEAR(sample.linear_acceleration.z(), 9.80665, 1e-5);
    EXPECT_NEAR(sample.linear_acceleration.head<2>().norm(), 0.0, 1e-6);
    EXPECT_EQ(sample.angular_velocity.norm(), 0.0);
    ++valid;
  }
  EXPECT_EQ(valid, 5);
  imu.close();
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(link)));
}

}  // namespace

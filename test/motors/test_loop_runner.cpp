// The loop runner: call order and counting with scripted components, then the full simulated chain
// (LoopRunner -> MotorBus -> in-process bus -> emulated motors -> a simple joint-space plant) holding Pat's
// standing posture, allocation-free per tick.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>

#include "firmware/control/loop_runner.hpp"
#include "hal/can/in_process_bus.hpp"
#include "hal/motor/joint_mapping.hpp"
#include "hal/motor/motor_bus.hpp"
#include "sim_host/motors/emulated_motor_set.hpp"
#include "test/support/allocation_counter.hpp"

namespace {

namespace io = rmpwbc::io;
using rmpwbc::control::LoopRunner;
using rmpwbc::control::TickRecord;

constexpr int kJoints = 6;

enum class Status : std::uint8_t { kOk = 0, kFailed };
enum class Call : std::uint8_t { kRead, kUpdate, kWrite };

struct CallLog {
  std::array<Call, 64> calls{};
  int size = 0;
  void add(Call c) {
    if (size < static_cast<int>(calls.size())) calls[static_cast<std::size_t>(size++)] = c;
  }
};

struct ScriptedHardware {
  CallLog* log;
  int fail_read_on_tick = -1;
  int tick = 0;
  std::int64_t last_write_timestamp = -1;
  double last_written_q_des = 0.0;
  Status read(io::SensorFrame<kJoints>& s) {
    log->add(Call::kRead);
    s.joint_position[0] = static_cast<double>(tick);
    return tick == fail_read_on_tick ? Status::kFailed : Status::kOk;
  }
  Status write(const io::CommandFrame<kJoints>& c) {
    log->add(Call::kWrite);
    last_write_timestamp = c.timestamp_ns;
    last_written_q_des = c.joints[0].q_des;
    ++tick;
    return Status::kOk;
  }
};

struct EchoController {
  CallLog* log;
  bool ok = true;
  std::int64_t seen_timestamp = -1;
  bool update(const io::SensorFrame<kJoints>& s, io::CommandFrame<kJoints>& c) {
    log->add(Call::kUpdate);
    seen_timestamp = s.timestamp_ns;
    c.joints[0].q_des = 2.0 * s.joint_position[0];  // proves update saw this tick's read
    return ok;
  }
};

struct FakeClock {
  std::int64_t now = 0;
  std::int64_t nowNs() { return now += 1000; }  // every reading is 1 us later
};

struct CountingObserver {
  int ticks = 0;
  TickRecord last{};
  void onTick(const TickRecord& r) {
    ++ticks;
    last = r;
  }
};

TEST(LoopRunner, ReadsThenUpdatesThenWritesAndCounts) {
  CallLog log;
  ScriptedHardware hw{&log};
  hw.fail_read_on_tick = 1;
  EchoController controller{&log};
  LoopRunner<kJoints, ScriptedHardware, EchoController, FakeClock, CountingObserver> runner(hw, controller);

  for (int k = 0; k < 5; ++k) {
    controller.ok = k != 3;
    const TickRecord& r = runner.tick(2'000'000LL * k);
    EXPECT_EQ(r.tick, static_cast<std::uint64_t>(k));
    EXPECT_EQ(r.read_ok, k != 1);
    EXPECT_EQ(r.update_ok, k != 3);
    EXPECT_TRUE(r.write_ok);
    EXPECT_EQ(controller.seen_timestamp, 2'000'000LL * k);
    EXPECT_EQ(hw.last_write_timestamp, 2'000'000LL * k);
    EXPECT_EQ(hw.last_written_q_des, 2.0 * k);
    // Four clock readings per tick, 1 us apart.
    EXPECT_EQ(r.read_ns, 1000);
    EXPECT_EQ(r.update_ns, 1000);
    EXPECT_EQ(r.write_ns, 1000);
    EXPECT_EQ(r.total_ns, 3000);
  }
  ASSERT_EQ(log.size, 15);
  for (int i = 0; i < log.size; ++i) {
    const Call expected = i % 3 == 0 ? Call::kRead : (i % 3 == 1 ? Call::kUpdate : Call::kWrite);
    EXPECT_EQ(log.calls[static_cast<std::size_t>(i)], expected) << i;
  }
  EXPECT_EQ(runner.counters().ticks, 5u);
  EXPECT_EQ(runner.counters().read_failures, 1u);
  EXPECT_EQ(runner.counters().update_failures, 1u);
  EXPECT_EQ(runner.counters().write_failures, 0u);
  EXPECT_EQ(runner.observer().ticks, 5);
  EXPECT_EQ(runner.observer().last.tick, 4u);
}

TEST(LoopRunner, WithoutAClockPhasesReadZero) {
  CallLog log;
  ScriptedHardware hw{&log};
  EchoController controller{&log};
  LoopRunner<kJoints, ScriptedHardware, EchoController> runner(hw, controller);
  const TickRecord& r = runner.tick(5);
  EXPECT_EQ(r.total_ns, 0);
  EXPECT_EQ(runner.sensors().timestamp_ns, 5);
}

// --- The full simulated chain ---------------------------------------------------------------------------

using rmpwbc::hal::can::InProcessBus;
using rmpwbc::hal::motor::MotorBus;
using rmpwbc::hal::motor::MotorBusStatus;
using rmpwbc::hal::motor::patJointMapping;
using rmpwbc::sim::motors::EmulatedMotorSet;
using Vector6 = Eigen::Matrix<double, kJoints, 1>;

// The hardware interface the simulator would provide: driver on one side of the in-process bus, emulated
// motors on the other, a decoupled joint-space plant (each joint a rotor-reflected inertia) as the "physics".
struct SimulatedJoints {
  SimulatedJoints() : driver(bus.host(), patJointMapping()), motors(bus.device(), patJointMapping()) {}

  MotorBusStatus read(io::SensorFrame<kJoints>& s) { return driver.read(s); }

  MotorBusStatus write(const io::CommandFrame<kJoints>& c) {
    const MotorBusStatus status = driver.write(c);
    motors.processCommands();
    // Physics for one 2 ms control period, in 0.1 ms steps.
    for (int i = 0; i < 20; ++i) {
      motors.step(q, qd, kDt, tau);
      qd += kDt * tau.cwiseQuotient(inertia);
      q += kDt * qd;
    }
    motors.sendReplies();
    return status;
  }

  static constexpr double kDt = 1e-4;
  InProcessBus bus;
  MotorBus<kJoints> driver;
  EmulatedMotorSet<kJoints> motors;
  Vector6 q = Vector6::Zero();
  Vector6 qd = Vector6::Zero();
  Vector6 tau = Vector6::Zero();
  // Link plus reflected rotor inertia (63e-6 kg m^2 times the total reduction squared), roughly.
  Vector6 inertia = (Vector6() << 0.005, 0.01, 0.015, 0.005, 0.01, 0.015).finished();
};

// Joint PD towards a posture, refusing to command joints whose sensors are stale.
struct PostureController {
  Vector6 posture = (Vector6() << 0.16, -0.46, 1.2, -0.16, -0.46, 1.2).finished();
  Status update(const io::SensorFrame<kJoints>& s, io::CommandFrame<kJoints>& c) {
    for (int j = 0; j < kJoints; ++j) {
      auto& jc = c.joints[static_cast<std::size_t>(j)];
      jc = {posture[j], 0.0, 5.0, 0.3, 0.0, s.joint_fault[j] == 0};
    }
    return Status::kOk;
  }
};

TEST(LoopRunner, DrivesTheEmulatedMotorsToAPostureInLockstep) {
  SimulatedJoints sim;
  PostureController controller;
  ASSERT_EQ(sim.driver.configure(), MotorBusStatus::kOk);
  ASSERT_EQ(sim.driver.activate(), MotorBusStatus::kOk);
  sim.motors.service();  // replies to the activation frames
  LoopRunner<kJoints, SimulatedJoints, PostureController> runner(sim, controller);

  // 2 s: a few ticks to settle start-up, then the rest with allocation counting on.
  int k = 0;
  for (; k < 10; ++k) runner.tick(2'000'000LL * k);
  std::size_t allocations = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  {
    rmpwbc::test::AllocationScope scope;
    for (; k < 1000; ++k) runner.tick(2'000'000LL * k);
    allocations = scope.allocations();
  }
  Eigen::internal::set_is_malloc_allowed(true);
  if (rmpwbc::test::allocationCountingAvailable()) {
    EXPECT_EQ(allocations, 0u);
  }
  EXPECT_EQ(runner.counters().read_failures, 0u);
  EXPECT_EQ(runner.counters().write_failures, 0u);
  // Dry friction 0.2 N m against kp 5 N m/rad leaves at most 0.04 rad (plus quantization).
  for (int j = 0; j < kJoints; ++j) {
    EXPECT_NEAR(sim.q[j], controller.posture[j], 0.2 / 5.0 + 0.005) << j;
    EXPECT_NEAR(runner.sensors().joint_position[j], sim.q[j], 0.01) << j;
  }
}

}  // namespace

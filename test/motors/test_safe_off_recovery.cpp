// The retried off sequence after a bus fault (hal/motor/safe_off_recovery.hpp), against the emulated motors over
// the in-process bus, with a transport in between that fails or silently loses the driver's frames as a bus-off
// controller does: the recovery retries at its period until every motor has answered zero torque and "exit motor
// mode", counts its attempts, never takes stale replies as a confirmation, and allocates nothing.
#include "hal/motor/safe_off_recovery.hpp"

#include <gtest/gtest.h>

#include "firmware/io/command_frame.hpp"
#include "firmware/io/sensor_frame.hpp"
#include "hal/motor/joint_mapping.hpp"
#include "hal/motor/motor_bus.hpp"
#include "test/support/allocation_counter.hpp"
#include "test/support/emulated_pat_motors.hpp"

namespace {

using namespace rmpwbc::hal::motor;
using rmpwbc::hal::can::CanFrame;
using rmpwbc::hal::can::CanStatus;
using rmpwbc::hal::can::CanTransport;
namespace io = rmpwbc::io;

constexpr int kJoints = kPatJointCount;
constexpr std::int64_t kRetryTicks = 50;  // 100 ms at 2 ms, as shipped

// Between the driver and the wire: the next `fail_sends` sends fail (as SocketCAN's write does with ENOBUFS or
// ENETDOWN while the controller is bus-off), or, with `lose_sends`, every send is accepted and then lost (a frame
// queued before the bus went off and flushed with the queue).
class FaultyTransport final : public CanTransport {
 public:
  explicit FaultyTransport(CanTransport& inner) : inner_(inner) {}
  CanStatus send(const CanFrame& frame) override {
    if (fail_sends > 0) {
      --fail_sends;
      return CanStatus::kBusError;
    }
    if (lose_sends) return CanStatus::kOk;
    return inner_.send(frame);
  }
  CanStatus receive(CanFrame& frame, std::chrono::microseconds timeout) override {
    return inner_.receive(frame, timeout);
  }
  int fail_sends = 0;
  bool lose_sends = false;

 private:
  CanTransport& inner_;
};

struct Robot : rmpwbc::test::EmulatedPatMotors {
  Robot() : faulty(bus.host()), driver(faulty, patJointMapping()) { recovery.setRetryPeriodTicks(kRetryTicks); }

  // Enabled, holding a stiff command (what a fault leaves the motors executing), then the bus fails.
  void enableAndFault() {
    EXPECT_EQ(driver.configure(), MotorBusStatus::kOk);
    EXPECT_EQ(driver.activate(), MotorBusStatus::kOk);
    for (auto& c : commands.joints) c = {0.3, 0.0, 20.0, 1.0, 1.0, true};
    EXPECT_EQ(driver.write(commands), MotorBusStatus::kOk);
    exchange();
    EXPECT_EQ(driver.read(sensors), MotorBusStatus::kOk);
    faulty.fail_sends = 1;
    EXPECT_EQ(driver.write(commands), MotorBusStatus::kBusError);
    EXPECT_EQ(driver.state(), MotorBusState::kFault);
    recovery.start();
  }
  // One control tick: the motors take what reached them and answer; the driver reads; the recovery decides.
  SafeOffPhase tick() {
    exchange();
    static_cast<void>(driver.read(sensors));
    return recovery.update(driver);
  }

  FaultyTransport faulty;
  MotorBus<kJoints> driver;
  SafeOffRecovery<kJoints> recovery;
  io::SensorFrame<kJoints> sensors;
  io::CommandFrame<kJoints> commands;
};

TEST(SafeOffRecovery, ABusThatComesBackAtOnceIsConfirmedOffAfterOneAttempt) {
  Robot r;
  r.enableAndFault();
  EXPECT_EQ(r.recovery.update(r.driver), SafeOffPhase::kRetrying);  // the first attempt at once
  EXPECT_EQ(r.recovery.attempts(), 1u);
  EXPECT_EQ(r.tick(), SafeOffPhase::kConfirmed);
  EXPECT_EQ(r.recovery.confirmedCount(), kJoints);
  EXPECT_EQ(r.motorsInMotorMode(), 0);
}

// The bus stays off for 5 retry periods (every send fails, nothing is received): the motors keep their stiff
// command the whole time, the recovery tries once per period, no more, and confirms within one period of the
// bus coming back.
TEST(SafeOffRecovery, RetriesAtItsPeriodWhileTheBusIsOffThenConfirmsOnceItIsBack) {
  Robot r;
  r.enableAndFault();
  r.faulty.fail_sends = 1 << 30;
  const std::int64_t off_ticks = 5 * kRetryTicks + 7;
  for (std::int64_t t = 0; t < off_ticks; ++t) {
    ASSERT_EQ(r.tick(), SafeOffPhase::kRetrying) << t;
    EXPECT_EQ(r.recovery.attempts(), static_cast<std::uint32_t>(t / kRetryTicks + 1)) << t;
  }
  EXPECT_EQ(r.recovery.confirmedCount(), 0);
  EXPECT_EQ(r.motorsInMotorMode(), kJoints);  // what one lost attempt would leave for good
  EXPECT_GE(r.driver.diagnostics().transport_errors, 6u * 2u * kJoints);

  r.faulty.fail_sends = 0;
  const std::uint32_t attempts_while_off = r.recovery.attempts();
  std::int64_t t = 0;
  while (r.tick() == SafeOffPhase::kRetrying && t < 2 * kRetryTicks) ++t;
  EXPECT_EQ(r.recovery.phase(), SafeOffPhase::kConfirmed);
  EXPECT_LE(t, kRetryTicks);  // the next attempt after the bus is back, and its replies one tick later
  EXPECT_EQ(r.recovery.attempts(), attempts_while_off + 1);
  EXPECT_EQ(r.motorsInMotorMode(), 0);
  for (int j = 0; j < kJoints; ++j) EXPECT_EQ(r.motors.motor(j).lastCommand().kp, 0.0) << j;
}

// The fake transport fails exactly N sends: the first three frames of the first attempt (joint 0's zero torque
// and exit, joint 1's zero torque). Joint 0's motor got nothing; joint 1's got its exit but the attempt was not
// whole, so neither is confirmed by it; the others are. The second attempt goes to those two only.
TEST(SafeOffRecovery, AMotorWhoseFramesFailedIsRetriedAndOnlyIt) {
  Robot r;
  r.enableAndFault();
  r.faulty.fail_sends = 3;
  EXPECT_EQ(r.tick(), SafeOffPhase::kRetrying);
  const std::uint64_t sent_after_first = r.driver.diagnostics().frames_sent;
  EXPECT_EQ(r.tick(), SafeOffPhase::kRetrying);
  EXPECT_EQ(r.recovery.confirmedCount(), kJoints - 2);
  EXPECT_FALSE(r.recovery.confirmed(0));
  EXPECT_FALSE(r.recovery.confirmed(1));
  for (int t = 2; t < kRetryTicks; ++t) ASSERT_EQ(r.tick(), SafeOffPhase::kRetrying) << t;
  EXPECT_EQ(r.driver.diagnostics().frames_sent, sent_after_first);  // nothing between two attempts
  EXPECT_EQ(r.recovery.attempts(), 1u);
  r.tick();  // the second attempt
  EXPECT_EQ(r.recovery.attempts(), 2u);
  EXPECT_EQ(r.driver.diagnostics().frames_sent, sent_after_first + 4u);  // two motors, two frames each
  EXPECT_EQ(r.tick(), SafeOffPhase::kConfirmed);
  EXPECT_EQ(r.motorsInMotorMode(), 0);
}

// Frames the transport accepted but that never reached the motors (flushed with a bus-off controller's queue)
// bring no replies: not confirmed. Replies that were already queued from before the attempt (two per motor
// here, as many as a confirmation needs) are drained, not counted.
TEST(SafeOffRecovery, AcceptedButLostFramesAndStaleRepliesDoNotConfirm) {
  Robot r;
  r.enableAndFault();
  r.faulty.lose_sends = true;
  // Two replies per motor on the wire, still unread when the attempt starts: the motors are handed two ordinary
  // commands directly (not through the driver).
  for (int k = 0; k < 2; ++k) {
    for (int j = 0; j < kJoints; ++j) {
      CanFrame command;
      ASSERT_TRUE(packZeroTorqueCommand(patJointMapping()[static_cast<std::size_t>(j)].motor_id,
                                        mitRanges(patJointMapping()[static_cast<std::size_t>(j)].type), command)
                      .ok());
      r.motors.dispatch(command);
    }
  }
  r.motors.sendReplies();  // 12 stale replies on the wire
  EXPECT_EQ(r.recovery.update(r.driver), SafeOffPhase::kRetrying);  // drains them, then sends into the void
  for (int t = 0; t < kRetryTicks - 1; ++t) ASSERT_EQ(r.tick(), SafeOffPhase::kRetrying) << t;
  EXPECT_EQ(r.recovery.confirmedCount(), 0);
  EXPECT_EQ(r.motorsInMotorMode(), kJoints);
  r.faulty.lose_sends = false;
  EXPECT_EQ(r.tick(), SafeOffPhase::kRetrying);  // the second attempt, whole
  EXPECT_EQ(r.tick(), SafeOffPhase::kConfirmed);
  EXPECT_EQ(r.recovery.attempts(), 2u);
  EXPECT_EQ(r.motorsInMotorMode(), 0);
}

// A motor that never answers keeps the recovery retrying (its state is unknown); the operator's `off` or a
// shutdown ends it as abandoned, the counts kept for the report.
TEST(SafeOffRecovery, ASilentMotorKeepsItRetryingUntilAbandoned) {
  Robot r;
  r.enableAndFault();
  r.motors.motor(3).setResponding(false);
  for (int t = 0; t < 4 * kRetryTicks; ++t) ASSERT_EQ(r.tick(), SafeOffPhase::kRetrying) << t;
  EXPECT_EQ(r.recovery.confirmedCount(), kJoints - 1);
  EXPECT_FALSE(r.recovery.confirmed(3));
  EXPECT_EQ(r.recovery.attempts(), 4u);
  r.recovery.abandon();
  EXPECT_EQ(r.recovery.phase(), SafeOffPhase::kAbandoned);
  EXPECT_EQ(r.recovery.update(r.driver), SafeOffPhase::kAbandoned);
  EXPECT_EQ(r.recovery.attempts(), 4u);
  EXPECT_EQ(r.recovery.confirmedCount(), kJoints - 1);
  r.recovery.start();  // a later fault starts afresh
  EXPECT_EQ(r.recovery.attempts(), 0u);
  EXPECT_EQ(r.recovery.confirmedCount(), 0);
}

TEST(SafeOffRecovery, UpdateAllocatesNothing) {
  if (!rmpwbc::test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable";
  Robot r;
  r.enableAndFault();
  r.faulty.fail_sends = 1 << 30;
  std::size_t allocations = 0;
  {
    rmpwbc::test::AllocationScope scope;
    for (int t = 0; t < 3 * kRetryTicks; ++t) {
      static_cast<void>(r.driver.read(r.sensors));
      static_cast<void>(r.recovery.update(r.driver));
    }
    allocations = scope.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(r.recovery.attempts(), 3u);
}

}  // namespace

// pat-firmware's lifecycle (firmware/app/robot_lifecycle.hpp), hold ramp and robot configuration reader.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "firmware/app/hold_ramp.hpp"
#include "firmware/app/robot_config.hpp"
#include "firmware/app/robot_lifecycle.hpp"
#include "firmware/config/config_file.hpp"

namespace {

using namespace rmpwbc::app;

TEST(RobotLifecycle, TheOperatorPathAndItsRefusals) {
  RobotLifecycle l;
  EXPECT_EQ(l.state(), LifecycleState::kOff);
  EXPECT_NE(l.request(OperatorCommand::kStep, 0, true), nullptr);  // not from OFF
  EXPECT_EQ(l.request(OperatorCommand::kHold, 1, false), nullptr);
  EXPECT_EQ(l.state(), LifecycleState::kConnect);
  EXPECT_NE(l.request(OperatorCommand::kHold, 2, false), nullptr);  // only once
  l.advance(LifecycleState::kEnable, 2, "all motors answered");
  l.advance(LifecycleState::kHold, 3, "holding");
  EXPECT_NE(l.request(OperatorCommand::kStep, 4, false), nullptr);  // ramp not done
  EXPECT_NE(l.request(OperatorCommand::kZero, 4, true), nullptr);   // set-zero only in OFF
  EXPECT_EQ(l.request(OperatorCommand::kStep, 5, true), nullptr);
  EXPECT_EQ(l.state(), LifecycleState::kStep);
  EXPECT_EQ(l.request(OperatorCommand::kStop, 6, true), nullptr);
  EXPECT_EQ(l.state(), LifecycleState::kStop);
  EXPECT_FALSE(l.faultLatched());
  l.advance(LifecycleState::kOff, 7, "stopped");
  EXPECT_EQ(l.request(OperatorCommand::kZero, 8, false), nullptr);
  EXPECT_EQ(l.transitions(), 6u);
  // The history holds the transitions in order.
  EXPECT_EQ(l.history()[0].from, LifecycleState::kOff);
  EXPECT_EQ(l.history()[0].to, LifecycleState::kConnect);
  EXPECT_STREQ(l.history()[0].reason.data(), "operator: hold");
}

TEST(RobotLifecycle, AFaultDampsLatchesItsReasonAndKeepsTheFirst) {
  RobotLifecycle l;
  l.request(OperatorCommand::kHold, 0, false);
  l.advance(LifecycleState::kEnable, 1, "ok");
  l.advance(LifecycleState::kHold, 2, "ok");
  l.request(OperatorCommand::kStep, 3, true);
  l.fault(4, "bus error");
  EXPECT_EQ(l.state(), LifecycleState::kDamping);
  l.fault(5, "motor 3 stopped answering");  // a consequence, not the cause
  EXPECT_STREQ(l.reason(), "bus error");
  l.advance(LifecycleState::kOff, 6, "motors off");
  EXPECT_EQ(l.state(), LifecycleState::kOff);
  EXPECT_STREQ(l.reason(), "bus error");  // latched into OFF
  EXPECT_TRUE(l.faultLatched());
  EXPECT_EQ(l.request(OperatorCommand::kHold, 7, false), nullptr);  // a new hold clears it
  EXPECT_FALSE(l.faultLatched());
}

// Leaving DAMPING after a bus fault with what was done about it: the cause stays first and latched, the outcome
// of the retried off sequence follows it, in the reason and in the transition's history entry.
TEST(RobotLifecycle, AnOutcomeIsAppendedToTheLatchedCause) {
  RobotLifecycle l;
  l.request(OperatorCommand::kHold, 0, false);
  l.advance(LifecycleState::kEnable, 1, "ok");
  l.advance(LifecycleState::kHold, 2, "ok");
  l.fault(3, "bus error");
  l.advanceWithDetail(LifecycleState::kOff, 300, "all 6 motors confirmed off after 6 attempts");
  EXPECT_EQ(l.state(), LifecycleState::kOff);
  EXPECT_STREQ(l.reason(), "bus error; all 6 motors confirmed off after 6 attempts");
  EXPECT_TRUE(l.faultLatched());
  const LifecycleTransition& t = l.history()[(l.transitions() - 1) % kLifecycleHistory];
  EXPECT_EQ(t.from, LifecycleState::kDamping);
  EXPECT_EQ(t.tick, 300);
  EXPECT_STREQ(t.reason.data(), "bus error; all 6 motors confirmed off after 6 attempts");
}

TEST(RobotLifecycle, FaultsWithoutEnabledMotorsGoStraightOff) {
  RobotLifecycle l;
  l.request(OperatorCommand::kHold, 0, false);
  l.failStartup(1, "motors did not answer: 3 (left_knee)");
  EXPECT_EQ(l.state(), LifecycleState::kOff);
  EXPECT_TRUE(l.faultLatched());
  EXPECT_NE(l.request(OperatorCommand::kDamp, 2, false), nullptr);
}

TEST(HoldRamp, StartsAndEndsAtRestAndReachesThePosture) {
  HoldRamp<2> ramp;
  ramp.start({0.0, 1.0}, {1.0, -1.0}, 2.0);
  std::array<double, 2> q{}, qd{};
  ramp.sample(0.0, q, qd);
  EXPECT_DOUBLE_EQ(q[0], 0.0);
  EXPECT_DOUBLE_EQ(qd[0], 0.0);
  ramp.sample(2.0, q, qd);
  EXPECT_DOUBLE_EQ(q[1], -1.0);
  EXPECT_DOUBLE_EQ(qd[1], 0.0);
  // The velocity is the derivative of the position (central difference), peaking at 15/8 of the mean speed.
  const double h = 1e-6;
  std::array<double, 2> qa{}, qb{};
  ramp.sample(1.0 - h, qa, qd);
  ramp.sample(1.0 + h, qb, qd);
  ramp.sample(1.0, q, qd);
  EXPECT_NEAR(qd[0], (qb[0] - qa[0]) / (2 * h), 1e-6);
  EXPECT_NEAR(qd[0], 15.0 / 8.0 * 0.5, 1e-12);
  EXPECT_FALSE(ramp.done(1.99));
  EXPECT_TRUE(ramp.done(2.0));
}

std::string shippedRobotConfig(const char* name) {
  std::ifstream in(std::string(RMPWBC_SOURCE_DIR) + "/firmware/app/config/" + name);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(RobotConfig, TheShippedConfigurationsAreValidAndSayWhatTheRobotNeeds) {
  const RobotConfig robot = parseRobotConfig(shippedRobotConfig("pat-robot.cfg"),
                                             std::string(RMPWBC_SOURCE_DIR) + "/firmware/app/config/pat-robot.cfg");
  EXPECT_EQ(robot.can_kind, CanKind::kSocketCan);
  EXPECT_EQ(robot.loop_mode, LoopMode::kRealtime);
  EXPECT_TRUE(robot.realtime_required);
  EXPECT_TRUE(robot.mpc_thread);
  EXPECT_LT(robot.mpc_priority, robot.control_priority);
  // After a bus fault the off sequence is retried every 100 ms (hal/motor/safe_off_recovery.hpp says why).
  EXPECT_EQ(robot.safe_off_retry_ms, 100);
  const RobotConfig hil = parseRobotConfig(shippedRobotConfig("pat-robot-hil.cfg"),
                                           std::string(RMPWBC_SOURCE_DIR) + "/firmware/app/config/pat-robot-hil.cfg");
  EXPECT_EQ(hil.can_kind, CanKind::kUnix);
  EXPECT_EQ(hil.loop_mode, LoopMode::kLockstep);
  EXPECT_EQ(hil.safe_off_retry_ms, robot.safe_off_retry_ms);  // Hil.bus-off-retry runs the robot's retry rate
  // The same robot: the joint mapping and the hold posture are the robot's, whatever drives it.
  for (std::size_t j = 0; j < robot.joints.size(); ++j) {
    EXPECT_EQ(robot.joints[j].motor_id, hil.joints[j].motor_id);
    EXPECT_EQ(robot.joints[j].direction, hil.joints[j].direction);
    EXPECT_EQ(robot.hold_posture[j], hil.hold_posture[j]);
  }
}

TEST(RobotConfig, EveryKeyIsRequired) {
  const std::string text = shippedRobotConfig("pat-robot.cfg");
  // Remove each key line in turn: every one must be reported missing by name.
  std::istringstream in(text);
  std::string line, section;
  int keys = 0;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    if (!l.empty() && l[0] == '[') section = l.substr(1, l.find(']') - 1);
    const auto eq = l.find('=');
    if (l.empty() || l[0] == '#' || l[0] == '[' || eq == std::string::npos) continue;
    std::string key = l.substr(0, l.find_first_of(" =")), without;
    for (std::size_t k = 0; k < lines.size(); ++k) {
      if (k != i) without += lines[k] + "\n";
    }
    ++keys;
    try {
      parseRobotConfig(without, "robot.cfg");
      ADD_FAILURE() << "removing " << section << "." << key << " was accepted";
    } catch (const rmpwbc::config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("missing key '" + section + "." + key + "'"), std::string::npos) << e.what();
    }
  }
  EXPECT_GT(keys, 50);
}

// The retry period of the off sequence: faster than 10 ms only fills a bus-off controller's queue, slower than
// 1 s leaves a motor on its last command too long after the bus is back.
TEST(RobotConfig, TheSafeOffRetryPeriodIsBounded) {
  const std::string text = shippedRobotConfig("pat-robot.cfg");
  const std::string key = "safe_off_retry_ms = 100";
  const auto at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  for (const char* value : {"9", "1001"}) {
    std::string bad = text;
    bad.replace(at, key.size(), std::string("safe_off_retry_ms = ") + value);
    EXPECT_THROW(parseRobotConfig(bad, "robot.cfg"), rmpwbc::config::ConfigError) << value;
  }
  std::string fast = text;
  fast.replace(at, key.size(), "safe_off_retry_ms = 10");
  EXPECT_EQ(parseRobotConfig(fast, "robot.cfg").safe_off_retry_ms, 10);
}

// The MCAP log's chunking (firmware/log/mcap_writer.hpp): 4 KiB .. 64 MiB, 10 ms .. 1 s (a cut log loses at most
// one chunk, so at most a second), compression none or zstd; each refusal names the key.
TEST(RobotConfig, TheLogChunkingIsBoundedAndNamed) {
  const std::string text = shippedRobotConfig("pat-robot.cfg");
  const RobotConfig shipped = parseRobotConfig(text, "robot.cfg");
  EXPECT_EQ(shipped.log_chunk_bytes, 1 << 20);
  EXPECT_EQ(shipped.log_chunk_seconds, 0.5);
  EXPECT_EQ(shipped.log_compression, "zstd");
  auto replaced = [&](const std::string& key, const std::string& value) {
    const auto at = text.find("\n" + key + " = ");
    EXPECT_NE(at, std::string::npos) << key;
    const auto end = text.find('\n', at + 1);
    return text.substr(0, at + 1) + key + " = " + value + text.substr(end);
  };
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"chunk_bytes", "4095"}, {"chunk_bytes", "67108865"}, {"chunk_seconds", "0.009"},
      {"chunk_seconds", "1.5"}, {"compression", "lz4"}};
  for (const auto& [key, value] : bad) {
    try {
      parseRobotConfig(replaced(key, value), "robot.cfg");
      ADD_FAILURE() << "log." << key << " = " << value << " was accepted";
    } catch (const rmpwbc::config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("log." + key), std::string::npos) << e.what();
    }
  }
  const RobotConfig small = parseRobotConfig(replaced("chunk_bytes", "4096"), "robot.cfg");
  EXPECT_EQ(small.log_chunk_bytes, 4096);
  EXPECT_EQ(parseRobotConfig(replaced("compression", "none"), "robot.cfg").log_compression, "none");
  EXPECT_EQ(parseRobotConfig(replaced("chunk_seconds", "1"), "robot.cfg").log_chunk_seconds, 1.0);
}

}  // namespace

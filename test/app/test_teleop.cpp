// Driving Pat from the firmware side (issue 26): what the gamepad means on the control thread (gamepad_teleop.hpp),
// who commands the velocity (velocity_command_source.hpp), the gamepad's reader thread on FIFOs
// (gamepad_service.hpp), the walk command's parsing and the lifecycle's answers to it.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <thread>
#include <vector>

#include "firmware/app/gamepad_service.hpp"
#include "firmware/app/gamepad_teleop.hpp"
#include "firmware/app/operator_channel.hpp"
#include "firmware/app/robot_config.hpp"
#include "firmware/app/robot_lifecycle.hpp"
#include "firmware/config/config_file.hpp"
#include "firmware/app/velocity_command_source.hpp"
#include "hal/gamepad/input_event_stream.hpp"
#include "hal/rt/periodic_timer.hpp"
#include "test/support/allocation_counter.hpp"

namespace rmpwbc::app {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::int64_t kMs = 1'000'000;

control::VelocityCommandLimits limits() { return control::VelocityCommandLimits{}; }  // 0.3/0.2/0.15/0.5, bands 0.02/0.05

GamepadConfig padConfig() {
  GamepadConfig c;
  c.kind = GamepadDeviceKind::kPath;
  c.target = "/dev/input/event0";
  return c;  // the Xbox defaults: ABS_Y/ABS_X/ABS_RX inverted, LB dead-man, A/B/Back+Xbox
}

// A pad's snapshots as the reader would publish them, with the clock in the test's hands.
struct Pad {
  GamepadSnapshot s;
  std::int64_t now_ns = 1'000 * kMs;
  Pad() {
    s.connection = 1;
    s.connected = true;
  }
  GamepadSnapshot& publish() {
    ++s.sequence;
    s.published_ns = now_ns;
    return s;
  }
};

class Teleop : public ::testing::Test {
 protected:
  void SetUp() override { teleop.configure(padConfig(), limits(), 2000); }
  // One tick 2 ms later; the reader published just before it.
  const GamepadTeleopOutput& tick(Pad& pad, bool reader_alive = true) {
    pad.now_ns += 2 * kMs;
    if (reader_alive) pad.publish();
    return teleop.update(pad.s, ++k, pad.now_ns);
  }
  void pressDeadman(Pad& pad) {
    pad.s.deadman_held = true;
    ++pad.s.deadman_presses;
    ++pad.s.frames;
  }
  GamepadTeleop teleop;
  std::int64_t k = 0;
};

TEST_F(Teleop, NotConfiguredNeverCommands) {
  GamepadTeleop none;
  none.configure(GamepadConfig{}, limits(), 2000);
  Pad pad;
  pad.s.deadman_held = true;
  pad.s.deadman_presses = 3;
  const auto& out = none.update(pad.publish(), 1, pad.now_ns);
  EXPECT_EQ(out.state, TeleopState::kNotConfigured);
  EXPECT_FALSE(out.commanding);
}

TEST_F(Teleop, VelocityOnlyWhileTheDeadmanIsHeldAndTheMappingSpansTheLimits) {
  Pad pad;
  pad.s.axes = {-1.0, 0.0, 0.0};  // full forward (up is negative), no dead-man
  EXPECT_EQ(tick(pad).state, TeleopState::kReleased);
  EXPECT_FALSE(teleop.output().commanding);
  EXPECT_EQ(teleop.output().vx, 0.0);
  pressDeadman(pad);
  const auto& out = tick(pad);
  EXPECT_TRUE(out.started);
  EXPECT_EQ(out.state, TeleopState::kCommanding);
  EXPECT_DOUBLE_EQ(out.vx, 0.3 + 0.02);  // the limit plus the deadband: after the shaper exactly the limit
  pad.s.axes = {1.0, -1.0, 1.0};         // full back, full left, full right turn
  tick(pad);
  EXPECT_DOUBLE_EQ(teleop.output().vx, -(0.2 + 0.02));
  EXPECT_DOUBLE_EQ(teleop.output().vy, 0.15 + 0.02);
  EXPECT_DOUBLE_EQ(teleop.output().wz, -(0.5 + 0.05));
  // Through the shaper's target: exactly the limits.
  control::VelocityCommandStatus st;
  const auto t = control::velocityCommandTarget(
      limits(), {teleop.output().vx, teleop.output().vy, teleop.output().wz, kInf}, 0.0, st);
  EXPECT_DOUBLE_EQ(t.target_vx, -0.2);
  EXPECT_DOUBLE_EQ(t.target_vy, 0.15);
  EXPECT_DOUBLE_EQ(t.target_yaw_rate, -0.5);
  EXPECT_EQ(st.clamped_axes, 0);
  // Released: zero at once, and why.
  pad.s.deadman_held = false;
  ++pad.s.frames;
  const auto& released = tick(pad);
  EXPECT_FALSE(released.commanding);
  EXPECT_EQ(released.loss, TeleopLoss::kReleased);
  EXPECT_EQ(released.vx, 0.0);
  EXPECT_EQ(released.wz, 0.0);
}

TEST_F(Teleop, ScaleAndInversionAreConfigured) {
  GamepadConfig c = padConfig();
  c.axes[0].scale = 0.5;
  c.axes[0].invert = false;
  teleop.configure(c, limits(), 2000);
  Pad pad;
  pad.s.axes = {1.0, 0.0, 0.0};
  tick(pad);  // the first look: what the pad holds then is no press
  pressDeadman(pad);
  tick(pad);
  EXPECT_DOUBLE_EQ(teleop.output().vx, 0.5 * 0.32);
}

TEST_F(Teleop, ADeadmanHeldWhenThePadConnectsMustBePressedAgain) {
  Pad pad;
  pad.s.deadman_held = true;
  pad.s.deadman_presses = 1;  // the reader counts a key held at the attach as pressed
  EXPECT_EQ(tick(pad).state, TeleopState::kRearm);
  EXPECT_FALSE(teleop.output().commanding);
  pad.s.deadman_held = false;
  ++pad.s.frames;
  tick(pad);
  pressDeadman(pad);
  EXPECT_TRUE(tick(pad).commanding);
}

TEST_F(Teleop, UnpluggedIsALossAndTheNextPadStartsReleased) {
  Pad pad;
  tick(pad);  // the first look: what the pad holds then is no press
  pressDeadman(pad);
  tick(pad);
  tick(pad);
  ASSERT_TRUE(teleop.output().commanding);
  pad.s.connected = false;
  ++pad.s.disconnects;
  const auto& out = tick(pad);
  EXPECT_TRUE(out.disconnected_now);
  EXPECT_EQ(out.loss, TeleopLoss::kDisconnected);
  EXPECT_EQ(out.state, TeleopState::kAbsent);
  // Plugged in again with the button held down (a new connection counts it from its attach): not commanding.
  pad.s.connected = true;
  pad.s.connection = 2;
  pad.s.deadman_presses = 1;
  pad.s.deadman_held = true;
  const auto& again = tick(pad);
  EXPECT_TRUE(again.connected_now);
  EXPECT_EQ(again.state, TeleopState::kRearm);
}

TEST_F(Teleop, AReaderThatStopsPublishingIsStaleAfterTheTimeout) {
  Pad pad;
  tick(pad);  // the first look: what the pad holds then is no press
  pressDeadman(pad);
  tick(pad);
  ASSERT_TRUE(teleop.output().commanding);
  // The reader stalls: its last snapshot ages by wall time; 200 ms are 100 ticks of 2 ms here.
  int stale_at = -1;
  for (int i = 1; i <= 150; ++i) {
    const auto& out = tick(pad, false);
    if (!out.commanding && stale_at < 0) {
      stale_at = i;
      EXPECT_EQ(out.loss, TeleopLoss::kStale);
      EXPECT_EQ(out.state, TeleopState::kStale);
      EXPECT_EQ(out.vx, 0.0);
    }
  }
  EXPECT_EQ(stale_at, 101);  // 202 ms after the last publication: more than 200
  EXPECT_GT(teleop.reportAgeNs(), 200 * kMs);
  // Back, the dead-man still held: it must be pressed again.
  EXPECT_EQ(tick(pad).state, TeleopState::kRearm);
  pad.s.deadman_held = false;
  ++pad.s.frames;
  tick(pad);
  pressDeadman(pad);
  EXPECT_TRUE(tick(pad).commanding);
}

TEST_F(Teleop, ASilentPadIsALossWhenSilenceIsConfigured) {
  GamepadConfig c = padConfig();
  c.silence_ms = 100;  // 50 ticks
  teleop.configure(c, limits(), 2000);
  Pad pad;
  tick(pad);  // the first look: what the pad holds then is no press
  pressDeadman(pad);
  tick(pad);
  int silent_at = -1;
  for (int i = 1; i <= 80; ++i) {
    const auto& out = tick(pad);  // the reader is alive, the pad sends nothing
    if (!out.commanding && silent_at < 0) {
      silent_at = i;
      EXPECT_EQ(out.loss, TeleopLoss::kSilent);
    }
  }
  EXPECT_EQ(silent_at, 51);
  // Silence off (the default): a still pad with the dead-man held commands on.
  teleop.configure(padConfig(), limits(), 2000);
  Pad still;
  tick(still);
  pressDeadman(still);
  for (int i = 0; i < 5000; ++i) tick(still);
  EXPECT_TRUE(teleop.output().commanding);
}

TEST_F(Teleop, GarbageIsALossUntilTheDeadmanIsPressedAgain) {
  Pad pad;
  tick(pad);  // the first look: what the pad holds then is no press
  pressDeadman(pad);
  tick(pad);
  ++pad.s.faults;
  const auto& out = tick(pad);
  EXPECT_TRUE(out.fault_now);
  EXPECT_EQ(out.loss, TeleopLoss::kFault);
  EXPECT_EQ(tick(pad).state, TeleopState::kRearm);
  pad.s.deadman_held = false;
  tick(pad);
  pressDeadman(pad);
  EXPECT_TRUE(tick(pad).commanding);
}

TEST_F(Teleop, ButtonPressesAreEdgesStepNeedsTheDeadmanStopAndDampDoNot) {
  Pad pad;
  ++pad.s.step_presses;
  EXPECT_FALSE(tick(pad).step);  // not commanding: no step
  ++pad.s.stop_presses;
  ++pad.s.damp_presses;
  const auto& out = tick(pad);
  EXPECT_TRUE(out.stop);
  EXPECT_TRUE(out.damp);
  EXPECT_FALSE(tick(pad).stop);  // an edge, once
  pressDeadman(pad);
  tick(pad);
  ++pad.s.step_presses;
  EXPECT_TRUE(tick(pad).step);
  // A press while the reader is stale is not taken (its snapshot repeats itself).
  ++pad.s.stop_presses;
  pad.publish();
  for (int i = 0; i < 120; ++i) tick(pad, false);
  EXPECT_FALSE(teleop.output().stop);
}

TEST_F(Teleop, UpdateDoesNotAllocate) {
  if (!test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable";
  Pad pad;
  test::AllocationScope scope;
  for (int i = 0; i < 1000; ++i) {
    if (i % 100 == 0) pressDeadman(pad);
    if (i % 100 == 50) pad.s.deadman_held = false;
    tick(pad, i % 7 != 0);
  }
  EXPECT_EQ(scope.allocations(), 0u);
}

GamepadTeleopOutput padCommanding(double vx) {
  GamepadTeleopOutput o;
  o.commanding = true;
  o.state = TeleopState::kCommanding;
  o.vx = vx;
  return o;
}

TEST(VelocityCommandSource, PatCtlWalkThePadTakingOverAndStopping) {
  VelocityCommandSource v;
  v.reset();
  EXPECT_FALSE(v.update(GamepadTeleopOutput{}, 0.2, 0.0));  // a reset hands nothing to the controller
  EXPECT_EQ(v.source(), CommandSource::kNone);
  EXPECT_EQ(v.walk({0.2, 0.0, 0.0, kInf}, false), nullptr);
  EXPECT_EQ(v.source(), CommandSource::kPatCtl);
  EXPECT_TRUE(v.update(GamepadTeleopOutput{}, 0.2, 0.0));
  EXPECT_FALSE(v.update(GamepadTeleopOutput{}, 0.2, 0.002));  // unchanged: not handed again
  // The pad takes it.
  EXPECT_TRUE(v.update(padCommanding(0.1), 0.3, 0.004));
  EXPECT_EQ(v.event(), SourceEvent::kPadTookFromCtl);
  EXPECT_EQ(v.source(), CommandSource::kGamepad);
  EXPECT_EQ(v.request().vx, 0.1);
  EXPECT_EQ(v.request().valid_until, 0.3);
  // pat-ctl is refused while it commands.
  EXPECT_NE(v.walk({0.2, 0.0, 0.0, kInf}, true), nullptr);
  // The pad stops: zero at once, valid until replaced.
  EXPECT_TRUE(v.update(GamepadTeleopOutput{}, 0.3, 0.006));
  EXPECT_EQ(v.event(), SourceEvent::kPadStopped);
  EXPECT_EQ(v.source(), CommandSource::kNone);
  EXPECT_EQ(v.request().vx, 0.0);
  EXPECT_TRUE(std::isinf(v.request().valid_until));
}

TEST(VelocityCommandSource, ATimedWalkExpiresWithoutANewRequest) {
  VelocityCommandSource v;
  v.reset();
  v.walk({0.0, 0.0, 0.4, 1.0}, false);
  EXPECT_TRUE(v.update(GamepadTeleopOutput{}, 0.0, 0.5));
  EXPECT_FALSE(v.update(GamepadTeleopOutput{}, 0.0, 1.0));
  EXPECT_EQ(v.source(), CommandSource::kPatCtl);
  EXPECT_FALSE(v.update(GamepadTeleopOutput{}, 0.0, 1.002));  // the controller's shaper sees valid_until pass
  EXPECT_EQ(v.event(), SourceEvent::kCtlExpired);
  EXPECT_EQ(v.source(), CommandSource::kNone);
  EXPECT_EQ(v.request().yaw_rate, 0.4);  // the request as handed over: it says itself that it ended
}

TEST(VelocityCommandSource, WalkZeroAndStepAreSteppingInPlace) {
  VelocityCommandSource v;
  v.reset();
  v.walk({0.2, 0.1, 0.0, kInf}, false);
  v.update(GamepadTeleopOutput{}, 0.0, 0.0);
  v.walk({0.0, 0.0, 0.0, kInf}, false);
  EXPECT_EQ(v.source(), CommandSource::kNone);
  EXPECT_TRUE(v.update(GamepadTeleopOutput{}, 0.0, 0.002));
  v.walk({0.2, 0.1, 0.0, kInf}, false);
  v.update(GamepadTeleopOutput{}, 0.0, 0.004);
  v.stepInPlace();
  EXPECT_TRUE(v.update(GamepadTeleopOutput{}, 0.0, 0.006));
  EXPECT_EQ(v.request().vx, 0.0);
  EXPECT_EQ(v.source(), CommandSource::kNone);
}

TEST(OperatorChannel, WalkParsesNumbersStrictly) {
  OperatorMessage m;
  std::string e;
  ASSERT_TRUE(parseOperatorCommand("walk 0.3 -0.1 .5", m, e)) << e;
  EXPECT_EQ(m.command, OperatorCommand::kWalk);
  EXPECT_EQ(m.vx, 0.3);
  EXPECT_EQ(m.vy, -0.1);
  EXPECT_EQ(m.wz, 0.5);
  EXPECT_TRUE(std::isinf(m.duration));
  ASSERT_TRUE(parseOperatorCommand("walk 0 0 0 --for 2.5", m, e)) << e;
  EXPECT_EQ(m.duration, 2.5);
  ASSERT_TRUE(parseOperatorCommand("walk 1e-1 0 0", m, e)) << e;
  EXPECT_EQ(m.vx, 0.1);
  for (const char* bad : {"walk", "walk 0.1", "walk 0.1 0", "walk a 0 0", "walk nan 0 0", "walk 0 inf 0", "walk 0x1 0 0",
                          "walk 0 0 -11", "walk 0.1 0 0 --for", "walk 0.1 0 0 --for 0", "walk 0.1 0 0 --for -1",
                          "walk 0.1 0 0 --for 3601", "walk 0.1 0 0 --for nan", "walk 0.1 0 0 -f 2",
                          "walk 0.1 0 0 --for 2 3", "walk 0.1,0,0 0 0"}) {
    EXPECT_FALSE(parseOperatorCommand(bad, m, e)) << bad;
    EXPECT_FALSE(e.empty()) << bad;
  }
}

TEST(RobotLifecycle, WalkOnlyInStepStepInStepStaysAndTheOriginIsNamed) {
  RobotLifecycle l;
  EXPECT_STREQ(l.request(OperatorCommand::kWalk, 0, true), "walk is only accepted in STEP");
  l.request(OperatorCommand::kHold, 1, false);
  l.advance(LifecycleState::kEnable, 2, "ok");
  l.advance(LifecycleState::kHold, 3, "ok");
  EXPECT_NE(l.request(OperatorCommand::kWalk, 4, true), nullptr);
  EXPECT_EQ(l.request(OperatorCommand::kStep, 5, true, "gamepad"), nullptr);
  EXPECT_STREQ(l.history()[3].reason.data(), "gamepad: step");
  const std::uint32_t transitions = l.transitions();
  EXPECT_EQ(l.request(OperatorCommand::kWalk, 6, true), nullptr);
  EXPECT_EQ(l.request(OperatorCommand::kStep, 7, true), nullptr);  // back to stepping in place: no transition
  EXPECT_EQ(l.transitions(), transitions);
  EXPECT_EQ(l.state(), LifecycleState::kStep);
  EXPECT_EQ(l.request(OperatorCommand::kDamp, 8, true, "gamepad lost"), nullptr);
  EXPECT_STREQ(l.reason(), "gamepad lost: damp");
}


std::string shipped(const char* name) {
  std::ifstream in(std::string(RMPWBC_SOURCE_DIR) + "/firmware/app/config/" + name);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// `key = value` replaced in the text (the first line that starts with the key in [gamepad] or after it: the
// gamepad's `device` is not the IMU's), for one bad value at a time.
std::string with(const std::string& text, const std::string& key, const std::string& value) {
  const auto at = text.find("\n" + key + " = ", text.find("\n[gamepad]"));
  EXPECT_NE(at, std::string::npos) << key;
  const auto end = text.find('\n', at + 1);
  return text.substr(0, at + 1) + key + " = " + value + text.substr(end);
}

TEST(RobotConfig, TheShippedPadMappingIsAnXboxPads) {
  const RobotConfig robot = parseRobotConfig(shipped("pat-robot.cfg"), "pat-robot.cfg");
  const GamepadConfig& g = robot.gamepad;
  EXPECT_EQ(g.kind, GamepadDeviceKind::kName);
  EXPECT_EQ(g.target, "Microsoft X-Box 360 pad");
  EXPECT_TRUE(g.grab);
  EXPECT_EQ(g.axes[0].code, ABS_Y);
  EXPECT_EQ(g.axes[1].code, ABS_X);
  EXPECT_EQ(g.axes[2].code, ABS_RX);
  for (const auto& a : g.axes) {
    EXPECT_TRUE(a.invert);
    EXPECT_EQ(a.scale, 1.0);
  }
  EXPECT_EQ(g.deadman, BTN_TL);
  EXPECT_EQ(g.step[0], BTN_SOUTH);
  EXPECT_EQ(g.stop[0], BTN_EAST);
  EXPECT_EQ(g.damp[0], BTN_SELECT);
  EXPECT_EQ(g.damp[1], BTN_MODE);
  EXPECT_EQ(g.on_loss, GamepadLossReaction::kStep);
  EXPECT_EQ(g.silence_ms, 0);
  // The HIL robot: the same mapping, no pad unless a scenario gives it one.
  const RobotConfig hil = parseRobotConfig(shipped("pat-robot-hil.cfg"), "pat-robot-hil.cfg");
  EXPECT_EQ(hil.gamepad.kind, GamepadDeviceKind::kNone);
  EXPECT_EQ(hil.gamepad.deadman, robot.gamepad.deadman);
  EXPECT_EQ(robot.gamepad.timeout_ms, 200);
  EXPECT_GE(hil.gamepad.timeout_ms, robot.gamepad.timeout_ms);  // lockstep on a loaded desktop: more slack
}

TEST(RobotConfig, GamepadDevicesButtonsAndReactionsParse) {
  const std::string text = shipped("pat-robot.cfg");
  EXPECT_EQ(parseRobotConfig(with(text, "device", "/dev/input/event7"), "r").gamepad.kind, GamepadDeviceKind::kPath);
  EXPECT_EQ(parseRobotConfig(with(text, "device", "none"), "r").gamepad.kind, GamepadDeviceKind::kNone);
  const RobotConfig named = parseRobotConfig(with(text, "device", "name: Sony Interactive Entertainment Wireless Controller"), "r");
  EXPECT_EQ(named.gamepad.target, "Sony Interactive Entertainment Wireless Controller");
  const RobotConfig buttons = parseRobotConfig(with(text, "damp", "BTN_MODE"), "r");
  EXPECT_EQ(buttons.gamepad.damp[0], BTN_MODE);
  EXPECT_EQ(buttons.gamepad.damp[1], kNoButton);
  EXPECT_EQ(parseRobotConfig(with(text, "step", "none"), "r").gamepad.step[0], kNoButton);
  EXPECT_EQ(parseRobotConfig(with(text, "on_loss", "damp"), "r").gamepad.on_loss, GamepadLossReaction::kDamp);
  EXPECT_EQ(parseRobotConfig(with(text, "wz.axis", "0x04"), "r").gamepad.axes[2].code, ABS_RY);
}

TEST(RobotConfig, BadGamepadValuesNameTheirKey) {
  const std::string text = shipped("pat-robot.cfg");
  const std::vector<std::array<std::string, 3>> bad = {
      {"device", "event3", "gamepad.device"},
      {"device", "name:", "gamepad.device"},
      {"timeout_ms", "10", "gamepad.timeout_ms"},
      {"silence_ms", "49", "gamepad.silence_ms"},
      {"vx.axis", "BTN_TL", "gamepad.vx.axis"},
      {"vy.axis", "ABS_Y", "gamepad.vy.axis"},
      {"wz.scale", "1.5", "gamepad.wz.scale"},
      {"vx.invert", "yes", "gamepad.vx.invert"},
      {"deadman", "ABS_X", "gamepad.deadman"},
      {"step", "BTN_TL", "gamepad.step"},
      {"damp", "BTN_SELECT, BTN_SELECT", "gamepad.damp"},
      {"damp", "BTN_A, BTN_B, BTN_X, BTN_Y, BTN_Z", "gamepad.damp"},
      {"stop", "BTN_EAST,", "gamepad.stop"},
      {"on_loss", "walk", "gamepad.on_loss"},
  };
  for (const auto& [key, value, named] : bad) {
    try {
      parseRobotConfig(with(text, key, value), "robot.cfg");
      ADD_FAILURE() << key << " = " << value << " was accepted";
    } catch (const config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(named), std::string::npos) << key << " = " << value << ": " << e.what();
    }
  }
}

// The reader thread's side on FIFOs in a folder of the test's own.
class Service : public ::testing::Test {
 protected:
  void SetUp() override {
    folder = std::filesystem::temp_directory_path() / ("gamepad-service-" + std::to_string(::getpid()));
    std::filesystem::create_directories(folder);
    fifo = (folder / "pad").string();
  }
  void TearDown() override {
    if (writer >= 0) ::close(writer);
    std::filesystem::remove_all(folder);
  }
  void plugIn() {
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    writer = ::open(fifo.c_str(), O_RDWR | O_NONBLOCK);
    ASSERT_GE(writer, 0);
  }
  void unplug() {
    ::close(writer);
    writer = -1;
    ::unlink(fifo.c_str());
  }
  void report(std::initializer_list<hal::gamepad::InputEventRecord> events) {
    std::vector<std::uint8_t> bytes((events.size() + 1) * hal::gamepad::kInputEventSize);
    std::size_t at = 0;
    for (auto e : events) {
      e.sec = 1'700'000'000 + t_;
      hal::gamepad::encodeInputEvent(e, bytes.data() + at);
      at += hal::gamepad::kInputEventSize;
    }
    hal::gamepad::encodeInputEvent({1'700'000'000 + t_, 0, EV_SYN, SYN_REPORT, 0}, bytes.data() + at);
    ++t_;
    ASSERT_EQ(::write(writer, bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
  }
  GamepadConfig config() const {
    GamepadConfig c;
    c.kind = GamepadDeviceKind::kPath;
    c.target = fifo;
    return c;
  }
  std::filesystem::path folder;
  std::string fifo;
  int writer = -1;
  std::int64_t t_ = 0;
};

TEST_F(Service, FindsAFifoReadsItsReportsAndNoticesItGo) {
  GamepadService service(config());
  service.runOnce(0);
  EXPECT_FALSE(service.status().connected);
  EXPECT_NE(service.status().state.find("No such file or directory"), std::string::npos) << service.status().state;
  plugIn();
  // It looks again only every 0.5 s.
  for (int i = 0; i < 200 && !service.status().connected; ++i) service.runOnce(5);
  ASSERT_TRUE(service.status().connected) << service.status().state;
  report({{0, 0, EV_KEY, BTN_TL, 1}, {0, 0, EV_ABS, ABS_Y, -32768}});
  service.runOnce(100);
  ASSERT_TRUE(service.take());
  const GamepadSnapshot& s = service.latest();
  EXPECT_TRUE(s.connected);
  EXPECT_TRUE(s.deadman_held);
  EXPECT_EQ(s.deadman_presses, 1u);
  EXPECT_EQ(s.axes[0], -1.0);
  EXPECT_EQ(s.connection, 1u);
  EXPECT_EQ(service.status().bytes, 3 * hal::gamepad::kInputEventSize);
  const std::string text = service.statusText(hal::rt::MonotonicClock::nowNs());
  EXPECT_NE(text.find("gamepad: connected " + fifo + " (not an evdev device"), std::string::npos) << text;
  EXPECT_NE(text.find("gamepad_bytes: 72\n"), std::string::npos) << text;
  // Garbage is counted as a fault in the snapshot.
  const std::uint8_t junk[5] = {1, 2, 3, 4, 5};
  ASSERT_EQ(::write(writer, junk, sizeof junk), 5);
  report({{0, 0, EV_ABS, ABS_X, 100}});
  service.runOnce(100);
  service.take();
  EXPECT_EQ(service.latest().faults, 1u);
  unplug();
  service.runOnce(100);
  service.take();
  EXPECT_FALSE(service.latest().connected);
  EXPECT_FALSE(service.latest().deadman_held);
  EXPECT_EQ(service.latest().disconnects, 1u);
  EXPECT_NE(service.status().state.find("removed: end of file"), std::string::npos) << service.status().state;
}

TEST_F(Service, AFifoWithoutAWriterIsAbsentNotAConnection) {
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  GamepadService service(config());
  service.runOnce(0);
  EXPECT_FALSE(service.status().connected);
  EXPECT_EQ(service.status().connections, 0u);
  EXPECT_NE(service.status().state.find("end of file"), std::string::npos) << service.status().state;
}

TEST_F(Service, ANameNobodyHasIsAbsentAndSaysWhatWasThere) {
  GamepadConfig c;
  c.kind = GamepadDeviceKind::kName;
  c.target = "Microsoft X-Box 360 pad";
  GamepadService service(c);
  service.setDeviceFolder(folder.string());
  service.runOnce(0);
  EXPECT_NE(service.status().state.find("no input device named 'Microsoft X-Box 360 pad'"), std::string::npos)
      << service.status().state;
}

// The thread and the control side's take() on two threads (ThreadSanitizer runs this one).
TEST_F(Service, ThreadPublishesToTheControlSideWithoutLocks) {
  plugIn();
  GamepadService service(config());
  service.start();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!service.status().connected && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_TRUE(service.status().connected);
  for (int i = 0; i < 200; ++i) report({{0, 0, EV_ABS, ABS_RX, i}});
  std::uint64_t sequence = 0;
  bool seen_last = false;
  while (std::chrono::steady_clock::now() < deadline && !seen_last) {
    if (service.take()) {
      EXPECT_GT(service.latest().sequence, sequence);
      sequence = service.latest().sequence;
      seen_last = service.latest().frames == 200;
    }
  }
  service.stop();
  EXPECT_TRUE(seen_last);
}

}  // namespace
}  // namespace rmpwbc::app

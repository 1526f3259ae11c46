// The candump-format bus log: exact lines, refused input, the writer, the tap on the in-process bus (every frame
// of a motor-bus exchange, in order), and can-utils' log2asc reading what we wrote (an independent parser).
// The kernel test bench replays the same log onto vcan0 with canplayer (steps/40-bus-log.sh): set
// RMPWBC_BUS_LOG=<path> to keep the log the tap test writes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/io/command_frame.hpp"
#include "firmware/io/sensor_frame.hpp"
#include "hal/can/candump_format.hpp"
#include "hal/can/candump_log_writer.hpp"
#include "hal/can/in_process_bus.hpp"
#include "hal/motor/joint_mapping.hpp"
#include "hal/motor/motor_bus.hpp"
#include "sim_host/motors/emulated_motor_set.hpp"
#include "test/support/allocation_counter.hpp"

namespace {

using namespace rmpwbc::hal::can;
namespace fs = std::filesystem;

CanFrame frameOf(std::uint16_t id, std::vector<std::uint8_t> bytes) {
  CanFrame frame;
  frame.id = id;
  frame.dlc = static_cast<std::uint8_t>(bytes.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) frame.data[i] = bytes[i];
  return frame;
}

std::string format(const CanFrame& frame, std::int64_t ns, const char* name = "can0") {
  CandumpLine line;
  const std::size_t n = formatCandumpLine(frame, ns, name, line);
  return std::string(line.data(), n);
}

fs::path scratch(const std::string& name) {
  const fs::path folder = fs::temp_directory_path() / "rmpwbc-test-candump";
  fs::create_directories(folder);
  return folder / name;
}

std::vector<std::string> readLines(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(CandumpFormat, LinesAreCandumpsLogFormat) {
  EXPECT_EQ(format(frameOf(0x44, {0x2A, 0x36, 0x6C, 0x2B, 0xBA}), 1'002'003'999), 
            "(0000000001.002003) can0 044#2A366C2BBA\n");  // microseconds truncated, as the kernel's timeval
  EXPECT_EQ(format(frameOf(0x7FF, {}), 0, "vcan0"), "(0000000000.000000) vcan0 7FF#\n");
  EXPECT_EQ(format(frameOf(0, {0, 1, 2, 3, 4, 5, 6, 0xFF}), 1'765'000'000'123'456'000LL, "a23456789012345"),
            "(1765000000.123456) a23456789012345 000#00010203040506FF\n");
  // Bytes past dlc never appear.
  CanFrame frame = frameOf(5, {0xAB});
  frame.data[1] = 0xCD;
  EXPECT_EQ(format(frame, 0), "(0000000000.000000) can0 005#AB\n");
}

TEST(CandumpFormat, InputReadersCouldNotParseIsRefused) {
  CandumpLine line;
  CanFrame frame = frameOf(1, {1});
  EXPECT_EQ(formatCandumpLine(frame, -1, "can0", line), 0u);
  EXPECT_EQ(formatCandumpLine(frame, 0, "", line), 0u);
  EXPECT_EQ(formatCandumpLine(frame, 0, nullptr, line), 0u);
  EXPECT_EQ(formatCandumpLine(frame, 0, "a234567890123456", line), 0u);  // 16 characters
  EXPECT_EQ(formatCandumpLine(frame, 0, "can 0", line), 0u);
  EXPECT_EQ(formatCandumpLine(frame, 0, "can#0", line), 0u);
  frame.dlc = 9;
  EXPECT_EQ(formatCandumpLine(frame, 0, "can0", line), 0u);
  frame.dlc = 1;
  frame.id = 0x800;
  EXPECT_EQ(formatCandumpLine(frame, 0, "can0", line), 0u);
}

TEST(CandumpFormat, FormattingDoesNotAllocate) {
  if (!rmpwbc::test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable";
  const CanFrame frame = frameOf(0x123, {1, 2, 3, 4, 5, 6, 7, 8});
  CandumpLine line;
  std::size_t total = 0;
  rmpwbc::test::AllocationScope scope;
  for (int i = 0; i < 100; ++i) total += formatCandumpLine(frame, i * 1'000'000LL, "can0", line);
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_EQ(total, 100u * 46u);  // "(0000000000.000000) can0 123#0102030405060708\n"
}

TEST(CandumpLogWriter, WritesLinesAndReportsFailures) {
  CandumpLogWriter writer;
  EXPECT_FALSE(writer.write(frameOf(1, {}), 0));  // not open
  EXPECT_NE(writer.open("/nonexistent-folder/x.log", "can0").find("cannot create"), std::string::npos);
  EXPECT_NE(writer.open(scratch("bad.log").string(), "no spaces").find("1 to 15 characters"), std::string::npos);
  const fs::path path = scratch("writer.log");
  ASSERT_EQ(writer.open(path.string(), "can0"), "");
  EXPECT_NE(writer.open(path.string(), "can0"), "");  // already open
  EXPECT_TRUE(writer.write(frameOf(1, {0xFF, 0xFC}), 2'000'000));
  CanFrame bad = frameOf(1, {});
  bad.id = 0x900;
  EXPECT_FALSE(writer.write(bad, 3'000'000));
  EXPECT_TRUE(writer.write(frameOf(0, {1, 2, 3, 4, 5, 6}), 2'500'000));
  EXPECT_EQ(writer.framesWritten(), 2u);
  EXPECT_TRUE(writer.close());
  EXPECT_EQ(readLines(path), (std::vector<std::string>{"(0000000000.002000) can0 001#FFFC",
                                                       "(0000000000.002500) can0 000#010203040506"}));
}

// Writes the log of 20 control ticks of Pat's motor bus (driver and emulated motors on the in-process bus), as
// the simulator's tap does. Returns the frames in the order they were sent, with their times.
struct LoggedFrame {
  CanFrame frame;
  std::int64_t ns;
};
std::vector<LoggedFrame> writeMotorBusLog(const fs::path& path) {
  using namespace rmpwbc::hal::motor;
  constexpr int kJoints = kPatJointCount;
  InProcessBus bus;
  CandumpLogWriter writer;
  EXPECT_EQ(writer.open(path.string(), "can0"), "");
  CandumpBusTap tap(writer);
  // A second tap-like recorder: what was sent, for the comparison.
  struct Recorder final : BusTap {
    std::vector<LoggedFrame> frames;
    std::int64_t ns = 0;
    CandumpBusTap* forward = nullptr;
    void onFrame(const CanFrame& frame, BusSide side) override {
      frames.push_back({frame, ns});
      forward->onFrame(frame, side);
    }
  } recorder;
  recorder.forward = &tap;
  bus.setTap(&recorder);
  MotorBus<kJoints> driver(bus.host(), patJointMapping());
  rmpwbc::sim::motors::EmulatedMotorSet<kJoints> motors(bus.device(), patJointMapping());
  rmpwbc::io::SensorFrame<kJoints> sensors;
  rmpwbc::io::CommandFrame<kJoints> commands;
  Eigen::Matrix<double, kJoints, 1> q = Eigen::Matrix<double, kJoints, 1>::Constant(0.1), qd, tau;
  qd.setZero();
  EXPECT_EQ(driver.configure(), MotorBusStatus::kOk);
  // Times from 1 s: log2asc starts a new ASC header for every line stamped within second 0.
  tap.setTime(1'000'000'000);  // activation one tick before the first
  recorder.ns = 1'000'000'000;
  EXPECT_EQ(driver.activate(), MotorBusStatus::kOk);
  for (int tick = 0; tick < 20; ++tick) {
    const std::int64_t now = 1'002'000'000LL + tick * 2'000'000LL;  // 2 ms ticks
    tap.setTime(now);
    recorder.ns = now;
    motors.processCommands();
    motors.step(q, qd, 2e-3, tau);
    motors.sendReplies();
    EXPECT_EQ(driver.read(sensors), MotorBusStatus::kOk);
    for (auto& joint : commands.joints) joint = {0.1, 0.0, 20.0, 0.5, 0.0, true};
    EXPECT_EQ(driver.write(commands), MotorBusStatus::kOk);
  }
  EXPECT_EQ(bus.statistics().host_to_device + bus.statistics().device_to_host, recorder.frames.size());
  EXPECT_EQ(writer.framesWritten(), recorder.frames.size());
  EXPECT_TRUE(writer.close());
  return recorder.frames;
}

TEST(CandumpBusTap, LogsEveryFrameOfTheInProcessBusInOrder) {
  const char* keep = std::getenv("RMPWBC_BUS_LOG");
  const fs::path path = keep != nullptr ? fs::path(keep) : scratch("motor-bus.log");
  const auto frames = writeMotorBusLog(path);
  // 6 x (enter motor mode + zero torque) + 20 ticks x 6 commands, each answered but the last tick's (sent
  // after the motors' last turn): 2 x (12 + 120) - 6 = 258 frames.
  ASSERT_EQ(frames.size(), 2u * (12u + 20u * 6u) - 6u);
  const auto lines = readLines(path);
  ASSERT_EQ(lines.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(lines[i] + "\n", format(frames[i].frame, frames[i].ns)) << i;
  }
}

TEST(CandumpBusTap, CanUtilsLog2AscReadsTheLog) {
  if (std::system("command -v log2asc >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "log2asc not installed (apt-get install can-utils; make kernel-test installs it)";
  }
  const fs::path log = scratch("motor-bus-asc.log");
  const fs::path asc = scratch("motor-bus.asc");
  const auto frames = writeMotorBusLog(log);
  const std::string command = "log2asc -I " + log.string() + " -O " + asc.string() + " can0";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  // ASC frame lines: "<relative time> 1  <id hex> Rx d <dlc> <bytes...>"; the header lines do not start with a
  // number.
  std::vector<std::string> frame_lines;
  for (const auto& line : readLines(asc)) {
    std::istringstream in(line);
    double t;
    if (in >> t) frame_lines.push_back(line);
  }
  ASSERT_EQ(frame_lines.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    std::istringstream in(frame_lines[i]);
    double t;
    int channel, dlc;
    std::string id, direction, kind;
    in >> t >> channel >> id >> direction >> kind >> dlc;
    ASSERT_TRUE(in) << frame_lines[i];
    EXPECT_NEAR(t, static_cast<double>(frames[i].ns - frames[0].ns) * 1e-9, 1e-6) << frame_lines[i];
    EXPECT_EQ(std::stoul(id, nullptr, 16), frames[i].frame.id) << frame_lines[i];
    EXPECT_EQ(direction, "Rx");
    ASSERT_EQ(dlc, frames[i].frame.dlc) << frame_lines[i];
    for (int b = 0; b < dlc; ++b) {
      std::string byte;
      in >> byte;
      EXPECT_EQ(std::stoul(byte, nullptr, 16), frames[i].frame.data[static_cast<std::size_t>(b)]) << frame_lines[i];
    }
  }
}

}  // namespace

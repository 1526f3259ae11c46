// The gamepad reader on real descriptors without hardware: pipes and socketpairs deliver generated event streams
// (sticks, the dead-man pressed and released, an unplug = the writer closing), a flood of 100,000 events read in
// bounded polls, the evdev queries on something that is not evdev, and device discovery in a folder.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "hal/gamepad/evdev_device.hpp"
#include "hal/gamepad/gamepad_reader.hpp"
#include "test/hal/gamepad_stream_writer.hpp"
#include "test/support/allocation_counter.hpp"

namespace rmpwbc::hal::gamepad {
namespace {

using test::StreamWriter;

struct Pipe {
  Pipe() { EXPECT_EQ(::pipe2(fd, O_CLOEXEC), 0); }
  ~Pipe() {
    closeWriter();
    if (fd[0] >= 0) ::close(fd[0]);
  }
  int takeReader() { return std::exchange(fd[0], -1); }
  void write(const std::vector<std::uint8_t>& bytes) {
    std::size_t at = 0;
    while (at < bytes.size()) {
      const ssize_t n = ::write(fd[1], bytes.data() + at, bytes.size() - at);
      ASSERT_GT(n, 0);
      at += static_cast<std::size_t>(n);
    }
  }
  void closeWriter() {
    if (fd[1] >= 0) ::close(fd[1]);
    fd[1] = -1;
  }
  int fd[2] = {-1, -1};
};

// Polls until the reader has nothing more (or the device went), at most `limit` times.
PollOutcome drain(GamepadReader& reader, int limit = 1000) {
  PollOutcome last = PollOutcome::kIdle;
  for (int i = 0; i < limit; ++i) {
    last = reader.poll(4096);
    if (last == PollOutcome::kIdle || last == PollOutcome::kRemoved) break;
  }
  return last;
}

TEST(GamepadReader, SticksAndTheDeadmanThroughAPipe) {
  Pipe pipe;
  EvdevDevice device;
  device.adopt(pipe.takeReader(), "pipe");
  EXPECT_FALSE(device.isEvdev());
  GamepadReader reader;
  EXPECT_EQ(reader.attach(std::move(device), true), GrabStatus::kNotEvdev);
  EXPECT_EQ(reader.poll(4096), PollOutcome::kIdle);  // nothing yet, and it does not block

  StreamWriter w;
  w.frame(0, {{EV_KEY, BTN_TL, 1}});
  w.frame(4000, {{EV_ABS, ABS_Y, -32768}, {EV_ABS, ABS_X, 16384}, {EV_ABS, ABS_RX, 32767}});
  pipe.write(w.bytes);
  EXPECT_EQ(reader.wait(1000), 1);
  EXPECT_EQ(reader.poll(4096), PollOutcome::kRead);
  const GamepadState& s = reader.state();
  EXPECT_TRUE(s.held(BTN_TL));
  EXPECT_EQ(s.axis(ABS_Y), -1.0);
  EXPECT_EQ(s.axis(ABS_RX), 1.0);
  EXPECT_NEAR(s.axis(ABS_X), (16384.5 - 128) / (32767.5 - 128), 1e-12);  // the default stick range

  StreamWriter release;
  release.frame(8000, {{EV_KEY, BTN_TL, 0}});
  pipe.write(release.bytes);
  drain(reader);
  EXPECT_FALSE(reader.state().held(BTN_TL));
  EXPECT_EQ(reader.state().presses(BTN_TL), 1u);
  EXPECT_EQ(reader.stream().frames, 3u);
}

TEST(GamepadReader, UnplugIsTheWriterClosing) {
  Pipe pipe;
  EvdevDevice device;
  device.adopt(pipe.takeReader(), "pipe");
  GamepadReader reader;
  reader.attach(std::move(device), false);
  StreamWriter w;
  w.frame(0, {{EV_KEY, BTN_TL, 1}});
  pipe.write(w.bytes);
  drain(reader);
  ASSERT_TRUE(reader.state().held(BTN_TL));
  pipe.closeWriter();
  EXPECT_EQ(reader.wait(1000), -1);  // a pipe hung up (POLLHUP, nothing left to read)
  ReadStatus why = ReadStatus::kData;
  EXPECT_EQ(reader.poll(4096, &why), PollOutcome::kRemoved);
  EXPECT_EQ(why, ReadStatus::kEndOfFile);
  EXPECT_FALSE(reader.attached());
  EXPECT_EQ(reader.counters().removals, 1u);
  EXPECT_EQ(reader.poll(4096), PollOutcome::kIdle);  // detached: nothing, no crash
}

TEST(GamepadReader, ASocketpairWorksAndItsCloseIsARemoval) {
  int sv[2];
  ASSERT_EQ(::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv), 0);
  EvdevDevice device;
  device.adopt(sv[0], "socketpair");
  GamepadReader reader;
  reader.attach(std::move(device), true);
  StreamWriter w;
  w.frame(0, {{EV_ABS, ABS_Y, 20000}, {EV_KEY, BTN_SOUTH, 1}});
  // Misaligned writes: 5 bytes, then the rest.
  ASSERT_EQ(::write(sv[1], w.bytes.data(), 5), 5);
  EXPECT_EQ(drain(reader), PollOutcome::kIdle);
  EXPECT_EQ(reader.stream().frames, 0u);
  ASSERT_EQ(::write(sv[1], w.bytes.data() + 5, w.bytes.size() - 5), static_cast<ssize_t>(w.bytes.size() - 5));
  drain(reader);
  EXPECT_TRUE(reader.state().held(BTN_SOUTH));
  EXPECT_GT(reader.state().axis(ABS_Y), 0.6);
  ::close(sv[1]);
  EXPECT_EQ(drain(reader), PollOutcome::kRemoved);
}

TEST(GamepadReader, GarbageIsAStreamFault) {
  Pipe pipe;
  EvdevDevice device;
  device.adopt(pipe.takeReader(), "pipe");
  GamepadReader reader;
  reader.attach(std::move(device), false);
  StreamWriter w;
  w.frame(0, {{EV_KEY, BTN_TL, 1}});
  w.raw({1, 2, 3, 4, 5, 6, 7, 0xff, 0xee, 0xdd, 0xcc, 0xbb, 0xaa, 0x99, 0x88, 0x77, 0x66});
  w.frame(4000, {{EV_ABS, ABS_Y, 5}});
  w.frame(8000, {{EV_ABS, ABS_Y, 6}});
  pipe.write(w.bytes);
  drain(reader);
  EXPECT_EQ(reader.streamFaults(), 1u);
  EXPECT_EQ(reader.stream().garbage_bytes, 17u);
  EXPECT_EQ(reader.state().axisValue(ABS_Y), 6);
}

// 100,000 events (50,000 frames) from a writer thread as fast as the pipe takes them: every poll returns after at
// most 4096 bytes, nothing is lost, and the final state is the last frame's.
TEST(GamepadReader, AFloodIsReadInBoundedPolls) {
  Pipe pipe;
  EvdevDevice device;
  device.adopt(pipe.takeReader(), "pipe");
  GamepadReader reader;
  reader.attach(std::move(device), false);
  constexpr int kFrames = 50'000;
  StreamWriter w;
  for (int k = 0; k < kFrames; ++k) w.frame(k, {{EV_ABS, ABS_RX, k % 30000}});
  ASSERT_EQ(w.bytes.size(), 100'000u * kInputEventSize);
  std::thread writer([&] { pipe.write(w.bytes); pipe.closeWriter(); });
  std::uint64_t polls = 0, limited = 0;
  std::uint64_t before = 0;
  while (true) {
    if (reader.wait(2000) == 0) break;
    const PollOutcome o = reader.poll(4096);
    ++polls;
    const std::uint64_t now = reader.stream().bytes;
    EXPECT_LE(now - before, 4096u);
    before = now;
    if (o == PollOutcome::kLimited) ++limited;
    if (o == PollOutcome::kRemoved) break;
  }
  writer.join();
  EXPECT_EQ(reader.stream().bytes, w.bytes.size());
  EXPECT_EQ(reader.stream().frames, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(reader.state().axisValue(ABS_RX), (kFrames - 1) % 30000);
  EXPECT_GE(polls, w.bytes.size() / 4096);
  EXPECT_GT(limited, 0u);
  EXPECT_EQ(reader.streamFaults(), 0u);
}

TEST(GamepadReader, PollDoesNotAllocate) {
  if (!rmpwbc::test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable";
  Pipe pipe;
  EvdevDevice device;
  device.adopt(pipe.takeReader(), "pipe");
  GamepadReader reader;
  reader.attach(std::move(device), false);
  StreamWriter w;
  for (int k = 0; k < 1000; ++k) w.frame(k, {{EV_ABS, ABS_Y, k}, {EV_KEY, BTN_TL, k % 2}});
  w.raw({9, 9, 9});
  pipe.write(std::vector<std::uint8_t>(w.bytes.begin(), w.bytes.begin() + 60000));
  rmpwbc::test::AllocationScope scope;
  for (int i = 0; i < 100; ++i) reader.poll(4096);
  EXPECT_EQ(scope.allocations(), 0u);
}

TEST(EvdevDevice, OpenReportsTheErrnoAndNonEvdevFilesAreNotRefused) {
  EvdevDevice d;
  const std::string e = d.open("/nonexistent/event0");
  EXPECT_NE(e.find("No such file"), std::string::npos) << e;
  EXPECT_FALSE(d.isOpen());
  const std::filesystem::path folder = std::filesystem::temp_directory_path() / ("gamepad-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  const std::string fifo = (folder / "pad").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  ASSERT_EQ(d.open(fifo), "");
  EXPECT_FALSE(d.isEvdev());
  EXPECT_TRUE(d.hasAxis(ABS_RX));  // nothing known, nothing refused
  EXPECT_EQ(d.grab(), GrabStatus::kNotEvdev);
  AxisRange r;
  std::int32_t v = 0;
  EXPECT_FALSE(d.axisInfo(ABS_X, r, v));
  std::uint8_t buffer[64];
  // A FIFO with no writer reads end of file: the caller treats it as gone.
  EXPECT_EQ(d.read(buffer, sizeof buffer).status, ReadStatus::kEndOfFile);
  d.close();
  EXPECT_NE(d.open(folder.string()).find("a folder, not an input device"), std::string::npos);
  std::ofstream(folder / "file") << "x";
  EXPECT_NE(d.open((folder / "file").string()).find("a regular file, not an input device"), std::string::npos);
  EXPECT_FALSE(d.isOpen());
  std::filesystem::remove_all(folder);
}

TEST(EvdevDevice, DiscoveryListsEventNodesInNumberOrderAndNamesWhatItSaw) {
  const std::filesystem::path folder = std::filesystem::temp_directory_path() / ("gamepad-dev-" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  for (const char* n : {"event10", "event2", "event0", "eventX", "mouse0", "event"}) std::ofstream(folder / n) << "";
  const auto paths = listEventDevices(folder.string());
  ASSERT_EQ(paths.size(), 3u);
  EXPECT_EQ(paths[0], (folder / "event0").string());
  EXPECT_EQ(paths[1], (folder / "event2").string());
  EXPECT_EQ(paths[2], (folder / "event10").string());
  EvdevDevice d;
  const std::string e = openEvdevByName("Microsoft X-Box 360 pad", folder.string(), d);
  EXPECT_NE(e.find("no input device named 'Microsoft X-Box 360 pad'"), std::string::npos) << e;
  EXPECT_NE(e.find("event2: a regular file, not an input device"), std::string::npos) << e;
  EXPECT_FALSE(d.isOpen());
  EXPECT_NE(openEvdevByName("x", (folder / "missing").string(), d).find("no event devices"), std::string::npos);
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace rmpwbc::hal::gamepad

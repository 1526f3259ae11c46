// The transports between processes: CAN frames over a UNIX SOCK_SEQPACKET socket, the lockstep batch exchange,
// the lock-free ring and the latest-value mailbox, the IMU on a pseudo-terminal and motion capture over loopback UDP.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <array>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <thread>

#include "hal/can/lockstep_transport.hpp"
#include "hal/imu/mip_imu_parser.hpp"
#include "hal/imu/serial_imu_port.hpp"
#include "hal/mocap/mocap_packet.hpp"
#include "hal/mocap/udp_mocap_port.hpp"
#include "hal/rt/latest_value_mailbox.hpp"
#include "hal/rt/spsc_ring.hpp"
#include "hal/unixcan/unix_can_transport.hpp"
#include "test/support/allocation_counter.hpp"

namespace {

using namespace rmpwbc::hal;
using std::chrono::microseconds;
using std::chrono::milliseconds;

std::string tempPath(const char* name) {
  const auto dir = std::filesystem::temp_directory_path() / ("rmpwbc-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

struct Pair {
  unixcan::UnixCanTransport server, client;
  explicit Pair(const char* name) {
    const std::string path = tempPath(name);
    EXPECT_TRUE(server.listen(path).ok);
    EXPECT_TRUE(client.connect(path).ok);
    EXPECT_TRUE(server.accept(milliseconds(1000)).ok);
  }
};

can::CanFrame frame(std::uint16_t id, std::uint8_t dlc, std::uint8_t fill) {
  can::CanFrame f;
  f.id = id;
  f.dlc = dlc;
  for (int i = 0; i < dlc; ++i) f.data[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(fill + i);
  return f;
}

TEST(UnixCanTransport, FramesArriveWholeInOrderWithoutAllocation) {
  Pair p("can-order");
  {
    rmpwbc::test::AllocationScope scope;
    for (int i = 0; i < 100; ++i) ASSERT_EQ(p.client.send(frame(static_cast<std::uint16_t>(1 + i % 6), 8, static_cast<std::uint8_t>(i))), can::CanStatus::kOk);
    can::CanFrame got;
    for (int i = 0; i < 100; ++i) {
      ASSERT_EQ(p.server.receive(got, microseconds(100000)), can::CanStatus::kOk);
      EXPECT_EQ(got, frame(static_cast<std::uint16_t>(1 + i % 6), 8, static_cast<std::uint8_t>(i)));
    }
    EXPECT_EQ(p.server.receive(got, microseconds(0)), can::CanStatus::kTimeout);
    if (rmpwbc::test::allocationCountingAvailable()) {
      EXPECT_EQ(scope.allocations(), 0u);
    }
  }
  EXPECT_EQ(p.client.framesSent(), 100u);
  EXPECT_EQ(p.server.framesReceived(), 100u);
}

TEST(UnixCanTransport, BadFramesAndAHungUpPeerAreReported) {
  Pair p("can-bad");
  can::CanFrame bad = frame(0x800, 8, 0);  // beyond 11 bits
  EXPECT_EQ(p.client.send(bad), can::CanStatus::kBadFrame);
  p.client.close();
  can::CanFrame got;
  EXPECT_EQ(p.server.receive(got, microseconds(100000)), can::CanStatus::kBusError);
  EXPECT_EQ(p.server.send(frame(1, 8, 0)), can::CanStatus::kBusError);
  unixcan::UnixCanTransport nobody;
  const auto r = nobody.connect(tempPath("nobody-listens"));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("connect()"), std::string::npos) << r.message;
}

TEST(LockstepTransport, OnePeriodsAnswerIsHandedOutWholeNeverMixedWithTheNext) {
  Pair p("can-lockstep");
  can::LockstepTransport program(p.client);
  ASSERT_EQ(program.send(frame(1, 8, 1)), can::CanStatus::kOk);
  EXPECT_TRUE(program.pendingSync());
  // The simulator answers this period with two replies and a SYNC, and (too early) a frame of the next period.
  std::thread simulator([&] {
    can::CanFrame f;
    EXPECT_EQ(p.server.receive(f, microseconds(1000000)), can::CanStatus::kOk);
    EXPECT_EQ(f.id, 1);
    EXPECT_EQ(p.server.receive(f, microseconds(1000000)), can::CanStatus::kOk);
    EXPECT_TRUE(can::isLockstepSync(f));
    p.server.send(frame(0, 6, 10));
    p.server.send(frame(0, 6, 20));
    can::CanFrame sync;
    sync.id = can::kLockstepSyncId;
    p.server.send(sync);
    p.server.send(frame(0, 6, 30));
  });
  can::CanFrame got;
  ASSERT_EQ(program.receive(got, microseconds(1000000)), can::CanStatus::kOk);
  EXPECT_EQ(got, frame(0, 6, 10));
  ASSERT_EQ(program.receive(got, microseconds(1000000)), can::CanStatus::kOk);
  EXPECT_EQ(got, frame(0, 6, 20));
  EXPECT_EQ(program.receive(got, microseconds(1000000)), can::CanStatus::kTimeout);  // the period is complete
  simulator.join();
  EXPECT_EQ(program.syncs(), 1u);
}

TEST(SpscRing, ValuesCrossThreadsInOrderAndAFullRingDropsAndCounts) {
  rt::SpscRing<std::uint64_t, 64> ring;
  constexpr std::uint64_t kCount = 200000;
  std::atomic<bool> done{false};
  std::uint64_t received = 0, expected = 0;
  bool in_order = true;
  std::thread consumer([&] {
    std::uint64_t v;
    while (!done.load() || ring.size() > 0) {
      while (ring.pop(v)) {
        in_order = in_order && v >= expected;
        expected = v + 1;
        ++received;
      }
    }
  });
  std::uint64_t pushed = 0;
  for (std::uint64_t i = 0; i < kCount; ++i) pushed += ring.push(i) ? 1 : 0;
  done.store(true);
  consumer.join();
  EXPECT_TRUE(in_order);
  EXPECT_EQ(received, pushed);
  EXPECT_EQ(pushed + ring.dropped(), kCount);  // nothing lost silently
  rt::SpscRing<int, 2> tiny;
  EXPECT_TRUE(tiny.push(1));
  EXPECT_TRUE(tiny.push(2));
  EXPECT_FALSE(tiny.push(3));
  EXPECT_EQ(tiny.dropped(), 1u);
}

// The operator's status reads the newest tick record while the log is still taking older ones: the peek sees a
// whole element that was pushed, never one older than a peek before it while nothing was taken, and takes nothing.
TEST(SpscRing, PeekNewestCopiesTheLastPushedWholeWhileTheProducerGoesOn) {
  struct Value {
    std::uint64_t n = 0;
    std::array<std::uint64_t, 16> copies{};
  };
  auto ring = std::make_unique<rt::SpscRing<Value, 8>>();
  Value v;
  EXPECT_FALSE(ring->peekNewest(v));
  for (std::uint64_t i = 1; i <= 3; ++i) {
    Value w;
    w.n = i;
    w.copies.fill(i);
    ASSERT_TRUE(ring->push(w));
  }
  ASSERT_TRUE(ring->peekNewest(v));
  EXPECT_EQ(v.n, 3u);
  EXPECT_EQ(ring->size(), 3u) << "a peek takes nothing";
  ASSERT_TRUE(ring->pop(v));
  EXPECT_EQ(v.n, 1u) << "the oldest is still first";

  // The producer pushes as the control thread does (a full ring drops); the consumer peeks, then takes one.
  constexpr std::uint64_t kCount = 200000;
  std::atomic<bool> done{false};
  std::uint64_t last_accepted = 3;  // read after the join
  std::thread producer([&] {
    for (std::uint64_t i = 4; i <= kCount; ++i) {
      Value w;
      w.n = i;
      w.copies.fill(i);
      if (ring->push(w)) last_accepted = i;
    }
    done.store(true, std::memory_order_release);
  });
  bool whole = true, monotonic = true;
  std::uint64_t newest_seen = 0, peeks = 0;
  bool last = false;
  do {  // once more after the producer is done: the ring then holds its last elements
    last = done.load(std::memory_order_acquire);
    if (ring->peekNewest(v)) {
      ++peeks;
      for (std::uint64_t c : v.copies) whole = whole && c == v.n;
      monotonic = monotonic && v.n >= newest_seen;  // a slot not yet written again would hold an older element
      newest_seen = v.n;
    }
    if (!last) static_cast<void>(ring->pop(v));
  } while (!last);
  producer.join();
  EXPECT_TRUE(whole) << "a peek copied an element the producer was writing";
  EXPECT_TRUE(monotonic) << "a peek saw an older element than the one before it";
  EXPECT_GT(peeks, 0u);
  EXPECT_EQ(newest_seen, last_accepted) << "the last peek, after the producer, sees the last element it pushed";
  while (ring->pop(v)) {
  }
  EXPECT_FALSE(ring->peekNewest(v)) << "empty: nothing to peek";
}

// The gamepad's hand-off: a writer thread publishes 200,000 values whose fields must agree; the reader sees only
// whole values, never an older one after a newer, and the last one it takes is the last written.
TEST(LatestValueMailbox, ValuesCrossThreadsWholeAndNeverGoBack) {
  struct Value {
    std::uint64_t n = 0;
    std::uint64_t twice = 0;
    std::array<std::uint64_t, 8> copies{};
  };
  rt::LatestValueMailbox<Value> box;
  EXPECT_FALSE(box.take());
  EXPECT_EQ(box.latest().n, 0u);
  constexpr std::uint64_t kCount = 200000;
  std::thread writer([&] {
    for (std::uint64_t i = 1; i <= kCount; ++i) {
      Value v;
      v.n = i;
      v.twice = 2 * i;
      v.copies.fill(i);
      box.write(v);
    }
  });
  std::uint64_t last = 0, takes = 0;
  bool whole = true, monotonic = true;
  while (last < kCount) {
    if (!box.take()) continue;
    const Value& v = box.latest();
    ++takes;
    whole = whole && v.twice == 2 * v.n;
    for (std::uint64_t c : v.copies) whole = whole && c == v.n;
    monotonic = monotonic && v.n > last;
    last = v.n;
  }
  writer.join();
  EXPECT_TRUE(whole);
  EXPECT_TRUE(monotonic);
  EXPECT_EQ(last, kCount);
  EXPECT_FALSE(box.take());  // nothing newer
  EXPECT_EQ(box.writes(), kCount);
  EXPECT_GE(takes, 1u);
}

TEST(SerialImuPort, ReadsMipPacketsFromAPseudoTerminalAndRejectsGarbage) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  imu::SerialImuPort port;
  ASSERT_EQ(port.open(::ptsname(master), 921600), "");
  rmpwbc::io::ImuSample truth;
  truth.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  truth.angular_velocity = Eigen::Vector3d(0.1, -0.2, 0.3);
  truth.linear_acceleration = Eigen::Vector3d(0.5, 0.2, 9.7);
  std::array<std::uint8_t, imu::kMipMaxPacketSize> bytes{};
  const std::size_t n = imu::encodeImuSample(truth, imu::MipImuSettings{}, bytes.data(), bytes.size());
  ASSERT_GT(n, 0u);
  const std::uint8_t garbage[] = {0x75, 0x65, 0x80, 0x02, 0x00, 0x00, 0x11, 0x22};  // a packet with a bad checksum
  ASSERT_EQ(::write(master, garbage, sizeof garbage), static_cast<ssize_t>(sizeof garbage));
  ASSERT_EQ(::write(master, bytes.data(), n), static_cast<ssize_t>(n));
  rmpwbc::io::ImuSample got;
  ASSERT_TRUE(port.waitReadable(1000000));
  std::this_thread::sleep_for(milliseconds(20));  // the pty delivers asynchronously
  EXPECT_EQ(port.poll(123, got), imu::ImuPollStatus::kNewSample);
  EXPECT_GE(port.rejectedPackets(), 1u);
  // Through single-precision floats: the encoding is the inverse of the parser's conversion to float precision.
  EXPECT_LT(got.orientation.angularDistance(truth.orientation), 1e-6);
  EXPECT_LT((got.angular_velocity - truth.angular_velocity).norm(), 1e-6);
  EXPECT_LT((got.linear_acceleration - truth.linear_acceleration).norm(), 1e-5);
  EXPECT_EQ(port.sampleAgeNs(123), 0);
  EXPECT_EQ(port.poll(200, got), imu::ImuPollStatus::kNothing);
  imu::SerialImuPort missing;
  EXPECT_NE(missing.open("/nonexistent/tty", 921600).find("open() failed"), std::string::npos);
  EXPECT_NE(missing.open("/dev/null", 921600).find("not a serial port"), std::string::npos);
  EXPECT_NE(missing.open(::ptsname(master), 9600).find("baud rate"), std::string::npos);
  ::close(master);
}

TEST(UdpMocapPort, TakesTheNewestValidPacketAndCountsLossAndRejects) {
  mocap::UdpMocapPort port;
  ASSERT_EQ(port.open("127.0.0.1", 0), "");
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(port.boundPort()));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  auto send = [&](std::uint32_t sequence, double x, bool corrupt) {
    mocap::MocapPacket p;
    p.sequence = sequence;
    p.position = {x, 0.0, 0.4};
    std::uint8_t bytes[mocap::kMocapPacketSize];
    mocap::encodeMocapPacket(p, bytes);
    if (corrupt) bytes[30] ^= 0xFF;
    ::sendto(fd, bytes, sizeof bytes, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  };
  send(1, 0.1, false);
  send(3, 0.3, false);   // one lost
  send(4, 0.4, true);    // bad CRC
  ASSERT_TRUE(port.waitReadable(1000000));
  rmpwbc::io::MocapSample s;
  EXPECT_EQ(port.poll(1000, s), mocap::MocapPollStatus::kNewSample);
  EXPECT_DOUBLE_EQ(s.position.x(), 0.3);
  EXPECT_EQ(port.receiver().lostPackets(), 1u);
  EXPECT_EQ(port.receiver().rejected(), 1u);
  EXPECT_EQ(port.poll(2000, s), mocap::MocapPollStatus::kNothing);
  EXPECT_EQ(port.sampleAgeNs(2000), 1000);
  ::close(fd);
  mocap::UdpMocapPort bad;
  EXPECT_NE(bad.open("localhost", 1).find("not an IPv4 address"), std::string::npos);
}

}  // namespace

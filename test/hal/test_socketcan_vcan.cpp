// SocketCAN as the robot uses it, on a real kernel CAN stack: receive filters for the reply ids, controller
// error frames (fatal -> bus error, advisory -> counted), kernel receive timestamps, the interface going down
// and coming back mid-run, reopen() after the interface is recreated, and no allocation on send/receive.
//
// They need a vcan0 interface and root (CAP_NET_ADMIN to take it down): the kernel test bench
// (make kernel-test, scripts/kernel-test/) runs them under Debian's PREEMPT_RT kernel. On a kernel without CAN
// (this project's build machines) they skip with a message.
#include <gtest/gtest.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include "hal/socketcan/can_error_frame.hpp"
#include "hal/socketcan/socketcan_transport.hpp"
#include "test/support/allocation_counter.hpp"

namespace {

using rmpwbc::hal::can::CanFrame;
using rmpwbc::hal::can::CanStatus;
using rmpwbc::hal::socketcan::SocketCanOptions;
using rmpwbc::hal::socketcan::SocketCanTransport;
namespace sc = rmpwbc::hal::socketcan;

constexpr std::chrono::microseconds kWait{100000};
constexpr std::chrono::microseconds kShort{2000};

#define REQUIRE_VCAN0()                                                                                   \
  if (::if_nametoindex("vcan0") == 0)                                                                     \
  GTEST_SKIP() << "no vcan0 interface (this kernel has no CAN); make kernel-test runs this test under the " \
                  "PREEMPT_RT kernel"

CanFrame dataFrame(std::uint16_t id, std::uint8_t fill) {
  CanFrame frame;
  frame.id = id;
  frame.dlc = 8;
  frame.data.fill(fill);
  return frame;
}

// A raw socket of the test's own that can write any kernel frame (error frames included), like a CAN
// controller's driver does.
class RawWriter {
 public:
  explicit RawWriter(const char* interface) {
    fd_ = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
    sockaddr_can address{};
    address.can_family = AF_CAN;
    address.can_ifindex = static_cast<int>(::if_nametoindex(interface));
    if (fd_ >= 0 && ::bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
      ::close(fd_);
      fd_ = -1;
    }
  }
  ~RawWriter() {
    if (fd_ >= 0) ::close(fd_);
  }
  bool ok() const { return fd_ >= 0; }
  bool write(const ::can_frame& frame) { return ::write(fd_, &frame, sizeof(frame)) == sizeof(frame); }

 private:
  int fd_ = -1;
};

// An error frame as a CAN controller's driver reports it (classes in the id, controller status in data[1]).
::can_frame errorFrame(canid_t classes, std::uint8_t controller_status = 0) {
  ::can_frame frame{};
  frame.can_id = CAN_ERR_FLAG | classes;
  frame.can_dlc = CAN_ERR_DLC;
  frame.data[1] = controller_status;
  return frame;
}

// Sets the interface administratively up or down (what `ip link set vcan0 up/down` does).
bool setLinkUp(const char* interface, bool up) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return false;
  ifreq request{};
  std::strncpy(request.ifr_name, interface, IFNAMSIZ - 1);
  bool ok = ::ioctl(fd, SIOCGIFFLAGS, &request) == 0;
  if (ok) {
    if (up) {
      request.ifr_flags = static_cast<short>(request.ifr_flags | IFF_UP);
    } else {
      request.ifr_flags = static_cast<short>(request.ifr_flags & ~IFF_UP);
    }
    ok = ::ioctl(fd, SIOCSIFFLAGS, &request) == 0;
  }
  ::close(fd);
  return ok;
}

// Brings vcan0 back up whatever a test did, so one failure does not cascade.
struct LinkRestorer {
  ~LinkRestorer() { setLinkUp("vcan0", true); }
};

std::int64_t realtimeNs() {
  timespec now{};
  ::clock_gettime(CLOCK_REALTIME, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
}

TEST(SocketCanVcan, ReceiveFiltersPassOnlyTheReplyIds) {
  REQUIRE_VCAN0();
  SocketCanTransport sender, receiver;
  ASSERT_TRUE(sender.open("vcan0").ok());
  SocketCanOptions options;
  options.accept_ids = {0, 5};
  const auto result = receiver.open("vcan0", options);
  ASSERT_TRUE(result.ok()) << result.message;
  for (const std::uint16_t id : {1, 0, 7, 5, 0x100, 0}) {
    ASSERT_EQ(sender.send(dataFrame(id, static_cast<std::uint8_t>(id))), CanStatus::kOk);
  }
  CanFrame got;
  for (const std::uint16_t expected : {0, 5, 0}) {
    ASSERT_EQ(receiver.receive(got, kWait), CanStatus::kOk);
    EXPECT_EQ(got.id, expected);
    EXPECT_EQ(got.data[0], static_cast<std::uint8_t>(expected));
  }
  EXPECT_EQ(receiver.receive(got, kShort), CanStatus::kTimeout);
  EXPECT_EQ(receiver.statistics().frames_received, 3u);
  EXPECT_EQ(sender.statistics().frames_sent, 6u);
}

TEST(SocketCanVcan, FiltersRejectBadIdsAtOpen) {
  // Checked before any socket exists: runs on every kernel.
  SocketCanTransport transport;
  SocketCanOptions options;
  options.accept_ids = {0x800};
  const auto result = transport.open("vcan0", options);
  EXPECT_EQ(result.error, sc::OpenError::kSetOptionFailed);
  EXPECT_NE(result.message.find("11-bit"), std::string::npos) << result.message;
  EXPECT_FALSE(transport.isOpen());
  options.accept_ids.assign(SocketCanTransport::kMaxFilters + 1, 0);
  EXPECT_NE(transport.open("vcan0", options).message.find("more than 32"), std::string::npos);
  options.accept_ids.clear();
  options.accept_only_id = 0x800;
  EXPECT_EQ(transport.open("vcan0", options).error, sc::OpenError::kSetOptionFailed);
}

TEST(SocketCanVcan, FatalErrorFramesAreBusErrorsAdvisoryOnesAreCounted) {
  REQUIRE_VCAN0();
  RawWriter controller("vcan0");
  ASSERT_TRUE(controller.ok());
  SocketCanTransport transport;
  ASSERT_TRUE(transport.open("vcan0").ok());

  // An error-warning report followed by a reply: the reply is delivered, the warning counted.
  ASSERT_TRUE(controller.write(errorFrame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_WARNING)));
  ::can_frame reply{};
  reply.can_id = 0;
  reply.can_dlc = 6;
  reply.data[0] = 3;
  ASSERT_TRUE(controller.write(reply));
  CanFrame got;
  ASSERT_EQ(transport.receive(got, kWait), CanStatus::kOk);
  EXPECT_EQ(got.id, 0);
  EXPECT_EQ(got.data[0], 3);
  EXPECT_EQ(transport.statistics().error_frames, 1u);
  EXPECT_EQ(transport.statistics().last_error_events, sc::kErrorWarning);

  // Bus-off: the driver must see a bus error.
  const ::can_frame bus_off = errorFrame(CAN_ERR_BUSOFF);
  ASSERT_TRUE(controller.write(bus_off));
  EXPECT_EQ(transport.receive(got, kWait), CanStatus::kBusError);
  EXPECT_EQ(transport.statistics().error_frames, 2u);
  EXPECT_EQ(transport.statistics().error_events, sc::kErrorWarning | sc::kErrorBusOff);
  EXPECT_STREQ(sc::describeErrorEvents(transport.statistics().last_error_events), "bus-off");

  // A receive-buffer overflow lost frames: also a bus error.
  ASSERT_TRUE(controller.write(errorFrame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW)));
  EXPECT_EQ(transport.receive(got, kWait), CanStatus::kBusError);
  EXPECT_EQ(transport.statistics().last_error_events, sc::kErrorOverflow);

  // Without the error subscription the same frame never reaches the socket.
  SocketCanTransport deaf;
  SocketCanOptions options;
  options.subscribe_error_frames = false;
  ASSERT_TRUE(deaf.open("vcan0", options).ok());
  ASSERT_TRUE(controller.write(bus_off));
  EXPECT_EQ(deaf.receive(got, kShort), CanStatus::kTimeout);
}

TEST(SocketCanVcan, AStormOfWarningsEndsInATimeoutNotAnEndlessReceive) {
  REQUIRE_VCAN0();
  RawWriter controller("vcan0");
  ASSERT_TRUE(controller.ok());
  SocketCanTransport transport;
  ASSERT_TRUE(transport.open("vcan0").ok());
  const ::can_frame warning = errorFrame(CAN_ERR_PROT);
  for (int i = 0; i < 40; ++i) ASSERT_TRUE(controller.write(warning));
  CanFrame got;
  int receives = 0;
  while (transport.receive(got, kShort) != CanStatus::kTimeout || transport.statistics().error_frames < 40) {
    ASSERT_LT(++receives, 50) << "receive() never reported the timeout";
  }
  EXPECT_EQ(transport.statistics().error_frames, 40u);
  EXPECT_EQ(transport.statistics().error_events, sc::kErrorProtocol);
}

TEST(SocketCanVcan, ReceiveTimestampsComeFromTheKernel) {
  REQUIRE_VCAN0();
  SocketCanTransport sender, receiver;
  ASSERT_TRUE(sender.open("vcan0").ok());
  ASSERT_TRUE(receiver.open("vcan0").ok());
  EXPECT_FALSE(receiver.lastReceiveTime().valid);
  const std::int64_t before = realtimeNs();
  ASSERT_EQ(sender.send(dataFrame(0, 1)), CanStatus::kOk);
  CanFrame got;
  ASSERT_EQ(receiver.receive(got, kWait), CanStatus::kOk);
  const std::int64_t after = realtimeNs();
  const auto stamp = receiver.lastReceiveTime();
  ASSERT_TRUE(stamp.valid);
  EXPECT_GE(stamp.ns, before);
  EXPECT_LE(stamp.ns, after);

  SocketCanTransport unstamped;
  SocketCanOptions options;
  options.receive_timestamps = false;
  ASSERT_TRUE(unstamped.open("vcan0", options).ok());
  ASSERT_EQ(sender.send(dataFrame(0, 2)), CanStatus::kOk);
  ASSERT_EQ(unstamped.receive(got, kWait), CanStatus::kOk);
  EXPECT_FALSE(unstamped.lastReceiveTime().valid);
}

TEST(SocketCanVcan, InterfaceDownIsABusErrorUntilItComesBack) {
  REQUIRE_VCAN0();
  LinkRestorer restore;
  SocketCanTransport host, motor;
  ASSERT_TRUE(host.open("vcan0").ok());
  ASSERT_TRUE(motor.open("vcan0").ok());
  CanFrame got;
  ASSERT_EQ(host.send(dataFrame(1, 1)), CanStatus::kOk);
  ASSERT_EQ(motor.receive(got, kWait), CanStatus::kOk);

  ASSERT_TRUE(setLinkUp("vcan0", false)) << "cannot take vcan0 down (needs root): " << std::strerror(errno);
  // Every call reports the outage for as long as it lasts, not just the first one.
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(host.send(dataFrame(1, 2)), CanStatus::kBusError) << "call " << i;
    EXPECT_EQ(host.receive(got, kShort), CanStatus::kBusError) << "call " << i;
    EXPECT_EQ(motor.receive(got, kShort), CanStatus::kBusError) << "call " << i;
  }
  EXPECT_TRUE(host.linkDown());
  EXPECT_EQ(host.statistics().link_down_events, 1u);

  // Back up: the same sockets carry frames again, without reopen().
  ASSERT_TRUE(setLinkUp("vcan0", true));
  ASSERT_EQ(host.send(dataFrame(2, 3)), CanStatus::kOk);
  EXPECT_FALSE(host.linkDown());
  ASSERT_EQ(motor.receive(got, kWait), CanStatus::kOk);
  EXPECT_EQ(got.id, 2);
  ASSERT_EQ(motor.send(dataFrame(0, 4)), CanStatus::kOk);
  ASSERT_EQ(host.receive(got, kWait), CanStatus::kOk);
  EXPECT_EQ(got.id, 0);
  EXPECT_EQ(got.data[0], 4);
}

TEST(SocketCanVcan, ReopenBindsAgainAfterTheInterfaceIsRecreated) {
  REQUIRE_VCAN0();
  // Creating an interface needs netlink; the bench has busybox ip.
  if (std::system("ip link add dev vcan7 type vcan 2>/dev/null && ip link set vcan7 up") != 0) {
    GTEST_SKIP() << "cannot create vcan7 (needs root and ip)";
  }
  SocketCanTransport host;
  SocketCanOptions options;
  options.accept_ids = {0};
  ASSERT_TRUE(host.open("vcan7", options).ok());
  ASSERT_EQ(std::system("ip link delete vcan7"), 0);
  CanFrame got;
  EXPECT_EQ(host.send(dataFrame(1, 1)), CanStatus::kBusError);
  EXPECT_EQ(host.receive(got, kShort), CanStatus::kBusError);
  EXPECT_FALSE(host.reopen().ok());  // not there yet: a clear failure, transport closed
  EXPECT_FALSE(host.isOpen());
  ASSERT_EQ(std::system("ip link add dev vcan7 type vcan && ip link set vcan7 up"), 0);
  const auto result = host.reopen();
  ASSERT_TRUE(result.ok()) << result.message;
  SocketCanTransport motor;
  ASSERT_TRUE(motor.open("vcan7").ok());
  ASSERT_EQ(motor.send(dataFrame(3, 9)), CanStatus::kOk);  // filtered out: the options survived reopen()
  ASSERT_EQ(motor.send(dataFrame(0, 9)), CanStatus::kOk);
  ASSERT_EQ(host.receive(got, kWait), CanStatus::kOk);
  EXPECT_EQ(got.id, 0);
  EXPECT_EQ(host.receive(got, kShort), CanStatus::kTimeout);
  EXPECT_EQ(std::system("ip link delete vcan7"), 0);
}

TEST(SocketCanVcan, OpeningWithTheReplyFilterDoesNotAllocate) {
  REQUIRE_VCAN0();
  if (!rmpwbc::test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable";
  SocketCanOptions options;
  options.accept_only_id = 0;  // the motors' reply id, as the firmware opens its bus
  SocketCanTransport transport;
  const std::string name = "vcan0";  // built before the scope: the caller's string
  std::size_t allocations = 0;
  bool ok = false;
  {
    rmpwbc::test::AllocationScope scope;
    ok = transport.open(name, options).ok();
    allocations = scope.allocations();
  }
  EXPECT_TRUE(ok);
  EXPECT_EQ(allocations, 0u);
}

TEST(SocketCanVcan, SendAndReceiveDoNotAllocateEvenWhileTheLinkIsDown) {
  REQUIRE_VCAN0();
  if (!rmpwbc::test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable";
  LinkRestorer restore;
  SocketCanTransport host, motor;
  SocketCanOptions options;
  options.accept_ids = {0};
  ASSERT_TRUE(host.open("vcan0", options).ok());
  ASSERT_TRUE(motor.open("vcan0").ok());
  CanFrame got;
  int received = 0;
  std::size_t allocations = 0;
  {
    rmpwbc::test::AllocationScope scope;
    for (int i = 0; i < 50; ++i) {
      if (host.send(dataFrame(1, 1)) != CanStatus::kOk) break;
      if (motor.receive(got, kWait) != CanStatus::kOk) break;
      if (motor.send(dataFrame(0, 2)) != CanStatus::kOk) break;
      if (host.receive(got, kWait) == CanStatus::kOk) ++received;
    }
    setLinkUp("vcan0", false);  // the ioctl itself allocates nothing in user space
    (void)host.send(dataFrame(1, 1));
    (void)host.receive(got, kShort);
    (void)host.receive(got, kShort);
    allocations = scope.allocations();
  }
  EXPECT_EQ(received, 50);
  EXPECT_EQ(allocations, 0u);
}

}  // namespace

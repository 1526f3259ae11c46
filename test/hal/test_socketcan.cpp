// SocketCAN transport without a CAN interface: frame conversions, clear open errors, safe calls when closed.
// With a vcan0 interface present (a later issue runs this under qemu), a loopback round trip.
#include <gtest/gtest.h>

#include <cstring>
#include <linux/can.h>
#include <linux/can/error.h>
#include <net/if.h>

#include "hal/socketcan/socketcan_transport.hpp"

namespace {

using rmpwbc::hal::can::CanFrame;
using rmpwbc::hal::can::CanStatus;
using rmpwbc::hal::socketcan::OpenError;
using rmpwbc::hal::socketcan::SocketCanTransport;

TEST(SocketCan, FramesConvertBothWays) {
  CanFrame frame;
  frame.id = 0x123;
  frame.dlc = 6;
  for (std::uint8_t i = 0; i < 6; ++i) frame.data[i] = static_cast<std::uint8_t>(0xA0 + i);
  ::can_frame kernel;
  ASSERT_TRUE(SocketCanTransport::toKernelFrame(frame, kernel));
  EXPECT_EQ(kernel.can_id, 0x123u);
  EXPECT_EQ(kernel.can_dlc, 6);
  EXPECT_EQ(kernel.data[6], 0);  // padding cleared
  CanFrame back;
  ASSERT_EQ(SocketCanTransport::fromKernelFrame(kernel, back), CanStatus::kOk);
  EXPECT_TRUE(back == frame);

  frame.id = 0x800;
  EXPECT_FALSE(SocketCanTransport::toKernelFrame(frame, kernel));
}

TEST(SocketCan, ErrorExtendedAndRemoteFramesAreNotData) {
  ::can_frame kernel{};
  CanFrame frame;
  kernel.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  kernel.can_dlc = CAN_ERR_DLC;
  EXPECT_EQ(SocketCanTransport::fromKernelFrame(kernel, frame), CanStatus::kBusError);
  kernel.can_id = CAN_EFF_FLAG | 0x1234567;
  kernel.can_dlc = 8;
  EXPECT_EQ(SocketCanTransport::fromKernelFrame(kernel, frame), CanStatus::kBadFrame);
  kernel.can_id = CAN_RTR_FLAG | 0x12;
  EXPECT_EQ(SocketCanTransport::fromKernelFrame(kernel, frame), CanStatus::kBadFrame);
  kernel.can_id = 0x12;
  kernel.can_dlc = 9;
  EXPECT_EQ(SocketCanTransport::fromKernelFrame(kernel, frame), CanStatus::kBadFrame);
}

TEST(SocketCan, ClosedTransportReportsBusErrorsAndNeverCrashes) {
  SocketCanTransport transport;
  EXPECT_FALSE(transport.isOpen());
  CanFrame frame;
  EXPECT_EQ(transport.send(frame), CanStatus::kBusError);
  EXPECT_EQ(transport.receive(frame, std::chrono::microseconds{10}), CanStatus::kBusError);
  transport.close();  // idempotent
  transport.close();
}

TEST(SocketCan, OpenFailsWithAClearReason) {
  SocketCanTransport transport;
  auto result = transport.open("");
  EXPECT_EQ(result.error, OpenError::kBadInterfaceName);
  EXPECT_NE(result.message.find("1 to 15 characters"), std::string::npos) << result.message;
  result = transport.open("a_name_much_too_long_for_linux");
  EXPECT_EQ(result.error, OpenError::kBadInterfaceName);

  result = transport.open("rmpwbcnone0");
  // Without CAN support in this kernel the socket fails; with it, the interface does not exist.
  EXPECT_TRUE(result.error == OpenError::kSocketFailed || result.error == OpenError::kNoSuchInterface)
      << result.message;
  EXPECT_NE(result.system_errno, 0);
  EXPECT_NE(result.message.find("rmpwbcnone0"), std::string::npos) << result.message;
  EXPECT_FALSE(transport.isOpen());
  EXPECT_STRNE(toString(result.error), "ok");
}

TEST(SocketCan, LoopbackOnVcanWhenAvailable) {
  if (::if_nametoindex("vcan0") == 0) GTEST_SKIP() << "no vcan0 interface on this machine";
  SocketCanTransport a, b;
  const auto ra = a.open("vcan0");
  ASSERT_TRUE(ra.ok()) << ra.message;
  const auto rb = b.open("vcan0");
  ASSERT_TRUE(rb.ok()) << rb.message;
  EXPECT_EQ(a.open("vcan0").error, OpenError::kAlreadyOpen);
  CanFrame frame;
  frame.id = 0x42;
  frame.dlc = 8;
  for (std::uint8_t i = 0; i < 8; ++i) frame.data[i] = i;
  ASSERT_EQ(a.send(frame), CanStatus::kOk);
  CanFrame got;
  ASSERT_EQ(b.receive(got, std::chrono::microseconds{100000}), CanStatus::kOk);
  EXPECT_TRUE(got == frame);
  // Own messages are not echoed back by default; nothing else is on the bus.
  EXPECT_EQ(a.receive(got, std::chrono::microseconds{1000}), CanStatus::kTimeout);

  // A kernel filter passes only the chosen id.
  SocketCanTransport filtered;
  rmpwbc::hal::socketcan::SocketCanOptions options;
  options.accept_only_id = 0;
  const auto rf = filtered.open("vcan0", options);
  ASSERT_TRUE(rf.ok()) << rf.message;
  ASSERT_EQ(a.send(frame), CanStatus::kOk);  // id 0x42: filtered out
  frame.id = 0;
  ASSERT_EQ(a.send(frame), CanStatus::kOk);
  ASSERT_EQ(filtered.receive(got, std::chrono::microseconds{100000}), CanStatus::kOk);
  EXPECT_EQ(got.id, 0);
  EXPECT_EQ(filtered.receive(got, std::chrono::microseconds{1000}), CanStatus::kTimeout);
}

}  // namespace

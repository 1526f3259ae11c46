// The CAN frame, the fixed-capacity ring and the deterministic in-process bus.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>

#include "hal/can/can_frame.hpp"
#include "hal/can/frame_ring.hpp"
#include "hal/can/in_process_bus.hpp"
#include "test/support/allocation_counter.hpp"

namespace {

using rmpwbc::hal::can::CanFrame;
using rmpwbc::hal::can::CanStatus;
using rmpwbc::hal::can::FrameRing;
using rmpwbc::hal::can::InProcessBus;
constexpr std::chrono::microseconds kNoWait{0};

CanFrame makeFrame(std::uint16_t id, std::uint8_t fill, std::uint8_t dlc = 8) {
  CanFrame f;
  f.id = id;
  f.dlc = dlc;
  for (std::uint8_t i = 0; i < dlc; ++i) f.data[i] = static_cast<std::uint8_t>(fill + i);
  return f;
}

TEST(CanFrame, WellFormedMeansElevenBitIdAndAtMostEightBytes) {
  EXPECT_TRUE(isWellFormed(makeFrame(0x7FF, 0)));
  EXPECT_TRUE(isWellFormed(makeFrame(0, 0, 0)));
  EXPECT_FALSE(isWellFormed(makeFrame(0x800, 0)));
  CanFrame too_long = makeFrame(1, 0);
  too_long.dlc = 9;
  EXPECT_FALSE(isWellFormed(too_long));
}

TEST(CanFrame, EqualityIgnoresBytesPastTheLength) {
  CanFrame a = makeFrame(3, 10, 4);
  CanFrame b = a;
  b.data[6] = 0xEE;
  EXPECT_TRUE(a == b);
  b.data[2] = 0xEE;
  EXPECT_FALSE(a == b);
}

TEST(FrameRing, IsFifoAcrossWrapAroundAndRefusesWhenFull) {
  FrameRing<3> ring;
  CanFrame out;
  EXPECT_FALSE(ring.pop(out));
  std::uint16_t next_in = 1;
  std::uint16_t next_out = 1;
  for (int round = 0; round < 10; ++round) {
    while (ring.push(makeFrame(next_in, 0))) ++next_in;
    EXPECT_EQ(ring.size(), 3u);
    ASSERT_TRUE(ring.pop(out));
    EXPECT_EQ(out.id, next_out++);
    ASSERT_TRUE(ring.pop(out));
    EXPECT_EQ(out.id, next_out++);
  }
  ring.clear();
  EXPECT_TRUE(ring.empty());
}

TEST(InProcessBus, CarriesFramesEachWayInOrder) {
  InProcessBus bus;
  ASSERT_EQ(bus.host().send(makeFrame(1, 0)), CanStatus::kOk);
  ASSERT_EQ(bus.host().send(makeFrame(2, 5)), CanStatus::kOk);
  ASSERT_EQ(bus.device().send(makeFrame(0, 9, 6)), CanStatus::kOk);
  EXPECT_EQ(bus.pendingToDevice(), 2u);
  EXPECT_EQ(bus.pendingToHost(), 1u);

  CanFrame f;
  ASSERT_EQ(bus.device().receive(f, kNoWait), CanStatus::kOk);
  EXPECT_TRUE(f == makeFrame(1, 0));
  ASSERT_EQ(bus.device().receive(f, kNoWait), CanStatus::kOk);
  EXPECT_TRUE(f == makeFrame(2, 5));
  EXPECT_EQ(bus.device().receive(f, kNoWait), CanStatus::kTimeout);

  ASSERT_EQ(bus.host().receive(f, std::chrono::microseconds{500}), CanStatus::kOk);
  EXPECT_TRUE(f == makeFrame(0, 9, 6));
  // Lockstep: an empty queue times out at once, whatever the timeout.
  EXPECT_EQ(bus.host().receive(f, std::chrono::microseconds{1'000'000}), CanStatus::kTimeout);
  EXPECT_EQ(bus.statistics().host_to_device, 2u);
  EXPECT_EQ(bus.statistics().device_to_host, 1u);
}

TEST(InProcessBus, RejectsMalformedFramesAndReportsOverrun) {
  InProcessBus bus;
  CanFrame bad = makeFrame(0x900, 0);
  EXPECT_EQ(bus.host().send(bad), CanStatus::kBadFrame);
  EXPECT_EQ(bus.statistics().bad_frames, 1u);
  for (std::size_t i = 0; i < InProcessBus::kQueueCapacity; ++i) {
    ASSERT_EQ(bus.host().send(makeFrame(1, 0)), CanStatus::kOk);
  }
  EXPECT_EQ(bus.host().send(makeFrame(1, 0)), CanStatus::kBusError);
  EXPECT_EQ(bus.statistics().overruns, 1u);
  bus.clear();
  EXPECT_EQ(bus.pendingToDevice(), 0u);
}

TEST(InProcessBus, BusOffFailsBothSidesAndKeepsQueuedFrames) {
  InProcessBus bus;
  ASSERT_EQ(bus.host().send(makeFrame(1, 0)), CanStatus::kOk);
  bus.setBusOff(true);
  CanFrame f;
  EXPECT_EQ(bus.host().send(makeFrame(2, 0)), CanStatus::kBusError);
  EXPECT_EQ(bus.device().receive(f, kNoWait), CanStatus::kBusError);
  bus.setBusOff(false);
  EXPECT_EQ(bus.device().receive(f, kNoWait), CanStatus::kOk);
  EXPECT_EQ(f.id, 1);
}

TEST(InProcessBus, NoAllocationPerFrame) {
  if (!rmpwbc::test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable";
  InProcessBus bus;
  CanFrame f;
  rmpwbc::test::AllocationScope scope;
  for (int i = 0; i < 1000; ++i) {
    static_cast<void>(bus.host().send(makeFrame(static_cast<std::uint16_t>(1 + i % 6), 0)));
    static_cast<void>(bus.device().receive(f, kNoWait));
    static_cast<void>(bus.device().send(f));
    static_cast<void>(bus.host().receive(f, kNoWait));
  }
  EXPECT_EQ(scope.allocations(), 0u);
}

TEST(CanStatus, EveryStatusHasAName) {
  EXPECT_STREQ(toString(CanStatus::kOk), "ok");
  EXPECT_STREQ(toString(CanStatus::kTimeout), "timeout");
  EXPECT_STREQ(toString(CanStatus::kBusError), "bus error");
  EXPECT_STREQ(toString(CanStatus::kBadFrame), "bad frame");
}

}  // namespace

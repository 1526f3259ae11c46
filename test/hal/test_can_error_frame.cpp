// The error-frame classification (no CAN interface needed): which controller events fail the bus.
#include <gtest/gtest.h>

#include <linux/can/error.h>

#include "hal/socketcan/can_error_frame.hpp"

namespace {

namespace sc = rmpwbc::hal::socketcan;

::can_frame errorFrame(canid_t classes, std::uint8_t controller = 0) {
  ::can_frame frame{};
  frame.can_id = CAN_ERR_FLAG | classes;
  frame.can_dlc = CAN_ERR_DLC;
  frame.data[1] = controller;
  return frame;
}

TEST(CanErrorFrame, BusOffOverflowNoAckAndTxTimeoutAreFatal) {
  EXPECT_TRUE(sc::decodeErrorFrame(errorFrame(CAN_ERR_BUSOFF)).fatal);
  EXPECT_TRUE(sc::decodeErrorFrame(errorFrame(CAN_ERR_ACK)).fatal);
  EXPECT_TRUE(sc::decodeErrorFrame(errorFrame(CAN_ERR_TX_TIMEOUT)).fatal);
  EXPECT_TRUE(sc::decodeErrorFrame(errorFrame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_OVERFLOW)).fatal);
  const auto summary = sc::decodeErrorFrame(errorFrame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW));
  EXPECT_EQ(summary.events, sc::kErrorOverflow);
}

TEST(CanErrorFrame, WarningsPassiveProtocolAndRestartAreAdvisory) {
  for (const auto& [classes, controller, event] :
       {std::tuple{CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING, sc::kErrorWarning},
        std::tuple{CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE, sc::kErrorPassive},
        std::tuple{CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE, sc::kErrorActiveAgain},
        std::tuple{CAN_ERR_PROT, 0, sc::kErrorProtocol},
        std::tuple{CAN_ERR_BUSERROR, 0, sc::kErrorProtocol},
        std::tuple{CAN_ERR_LOSTARB, 0, sc::kErrorLostArbitration},
        std::tuple{CAN_ERR_TRX, 0, sc::kErrorTransceiver},
        std::tuple{CAN_ERR_RESTARTED, 0, sc::kErrorRestarted}}) {
    const auto summary = sc::decodeErrorFrame(errorFrame(static_cast<canid_t>(classes),
                                                         static_cast<std::uint8_t>(controller)));
    EXPECT_FALSE(summary.fatal) << sc::describeErrorEvents(event);
    EXPECT_EQ(summary.events, static_cast<std::uint32_t>(event)) << sc::describeErrorEvents(event);
  }
}

TEST(CanErrorFrame, SeveralClassesInOneFrameAndTheMostSeriousIsNamed) {
  const auto summary = sc::decodeErrorFrame(errorFrame(CAN_ERR_CRTL | CAN_ERR_BUSOFF, CAN_ERR_CRTL_TX_PASSIVE));
  EXPECT_TRUE(summary.fatal);
  EXPECT_EQ(summary.events, sc::kErrorBusOff | sc::kErrorPassive);
  EXPECT_STREQ(sc::describeErrorEvents(summary.events), "bus-off");
  EXPECT_STREQ(sc::describeErrorEvents(sc::kErrorNone), "none");
}

TEST(CanErrorFrame, DataFramesAndShortErrorFramesAreHandledSafely) {
  ::can_frame data{};
  data.can_id = 0x12;
  data.can_dlc = 8;
  data.data[1] = CAN_ERR_CRTL_RX_OVERFLOW;  // would mean overflow in an error frame; not here
  EXPECT_EQ(sc::decodeErrorFrame(data).events, sc::kErrorNone);
  EXPECT_FALSE(sc::decodeErrorFrame(data).fatal);
  // The controller byte lies past a short frame's length: not read.
  ::can_frame short_frame = errorFrame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW);
  short_frame.can_dlc = 1;
  EXPECT_FALSE(sc::decodeErrorFrame(short_frame).fatal);
}

}  // namespace

#include "hal/socketcan/can_error_frame.hpp"

#include <linux/can/error.h>

namespace rmpwbc::hal::socketcan {

CanErrorSummary decodeErrorFrame(const ::can_frame& frame) {
  CanErrorSummary summary;
  if ((frame.can_id & CAN_ERR_FLAG) == 0) return summary;
  const canid_t classes = frame.can_id & CAN_ERR_MASK;
  // Data bytes are meaningful only within the frame's length (CAN_ERR_DLC = 8 from the kernel's drivers).
  const auto byte = [&frame](int index) -> std::uint8_t {
    return index < frame.can_dlc ? frame.data[index] : std::uint8_t{0};
  };
  std::uint32_t events = kErrorNone;
  if ((classes & CAN_ERR_BUSOFF) != 0) events |= kErrorBusOff;
  if ((classes & CAN_ERR_TX_TIMEOUT) != 0) events |= kErrorTxTimeout;
  if ((classes & CAN_ERR_ACK) != 0) events |= kErrorNoAck;
  if ((classes & CAN_ERR_LOSTARB) != 0) events |= kErrorLostArbitration;
  if ((classes & (CAN_ERR_PROT | CAN_ERR_BUSERROR)) != 0) events |= kErrorProtocol;
  if ((classes & CAN_ERR_TRX) != 0) events |= kErrorTransceiver;
  if ((classes & CAN_ERR_RESTARTED) != 0) events |= kErrorRestarted;
  if ((classes & CAN_ERR_CRTL) != 0) {
    const std::uint8_t controller = byte(1);
    if ((controller & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) != 0) events |= kErrorOverflow;
    if ((controller & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0) events |= kErrorWarning;
    if ((controller & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0) events |= kErrorPassive;
    if ((controller & CAN_ERR_CRTL_ACTIVE) != 0) events |= kErrorActiveAgain;
  }
  summary.events = events;
  summary.fatal = (events & (kErrorBusOff | kErrorOverflow | kErrorTxTimeout | kErrorNoAck)) != 0;
  return summary;
}

const char* describeErrorEvents(std::uint32_t events) {
  // Most serious first.
  if ((events & kErrorBusOff) != 0) return "bus-off";
  if ((events & kErrorOverflow) != 0) return "controller overflow (frames lost)";
  if ((events & kErrorNoAck) != 0) return "no acknowledge (nobody on the bus)";
  if ((events & kErrorTxTimeout) != 0) return "transmit timeout";
  if ((events & kErrorPassive) != 0) return "controller error-passive";
  if ((events & kErrorWarning) != 0) return "controller error warning";
  if ((events & kErrorProtocol) != 0) return "protocol violation";
  if ((events & kErrorTransceiver) != 0) return "transceiver problem";
  if ((events & kErrorLostArbitration) != 0) return "lost arbitration";
  if ((events & kErrorRestarted) != 0) return "controller restarted";
  if ((events & kErrorActiveAgain) != 0) return "controller error-active again";
  return "none";
}

}  // namespace rmpwbc::hal::socketcan

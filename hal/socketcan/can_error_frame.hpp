// What a SocketCAN error frame says, and whether the driver must treat it as a failed bus.
//
// The kernel's CAN drivers report controller and bus events as error frames (CAN_ERR_FLAG in the id, the class
// bits in the id, details in the data bytes; linux/can/error.h). Our transports expose one failure value,
// CanStatus::kBusError (the motor driver faults on it and the supervisor latches "bus error"); the classes split
// into two groups:
//   fatal: bus-off, controller receive/transmit overflow (frames were lost), transmit timeout, no acknowledge
//          (nobody on the bus answers) -> receive() returns kBusError;
//   advisory: error warning/passive levels, back to error-active, protocol violations and bus errors (single
//          frames retransmitted by the controller), lost arbitration, transceiver status, controller restarted
//          -> counted and logged, the receive goes on: the bus still carries frames.
// Pure functions; nothing allocates.
#pragma once

#include <cstdint>

#include <linux/can.h>

namespace rmpwbc::hal::socketcan {

// One bit per event class the operator may want counted (several may be set by one frame).
enum CanErrorEvent : std::uint32_t {
  kErrorNone = 0,
  kErrorBusOff = 1u << 0,
  kErrorOverflow = 1u << 1,          // controller receive or transmit buffer overflow
  kErrorTxTimeout = 1u << 2,
  kErrorNoAck = 1u << 3,
  kErrorWarning = 1u << 4,           // error counters reached the warning level (96)
  kErrorPassive = 1u << 5,           // error counters reached error-passive (128)
  kErrorActiveAgain = 1u << 6,       // back to error-active
  kErrorProtocol = 1u << 7,          // protocol violation or generic bus error (frame retransmitted)
  kErrorLostArbitration = 1u << 8,
  kErrorTransceiver = 1u << 9,
  kErrorRestarted = 1u << 10,        // the controller was restarted after bus-off
};

struct CanErrorSummary {
  std::uint32_t events = kErrorNone;  // CanErrorEvent bits
  bool fatal = false;                 // the transport reports kBusError for this frame
};

// Decodes an error frame (can_id has CAN_ERR_FLAG). A frame without the flag gives an empty summary.
CanErrorSummary decodeErrorFrame(const ::can_frame& frame);

// A short text for the most serious event in `events` ("bus-off", "controller overflow", ...; "none").
const char* describeErrorEvents(std::uint32_t events);

}  // namespace rmpwbc::hal::socketcan

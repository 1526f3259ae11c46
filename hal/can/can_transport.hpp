// The one interface the motor driver talks to: send a frame, receive a frame within a timeout.
// Implemented by the in-process bus (simulator) and by SocketCAN (robot). Both are allocation-free per frame and
// never throw; every outcome is a CanStatus.
#pragma once

#include <chrono>
#include <cstdint>

#include "hal/can/can_frame.hpp"

namespace rmpwbc::hal::can {

enum class CanStatus : std::uint8_t {
  kOk = 0,      // the frame was queued (send) or one frame was received (receive)
  kTimeout,     // nothing arrived within the timeout (receive) or the transmit queue stayed full (send)
  kBusError,    // the transport failed: interface down, controller error frame, queue overflow, closed socket
  kBadFrame,    // the frame is not a valid CAN 2.0A data frame (id > 0x7FF, dlc > 8, remote/extended frame)
};

const char* toString(CanStatus status);

class CanTransport {
 public:
  CanTransport() = default;
  CanTransport(const CanTransport&) = delete;
  CanTransport& operator=(const CanTransport&) = delete;
  virtual ~CanTransport() = default;

  virtual CanStatus send(const CanFrame& frame) = 0;
  // Waits at most `timeout` for one frame. A zero timeout polls.
  virtual CanStatus receive(CanFrame& frame, std::chrono::microseconds timeout) = 0;
};

}  // namespace rmpwbc::hal::can

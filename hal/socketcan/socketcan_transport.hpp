// CanTransport over a Linux raw CAN socket (PF_CAN, SOCK_RAW, CAN_RAW), for the robot.
//
// Lifecycle: open(interface) at start-up (may allocate; failures come back as an OpenResult with the errno and
// a sentence naming the interface and the failed step), then send()/receive() on the tick, then close() (also
// done by the destructor). The socket is non-blocking: send() never waits (a full transmit queue is reported as
// kTimeout so the driver can count it), receive() waits with ppoll() for at most the timeout (microsecond
// resolution). Controller error frames (bus-off, error-passive, lost arbitration, ...) are subscribed and turned
// into kBusError; extended-id and remote frames, which the MIT protocol never uses, are kBadFrame.
//
// send/receive do no allocation and throw nothing (one system call each, plus ppoll in receive).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include <linux/can.h>

#include "hal/can/can_transport.hpp"

namespace rmpwbc::hal::socketcan {

enum class OpenError : std::uint8_t {
  kNone = 0,
  kAlreadyOpen,
  kBadInterfaceName,    // empty or longer than IFNAMSIZ - 1
  kSocketFailed,        // socket(PF_CAN) failed: no CAN support in the kernel (modprobe can-raw) or no permission
  kNoSuchInterface,     // no network interface of that name (ip link add dev vcan0 type vcan; ip link set up ...)
  kSetOptionFailed,     // setsockopt (error filter) failed
  kBindFailed,          // bind to the interface failed (interface down?)
  kNonBlockingFailed,   // fcntl O_NONBLOCK failed
};
const char* toString(OpenError error);

struct OpenResult {
  OpenError error = OpenError::kNone;
  int system_errno = 0;     // errno of the failed call, 0 if none
  std::string message;      // a sentence for the operator; empty on success
  [[nodiscard]] bool ok() const { return error == OpenError::kNone; }
};

struct SocketCanOptions {
  bool subscribe_error_frames = true;  // report controller errors as kBusError
  bool receive_own_messages = false;   // our own transmissions are not echoed back to us
  int accept_only_id = -1;             // >= 0: a kernel filter passes only this standard id (e.g. 0, the
                                       // motors' reply id); -1: all data frames
};

class SocketCanTransport final : public can::CanTransport {
 public:
  SocketCanTransport() = default;
  ~SocketCanTransport() override;

  OpenResult open(const std::string& interface_name, const SocketCanOptions& options = {});
  void close();
  [[nodiscard]] bool isOpen() const { return fd_ >= 0; }
  [[nodiscard]] const std::string& interfaceName() const { return interface_name_; }

  can::CanStatus send(const can::CanFrame& frame) override;
  can::CanStatus receive(can::CanFrame& frame, std::chrono::microseconds timeout) override;

  // errno of the last failed send/receive system call (0 if none), for the log.
  [[nodiscard]] int lastErrno() const { return last_errno_; }
  [[nodiscard]] std::uint64_t errorFrames() const { return error_frames_; }

  // Conversions to and from the kernel's frame (pure; exposed for tests).
  static bool toKernelFrame(const can::CanFrame& frame, ::can_frame& kernel);
  static can::CanStatus fromKernelFrame(const ::can_frame& kernel, can::CanFrame& frame);

 private:
  int fd_ = -1;
  int last_errno_ = 0;
  std::uint64_t error_frames_ = 0;
  std::string interface_name_;
};

}  // namespace rmpwbc::hal::socketcan

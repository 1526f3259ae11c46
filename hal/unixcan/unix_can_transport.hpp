// A CAN bus between two processes without a kernel CAN stack: every datagram of a UNIX-domain SOCK_SEQPACKET
// socket is one Linux `struct can_frame` (16 bytes, the same bytes a CAN_RAW socket carries), so message
// boundaries and ordering are kept and the driver code above it is the robot's. One side listens (the simulator:
// its emulated motors are the device end), the other connects (pat-firmware, `can = unix:<path>`).
//
// send/receive behave as SocketCanTransport's: non-blocking send (a full socket buffer is kTimeout), receive waits
// with ppoll for at most the timeout; a peer that hung up or a socket error is kBusError; a datagram that is not a
// well-formed standard data frame is kBadFrame. One system call each (plus ppoll), no allocation.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "hal/can/can_transport.hpp"

namespace rmpwbc::hal::unixcan {

struct UnixCanResult {
  bool ok = false;
  int system_errno = 0;
  std::string message;  // a sentence for the operator naming the path and the failed step; empty on success
};

class UnixCanTransport final : public can::CanTransport {
 public:
  UnixCanTransport() = default;
  ~UnixCanTransport() override;

  // Client side: connects to a listening peer at `path`.
  UnixCanResult connect(const std::string& path);
  // Server side: creates the socket file at `path` (replacing a stale one) and listens; then accept() waits at
  // most `timeout` for the peer.
  UnixCanResult listen(const std::string& path);
  UnixCanResult accept(std::chrono::milliseconds timeout);
  void close();
  [[nodiscard]] bool isConnected() const { return fd_ >= 0; }
  [[nodiscard]] const std::string& path() const { return path_; }

  can::CanStatus send(const can::CanFrame& frame) override;
  can::CanStatus receive(can::CanFrame& frame, std::chrono::microseconds timeout) override;
  // Device side (the simulator's end of the bus): a controller error frame, as the kernel hands one to a CAN_RAW
  // socket that subscribed to error frames (CAN_ERR_FLAG | `error_classes` in the id, CAN_ERR_DLC data bytes,
  // linux/can/error.h), e.g. CAN_ERR_BUSOFF when the controller goes bus-off. The peer's receive() reports it as
  // kBusError, as SocketCanTransport does for a fatal error frame.
  can::CanStatus sendErrorFrame(std::uint32_t error_classes);

  [[nodiscard]] std::uint64_t framesSent() const { return sent_; }
  [[nodiscard]] std::uint64_t framesReceived() const { return received_; }
  [[nodiscard]] int lastErrno() const { return last_errno_; }

 private:
  int fd_ = -1;         // the connected socket
  int listen_fd_ = -1;  // server side only
  std::string path_;
  bool unlink_on_close_ = false;
  int last_errno_ = 0;
  std::uint64_t sent_ = 0;
  std::uint64_t received_ = 0;
};

}  // namespace rmpwbc::hal::unixcan

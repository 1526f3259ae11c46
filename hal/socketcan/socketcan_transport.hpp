// CanTransport over a Linux raw CAN socket (PF_CAN, SOCK_RAW, CAN_RAW), for the robot.
//
// Lifecycle: open(interface) at start-up (may allocate; failures come back as an OpenResult with the errno and
// a sentence naming the interface and the failed step), then send()/receive() on the tick, then close() (also
// done by the destructor). The socket is non-blocking: send() never waits (a full transmit queue is reported as
// kTimeout so the driver can count it), receive() waits with ppoll() for at most the timeout (microsecond
// resolution).
//
// As the robot uses it:
//  * Kernel receive filters: only the ids in `accept_ids` reach the socket (the motors' reply id 0 for the
//    firmware, the motor ids for the emulator), so other traffic never costs the tick a system call.
//  * Controller error frames are subscribed and classified (can_error_frame.hpp): fatal ones (bus-off, overflow,
//    no acknowledge, transmit timeout) return kBusError, advisory ones (warning, passive, protocol, ...) are
//    counted and the receive goes on. Extended-id and remote frames, never used by the MIT protocol, are
//    kBadFrame.
//  * Receive timestamps: the kernel's software receive time (SO_TIMESTAMPNS, CLOCK_REALTIME) of the last frame,
//    when the kernel gives one (lastReceiveTime()).
//  * Interface down (ip link set can0 down): the kernel reports ENETDOWN; from then on send() and receive()
//    return kBusError (checking the interface's flags, one ioctl per call) until the interface is up again, and
//    then work again on the same socket. The transport never hides the outage: the driver above sees bus errors
//    for as long as it lasts (and the supervisor latches the fault). If the interface was deleted and created
//    again, reopen() binds a new socket with the same options.
//
// send/receive do no allocation and throw nothing (system calls: ppoll and recvmsg in receive, write in send,
// plus the flags ioctl while the interface is down).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include <linux/can.h>
#include <net/if.h>

#include "hal/can/can_transport.hpp"

namespace rmpwbc::hal::socketcan {

enum class OpenError : std::uint8_t {
  kNone = 0,
  kAlreadyOpen,
  kBadInterfaceName,    // empty or longer than IFNAMSIZ - 1
  kSocketFailed,        // socket(PF_CAN) failed: no CAN support in the kernel (modprobe can-raw) or no permission
  kNoSuchInterface,     // no network interface of that name (ip link add dev vcan0 type vcan; ip link set up ...)
  kSetOptionFailed,     // setsockopt (error filter, receive filter, timestamps) failed, or a bad filter id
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
  bool subscribe_error_frames = true;  // controller errors are classified (fatal ones -> kBusError)
  bool receive_own_messages = false;   // our own transmissions are not echoed back to us
  bool receive_timestamps = true;      // ask the kernel for each frame's receive time (SO_TIMESTAMPNS)
  std::vector<std::uint16_t> accept_ids;  // non-empty: kernel filters pass only these standard ids (at most
                                          // kMaxFilters); empty: all data frames
  int accept_only_id = -1;             // >= 0: one more accepted id (kept for callers that filter one id)
};

// What the transport saw since open(), for the operator's status page and the log (never reset by the tick).
struct SocketCanStatistics {
  std::uint64_t frames_sent = 0;        // data frames the kernel accepted
  std::uint64_t frames_received = 0;    // data frames handed to the caller
  std::uint64_t error_frames = 0;       // controller error frames, fatal or advisory
  std::uint32_t error_events = 0;       // CanErrorEvent bits of every error frame seen (accumulated)
  std::uint32_t last_error_events = 0;  // CanErrorEvent bits of the newest error frame
  std::uint64_t link_down_events = 0;   // times the interface was found down (ENETDOWN)
  std::uint64_t dropped_frames = 0;     // frames the kernel dropped because our receive queue was full
};

// The receive time of the last frame, on CLOCK_REALTIME as the kernel stamped it. valid = false when the kernel
// gave no timestamp (or timestamps are off).
struct ReceiveTime {
  bool valid = false;
  std::int64_t ns = 0;
};

class SocketCanTransport final : public can::CanTransport {
 public:
  static constexpr std::size_t kMaxFilters = 32;

  SocketCanTransport() = default;
  ~SocketCanTransport() override;

  OpenResult open(const std::string& interface_name, const SocketCanOptions& options = {});
  // close() and open() again with the same interface name and options (start-up code: may allocate).
  OpenResult reopen();
  void close();
  [[nodiscard]] bool isOpen() const { return fd_ >= 0; }
  [[nodiscard]] const std::string& interfaceName() const { return interface_name_; }

  can::CanStatus send(const can::CanFrame& frame) override;
  can::CanStatus receive(can::CanFrame& frame, std::chrono::microseconds timeout) override;

  // Waits at most `timeout` until a frame (or an error) can be read, without taking it: kOk when readable,
  // kTimeout, or kBusError (closed, interface down). For programs that sleep until traffic arrives.
  can::CanStatus waitReadable(std::chrono::microseconds timeout);

  // errno of the last failed send/receive system call (0 if none), for the log.
  [[nodiscard]] int lastErrno() const { return last_errno_; }
  [[nodiscard]] std::uint64_t errorFrames() const { return statistics_.error_frames; }
  [[nodiscard]] const SocketCanStatistics& statistics() const { return statistics_; }
  [[nodiscard]] ReceiveTime lastReceiveTime() const { return last_receive_time_; }
  // True while the interface is known to be down (after ENETDOWN, until it is seen up again).
  [[nodiscard]] bool linkDown() const { return link_down_; }

  // Conversions to and from the kernel's frame (pure; exposed for tests).
  static bool toKernelFrame(const can::CanFrame& frame, ::can_frame& kernel);
  static can::CanStatus fromKernelFrame(const ::can_frame& kernel, can::CanFrame& frame);

 private:
  // While the link is down: true (and link_down_ cleared) once the interface is up again.
  bool linkCameBack();
  void noteFailure(int err);

  int fd_ = -1;
  int last_errno_ = 0;
  bool link_down_ = false;
  char ifreq_name_[IFNAMSIZ] = {};  // the interface name for the flags ioctl, copied at open (no allocation later)
  SocketCanStatistics statistics_;
  ReceiveTime last_receive_time_;
  std::string interface_name_;
  SocketCanOptions options_;
};

}  // namespace rmpwbc::hal::socketcan

#include "hal/socketcan/socketcan_transport.hpp"

#include "hal/socketcan/can_error_frame.hpp"

#include <array>
#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/ioctl.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

namespace rmpwbc::hal::socketcan {
namespace {

OpenResult failure(OpenError error, int err, const std::string& interface_name, const std::string& what) {
  OpenResult result;
  result.error = error;
  result.system_errno = err;
  result.message = "SocketCAN interface '" + interface_name + "': " + what;
  if (err != 0) {
    result.message += " (";
    result.message += std::strerror(err);
    result.message += ")";
  }
  return result;
}

// At most this many advisory error frames are skipped inside one receive() before it reports a timeout, so a
// storm of warnings cannot keep the tick in the transport.
constexpr int kMaxAdvisoryFramesPerReceive = 8;

bool isLinkDownErrno(int err) { return err == ENETDOWN || err == ENODEV || err == ENXIO; }

}  // namespace

const char* toString(OpenError error) {
  switch (error) {
    case OpenError::kNone: return "ok";
    case OpenError::kAlreadyOpen: return "transport already open";
    case OpenError::kBadInterfaceName: return "bad interface name";
    case OpenError::kSocketFailed: return "cannot create a CAN socket";
    case OpenError::kNoSuchInterface: return "no such CAN interface";
    case OpenError::kSetOptionFailed: return "cannot set socket option";
    case OpenError::kBindFailed: return "cannot bind to the interface";
    case OpenError::kNonBlockingFailed: return "cannot make the socket non-blocking";
  }
  return "unknown open error";
}

SocketCanTransport::~SocketCanTransport() { close(); }

OpenResult SocketCanTransport::open(const std::string& interface_name, const SocketCanOptions& options) {
  if (isOpen()) return failure(OpenError::kAlreadyOpen, 0, interface_name, "already open; close() it first");
  if (interface_name.empty() || interface_name.size() >= IFNAMSIZ) {
    return failure(OpenError::kBadInterfaceName, 0, interface_name,
                   "an interface name must have 1 to 15 characters (e.g. can0, vcan0)");
  }
  // The kernel filters, built on the stack: opening with filters allocates nothing (the firmware opens its bus
  // when the operator asks for CONNECT, and counts its control thread's allocations).
  std::array<can_filter, kMaxFilters + 1> filters{};
  std::size_t filter_count = 0;
  if (options.accept_ids.size() > kMaxFilters) {
    return failure(OpenError::kSetOptionFailed, 0, interface_name, "more than 32 receive filter ids");
  }
  for (const std::uint16_t id : options.accept_ids) {
    if (id > CAN_SFF_MASK) {
      return failure(OpenError::kSetOptionFailed, 0, interface_name,
                     "receive filter id " + std::to_string(id) + " is not an 11-bit id");
    }
    filters[filter_count++].can_id = id;
  }
  if (options.accept_only_id >= 0) {
    if (options.accept_only_id > static_cast<int>(CAN_SFF_MASK)) {
      return failure(OpenError::kSetOptionFailed, 0, interface_name, "accept_only_id is not an 11-bit id");
    }
    filters[filter_count++].can_id = static_cast<canid_t>(options.accept_only_id);
  }
  // Each filter passes one standard data frame id (the EFF and RTR bits are part of the comparison, so extended
  // and remote frames with the same low bits are refused by the kernel).
  for (std::size_t i = 0; i < filter_count; ++i) filters[i].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) {
    return failure(OpenError::kSocketFailed, errno, interface_name,
                   "socket(PF_CAN, SOCK_RAW, CAN_RAW) failed; is the can-raw kernel module available?");
  }
  const auto fail = [fd, &interface_name](OpenError error, int err, const char* what) {
    ::close(fd);
    return failure(error, err, interface_name, what);
  };
  const unsigned int index = ::if_nametoindex(interface_name.c_str());
  if (index == 0) {
    return fail(OpenError::kNoSuchInterface, errno,
                "no such network interface (for a virtual bus: ip link add dev vcan0 type vcan && "
                "ip link set up vcan0)");
  }
  if (options.subscribe_error_frames) {
    const can_err_mask_t mask = CAN_ERR_MASK;
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof(mask)) != 0) {
      return fail(OpenError::kSetOptionFailed, errno, "setsockopt(CAN_RAW_ERR_FILTER) failed");
    }
  }
  if (filter_count > 0) {
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                     static_cast<socklen_t>(filter_count * sizeof(can_filter))) != 0) {
      return fail(OpenError::kSetOptionFailed, errno, "setsockopt(CAN_RAW_FILTER) failed");
    }
  }
  const int own = options.receive_own_messages ? 1 : 0;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof(own)) != 0) {
    return fail(OpenError::kSetOptionFailed, errno, "setsockopt(CAN_RAW_RECV_OWN_MSGS) failed");
  }
  if (options.receive_timestamps) {
    const int on = 1;
    if (::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on)) != 0) {
      return fail(OpenError::kSetOptionFailed, errno, "setsockopt(SO_TIMESTAMPNS) failed");
    }
  }
  // Count frames the kernel drops when our receive queue is full (delivered with each frame, SO_RXQ_OVFL).
  const int on = 1;
  if (::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof(on)) != 0) {
    return fail(OpenError::kSetOptionFailed, errno, "setsockopt(SO_RXQ_OVFL) failed");
  }
  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = static_cast<int>(index);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    return fail(OpenError::kBindFailed, errno, "bind() failed; is the interface up?");
  }
  const int flags = ::fcntl(fd, F_GETFL, 0);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags | O_NONBLOCK) != 0) {
    return fail(OpenError::kNonBlockingFailed, errno, "fcntl(O_NONBLOCK) failed");
  }
  fd_ = fd;
  interface_name_ = interface_name;
  options_ = options;
  std::memset(ifreq_name_, 0, sizeof(ifreq_name_));
  std::memcpy(ifreq_name_, interface_name.c_str(), interface_name.size());
  last_errno_ = 0;
  link_down_ = false;
  statistics_ = {};
  last_receive_time_ = {};
  return {};
}

OpenResult SocketCanTransport::reopen() {
  const std::string name = interface_name_;
  const SocketCanOptions options = options_;
  close();
  if (name.empty()) return failure(OpenError::kBadInterfaceName, 0, name, "reopen() before any open()");
  return open(name, options);
}

void SocketCanTransport::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool SocketCanTransport::toKernelFrame(const can::CanFrame& frame, ::can_frame& kernel) {
  if (!can::isWellFormed(frame)) return false;
  std::memset(&kernel, 0, sizeof(kernel));
  kernel.can_id = frame.id;  // standard data frame: no EFF/RTR/ERR flags
  kernel.can_dlc = frame.dlc;
  std::memcpy(kernel.data, frame.data.data(), frame.dlc);
  return true;
}

can::CanStatus SocketCanTransport::fromKernelFrame(const ::can_frame& kernel, can::CanFrame& frame) {
  if ((kernel.can_id & CAN_ERR_FLAG) != 0) return can::CanStatus::kBusError;
  if ((kernel.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG)) != 0) return can::CanStatus::kBadFrame;
  if (kernel.can_dlc > can::kMaxDataLength) return can::CanStatus::kBadFrame;
  frame.id = static_cast<std::uint16_t>(kernel.can_id & CAN_SFF_MASK);
  frame.dlc = kernel.can_dlc;
  frame.data.fill(0);
  std::memcpy(frame.data.data(), kernel.data, kernel.can_dlc);
  return can::CanStatus::kOk;
}

void SocketCanTransport::noteFailure(int err) {
  last_errno_ = err;
  if (isLinkDownErrno(err) && !link_down_) {
    link_down_ = true;
    ++statistics_.link_down_events;
  }
}

bool SocketCanTransport::linkCameBack() {
  ifreq request{};
  std::memcpy(request.ifr_name, ifreq_name_, sizeof(ifreq_name_));
  if (::ioctl(fd_, SIOCGIFFLAGS, &request) != 0) {
    last_errno_ = errno;  // ENODEV: the interface was deleted; only reopen() can help
    return false;
  }
  const bool up = (request.ifr_flags & IFF_UP) != 0 && (request.ifr_flags & IFF_RUNNING) != 0;
  if (up) link_down_ = false;
  return up;
}

can::CanStatus SocketCanTransport::send(const can::CanFrame& frame) {
  if (!isOpen()) return can::CanStatus::kBusError;
  ::can_frame kernel;
  if (!toKernelFrame(frame, kernel)) return can::CanStatus::kBadFrame;
  if (link_down_ && !linkCameBack()) return can::CanStatus::kBusError;
  const ssize_t written = ::write(fd_, &kernel, sizeof(kernel));
  if (written == static_cast<ssize_t>(sizeof(kernel))) {
    ++statistics_.frames_sent;
    return can::CanStatus::kOk;
  }
  const int err = written < 0 ? errno : EIO;
  // A full transmit queue is transient (the bus is busy or nobody acknowledges); anything else is a failure.
  if (err == EAGAIN || err == EWOULDBLOCK || err == ENOBUFS) {
    last_errno_ = err;
    return can::CanStatus::kTimeout;
  }
  noteFailure(err);
  return can::CanStatus::kBusError;
}

can::CanStatus SocketCanTransport::waitReadable(std::chrono::microseconds timeout) {
  if (!isOpen()) return can::CanStatus::kBusError;
  if (link_down_ && !linkCameBack()) return can::CanStatus::kBusError;
  const auto us = timeout.count() < 0 ? 0 : timeout.count();
  timespec wait{};
  wait.tv_sec = static_cast<time_t>(us / 1'000'000);
  wait.tv_nsec = static_cast<long>((us % 1'000'000) * 1000);
  pollfd descriptor{fd_, POLLIN, 0};
  const int ready = ::ppoll(&descriptor, 1, &wait, nullptr);
  if (ready == 0) return can::CanStatus::kTimeout;
  if (ready < 0) {
    last_errno_ = errno;
    return last_errno_ == EINTR ? can::CanStatus::kTimeout : can::CanStatus::kBusError;
  }
  if ((descriptor.revents & POLLNVAL) != 0) {
    last_errno_ = EBADF;
    return can::CanStatus::kBusError;
  }
  return can::CanStatus::kOk;  // readable, or POLLERR: the next recvmsg() collects the pending error
}

can::CanStatus SocketCanTransport::receive(can::CanFrame& frame, std::chrono::microseconds timeout) {
  std::chrono::microseconds wait = timeout;
  for (int advisory = 0; advisory <= kMaxAdvisoryFramesPerReceive; ++advisory) {
    const can::CanStatus readable = waitReadable(wait);
    if (readable != can::CanStatus::kOk) return readable;
    wait = std::chrono::microseconds{0};  // after an advisory error frame, take only what is already queued

    ::can_frame kernel;
    iovec vector{&kernel, sizeof(kernel)};
    // Room for the receive timestamp and the drop counter; aligned as the kernel writes cmsghdr into it.
    alignas(cmsghdr) unsigned char control[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))];
    msghdr message{};
    message.msg_iov = &vector;
    message.msg_iovlen = 1;
    message.msg_control = control;
    message.msg_controllen = sizeof(control);
    const ssize_t got = ::recvmsg(fd_, &message, MSG_DONTWAIT);
    if (got < 0) {
      const int err = errno;
      if (err == EAGAIN || err == EWOULDBLOCK || err == EINTR) {
        last_errno_ = err;
        return can::CanStatus::kTimeout;
      }
      noteFailure(err);  // ENETDOWN when the interface went down: reported once by the kernel, remembered here
      return can::CanStatus::kBusError;
    }
    if (got != static_cast<ssize_t>(sizeof(kernel))) return can::CanStatus::kBadFrame;  // CAN FD frame or short

    last_receive_time_ = {};
    for (cmsghdr* item = CMSG_FIRSTHDR(&message); item != nullptr; item = CMSG_NXTHDR(&message, item)) {
      if (item->cmsg_level != SOL_SOCKET) continue;
      if (item->cmsg_type == SO_TIMESTAMPNS) {
        timespec stamp;
        std::memcpy(&stamp, CMSG_DATA(item), sizeof(stamp));
        last_receive_time_.valid = true;
        last_receive_time_.ns = static_cast<std::int64_t>(stamp.tv_sec) * 1'000'000'000 + stamp.tv_nsec;
      } else if (item->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t dropped;
        std::memcpy(&dropped, CMSG_DATA(item), sizeof(dropped));
        statistics_.dropped_frames = dropped;  // the kernel's running total for this socket
      }
    }

    if ((kernel.can_id & CAN_ERR_FLAG) != 0) {
      const CanErrorSummary summary = decodeErrorFrame(kernel);
      ++statistics_.error_frames;
      statistics_.error_events |= summary.events;
      statistics_.last_error_events = summary.events;
      if (summary.fatal) return can::CanStatus::kBusError;
      continue;  // advisory: the bus still works; look for the data frame the caller waits for
    }
    const can::CanStatus status = fromKernelFrame(kernel, frame);
    if (status == can::CanStatus::kOk) ++statistics_.frames_received;
    return status;
  }
  return can::CanStatus::kTimeout;
}

}  // namespace rmpwbc::hal::socketcan

#include "hal/socketcan/socketcan_transport.hpp"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

namespace rmpwbc::hal::socketcan {
namespace {

OpenResult failure(OpenError error, int err, const std::string& interface_name, const char* what) {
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
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) {
    return failure(OpenError::kSocketFailed, errno, interface_name,
                   "socket(PF_CAN, SOCK_RAW, CAN_RAW) failed; is the can-raw kernel module available?");
  }
  const unsigned int index = ::if_nametoindex(interface_name.c_str());
  if (index == 0) {
    const int err = errno;
    ::close(fd);
    return failure(OpenError::kNoSuchInterface, err, interface_name,
                   "no such network interface (for a virtual bus: ip link add dev vcan0 type vcan && "
                   "ip link set up vcan0)");
  }
  if (options.subscribe_error_frames) {
    const can_err_mask_t mask = CAN_ERR_MASK;
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof(mask)) != 0) {
      const int err = errno;
      ::close(fd);
      return failure(OpenError::kSetOptionFailed, err, interface_name, "setsockopt(CAN_RAW_ERR_FILTER) failed");
    }
  }
  if (options.accept_only_id >= 0) {
    if (options.accept_only_id > static_cast<int>(CAN_SFF_MASK)) {
      ::close(fd);
      return failure(OpenError::kSetOptionFailed, 0, interface_name, "accept_only_id is not an 11-bit id");
    }
    can_filter filter{};
    filter.can_id = static_cast<canid_t>(options.accept_only_id);
    filter.can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, &filter, sizeof(filter)) != 0) {
      const int err = errno;
      ::close(fd);
      return failure(OpenError::kSetOptionFailed, err, interface_name, "setsockopt(CAN_RAW_FILTER) failed");
    }
  }
  const int own = options.receive_own_messages ? 1 : 0;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof(own)) != 0) {
    const int err = errno;
    ::close(fd);
    return failure(OpenError::kSetOptionFailed, err, interface_name, "setsockopt(CAN_RAW_RECV_OWN_MSGS) failed");
  }
  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = static_cast<int>(index);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    const int err = errno;
    ::close(fd);
    return failure(OpenError::kBindFailed, err, interface_name, "bind() failed; is the interface up?");
  }
  const int flags = ::fcntl(fd, F_GETFL, 0);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags | O_NONBLOCK) != 0) {
    const int err = errno;
    ::close(fd);
    return failure(OpenError::kNonBlockingFailed, err, interface_name, "fcntl(O_NONBLOCK) failed");
  }
  fd_ = fd;
  interface_name_ = interface_name;
  last_errno_ = 0;
  error_frames_ = 0;
  return {};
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

can::CanStatus SocketCanTransport::send(const can::CanFrame& frame) {
  if (!isOpen()) return can::CanStatus::kBusError;
  ::can_frame kernel;
  if (!toKernelFrame(frame, kernel)) return can::CanStatus::kBadFrame;
  const ssize_t written = ::write(fd_, &kernel, sizeof(kernel));
  if (written == static_cast<ssize_t>(sizeof(kernel))) return can::CanStatus::kOk;
  last_errno_ = written < 0 ? errno : EIO;
  // A full transmit queue is transient (the bus is busy or nobody acknowledges); anything else is a failure.
  if (last_errno_ == EAGAIN || last_errno_ == EWOULDBLOCK || last_errno_ == ENOBUFS) {
    return can::CanStatus::kTimeout;
  }
  return can::CanStatus::kBusError;
}

can::CanStatus SocketCanTransport::receive(can::CanFrame& frame, std::chrono::microseconds timeout) {
  if (!isOpen()) return can::CanStatus::kBusError;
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
  if ((descriptor.revents & (POLLERR | POLLHUP | POLLNVAL)) != 0) {
    last_errno_ = EIO;
    return can::CanStatus::kBusError;
  }
  ::can_frame kernel;
  const ssize_t got = ::read(fd_, &kernel, sizeof(kernel));
  if (got < 0) {
    last_errno_ = errno;
    return (last_errno_ == EAGAIN || last_errno_ == EWOULDBLOCK) ? can::CanStatus::kTimeout
                                                                 : can::CanStatus::kBusError;
  }
  if (got != static_cast<ssize_t>(sizeof(kernel))) return can::CanStatus::kBadFrame;  // CAN FD frame or short
  const can::CanStatus status = fromKernelFrame(kernel, frame);
  if (status == can::CanStatus::kBusError) ++error_frames_;
  return status;
}

}  // namespace rmpwbc::hal::socketcan

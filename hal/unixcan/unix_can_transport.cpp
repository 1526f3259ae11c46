#include "hal/unixcan/unix_can_transport.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <linux/can/error.h>

#include "hal/socketcan/socketcan_transport.hpp"

namespace rmpwbc::hal::unixcan {
namespace {

UnixCanResult failure(int err, const std::string& path, const char* step) {
  UnixCanResult r;
  r.system_errno = err;
  r.message = "CAN socket " + path + ": " + step + ": " + std::strerror(err);
  return r;
}

bool makeAddress(const std::string& path, sockaddr_un& address) {
  std::memset(&address, 0, sizeof(address));
  address.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof(address.sun_path)) return false;
  std::memcpy(address.sun_path, path.c_str(), path.size());
  return true;
}

bool setNonBlocking(int fd) {
  const int flags = ::fcntl(fd, F_GETFL, 0);
  return flags >= 0 && ::fcntl(fd, F_SETFL, flags | O_NONBLOCK) == 0;
}

timespec toTimespec(std::int64_t us) {
  if (us < 0) us = 0;
  timespec t{};
  t.tv_sec = static_cast<time_t>(us / 1'000'000);
  t.tv_nsec = static_cast<long>((us % 1'000'000) * 1000);
  return t;
}

}  // namespace

UnixCanTransport::~UnixCanTransport() { close(); }

UnixCanResult UnixCanTransport::connect(const std::string& path) {
  close();
  sockaddr_un address;
  if (!makeAddress(path, address)) return failure(ENAMETOOLONG, path, "path is empty or too long");
  const int fd = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
  if (fd < 0) return failure(errno, path, "socket() failed");
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    const int err = errno;
    ::close(fd);
    return failure(err, path, "connect() failed; is the peer (pat-sim hil) listening there?");
  }
  if (!setNonBlocking(fd)) {
    const int err = errno;
    ::close(fd);
    return failure(err, path, "fcntl(O_NONBLOCK) failed");
  }
  fd_ = fd;  // the path is not kept: connect() runs in the robot's CONNECT state and must not allocate
  UnixCanResult ok;
  ok.ok = true;
  return ok;
}

UnixCanResult UnixCanTransport::listen(const std::string& path) {
  close();
  sockaddr_un address;
  if (!makeAddress(path, address)) return failure(ENAMETOOLONG, path, "path is empty or too long");
  // A socket file left by an earlier run would make bind() fail; anything else at that path is not ours.
  struct stat info {};
  if (::lstat(path.c_str(), &info) == 0) {
    if (!S_ISSOCK(info.st_mode)) return failure(EEXIST, path, "exists and is not a socket");
    ::unlink(path.c_str());
  }
  const int fd = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
  if (fd < 0) return failure(errno, path, "socket() failed");
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    const int err = errno;
    ::close(fd);
    return failure(err, path, "bind() failed");
  }
  if (::listen(fd, 1) != 0) {
    const int err = errno;
    ::close(fd);
    ::unlink(path.c_str());
    return failure(err, path, "listen() failed");
  }
  listen_fd_ = fd;
  path_ = path;
  unlink_on_close_ = true;
  UnixCanResult ok;
  ok.ok = true;
  return ok;
}

UnixCanResult UnixCanTransport::accept(std::chrono::milliseconds timeout) {
  if (listen_fd_ < 0) return failure(EBADF, path_, "accept() before listen()");
  pollfd descriptor{listen_fd_, POLLIN, 0};
  const timespec wait = toTimespec(static_cast<std::int64_t>(timeout.count()) * 1000);
  const int ready = ::ppoll(&descriptor, 1, &wait, nullptr);
  if (ready == 0) return failure(ETIMEDOUT, path_, "no peer connected in time");
  if (ready < 0) return failure(errno, path_, "ppoll() failed");
  const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
  if (fd < 0) return failure(errno, path_, "accept() failed");
  if (fd_ >= 0) ::close(fd_);
  fd_ = fd;
  UnixCanResult ok;
  ok.ok = true;
  return ok;
}

void UnixCanTransport::close() {
  if (fd_ >= 0) ::close(fd_);
  if (listen_fd_ >= 0) ::close(listen_fd_);
  if (unlink_on_close_ && !path_.empty()) ::unlink(path_.c_str());
  fd_ = -1;
  listen_fd_ = -1;
  unlink_on_close_ = false;
}

can::CanStatus UnixCanTransport::send(const can::CanFrame& frame) {
  if (fd_ < 0) return can::CanStatus::kBusError;
  ::can_frame kernel;
  if (!socketcan::SocketCanTransport::toKernelFrame(frame, kernel)) return can::CanStatus::kBadFrame;
  const ssize_t written = ::send(fd_, &kernel, sizeof(kernel), MSG_NOSIGNAL);
  if (written == static_cast<ssize_t>(sizeof(kernel))) {
    ++sent_;
    return can::CanStatus::kOk;
  }
  last_errno_ = written < 0 ? errno : EIO;
  if (last_errno_ == EAGAIN || last_errno_ == EWOULDBLOCK || last_errno_ == ENOBUFS) return can::CanStatus::kTimeout;
  return can::CanStatus::kBusError;  // EPIPE, ECONNRESET: the peer is gone
}

can::CanStatus UnixCanTransport::sendErrorFrame(std::uint32_t error_classes) {
  if (fd_ < 0) return can::CanStatus::kBusError;
  ::can_frame kernel;
  std::memset(&kernel, 0, sizeof(kernel));
  kernel.can_id = CAN_ERR_FLAG | (error_classes & CAN_ERR_MASK);
  kernel.can_dlc = CAN_ERR_DLC;
  const ssize_t written = ::send(fd_, &kernel, sizeof(kernel), MSG_NOSIGNAL);
  if (written == static_cast<ssize_t>(sizeof(kernel))) return can::CanStatus::kOk;
  last_errno_ = written < 0 ? errno : EIO;
  return can::CanStatus::kBusError;
}

can::CanStatus UnixCanTransport::receive(can::CanFrame& frame, std::chrono::microseconds timeout) {
  if (fd_ < 0) return can::CanStatus::kBusError;
  ::can_frame kernel;
  // Try first without a system call for the wait: most replies are already queued.
  ssize_t got = ::recv(fd_, &kernel, sizeof(kernel), MSG_DONTWAIT | MSG_TRUNC);
  if (got < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
    if (timeout.count() <= 0) return can::CanStatus::kTimeout;
    pollfd descriptor{fd_, POLLIN, 0};
    const timespec wait = toTimespec(static_cast<std::int64_t>(timeout.count()));
    const int ready = ::ppoll(&descriptor, 1, &wait, nullptr);
    if (ready == 0) return can::CanStatus::kTimeout;
    if (ready < 0) {
      last_errno_ = errno;
      return last_errno_ == EINTR ? can::CanStatus::kTimeout : can::CanStatus::kBusError;
    }
    got = ::recv(fd_, &kernel, sizeof(kernel), MSG_DONTWAIT | MSG_TRUNC);
  }
  if (got == 0) {
    last_errno_ = ECONNRESET;  // orderly shutdown by the peer
    return can::CanStatus::kBusError;
  }
  if (got < 0) {
    last_errno_ = errno;
    return (last_errno_ == EAGAIN || last_errno_ == EWOULDBLOCK) ? can::CanStatus::kTimeout
                                                                 : can::CanStatus::kBusError;
  }
  if (got != static_cast<ssize_t>(sizeof(kernel))) return can::CanStatus::kBadFrame;  // MSG_TRUNC: true length
  const can::CanStatus status = socketcan::SocketCanTransport::fromKernelFrame(kernel, frame);
  if (status == can::CanStatus::kOk) ++received_;
  return status;
}

}  // namespace rmpwbc::hal::unixcan

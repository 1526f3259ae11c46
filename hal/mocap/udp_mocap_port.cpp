#include "hal/mocap/udp_mocap_port.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "hal/rt/wait_readable.hpp"

namespace rmpwbc::hal::mocap {
namespace {
// A mocap system sends at most a few samples per control tick; more than this in one tick is a flood, and the
// rest waits for the next tick rather than holding this one.
constexpr int kMaxDatagramsPerPoll = 16;
}  // namespace

const char* toString(MocapPollStatus status) {
  switch (status) {
    case MocapPollStatus::kNewSample: return "new sample";
    case MocapPollStatus::kNothing: return "no packet";
    case MocapPollStatus::kInvalid: return "invalid packets only";
    case MocapPollStatus::kSocketError: return "socket error";
  }
  return "unknown";
}

UdpMocapPort::~UdpMocapPort() { close(); }

std::string UdpMocapPort::open(const std::string& address, int port, const MocapReceiverSettings& settings) {
  close();
  const std::string where = "motion capture " + address + ":" + std::to_string(port);
  if (port < 0 || port > 65535) return where + ": port out of range [0, 65535]";
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::inet_pton(AF_INET, address.c_str(), &a.sin_addr) != 1) return where + ": not an IPv4 address";
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) return where + ": socket() failed: " + std::strerror(errno);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof(a)) != 0) {
    const int err = errno;
    ::close(fd);
    return where + ": bind() failed: " + std::strerror(err);
  }
  sockaddr_in bound{};
  socklen_t len = sizeof(bound);
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &len);
  bound_port_ = ntohs(bound.sin_port);
  fd_ = fd;
  receiver_ = MocapReceiver(settings);
  have_sample_ = false;
  return {};
}

void UdpMocapPort::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool UdpMocapPort::waitReadable(std::int64_t timeout_us) const { return rt::waitReadable(fd_, timeout_us); }

MocapPollStatus UdpMocapPort::poll(std::int64_t now_ns, io::MocapSample& sample) {
  if (fd_ < 0) return MocapPollStatus::kSocketError;
  bool got_valid = false;
  bool got_invalid = false;
  for (int n = 0; n < kMaxDatagramsPerPoll; ++n) {
    const ssize_t size = ::recv(fd_, buffer_.data(), buffer_.size(), MSG_DONTWAIT | MSG_TRUNC);
    if (size < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) break;
      return MocapPollStatus::kSocketError;
    }
    // MSG_TRUNC returns the datagram's true size, so an oversized datagram is rejected as the wrong size.
    const auto length = static_cast<std::size_t>(size);
    io::MocapSample parsed;
    if (length <= buffer_.size() &&
        receiver_.receive(buffer_.data(), length, now_ns, parsed) == MocapParseError::kNone) {
      sample = parsed;
      got_valid = true;
    } else if (length > buffer_.size()) {
      receiver_.receive(buffer_.data(), length, now_ns, parsed);  // counted as a wrong-size rejection
      got_invalid = true;
    } else {
      got_invalid = true;
    }
  }
  if (got_valid) {
    have_sample_ = true;
    last_sample_ns_ = now_ns;
    return MocapPollStatus::kNewSample;
  }
  return got_invalid ? MocapPollStatus::kInvalid : MocapPollStatus::kNothing;
}

}  // namespace rmpwbc::hal::mocap

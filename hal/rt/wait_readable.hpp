// Waits at most `timeout_us` for a file descriptor to become readable (one ppoll). Shared by the ports that a
// lockstep simulation feeds (IMU pseudo-terminal, mocap socket). False on a timeout, an error or a closed fd.
#pragma once

#include <poll.h>

#include <cstdint>
#include <ctime>

namespace rmpwbc::hal::rt {

inline bool waitReadable(int fd, std::int64_t timeout_us) {
  if (fd < 0) return false;
  if (timeout_us < 0) timeout_us = 0;
  pollfd p{fd, POLLIN, 0};
  timespec wait{};
  wait.tv_sec = static_cast<time_t>(timeout_us / 1'000'000);
  wait.tv_nsec = static_cast<long>((timeout_us % 1'000'000) * 1000);
  return ::ppoll(&p, 1, &wait, nullptr) > 0;
}

}  // namespace rmpwbc::hal::rt

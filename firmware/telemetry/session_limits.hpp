// What one client may cost the server and how long it may take: the bounds of its queue, of a request, of the
// HTTP headers, the handshake, a stalled write, an idle connection, and the kernel's send buffer.
#pragma once

#include <chrono>
#include <cstddef>

#include "firmware/telemetry/send_queue.hpp"

namespace rmpwbc::telemetry {

struct SessionLimits {
  SendQueueLimits queue{};
  std::size_t max_message_bytes = 64u << 10;          // a client's request (subscribe lists are far smaller)
  std::size_t max_http_header_bytes = 8u << 10;
  std::chrono::milliseconds handshake_timeout{5000};  // HTTP request + WebSocket handshake, and the close
  std::chrono::milliseconds stall_timeout{5000};      // a write that does not finish for this long: not reading
  std::chrono::milliseconds idle_timeout{30000};      // nothing received (pings answered count) for this long
  int socket_send_buffer = 256 << 10;                 // SO_SNDBUF: bounds what the kernel holds per client too
};

}  // namespace rmpwbc::telemetry

#include "firmware/telemetry/telemetry_status.hpp"

#include <cstdio>

namespace rmpwbc::telemetry {

std::string formatStatus(const TelemetryStatus& s) {
  std::string out;
  char line[512];
  if (!s.listening) {
    out += "live: not listening\n";
  } else {
    std::snprintf(line, sizeof line,
                  "live: listening ws://%s:%d (clients %zu of %d; connections %llu, refused %llu, disconnected %llu; "
                  "published %llu, dropped %llu; records not handed over %llu)\n",
                  s.address.c_str(), s.port, s.clients.size(), s.max_clients,
                  static_cast<unsigned long long>(s.connections), static_cast<unsigned long long>(s.refused),
                  static_cast<unsigned long long>(s.disconnected), static_cast<unsigned long long>(s.published),
                  static_cast<unsigned long long>(s.dropped), static_cast<unsigned long long>(s.source_dropped));
    out += line;
  }
  for (const ClientStatus& c : s.clients) {
    std::snprintf(line, sizeof line,
                  "live_client %u: %s %s subscriptions %zu sent %llu dropped %llu queued %zu (%.1f KiB)\n", c.id,
                  c.peer.c_str(), c.subprotocol.c_str(), c.subscriptions, static_cast<unsigned long long>(c.sent),
                  static_cast<unsigned long long>(c.dropped), c.queued_messages,
                  static_cast<double>(c.queued_bytes) / 1024.0);
    out += line;
  }
  for (const ClosedClient& c : s.recent) {
    out += "live_closed " + std::to_string(c.id) + ": " + c.peer + ": " + c.reason + " (sent " +
           std::to_string(c.sent) + ", dropped " + std::to_string(c.dropped) + ")\n";
  }
  return out;
}

}  // namespace rmpwbc::telemetry

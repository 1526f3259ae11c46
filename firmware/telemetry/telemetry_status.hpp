// A snapshot of the telemetry server for the operator (pat-ctl status) and the tests: where it listens, the
// clients connected now (each with its messages sent, dropped and queued), the last clients that left and why, and
// totals. Copied out under the server's mutex, so any thread may ask.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace rmpwbc::telemetry {

struct ClientStatus {
  std::uint32_t id = 0;
  std::string peer;         // address:port
  std::string subprotocol;  // foxglove.websocket.v1 or foxglove.sdk.v1
  std::size_t subscriptions = 0;
  std::uint64_t sent = 0;     // messages written to the socket
  std::uint64_t dropped = 0;  // messages lost because the client's queue was full
  std::size_t queued_messages = 0, queued_bytes = 0;
};

struct ClosedClient {
  std::uint32_t id = 0;
  std::string peer;
  std::string reason;  // why it left: closed by the client, refused, not reading, protocol error, ...
  std::uint64_t sent = 0, dropped = 0;
};

struct TelemetryStatus {
  bool listening = false;
  std::string address;
  int port = 0;
  int max_clients = 0;
  std::uint64_t connections = 0;   // TCP connections accepted
  std::uint64_t refused = 0;       // closed before or at the handshake (too many, not WebSocket, no subprotocol)
  std::uint64_t disconnected = 0;  // admitted clients that left, for whatever reason
  std::uint64_t dropped = 0;       // messages dropped for every client, those that left included
  std::uint64_t published = 0;     // messages the source published (before the per-client fan-out)
  std::uint64_t source_dropped = 0;  // records the producer could not hand to the server's thread
  std::vector<ClientStatus> clients;
  std::vector<ClosedClient> recent;  // the last kRecentClosed that left or were refused, oldest first
  static constexpr std::size_t kRecentClosed = 8;
};

// `key: value` lines in pat-ctl status's style:
//   live: listening ws://127.0.0.1:8765 (clients 1 of 4; connections 5, refused 2, disconnected 2; published N,
//         dropped D; records not handed over R)
//   live_client 3: 127.0.0.1:40122 foxglove.websocket.v1 subscriptions 7 sent 1200 dropped 0 queued 2 (3.1 KiB)
//   live_closed 2: 127.0.0.1:40110: not reading: ... (sent 40, dropped 700)
std::string formatStatus(const TelemetryStatus& status);

}  // namespace rmpwbc::telemetry

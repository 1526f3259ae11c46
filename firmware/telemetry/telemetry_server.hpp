// The Foxglove WebSocket server: listens on an IPv4 address and port, runs one thread with its own io_context
// (Boost.Asio), and on it the acceptor, every client session (client_session.hpp) and, every poll period, the
// source (telemetry_source.hpp), which publishes what the clients subscribe to at each channel's rate. The thread
// that produces the records never waits for it (it only pushes into the source's ring), and nothing here blocks:
// a full client queue drops (counted per client), a client that stops reading is disconnected, at most
// max_clients are admitted (one more is told why and closed with 1013), at most max_pending_handshakes more may
// be in their handshake at once (a flood of half-open connections is closed at accept).
//
// Memory: per admitted client its queue (SessionLimits::queue, 1 MiB of messages at most), one request of at most
// max_message_bytes, Beast's stream state; per pending connection 8 KiB of HTTP headers; the status keeps the
// last TelemetryStatus::kRecentClosed reasons. Nothing grows with the run's length.
//
// stop() (any thread but the server's): closes every client with 1001 "server shutting down", gives the close
// frames up to a second, ends the thread. pat-firmware calls it on SIGTERM/SIGINT through its non-real-time
// service; pat-sim at the end of a run.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include "firmware/telemetry/listen_address.hpp"
#include "firmware/telemetry/session_limits.hpp"
#include "firmware/telemetry/telemetry_source.hpp"
#include "firmware/telemetry/telemetry_status.hpp"

namespace rmpwbc::telemetry {

struct TelemetryServerSettings {
  std::string address = kDefaultLiveAddress;
  int port = kDefaultLivePort;  // 0: any free port (port() says which)
  int max_clients = 4;
  std::string name = "rmpwbc";  // serverInfo's name and the HTTP Server header
  std::chrono::milliseconds poll_period{10};
  SessionLimits limits{};
  int max_pending_handshakes = 8;
  // Run first on the server's thread (pat-firmware: leave the real-time scheduling the thread inherited).
  std::function<void()> on_thread_start;
  // One line per event (a client admitted, refused or gone, with its reason), from the server's thread.
  std::function<void(const std::string&)> on_event;
};

// The largest max_clients a configuration may ask for: each client costs up to about 1.2 MiB.
inline constexpr int kMaxLiveClients = 32;

class TelemetryServer {
 public:
  // The source must outlive the server.
  TelemetryServer(TelemetryServerSettings settings, TelemetrySource& source);
  ~TelemetryServer();
  TelemetryServer(const TelemetryServer&) = delete;
  TelemetryServer& operator=(const TelemetryServer&) = delete;

  // Binds and listens (errors come back as a sentence naming the address: "live: cannot listen on
  // 127.0.0.1:8765: Address already in use"), then starts the thread. Once.
  std::string start();
  void stop();
  // The port listened on (the kernel's choice when settings.port was 0); 0 before start().
  [[nodiscard]] int port() const;
  [[nodiscard]] TelemetryStatus status() const;

 private:
  class Impl;  // Asio and Beast stay out of this header (and out of every file that includes it)
  std::unique_ptr<Impl> impl_;
};

}  // namespace rmpwbc::telemetry

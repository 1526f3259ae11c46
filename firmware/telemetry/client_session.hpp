// One client of the telemetry server: a TCP connection that becomes a Foxglove WebSocket session (Boost.Beast does
// the HTTP upgrade and the WebSocket framing; nothing here parses either). Runs on the server's io_context thread
// only, so it needs no lock. Its life:
//   1. the HTTP upgrade request (at most 8 KiB of headers, within the handshake timeout); a plain HTTP request
//      gets a short text answer, a WebSocket request that offers neither foxglove.websocket.v1 nor
//      foxglove.sdk.v1 gets 400 naming them; both are refused;
//   2. the WebSocket handshake, answered with the chosen subprotocol; then the server admits the client (or closes
//      it at once with code 1013 when max_clients are connected) and queues serverInfo and advertise;
//   3. requests: subscribe / unsubscribe (each bad item answered with an error status, the good ones applied: an
//      unknown channel, a subscription id in use, a second subscription to a channel), any other op a warning
//      status; a binary message an error status; a message above max_message_bytes closes with 1009 (Beast) and
//      a broken frame with 1002 (Beast);
//   4. messages to the subscriber through a bounded queue (send_queue.hpp): when it is full the message is dropped
//      and counted; a client that has taken nothing for stall_timeout while a write waits is disconnected ("not
//      reading"), its socket closed outright (a close frame cannot pass a full socket);
//   5. the end, once, with a reason, reported to the host (the server), which keeps it for pat-ctl status.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/empty_body.hpp>
#include <boost/beast/http/parser.hpp>
#include <boost/beast/http/string_body.hpp>
#include <boost/beast/websocket/stream.hpp>

#include "firmware/telemetry/foxglove_protocol.hpp"
#include "firmware/telemetry/send_queue.hpp"
#include "firmware/telemetry/session_limits.hpp"
#include "firmware/telemetry/telemetry_channel.hpp"

namespace rmpwbc::telemetry {

// What every session shares: the channels and the messages sent on connect.
struct ChannelTable {
  const std::vector<TelemetryChannel>* channels = nullptr;
  std::vector<bool> advertised;  // by channel index; the protocol's channel id is index + 1
  std::vector<std::shared_ptr<const std::string>> latched;  // by channel index; null: none
  std::string server_info_json, advertise_json;
};

class ClientSession;

class SessionHost {
 public:
  virtual ~SessionHost() = default;
  // The handshake is complete: may the client stay? If not, `reason` goes into the close frame.
  virtual bool admitClient(ClientSession& session, std::string& reason) = 0;
  // The session is over (after admitClient or before it); called exactly once.
  virtual void sessionEnded(ClientSession& session, const std::string& reason) = 0;
};

class ClientSession : public std::enable_shared_from_this<ClientSession> {
 public:
  ClientSession(boost::asio::ip::tcp::socket socket, std::uint32_t id, SessionHost& host, const ChannelTable& table,
                const SessionLimits& limits, std::string server_name);
  ClientSession(const ClientSession&) = delete;
  ClientSession& operator=(const ClientSession&) = delete;

  void start();
  // Ends the session: a close frame with the code and reason when the socket can take one, the socket closed
  // outright after handshake_timeout otherwise (or at once when `hard`). The first reason given is kept.
  void close(std::uint16_t code, const std::string& reason, bool hard = false);
  // A data message to this client's subscription of `channel`, if it has one. False when dropped (queue full).
  bool sendData(std::size_t channel, std::uint64_t timestamp_ns, const std::shared_ptr<const std::string>& payload);
  // Disconnects a client whose pending write has not finished for stall_timeout.
  void checkStall(std::chrono::steady_clock::time_point now);

  [[nodiscard]] std::uint32_t id() const { return id_; }
  [[nodiscard]] const std::string& peer() const { return peer_; }
  [[nodiscard]] const std::string& subprotocol() const { return subprotocol_; }
  [[nodiscard]] bool admitted() const { return admitted_; }
  [[nodiscard]] bool open() const { return admitted_ && !closing_; }
  [[nodiscard]] bool subscribes(std::size_t channel) const {
    return open() && channel < by_channel_.size() && by_channel_[channel].has_value();
  }
  [[nodiscard]] std::size_t subscriptions() const { return subscriptions_.size(); }
  [[nodiscard]] std::uint64_t sent() const { return sent_; }
  [[nodiscard]] std::uint64_t dropped() const { return queue_.dropped(); }
  [[nodiscard]] std::size_t queuedMessages() const { return queue_.messages() + (writing_ ? 1 : 0); }
  [[nodiscard]] std::size_t queuedBytes() const { return queue_.bytes() + (writing_ ? in_flight_.size() : 0); }

 private:
  void readHttpRequest(boost::beast::error_code ec, std::size_t bytes);
  void refuseHttp(unsigned status, std::string body, const std::string& reason);
  void accepted(boost::beast::error_code ec);
  void readNext();
  void readDone(boost::beast::error_code ec, std::size_t bytes);
  void handleText(std::string_view text);
  void sendStatus(foxglove::StatusLevel level, const std::string& message);
  void queue(OutgoingMessage message);
  void writeNext();
  void writeDone(boost::beast::error_code ec, std::size_t bytes);
  void startClose();
  void teardown();
  void finish(const std::string& reason);

  using WebSocket = boost::beast::websocket::stream<boost::beast::tcp_stream>;
  WebSocket ws_;
  std::uint32_t id_;
  SessionHost& host_;
  const ChannelTable& table_;
  SessionLimits limits_;
  std::string server_name_;
  std::string peer_;
  std::string subprotocol_;
  boost::beast::flat_buffer buffer_;
  std::optional<boost::beast::http::request_parser<boost::beast::http::empty_body>> request_;
  std::unique_ptr<boost::beast::http::response<boost::beast::http::string_body>> http_response_;
  boost::asio::steady_timer close_timer_;

  SendQueue queue_;
  OutgoingMessage in_flight_;
  std::array<boost::asio::const_buffer, 2> in_flight_buffers_{};
  bool writing_ = false;
  std::chrono::steady_clock::time_point write_started_{};
  std::uint64_t sent_ = 0;

  std::map<std::uint32_t, std::size_t> subscriptions_;  // subscription id -> channel index
  std::vector<std::optional<std::uint32_t>> by_channel_;  // channel index -> subscription id

  bool admitted_ = false;
  bool closing_ = false;       // close() was called: no more reads handled, no more messages queued
  bool close_sent_ = false;    // async_close started
  bool ended_ = false;         // finish() ran
  std::uint16_t close_code_ = 1000;
  std::string close_reason_;   // the first reason given
};

}  // namespace rmpwbc::telemetry

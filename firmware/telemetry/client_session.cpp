#include "firmware/telemetry/client_session.hpp"

#include <cstdio>

#include <boost/asio/error.hpp>
#include <boost/beast/core/error.hpp>
#include <boost/beast/http/read.hpp>
#include <boost/beast/http/write.hpp>
#include <boost/beast/websocket/rfc6455.hpp>

namespace rmpwbc::telemetry {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;

std::string seconds(std::chrono::milliseconds ms) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f s", 1e-3 * static_cast<double>(ms.count()));
  return text;
}

// A close frame's reason holds at most 123 bytes (a control frame's 125 minus the code).
std::string closeFrameReason(const std::string& reason) { return reason.size() <= 123 ? reason : reason.substr(0, 123); }

}  // namespace

ClientSession::ClientSession(asio::ip::tcp::socket socket, std::uint32_t id, SessionHost& host,
                             const ChannelTable& table, const SessionLimits& limits, std::string server_name)
    : ws_(std::move(socket)),
      id_(id),
      host_(host),
      table_(table),
      limits_(limits),
      server_name_(std::move(server_name)),
      close_timer_(ws_.get_executor()),
      queue_(limits.queue),
      by_channel_(table.channels != nullptr ? table.channels->size() : 0) {}

void ClientSession::start() {
  auto& tcp = beast::get_lowest_layer(ws_);
  beast::error_code ec;
  const auto endpoint = tcp.socket().remote_endpoint(ec);
  peer_ = ec ? std::string("unknown peer") : endpoint.address().to_string() + ":" + std::to_string(endpoint.port());
  // Small messages at a steady rate: no Nagle delay. A bounded kernel send buffer: a client that stops reading
  // holds at most this much in the kernel, and the server notices (stall_timeout) instead of filling megabytes.
  tcp.socket().set_option(asio::ip::tcp::no_delay(true), ec);
  tcp.socket().set_option(asio::socket_base::send_buffer_size(limits_.socket_send_buffer), ec);
  request_.emplace();
  request_->header_limit(static_cast<std::uint32_t>(limits_.max_http_header_bytes));
  tcp.expires_after(limits_.handshake_timeout);
  http::async_read(tcp, buffer_, *request_,
                   [self = shared_from_this()](beast::error_code e, std::size_t n) { self->readHttpRequest(e, n); });
}

void ClientSession::readHttpRequest(beast::error_code ec, std::size_t) {
  if (closing_) {
    finish(close_reason_);
    return;
  }
  if (ec) {
    teardown();
    if (ec == beast::error::timeout) {
      finish("refused: no complete HTTP request within " + seconds(limits_.handshake_timeout));
    } else if (ec == http::error::end_of_stream || ec == asio::error::eof) {
      finish("refused: closed before sending an HTTP request");
    } else {
      finish("refused: not an HTTP request (" + ec.message() + ")");
    }
    return;
  }
  const auto& request = request_->get();
  if (!websocket::is_upgrade(request)) {
    refuseHttp(426,
               server_name_ + ": a Foxglove WebSocket server (subprotocol foxglove.websocket.v1). In Foxglove: Open "
                              "connection, Foxglove WebSocket, ws://<this host>:<port>\n",
               "refused: a plain HTTP request, not a WebSocket upgrade");
    return;
  }
  const std::string offered(request[http::field::sec_websocket_protocol]);
  subprotocol_ = foxglove::chooseSubprotocol(offered);
  if (subprotocol_.empty()) {
    refuseHttp(400,
               "no supported WebSocket subprotocol offered: this server speaks foxglove.websocket.v1 (and accepts "
               "foxglove.sdk.v1)\n",
               "refused: offered no supported subprotocol ('" + offered.substr(0, 60) + "')");
    return;
  }
  beast::get_lowest_layer(ws_).expires_never();  // from here on the WebSocket's own timeouts apply
  websocket::stream_base::timeout timeouts{};
  timeouts.handshake_timeout = limits_.handshake_timeout;
  timeouts.idle_timeout = limits_.idle_timeout;
  timeouts.keep_alive_pings = true;
  ws_.set_option(timeouts);
  ws_.set_option(websocket::stream_base::decorator(
      [protocol = subprotocol_, name = server_name_](websocket::response_type& response) {
        response.set(http::field::sec_websocket_protocol, protocol);
        response.set(http::field::server, name);
      }));
  ws_.read_message_max(limits_.max_message_bytes);
  ws_.auto_fragment(false);
  ws_.async_accept(request, [self = shared_from_this()](beast::error_code e) { self->accepted(e); });
}

void ClientSession::refuseHttp(unsigned status, std::string body, const std::string& reason) {
  close_reason_ = reason;
  closing_ = true;
  http_response_ = std::make_unique<http::response<http::string_body>>(static_cast<http::status>(status), 11);
  http_response_->set(http::field::server, server_name_);
  http_response_->set(http::field::content_type, "text/plain; charset=utf-8");
  http_response_->keep_alive(false);
  http_response_->body() = std::move(body);
  http_response_->prepare_payload();
  auto& tcp = beast::get_lowest_layer(ws_);
  tcp.expires_after(limits_.handshake_timeout);
  http::async_write(tcp, *http_response_, [self = shared_from_this()](beast::error_code, std::size_t) {
    self->teardown();
    self->finish(self->close_reason_);
  });
}

void ClientSession::accepted(beast::error_code ec) {
  if (ec) {
    teardown();
    finish(closing_ ? close_reason_ : "refused: WebSocket handshake failed (" + ec.message() + ")");
    return;
  }
  if (closing_) {  // the server shut down during the handshake
    startClose();
    return;
  }
  std::string reason;
  if (!host_.admitClient(*this, reason)) {
    close(static_cast<std::uint16_t>(websocket::close_code::try_again_later), "refused: " + reason);
    return;
  }
  admitted_ = true;
  queue(OutgoingMessage::text(table_.server_info_json));
  queue(OutgoingMessage::text(table_.advertise_json));
  readNext();
}

void ClientSession::readNext() {
  ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code e, std::size_t n) { self->readDone(e, n); });
}

void ClientSession::readDone(beast::error_code ec, std::size_t) {
  if (ec) {
    std::string reason;
    if (closing_) {
      reason = close_reason_;
    } else if (ec == websocket::error::closed) {
      // No code in the client's close frame (1005): Beast reports 0.
      const websocket::close_reason& r = ws_.reason();
      reason = "closed by the client";
      if (r.code != websocket::close_code::none) reason += " (code " + std::to_string(static_cast<unsigned>(r.code));
      if (r.code != websocket::close_code::none && !r.reason.empty()) {
        reason += ", '" + std::string(r.reason.c_str()).substr(0, 60) + "'";
      }
      if (r.code != websocket::close_code::none) reason += ")";
    } else if (ec == websocket::error::message_too_big) {
      reason = "disconnected: sent a message of more than " + std::to_string(limits_.max_message_bytes) +
               " bytes (closed with 1009)";
    } else if (ec == beast::error::timeout) {
      reason = "disconnected: nothing received for " + seconds(limits_.idle_timeout) + " (keep-alive pings unanswered)";
    } else if (ec == websocket::condition::protocol_violation) {
      reason = "disconnected: broke the WebSocket protocol: " + ec.message() + " (closed with 1002)";
    } else {
      reason = "connection lost: " + ec.message();
    }
    teardown();
    finish(reason);
    return;
  }
  if (!closing_) {
    if (ws_.got_text()) {
      const auto data = buffer_.cdata();
      handleText(std::string_view(static_cast<const char*>(data.data()), data.size()));
    } else {
      sendStatus(foxglove::StatusLevel::kError,
                 "binary messages are not accepted: this server has no clientPublish or services capability");
    }
  }
  buffer_.consume(buffer_.size());
  readNext();
}

void ClientSession::handleText(std::string_view text) {
  using Kind = foxglove::ClientRequest::Kind;
  const foxglove::ClientRequest request = foxglove::parseClientText(text);
  for (const std::string& problem : request.problems) {
    sendStatus(foxglove::StatusLevel::kError,
               request.kind == Kind::kInvalid ? "request not understood: " + problem : problem);
  }
  const std::vector<TelemetryChannel>& channels = *table_.channels;
  switch (request.kind) {
    case Kind::kInvalid:
      return;
    case Kind::kUnsupported:
      sendStatus(foxglove::StatusLevel::kWarning,
                 "op '" + request.op.substr(0, 40) +
                     "' is not supported: this server offers subscribe and unsubscribe only (no capabilities)");
      return;
    case Kind::kSubscribe:
      for (const foxglove::Subscription& s : request.subscriptions) {
        const std::size_t channel = s.channel_id == 0 ? channels.size() : s.channel_id - 1;
        if (channel >= channels.size() || !table_.advertised[channel]) {
          sendStatus(foxglove::StatusLevel::kError,
                     "subscribe: no channel with id " + std::to_string(s.channel_id) + " (see the advertise message)");
        } else if (const auto in_use = subscriptions_.find(s.id); in_use != subscriptions_.end()) {
          sendStatus(foxglove::StatusLevel::kError, "subscribe: subscription id " + std::to_string(s.id) +
                                                        " is in use (channel " + channels[in_use->second].topic + ")");
        } else if (by_channel_[channel].has_value()) {
          sendStatus(foxglove::StatusLevel::kError, "subscribe: channel " + std::to_string(s.channel_id) + " (" +
                                                        channels[channel].topic + ") is already subscribed as " +
                                                        std::to_string(*by_channel_[channel]));
        } else {
          subscriptions_.emplace(s.id, channel);
          by_channel_[channel] = s.id;
          if (table_.latched.size() > channel && table_.latched[channel]) {
            queue(OutgoingMessage::data(s.id, 0, table_.latched[channel]));
          }
        }
      }
      return;
    case Kind::kUnsubscribe:
      for (const std::uint32_t id : request.subscription_ids) {
        const auto it = subscriptions_.find(id);
        if (it == subscriptions_.end()) {
          sendStatus(foxglove::StatusLevel::kWarning, "unsubscribe: no subscription " + std::to_string(id));
          continue;
        }
        by_channel_[it->second].reset();
        subscriptions_.erase(it);
      }
      return;
  }
}

void ClientSession::sendStatus(foxglove::StatusLevel level, const std::string& message) {
  queue(OutgoingMessage::text(foxglove::statusJson(level, message)));
}

void ClientSession::queue(OutgoingMessage message) {
  if (closing_) return;
  if (queue_.push(std::move(message))) writeNext();
}

bool ClientSession::sendData(std::size_t channel, std::uint64_t timestamp_ns,
                             const std::shared_ptr<const std::string>& payload) {
  if (!subscribes(channel)) return true;
  if (!queue_.push(OutgoingMessage::data(*by_channel_[channel], timestamp_ns, payload))) return false;
  writeNext();
  return true;
}

void ClientSession::writeNext() {
  if (writing_ || close_sent_ || queue_.empty()) return;
  in_flight_ = queue_.front();
  queue_.pop();
  in_flight_buffers_ = {asio::const_buffer(in_flight_.header.data(), in_flight_.header_size),
                        asio::const_buffer(in_flight_.payload->data(), in_flight_.payload->size())};
  ws_.binary(in_flight_.binary);
  writing_ = true;
  write_started_ = std::chrono::steady_clock::now();
  ws_.async_write(in_flight_buffers_,
                  [self = shared_from_this()](beast::error_code e, std::size_t n) { self->writeDone(e, n); });
}

void ClientSession::writeDone(beast::error_code ec, std::size_t) {
  writing_ = false;
  in_flight_.payload.reset();
  if (ec) {
    if (!closing_) close(static_cast<std::uint16_t>(websocket::close_code::going_away),
                         "connection lost: write failed (" + ec.message() + ")", true);
    return;
  }
  ++sent_;
  if (closing_) {
    if (!close_sent_ && ws_.is_open()) startClose();
    return;
  }
  writeNext();
}

void ClientSession::checkStall(std::chrono::steady_clock::time_point now) {
  if (!writing_ || closing_ || now - write_started_ < limits_.stall_timeout) return;
  close(static_cast<std::uint16_t>(websocket::close_code::policy_error),
        "disconnected: not reading (a message waited " + seconds(limits_.stall_timeout) + " to be taken; " +
            std::to_string(queue_.dropped()) + " messages dropped)",
        true);
}

void ClientSession::close(std::uint16_t code, const std::string& reason, bool hard) {
  if (ended_) return;
  if (closing_) {
    if (hard) teardown();
    return;
  }
  closing_ = true;
  close_code_ = code;
  close_reason_ = reason;
  queue_.clear();
  // Whatever happens to the close handshake, the session ends within the handshake timeout.
  close_timer_.expires_after(hard ? std::chrono::milliseconds(0) : limits_.handshake_timeout);
  close_timer_.async_wait([self = shared_from_this()](beast::error_code e) {
    if (e == asio::error::operation_aborted) return;
    self->teardown();
    self->finish(self->close_reason_);
  });
  if (hard || !ws_.is_open()) {
    teardown();
    return;
  }
  if (!writing_) startClose();
}

void ClientSession::startClose() {
  if (close_sent_) return;
  close_sent_ = true;
  ws_.async_close(websocket::close_reason(static_cast<websocket::close_code>(close_code_), closeFrameReason(close_reason_)),
                  [self = shared_from_this()](beast::error_code) {
                    self->teardown();
                    self->finish(self->close_reason_);
                  });
}

void ClientSession::teardown() {
  beast::get_lowest_layer(ws_).close();  // cancels every pending operation; their handlers see operation_aborted
}

void ClientSession::finish(const std::string& reason) {
  if (ended_) return;
  ended_ = true;
  closing_ = true;
  close_timer_.cancel();
  queue_.clear();
  subscriptions_.clear();
  for (auto& s : by_channel_) s.reset();
  host_.sessionEnded(*this, reason.empty() ? std::string("closed") : reason);
}

}  // namespace rmpwbc::telemetry

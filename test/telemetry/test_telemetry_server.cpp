// The live view's server (firmware/telemetry/telemetry_server.hpp) in-process, with small limits so that every
// bound is reached within a second, against a WebSocket client written here on plain POSIX sockets (RFC 6455 by
// hand: the handshake, masked client frames, the server's unmasked frames), so the test does not share the
// server's library: the handshake and advertise, subscribe and the Message Data that follow (subscription id,
// timestamp, payload), the rate on the source's clock, unsubscribe, admission of max_clients and the next one
// closed with 1013 and a reason, a client that stops reading dropped and then disconnected as "not reading" while
// its queue stays within its bound, and stop() closing everyone with 1001. The end-to-end checks with Foxglove's
// own client library are test_live_view (pat-sim) and Hil.live-view (pat-firmware).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <deque>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "firmware/telemetry/telemetry_server.hpp"

namespace {

using namespace rmpwbc::telemetry;
using Json = nlohmann::json;
using namespace std::chrono_literals;

// A source fed by the test: what push() queues, poll() publishes on channel 0 when the publisher admits it.
class TestSource : public TelemetrySource {
 public:
  explicit TestSource(double rate_hz) {
    channels_.push_back({"/a", "test.A", R"({"type":"object"})", "json", "jsonschema", rate_hz, ""});
    channels_.push_back({"/off", "test.Off", R"({"type":"object"})", "json", "jsonschema", 0.0, ""});
  }
  const std::vector<TelemetryChannel>& channels() const override { return channels_; }
  void poll(TelemetryPublisher& publisher) override {
    std::deque<std::pair<std::int64_t, std::string>> frames;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      frames.swap(pending_);
    }
    for (auto& [t, payload] : frames) {
      if (publisher.admit(0, t)) publisher.publish(0, t, std::move(payload));
    }
  }
  void push(std::int64_t time_ns, std::string payload) {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_.emplace_back(time_ns, std::move(payload));
  }

 private:
  std::vector<TelemetryChannel> channels_;
  std::mutex mutex_;
  std::deque<std::pair<std::int64_t, std::string>> pending_;
};

struct Frame {
  int opcode = 0;
  std::string payload;
};

// A WebSocket client on a plain TCP socket.
class RawClient {
 public:
  explicit RawClient(int port, int receive_buffer = 0) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    if (receive_buffer > 0) ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receive_buffer, sizeof receive_buffer);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~RawClient() { if (fd_ >= 0) ::close(fd_); }
  RawClient(const RawClient&) = delete;
  RawClient& operator=(const RawClient&) = delete;

  // The upgrade request; returns the response's status line.
  std::string handshake(const std::string& subprotocol = "foxglove.websocket.v1") {
    send("GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
         "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
         "Sec-WebSocket-Protocol: " + subprotocol + "\r\n\r\n");
    const auto end = std::chrono::steady_clock::now() + 5s;
    while (buffer_.find("\r\n\r\n") == std::string::npos && std::chrono::steady_clock::now() < end) {
      if (!fill(100)) break;
    }
    const auto at = buffer_.find("\r\n\r\n");
    if (at == std::string::npos) return "";
    response_ = buffer_.substr(0, at);
    buffer_.erase(0, at + 4);
    return response_.substr(0, response_.find("\r\n"));
  }
  const std::string& response() const { return response_; }

  // A masked text frame (payload < 65536 bytes).
  void sendText(const std::string& text) {
    std::string f;
    f += static_cast<char>(0x81);
    if (text.size() < 126) {
      f += static_cast<char>(0x80 | text.size());
    } else {
      f += static_cast<char>(0x80 | 126);
      f += static_cast<char>(text.size() >> 8);
      f += static_cast<char>(text.size() & 0xff);
    }
    const unsigned char mask[4] = {0x12, 0x34, 0x56, 0x78};
    f.append(reinterpret_cast<const char*>(mask), 4);
    for (std::size_t i = 0; i < text.size(); ++i) f += static_cast<char>(text[i] ^ mask[i % 4]);
    send(f);
  }

  // The client's half of the close handshake: a masked close frame with the code.
  void sendClose(int code) {
    const unsigned char mask[4] = {1, 2, 3, 4};
    const unsigned char body[2] = {static_cast<unsigned char>(code >> 8), static_cast<unsigned char>(code & 0xff)};
    std::string f = {static_cast<char>(0x88), static_cast<char>(0x80 | 2)};
    f.append(reinterpret_cast<const char*>(mask), 4);
    for (int i = 0; i < 2; ++i) f += static_cast<char>(body[i] ^ mask[i]);
    send(f);
    ::shutdown(fd_, SHUT_WR);  // and the TCP end: a server's close waits for the client's FIN (RFC 6455 7.1.1)
  }

  // The next frame from the server within timeout_ms (pings are answered by nobody: the test is short).
  std::optional<Frame> next(int timeout_ms = 3000) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    for (;;) {
      if (std::optional<Frame> f = parse()) return f;
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
      if (left.count() <= 0 || !fill(static_cast<int>(left.count()))) return std::nullopt;
    }
  }
  // The next frame that is not of `skip` opcode.
  std::optional<Frame> nextNot(int skip, int timeout_ms = 3000) {
    for (;;) {
      std::optional<Frame> f = next(timeout_ms);
      if (!f || f->opcode != skip) return f;
    }
  }
  bool connected() const { return connected_; }
  // True once the server has closed the TCP connection (reads what is left).
  bool closedWithin(int timeout_ms) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (std::chrono::steady_clock::now() < end) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      char b[65536];
      const ssize_t n = ::recv(fd_, b, sizeof b, 0);
      if (n <= 0) return true;
    }
    return false;
  }

 private:
  void send(const std::string& bytes) { ASSERT_EQ(::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL), static_cast<ssize_t>(bytes.size())); }
  bool fill(int timeout_ms) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return false;
    char b[65536];
    const ssize_t n = ::recv(fd_, b, sizeof b, 0);
    if (n <= 0) return false;
    buffer_.append(b, static_cast<std::size_t>(n));
    return true;
  }
  std::optional<Frame> parse() {
    if (buffer_.size() < 2) return std::nullopt;
    const auto* u = reinterpret_cast<const unsigned char*>(buffer_.data());
    EXPECT_EQ(u[1] & 0x80, 0) << "a server frame must not be masked";
    std::uint64_t length = u[1] & 0x7f;
    std::size_t at = 2;
    if (length == 126) {
      if (buffer_.size() < 4) return std::nullopt;
      length = (std::uint64_t{u[2]} << 8) | u[3];
      at = 4;
    } else if (length == 127) {
      if (buffer_.size() < 10) return std::nullopt;
      length = 0;
      for (int i = 0; i < 8; ++i) length = (length << 8) | u[2 + i];
      at = 10;
    }
    if (buffer_.size() < at + length) return std::nullopt;
    Frame f{u[0] & 0x0f, buffer_.substr(at, length)};
    buffer_.erase(0, at + length);
    return f;
  }

  int fd_ = -1;
  bool connected_ = false;
  std::string buffer_, response_;
};

std::uint32_t le32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(s[at + i]);
  return v;
}
std::uint64_t le64(const std::string& s, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(s[at + i]);
  return v;
}
int closeCode(const Frame& f) {
  return f.payload.size() >= 2 ? (static_cast<unsigned char>(f.payload[0]) << 8) | static_cast<unsigned char>(f.payload[1]) : -1;
}

TelemetryServerSettings settings(int max_clients) {
  TelemetryServerSettings s;
  s.address = "127.0.0.1";
  s.port = 0;
  s.max_clients = max_clients;
  s.name = "test-server";
  s.poll_period = 5ms;
  return s;
}

template <class F>
bool eventually(F condition, std::chrono::milliseconds within = 5000ms) {
  const auto end = std::chrono::steady_clock::now() + within;
  while (std::chrono::steady_clock::now() < end) {
    if (condition()) return true;
    std::this_thread::sleep_for(10ms);
  }
  return condition();
}

// serverInfo, then advertise; returns the id of /a.
std::uint32_t readGreeting(RawClient& c) {
  const std::optional<Frame> info = c.next();
  EXPECT_TRUE(info && info->opcode == 0x1);
  if (!info) return 0;
  const Json i = Json::parse(info->payload);
  EXPECT_EQ(i["op"], "serverInfo");
  EXPECT_EQ(i["name"], "test-server");
  const std::optional<Frame> ad = c.next();
  EXPECT_TRUE(ad && ad->opcode == 0x1);
  if (!ad) return 0;
  const Json a = Json::parse(ad->payload);
  EXPECT_EQ(a["op"], "advertise");
  EXPECT_EQ(a["channels"].size(), 1u) << "a channel of rate 0 and nothing latched is not advertised";
  EXPECT_EQ(a["channels"][0]["topic"], "/a");
  EXPECT_EQ(a["channels"][0]["schemaName"], "test.A");
  EXPECT_EQ(a["channels"][0]["schemaEncoding"], "jsonschema");
  return a["channels"][0]["id"].get<std::uint32_t>();
}

TEST(TelemetryServer, AdvertisesSendsSubscribedMessagesAtTheirRateAndStopsOnUnsubscribe) {
  TestSource source(50.0);  // every 10th of 500 Hz ticks
  TelemetryServer server(settings(2), source);
  ASSERT_EQ(server.start(), "");
  ASSERT_GT(server.port(), 0);
  RawClient c(server.port());
  ASSERT_TRUE(c.connected());
  ASSERT_EQ(c.handshake(), "HTTP/1.1 101 Switching Protocols");
  EXPECT_NE(c.response().find("Sec-WebSocket-Protocol: foxglove.websocket.v1"), std::string::npos) << c.response();
  const std::uint32_t channel = readGreeting(c);
  c.sendText(R"({"op":"subscribe","subscriptions":[{"id":42,"channelId":)" + std::to_string(channel) + "}]}");
  ASSERT_TRUE(eventually([&] { const auto s = server.status(); return !s.clients.empty() && s.clients[0].subscriptions == 1; }));
  for (int tick = 0; tick < 100; ++tick) source.push(tick * 2'000'000LL, "{\"tick\":" + std::to_string(tick) + "}");
  for (int k = 0; k < 10; ++k) {  // ticks 0, 10, ..., 90
    const std::optional<Frame> f = c.nextNot(0x9);
    ASSERT_TRUE(f) << k;
    ASSERT_EQ(f->opcode, 0x2) << f->payload;
    ASSERT_GE(f->payload.size(), 13u);
    EXPECT_EQ(static_cast<unsigned char>(f->payload[0]), 0x01);  // Message Data
    EXPECT_EQ(le32(f->payload, 1), 42u);
    EXPECT_EQ(le64(f->payload, 5), static_cast<std::uint64_t>(k) * 10 * 2'000'000);
    EXPECT_EQ(f->payload.substr(13), "{\"tick\":" + std::to_string(k * 10) + "}");
  }
  c.sendText(R"({"op":"unsubscribe","subscriptionIds":[42]})");
  ASSERT_TRUE(eventually([&] { const auto s = server.status(); return !s.clients.empty() && s.clients[0].subscriptions == 0; }));
  for (int tick = 100; tick < 200; ++tick) source.push(tick * 2'000'000LL, "{}");
  const std::optional<Frame> after = c.nextNot(0x9, 300);
  EXPECT_FALSE(after) << "a message after unsubscribe: " << (after ? after->payload : "");
  const TelemetryStatus s = server.status();
  EXPECT_EQ(s.connections, 1u);
  EXPECT_EQ(s.published, 10u);
  ASSERT_EQ(s.clients.size(), 1u);
  EXPECT_EQ(s.clients[0].sent, 10u + 2u);  // serverInfo and advertise are messages too
  EXPECT_EQ(s.clients[0].dropped, 0u);
  server.stop();
}

TEST(TelemetryServer, AdmitsMaxClientsAndClosesTheNextWith1013AndAReason) {
  TestSource source(10.0);
  TelemetryServer server(settings(1), source);
  ASSERT_EQ(server.start(), "");
  RawClient first(server.port());
  ASSERT_EQ(first.handshake(), "HTTP/1.1 101 Switching Protocols");
  readGreeting(first);
  RawClient second(server.port());
  const std::string status = second.handshake();
  std::optional<Frame> close;
  if (status == "HTTP/1.1 101 Switching Protocols") close = second.nextNot(0x1);
  ASSERT_TRUE(close) << status;
  EXPECT_EQ(close->opcode, 0x8);
  EXPECT_EQ(closeCode(*close), 1013);
  EXPECT_NE(close->payload.find("too many clients (1 connected, at most 1)"), std::string::npos) << close->payload.substr(2);
  second.sendClose(1013);  // the close handshake done, the server ends the session at once (else within 5 s)
  ASSERT_TRUE(eventually([&] { return server.status().refused == 1; }));
  const TelemetryStatus s = server.status();
  EXPECT_EQ(s.clients.size(), 1u);
  ASSERT_FALSE(s.recent.empty());
  EXPECT_NE(s.recent.back().reason.find("refused: too many clients"), std::string::npos) << s.recent.back().reason;
  // No subprotocol of Foxglove's: refused at the handshake with HTTP 400, naming the one it speaks.
  RawClient third(server.port());
  EXPECT_EQ(third.handshake("chat"), "HTTP/1.1 400 Bad Request");
  ASSERT_TRUE(eventually([&] { return server.status().refused == 2; }));
  server.stop();
}

TEST(TelemetryServer, AClientThatStopsReadingLosesMessagesWithinItsBoundThenIsDisconnected) {
  TestSource source(500.0);
  TelemetryServerSettings st = settings(2);
  st.limits.queue = {/*max_messages=*/16, /*max_bytes=*/64 * 1024};
  st.limits.stall_timeout = 300ms;
  st.limits.socket_send_buffer = 4096;
  TelemetryServer server(st, source);
  ASSERT_EQ(server.start(), "");
  RawClient stuck(server.port(), /*receive_buffer=*/4096);
  ASSERT_EQ(stuck.handshake(), "HTTP/1.1 101 Switching Protocols");
  const std::uint32_t channel = readGreeting(stuck);
  stuck.sendText(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":)" + std::to_string(channel) + "}]}");
  ASSERT_TRUE(eventually([&] { const auto s = server.status(); return !s.clients.empty() && s.clients[0].subscriptions == 1; }));
  // From here the client reads nothing: 4 MiB offered, far more than the socket buffers and the queue hold.
  std::size_t most_queued = 0;
  std::int64_t tick = 0;
  const bool gone = eventually([&] {
    for (int i = 0; i < 50; ++i, ++tick) source.push(tick * 2'000'000LL, std::string(2048, 'x'));
    const TelemetryStatus s = server.status();
    for (const ClientStatus& c : s.clients) most_queued = std::max(most_queued, c.queued_bytes);
    return s.clients.empty();
  });
  ASSERT_TRUE(gone) << "the client that stopped reading is still connected";
  const TelemetryStatus s = server.status();
  EXPECT_LE(most_queued, 64u * 1024) << "the queue went past its bound";
  ASSERT_FALSE(s.recent.empty());
  const ClosedClient& c = s.recent.back();
  EXPECT_NE(c.reason.find("disconnected: not reading"), std::string::npos) << c.reason;
  EXPECT_GT(c.dropped, 0u);
  EXPECT_GT(s.dropped, 0u);
  EXPECT_EQ(s.disconnected, 1u);
  EXPECT_TRUE(stuck.closedWithin(3000));
  server.stop();
}

TEST(TelemetryServer, StopClosesEveryClientWith1001) {
  TestSource source(10.0);
  TelemetryServer server(settings(4), source);
  ASSERT_EQ(server.start(), "");
  RawClient a(server.port()), b(server.port());
  ASSERT_EQ(a.handshake(), "HTTP/1.1 101 Switching Protocols");
  ASSERT_EQ(b.handshake(), "HTTP/1.1 101 Switching Protocols");
  readGreeting(a);
  readGreeting(b);
  ASSERT_TRUE(eventually([&] { return server.status().clients.size() == 2; }));
  std::thread stopper([&] { server.stop(); });
  for (RawClient* c : {&a, &b}) {
    const std::optional<Frame> close = c->nextNot(0x9);
    ASSERT_TRUE(close);
    EXPECT_EQ(close->opcode, 0x8);
    EXPECT_EQ(closeCode(*close), 1001);
    EXPECT_NE(close->payload.find("server shutting down"), std::string::npos) << close->payload.substr(2);
  }
  stopper.join();
  EXPECT_FALSE(server.status().listening);
}

TEST(TelemetryServer, ABadAddressOrAPortInUseIsASentence) {
  TestSource source(10.0);
  TelemetryServerSettings bad = settings(1);
  bad.address = "localhost";
  TelemetryServer a(bad, source);
  EXPECT_NE(a.start().find("'localhost' is not an IPv4 address"), std::string::npos);
  TelemetryServer first(settings(1), source);
  ASSERT_EQ(first.start(), "");
  TelemetryServerSettings same = settings(1);
  same.port = first.port();
  TelemetryServer second(same, source);
  const std::string e = second.start();
  EXPECT_NE(e.find("cannot listen on 127.0.0.1:" + std::to_string(first.port())), std::string::npos) << e;
  first.stop();
}

}  // namespace

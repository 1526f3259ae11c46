#include "firmware/telemetry/telemetry_server.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>

#include <boost/asio/post.hpp>
#include <boost/beast/websocket/rfc6455.hpp>

#include "firmware/telemetry/client_session.hpp"
#include "firmware/telemetry/foxglove_protocol.hpp"
#include "firmware/telemetry/rate_gate.hpp"

namespace rmpwbc::telemetry {
namespace {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

}  // namespace

class TelemetryServer::Impl final : public SessionHost, public TelemetryPublisher {
 public:
  Impl(TelemetryServerSettings settings, TelemetrySource& source);
  ~Impl() override;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  std::string start();
  void stop();
  [[nodiscard]] int port() const { return port_.load(); }
  [[nodiscard]] TelemetryStatus status() const;

  // SessionHost
  bool admitClient(ClientSession& session, std::string& reason) override;
  void sessionEnded(ClientSession& session, const std::string& reason) override;
  // TelemetryPublisher
  bool admit(std::size_t channel, std::int64_t time_ns) override;
  void publish(std::size_t channel, std::int64_t time_ns, std::string payload) override;
  [[nodiscard]] bool anySubscriber() const override;

 private:
  void run();
  void accept();
  void armPoll();
  void poll();
  void beginShutdown();
  void remember(ClosedClient closed);
  void updateSnapshot();
  void event(const std::string& line) const;

  TelemetryServerSettings settings_;
  TelemetrySource& source_;
  ChannelTable table_;
  std::vector<RateGate> gates_;

  // Declared before everything that holds its handlers or sockets: destroyed last.
  asio::io_context io_;
  tcp::acceptor acceptor_;
  asio::steady_timer poll_timer_, retry_timer_, shutdown_timer_;
  std::vector<std::shared_ptr<ClientSession>> sessions_;  // from accept until ended (the server's thread only)
  std::uint32_t next_id_ = 1;
  bool stopping_ = false;
  std::thread thread_;
  std::atomic<int> port_{0};

  // Counters (the server's thread), copied into snapshot_ every poll.
  std::uint64_t connections_ = 0, refused_ = 0, disconnected_ = 0, dropped_closed_ = 0, published_ = 0;
  std::vector<ClosedClient> recent_;

  mutable std::mutex mutex_;
  TelemetryStatus snapshot_;
};

TelemetryServer::TelemetryServer(TelemetryServerSettings settings, TelemetrySource& source)
    : impl_(std::make_unique<Impl>(std::move(settings), source)) {}
TelemetryServer::~TelemetryServer() = default;
std::string TelemetryServer::start() { return impl_->start(); }
void TelemetryServer::stop() { impl_->stop(); }
int TelemetryServer::port() const { return impl_->port(); }
TelemetryStatus TelemetryServer::status() const { return impl_->status(); }

TelemetryServer::Impl::Impl(TelemetryServerSettings settings, TelemetrySource& source)
    : settings_(std::move(settings)),
      source_(source),
      acceptor_(io_),
      poll_timer_(io_),
      retry_timer_(io_),
      shutdown_timer_(io_) {}

TelemetryServer::Impl::~Impl() { stop(); }

std::string TelemetryServer::Impl::start() {
  const std::string where = settings_.address + ":" + std::to_string(settings_.port);
  if (thread_.joinable()) return "live: already started";
  if (settings_.max_clients < 1 || settings_.max_clients > kMaxLiveClients) {
    return "live: max_clients " + std::to_string(settings_.max_clients) + " is outside 1.." +
           std::to_string(kMaxLiveClients);
  }
  const std::vector<TelemetryChannel>& channels = source_.channels();
  table_.channels = &channels;
  table_.advertised.assign(channels.size(), false);
  table_.latched.assign(channels.size(), nullptr);
  gates_.clear();
  std::vector<foxglove::AdvertisedChannel> advertised;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const TelemetryChannel& c = channels[i];
    if (c.rate_hz < 0.0 || c.rate_hz > kMaxChannelRateHz) {
      return "live: channel " + c.topic + ": rate " + std::to_string(c.rate_hz) + " Hz is outside 0..500";
    }
    gates_.emplace_back(c.rate_hz);
    if (!c.latched.empty()) table_.latched[i] = std::make_shared<const std::string>(c.latched);
    if (c.rate_hz > 0.0 || !c.latched.empty()) {
      table_.advertised[i] = true;
      advertised.push_back({static_cast<std::uint32_t>(i + 1), c.topic, c.encoding, c.schema_name, c.schema,
                            c.schema_encoding});
    }
  }
  // The session id tells a client whether it reconnected to the same server (Foxglove keeps its layout).
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  table_.server_info_json = foxglove::serverInfoJson(
      settings_.name, std::to_string(std::chrono::duration_cast<std::chrono::nanoseconds>(now).count()));
  table_.advertise_json = foxglove::advertiseJson(advertised);

  boost::system::error_code ec;
  const asio::ip::address_v4 address = asio::ip::make_address_v4(settings_.address, ec);
  if (ec) return "live: '" + settings_.address + "' is not an IPv4 address";
  const tcp::endpoint endpoint(address, static_cast<unsigned short>(settings_.port));
  acceptor_.open(endpoint.protocol(), ec);
  if (!ec) acceptor_.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) acceptor_.bind(endpoint, ec);
  if (!ec) acceptor_.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    acceptor_.close();
    return "live: cannot listen on " + where + ": " + ec.message();
  }
  port_.store(acceptor_.local_endpoint().port());
  {
    std::lock_guard<std::mutex> lock(mutex_);
    snapshot_.listening = true;
    snapshot_.address = settings_.address;
    snapshot_.port = port_.load();
    snapshot_.max_clients = settings_.max_clients;
  }
  accept();
  armPoll();
  thread_ = std::thread([this] { run(); });
  return {};
}

void TelemetryServer::Impl::run() {
  if (settings_.on_thread_start) settings_.on_thread_start();
  // A handler that throws (only an allocation failure could) must not end the server's thread: report and go on.
  while (true) {
    try {
      io_.run();
      return;
    } catch (const std::exception& e) {
      event(std::string("live: internal error, continuing: ") + e.what());
    }
  }
}

void TelemetryServer::Impl::stop() {
  if (!thread_.joinable()) return;
  asio::post(io_, [this] { beginShutdown(); });
  thread_.join();
  std::lock_guard<std::mutex> lock(mutex_);
  snapshot_.listening = false;
  snapshot_.clients.clear();
}

void TelemetryServer::Impl::beginShutdown() {
  stopping_ = true;
  boost::system::error_code ec;
  acceptor_.close(ec);
  poll_timer_.cancel();
  retry_timer_.cancel();
  for (const auto& s : std::vector<std::shared_ptr<ClientSession>>(sessions_)) {
    s->close(static_cast<std::uint16_t>(boost::beast::websocket::close_code::going_away), "server shutting down");
  }
  if (sessions_.empty()) return;
  // A second for the close frames; a client that does not take its frame is cut off with the io_context.
  shutdown_timer_.expires_after(std::chrono::seconds(1));
  shutdown_timer_.async_wait([this](boost::system::error_code e) {
    if (!e) io_.stop();
  });
}

void TelemetryServer::Impl::accept() {
  acceptor_.async_accept([this](boost::system::error_code ec, tcp::socket socket) {
    if (stopping_ || ec == asio::error::operation_aborted) return;
    if (ec) {
      // E.g. EMFILE: the process is out of file descriptors. Try again shortly instead of spinning.
      event("live: accept failed: " + ec.message() + "; retrying in 100 ms");
      retry_timer_.expires_after(std::chrono::milliseconds(100));
      retry_timer_.async_wait([this](boost::system::error_code e) {
        if (!e && !stopping_) accept();
      });
      return;
    }
    ++connections_;
    const std::uint32_t id = next_id_++;
    const auto limit = static_cast<std::size_t>(settings_.max_clients + settings_.max_pending_handshakes);
    if (sessions_.size() >= limit) {
      boost::system::error_code e;
      const auto peer = socket.remote_endpoint(e);
      ++refused_;
      remember({id, e ? std::string("unknown peer") : peer.address().to_string() + ":" + std::to_string(peer.port()),
                "refused at accept: " + std::to_string(sessions_.size()) + " connections open or in their handshake",
                0, 0});
      socket.close(e);
    } else {
      auto session = std::make_shared<ClientSession>(std::move(socket), id, static_cast<SessionHost&>(*this), table_,
                                                     settings_.limits, settings_.name);
      sessions_.push_back(session);
      session->start();
    }
    accept();
  });
}

bool TelemetryServer::Impl::admitClient(ClientSession& session, std::string& reason) {
  const auto admitted = static_cast<int>(
      std::count_if(sessions_.begin(), sessions_.end(), [](const auto& s) { return s->open(); }));
  if (admitted >= settings_.max_clients) {
    reason = "too many clients (" + std::to_string(admitted) + " connected, at most " +
             std::to_string(settings_.max_clients) + ")";
    return false;
  }
  event("live: client " + std::to_string(session.id()) + " (" + session.peer() + ") connected, " +
        session.subprotocol());
  return true;
}

void TelemetryServer::Impl::sessionEnded(ClientSession& session, const std::string& reason) {
  const auto it = std::find_if(sessions_.begin(), sessions_.end(), [&](const auto& s) { return s.get() == &session; });
  if (session.admitted()) {
    ++disconnected_;
  } else {
    ++refused_;
  }
  dropped_closed_ += session.dropped();
  remember({session.id(), session.peer(), reason, session.sent(), session.dropped()});
  event("live: client " + std::to_string(session.id()) + " (" + session.peer() + "): " + reason + " (sent " +
        std::to_string(session.sent()) + ", dropped " + std::to_string(session.dropped()) + ")");
  if (it != sessions_.end()) sessions_.erase(it);
  if (stopping_ && sessions_.empty()) shutdown_timer_.cancel();
}

void TelemetryServer::Impl::remember(ClosedClient closed) {
  recent_.push_back(std::move(closed));
  if (recent_.size() > TelemetryStatus::kRecentClosed) recent_.erase(recent_.begin());
}

bool TelemetryServer::Impl::admit(std::size_t channel, std::int64_t time_ns) {
  if (channel >= gates_.size() || !table_.advertised[channel]) return false;
  const bool wanted =
      std::any_of(sessions_.begin(), sessions_.end(), [&](const auto& s) { return s->subscribes(channel); });
  if (!wanted) {
    gates_[channel].reset();
    return false;
  }
  return gates_[channel].admit(time_ns);
}

void TelemetryServer::Impl::publish(std::size_t channel, std::int64_t time_ns, std::string payload) {
  ++published_;
  const auto shared = std::make_shared<const std::string>(std::move(payload));
  const auto timestamp = static_cast<std::uint64_t>(time_ns < 0 ? 0 : time_ns);
  for (const auto& s : sessions_) s->sendData(channel, timestamp, shared);
}

bool TelemetryServer::Impl::anySubscriber() const {
  return std::any_of(sessions_.begin(), sessions_.end(), [](const auto& s) { return s->open() && s->subscriptions() > 0; });
}

void TelemetryServer::Impl::armPoll() {
  poll_timer_.expires_after(settings_.poll_period);
  poll_timer_.async_wait([this](boost::system::error_code ec) {
    if (ec || stopping_) return;
    poll();
    armPoll();
  });
}

void TelemetryServer::Impl::poll() {
  try {
    source_.poll(*this);
  } catch (const std::exception& e) {
    event(std::string("live: the source failed to encode a message: ") + e.what());
  }
  const auto now = std::chrono::steady_clock::now();
  for (const auto& s : std::vector<std::shared_ptr<ClientSession>>(sessions_)) s->checkStall(now);
  updateSnapshot();
}

void TelemetryServer::Impl::updateSnapshot() {
  std::lock_guard<std::mutex> lock(mutex_);
  TelemetryStatus& s = snapshot_;
  s.connections = connections_;
  s.refused = refused_;
  s.disconnected = disconnected_;
  s.published = published_;
  s.dropped = dropped_closed_;
  s.clients.clear();
  for (const auto& session : sessions_) {
    if (!session->admitted()) continue;
    s.dropped += session->dropped();
    s.clients.push_back({session->id(), session->peer(), session->subprotocol(), session->subscriptions(),
                         session->sent(), session->dropped(), session->queuedMessages(), session->queuedBytes()});
  }
  s.recent = recent_;
}

TelemetryStatus TelemetryServer::Impl::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  TelemetryStatus s = snapshot_;
  s.source_dropped = source_.droppedRecords();
  return s;
}

void TelemetryServer::Impl::event(const std::string& line) const {
  if (settings_.on_event) settings_.on_event(line);
}

}  // namespace rmpwbc::telemetry

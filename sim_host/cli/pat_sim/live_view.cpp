#include "sim_host/cli/pat_sim/live_view.hpp"

#include <cstdio>
#include <map>
#include <thread>

#include "firmware/config/strict_number.hpp"
#include "firmware/telemetry/listen_address.hpp"
#include "firmware/telemetry/telemetry_channel.hpp"
#include "firmware/telemetry/telemetry_server.hpp"
#include "sim_host/cli/pat_sim/cli_options.hpp"
#include "sim_host/scenarios/pat_run_live_source.hpp"

namespace rmpwbc::sim::cli {

void addLiveViewOptions(CLI::App& app, LiveViewOptions& o) {
  CLI::Option* live = app.add_option("--live", o.listen,
                 "serve the run live to Foxglove (WebSocket, foxglove.websocket.v1) on [ADDR:]PORT: address "
                 "127.0.0.1 by default (this computer only), port 0 for any free one; the run is paced at real time")
      ->type_name("[ADDR:]PORT");
  addInteger(app, "--live-max-clients", o.max_clients, "with --live: clients served at once (default 4)", 1,
             telemetry::kMaxLiveClients)
      ->needs(live);
  app.add_option("--live-rate", o.rates,
                 "with --live: TOPIC=HZ, a channel's messages per simulated second (0..500, 0: not served; "
                 "repeatable; default /tf, /joint_states, /controller/status, /feet 50, /sensors, /base_state, "
                 "/scene 20, /timing 10)")
      ->type_name("TOPIC=HZ")
      ->needs(live);
}

LiveView::LiveView(const LiveViewOptions& o) {
  telemetry::ListenAddress where;
  if (const std::string e = telemetry::parseListenAddress(o.listen, where); !e.empty()) {
    throw UsageError("--live: " + e + " (expected [ADDR:]PORT, e.g. 8765 or 127.0.0.1:8765)");
  }
  std::map<std::string, double> rates;
  const std::map<std::string, double> defaults = defaultLiveRates();
  for (const std::string& item : o.rates) {
    const std::size_t equals = item.find('=');
    const std::string topic = item.substr(0, equals);
    if (equals == std::string::npos || defaults.count(topic) == 0) {
      std::string topics;
      for (const auto& [t, hz] : defaults) topics += (topics.empty() ? "" : ", ") + t;
      throw UsageError("--live-rate: '" + item + "' is not TOPIC=HZ with one of the topics " + topics);
    }
    std::string why;
    const std::optional<double> hz = config::parseStrictDouble(item.substr(equals + 1), why);
    if (!hz || *hz < 0.0 || *hz > telemetry::kMaxChannelRateHz) {
      throw UsageError("--live-rate: " + item + ": the rate must be a decimal number in [0, 500] (messages per "
                       "simulated second)");
    }
    rates[topic] = *hz;
  }
  source_ = std::make_unique<PatRunLiveSource>(rates, "");
  telemetry::TelemetryServerSettings settings;
  settings.address = where.address;
  settings.port = where.port;
  settings.max_clients = static_cast<int>(o.max_clients);
  settings.name = "pat-sim";
  settings.on_event = [](const std::string& line) {
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  };
  server_ = std::make_unique<telemetry::TelemetryServer>(std::move(settings), *source_);
  if (const std::string e = server_->start(); !e.empty()) throw UsageError("--live: " + e);
  std::printf("live: Foxglove WebSocket (foxglove.websocket.v1) on ws://%s:%d, at most %lld clients; the run is paced "
              "at real time\n",
              where.address.c_str(), server_->port(), o.max_clients);
  std::fflush(stdout);
}

LiveView::~LiveView() { stop(); }

void LiveView::frame(const PatRunFrame& f) {
  source_->offer(f);
  const auto now = std::chrono::steady_clock::now();
  if (!started_clock_) {
    start_ = now - std::chrono::nanoseconds(f.time_ns);
    started_clock_ = true;
  }
  std::this_thread::sleep_until(start_ + std::chrono::nanoseconds(f.time_ns));
}

void LiveView::stop() {
  if (!server_) return;
  server_->stop();
  const telemetry::TelemetryStatus s = server_->status();
  std::printf("live: served %llu connections (%llu refused), published %llu messages, dropped %llu for slow clients, "
              "%llu frames not handed over\n",
              static_cast<unsigned long long>(s.connections), static_cast<unsigned long long>(s.refused),
              static_cast<unsigned long long>(s.published), static_cast<unsigned long long>(s.dropped),
              static_cast<unsigned long long>(s.source_dropped));
  std::fflush(stdout);
  server_.reset();
}

}  // namespace rmpwbc::sim::cli

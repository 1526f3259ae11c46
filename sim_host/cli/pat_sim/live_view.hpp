// pat-sim's live view (step and push with --live [ADDR:]PORT): the run served to Foxglove over its WebSocket protocol
// by firmware/telemetry's server, from the same frames and with the same messages as the MCAP log
// (sim_host/scenarios/pat_run_live_source.hpp), and paced at real time so that a person can watch it. Options:
//   --live [ADDR:]PORT      127.0.0.1 by default (this computer only); port 0: any free one (printed)
//   --live-max-clients N    1..32 (default 4); one more is refused with a reason
//   --live-rate TOPIC=HZ    a channel's messages per simulated second, 0..500 (repeatable; 0: not served)
// Everything is checked, and the server listening, before the simulation starts.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "sim_host/scenarios/pat_run_frame.hpp"

namespace rmpwbc::telemetry {
class TelemetryServer;
}

namespace rmpwbc::sim {
class PatRunLiveSource;
}

namespace rmpwbc::sim::cli {

struct LiveViewOptions {
  std::string listen;  // empty: no live view
  long long max_clients = 4;
  std::vector<std::string> rates;
};
void addLiveViewOptions(CLI::App& app, LiveViewOptions& options);

class LiveView {
 public:
  // Parses the options (UsageError naming the option), starts the server and prints where it listens.
  explicit LiveView(const LiveViewOptions& options);
  ~LiveView();
  LiveView(const LiveView&) = delete;
  LiveView& operator=(const LiveView&) = delete;

  // Every tick's frame, on the simulation's thread: handed to the server without waiting, then the simulation is
  // held back until the frame's simulated time has passed on the wall clock.
  void frame(const PatRunFrame& frame);
  // Ends every client's session ("server shutting down") and prints what was served.
  void stop();

 private:
  std::unique_ptr<PatRunLiveSource> source_;
  std::unique_ptr<telemetry::TelemetryServer> server_;
  bool started_clock_ = false;
  std::chrono::steady_clock::time_point start_{};
};

}  // namespace rmpwbc::sim::cli

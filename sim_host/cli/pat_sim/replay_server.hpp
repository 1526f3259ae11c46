// A tiny HTTP/1.0 file server on 127.0.0.1 for the replay page (pat-sim view): GET of the page's files from one
// folder and of one run log as /run.mcap. One connection at a time, `Connection: close`; only files in the page
// folder (no "..", no hidden files) and the run are served, everything else is 404. Host tool, not firmware.
#pragma once

#include <atomic>
#include <string>

namespace rmpwbc::sim {

struct ReplayServerSettings {
  std::string page_folder;  // index.html, replay.js
  std::string run_file;     // served as /run.mcap
  int port = 8765;          // 0: any free port (the bound one is reported by onListening)
};

// Binds and serves until `stop` becomes true (checked every 100 ms). Calls on_listening(port) once bound.
// Returns an error sentence (bind failed, ...) or empty after a stop.
std::string serveReplay(const ReplayServerSettings& settings, const std::atomic<bool>& stop,
                        void (*on_listening)(int port, const ReplayServerSettings& settings));

}  // namespace rmpwbc::sim

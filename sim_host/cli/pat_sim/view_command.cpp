// pat-sim view RUN.mcap: serves the 3D replay page (tools/replay, bundled into <build>/replay) and the run on
// http://127.0.0.1:<port>/ until SIGINT/SIGTERM.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "sim_host/cli/pat_sim/commands.hpp"
#include "sim_host/cli/pat_sim/replay_server.hpp"

namespace rmpwbc::sim::cli {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void onSignal(int /*signal*/) { g_stop.store(true); }

void announce(int port, const ReplayServerSettings& s) {
  std::printf("pat-sim view: serving %s on http://127.0.0.1:%d/ (the page: %s; Ctrl-C stops)\n", s.run_file.c_str(),
              port, s.page_folder.c_str());
  std::fflush(stdout);
}

}  // namespace

Command addViewCommand(CLI::App& root) {
  CLI::App* app = root.add_subcommand("view", "serve the 3D replay page of a run log (pat-sim step|push --log FILE) "
                                              "on localhost: open the printed address in a browser");
  auto s = std::make_shared<ReplayServerSettings>();
  s->page_folder = RMPWBC_REPLAY_PAGE;
  app->add_option("run", s->run_file, "the run's MCAP log")->required()->type_name("RUN.mcap");
  auto port_value = std::make_shared<long long>(8765);
  addInteger(*app, "--port", *port_value, "TCP port on 127.0.0.1 (default 8765; 0: any free port)", 0, 65535);
  app->add_option("--page", s->page_folder, "the bundled page folder (default: this build's replay/)")
      ->type_name("FOLDER");
  return {app, [s, port_value] {
            s->port = static_cast<int>(*port_value);
            std::ifstream run(s->run_file, std::ios::binary);
            char magic[8] = {};
            if (!run || !run.read(magic, 8) || std::string(magic + 1, 4) != "MCAP") {
              throw UsageError(s->run_file + ": not an MCAP file (write one with pat-sim step|push --log FILE)");
            }
            if (!std::filesystem::exists(std::filesystem::path(s->page_folder) / "index.html")) {
              throw UsageError("--page " + s->page_folder + ": no index.html (build the target replay_page)");
            }
            std::signal(SIGINT, onSignal);
            std::signal(SIGTERM, onSignal);
            const std::string e = serveReplay(*s, g_stop, announce);
            if (!e.empty()) throw UsageError(e);
            return 0;
          }};
}

}  // namespace rmpwbc::sim::cli

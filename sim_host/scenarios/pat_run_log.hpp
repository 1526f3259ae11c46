// A Pat simulation run as an MCAP file for Foxglove (firmware/log/): the robot's transforms, joint states,
// sensors, estimate vs truth, controller status, feet, timing, and a 3D scene (capsules, footholds, the active
// stepping region, the push). The channels and their messages are pat_run_messages.hpp's (shared with the live
// view); every channel but /robot_description has one message per control tick, /scene one per
// `scene_every_ticks` ticks. Times: simulated time in ns from the run's start (log and publish time alike).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "sim_host/scenarios/pat_run_frame.hpp"
#include "sim_host/scenarios/pat_run_messages.hpp"

namespace rmpwbc::log {
class McapWriter;
}

namespace rmpwbc::sim {

struct PatRunLogSettings {
  std::string urdf_path;  // published on /robot_description; empty: the source tree's codegen/robots/pat.urdf
  int scene_every_ticks = 5;                       // 100 Hz at Pat's 500 Hz control
};

class PatRunLog {
 public:
  // Opens `path` and writes the schemas, channels and the robot description. Throws std::runtime_error.
  PatRunLog(const std::string& path, const PatRunLogSettings& settings);
  ~PatRunLog();
  PatRunLog(const PatRunLog&) = delete;
  PatRunLog& operator=(const PatRunLog&) = delete;

  void record(const PatRunFrame& frame);
  // Writes the summary and closes; throws std::runtime_error on an I/O error.
  void close();
  [[nodiscard]] std::uint64_t messageCount() const;

 private:
  std::unique_ptr<log::McapWriter> writer_;
  PatRunLogSettings settings_;
  std::string path_;
  std::array<std::uint16_t, kPatRunChannels> ids_{};  // the log's channel id per PatRunChannel (0: not yet)
};

}  // namespace rmpwbc::sim

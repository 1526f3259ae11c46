// pat-sim's frames for the live view (firmware/telemetry/): the simulation offers every tick's PatRunFrame
// (offer(): one copy into a lock-free ring, never waiting; a full ring drops the frame and counts it), and the
// telemetry server's thread takes them every poll and encodes, for each channel a client subscribes to and at the
// channel's rate (per second of simulated time), the same JSON as the MCAP run log (pat_run_messages.hpp).
// /robot_description is latched: each client gets the URDF when it subscribes. While nobody subscribes, offer()
// does not even copy.
#pragma once

#include <array>
#include <atomic>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "firmware/telemetry/telemetry_source.hpp"
#include "hal/rt/spsc_ring.hpp"
#include "sim_host/scenarios/pat_run_frame.hpp"
#include "sim_host/scenarios/pat_run_messages.hpp"

namespace rmpwbc::sim {

// Messages per second of simulated time per topic, the default of pat-sim --live (pat-sim --live-rate TOPIC=HZ
// changes one). /robot_description has no rate (latched).
std::map<std::string, double> defaultLiveRates();

class PatRunLiveSource final : public telemetry::TelemetrySource {
 public:
  using FrameRing = hal::rt::SpscRing<PatRunFrame, 256>;  // half a simulated second at 500 Hz

  // rates: by topic (every topic but /robot_description; defaultLiveRates() for those not given); urdf_path:
  // empty for the source tree's codegen/robots/pat.urdf. Throws std::runtime_error when it cannot be read.
  PatRunLiveSource(const std::map<std::string, double>& rates, const std::string& urdf_path);

  void offer(const PatRunFrame& frame);  // the simulation's thread (the ring's producer)

  [[nodiscard]] const std::vector<telemetry::TelemetryChannel>& channels() const override { return channels_; }
  void poll(telemetry::TelemetryPublisher& publisher) override;  // the server's thread (the ring's consumer)
  [[nodiscard]] std::uint64_t droppedRecords() const override { return ring_->dropped(); }

 private:
  std::vector<telemetry::TelemetryChannel> channels_;  // patRunChannels() order
  std::unique_ptr<FrameRing> ring_;
  std::atomic<bool> wanted_{false};
  PatRunFrame scratch_{};  // the frame being encoded (the server's thread only)
};

}  // namespace rmpwbc::sim

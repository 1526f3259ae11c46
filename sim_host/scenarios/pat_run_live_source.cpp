#include "sim_host/scenarios/pat_run_live_source.hpp"

namespace rmpwbc::sim {

std::map<std::string, double> defaultLiveRates() {
  return {{"/tf", 50.0},       {"/joint_states", 50.0},       {"/sensors", 20.0}, {"/base_state", 20.0},
          {"/controller/status", 50.0}, {"/feet", 50.0}, {"/timing", 10.0},  {"/scene", 20.0}};
}

PatRunLiveSource::PatRunLiveSource(const std::map<std::string, double>& rates, const std::string& urdf_path)
    : ring_(std::make_unique<FrameRing>()) {
  const std::map<std::string, double> defaults = defaultLiveRates();
  for (const PatRunChannelInfo& info : patRunChannels()) {
    const log::schemas::NamedSchema& schema = info.schema();
    telemetry::TelemetryChannel c;
    c.topic = info.topic;
    c.schema_name = std::string(schema.name);
    c.schema = std::string(schema.json);
    if (info.channel == PatRunChannel::kRobotDescription) {
      c.latched = robotDescriptionJson(urdf_path.empty() ? std::string(RMPWBC_PAT_URDF) : urdf_path);
    } else {
      const auto given = rates.find(c.topic);
      c.rate_hz = given != rates.end() ? given->second : defaults.at(c.topic);
    }
    channels_.push_back(std::move(c));
  }
}

void PatRunLiveSource::offer(const PatRunFrame& frame) {
  if (wanted_.load(std::memory_order_relaxed)) ring_->push(frame);
}

void PatRunLiveSource::poll(telemetry::TelemetryPublisher& publisher) {
  wanted_.store(publisher.anySubscriber(), std::memory_order_relaxed);
  PatRunFrame& frame = scratch_;
  while (ring_->pop(frame)) {
    for (const PatRunChannelInfo& info : patRunChannels()) {
      if (info.channel == PatRunChannel::kRobotDescription) continue;
      const auto index = static_cast<std::size_t>(info.channel);
      if (publisher.admit(index, frame.time_ns)) {
        publisher.publish(index, frame.time_ns, encodePatRunMessage(info.channel, frame));
      }
    }
  }
}

}  // namespace rmpwbc::sim

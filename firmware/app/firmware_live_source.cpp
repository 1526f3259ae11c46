#include "firmware/app/firmware_live_source.hpp"

namespace rmpwbc::app {

FirmwareLiveSource::FirmwareLiveSource(const std::array<double, kFirmwareChannels>& rates_hz)
    : ring_(std::make_unique<LiveRing>()) {
  for (const FirmwareChannelInfo& c : firmwareChannels()) {
    const log::schemas::NamedSchema& schema = c.schema();
    telemetry::TelemetryChannel channel;
    channel.topic = c.topic;
    channel.schema_name = std::string(schema.name);
    channel.schema = std::string(schema.json);
    channel.rate_hz = rates_hz[static_cast<std::size_t>(c.channel)];
    channels_.push_back(std::move(channel));
  }
}

void FirmwareLiveSource::offer(const TickLogRecord& record) {
  if (wanted_.load(std::memory_order_relaxed)) ring_->push(record);
}

void FirmwareLiveSource::poll(telemetry::TelemetryPublisher& publisher) {
  wanted_.store(publisher.anySubscriber(), std::memory_order_relaxed);
  TickLogRecord& record = scratch_;
  while (ring_->pop(record)) {
    for (const FirmwareChannelInfo& c : firmwareChannels()) {
      const auto index = static_cast<std::size_t>(c.channel);
      if (publisher.admit(index, record.time_ns)) publisher.publish(index, record.time_ns, encoder_.encode(c.channel, record));
    }
  }
}

}  // namespace rmpwbc::app

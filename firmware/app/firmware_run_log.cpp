#include "firmware/app/firmware_run_log.hpp"

namespace rmpwbc::app {

std::string FirmwareRunLog::open(const std::string& path, log::McapWriterOptions options) {
  options.sync_chunks = true;
  writer_.setOptions(options);
  if (std::string e = writer_.open(path, "", "rmpwbc pat-firmware"); !e.empty()) return e;
  for (const FirmwareChannelInfo& c : firmwareChannels()) {
    const log::schemas::NamedSchema& schema = c.schema();
    ids_[static_cast<std::size_t>(c.channel)] =
        writer_.addChannel(writer_.addSchema(schema.name, "jsonschema", schema.json), c.topic, "json");
  }
  encoder_.reset();
  return {};
}

void FirmwareRunLog::record(const TickLogRecord& r) {
  // After a failed write the writer only counts what it cannot write: skip the encoding too.
  if (!writer_.isOpen()) return;
  if (!writer_.error().empty()) {
    writer_.countLost(kFirmwareChannels);
    return;
  }
  const auto t = static_cast<std::uint64_t>(r.time_ns < 0 ? 0 : r.time_ns);
  for (const FirmwareChannelInfo& c : firmwareChannels()) {
    writer_.writeMessage(ids_[static_cast<std::size_t>(c.channel)], t, t, encoder_.encode(c.channel, r));
  }
}

std::string FirmwareRunLog::close() { return writer_.close(); }

}  // namespace rmpwbc::app

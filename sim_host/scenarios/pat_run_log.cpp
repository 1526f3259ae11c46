#include "sim_host/scenarios/pat_run_log.hpp"

#include <stdexcept>

#include "firmware/log/mcap_writer.hpp"
#include "sim_host/scenarios/pat_run_messages.hpp"

namespace rmpwbc::sim {

PatRunLog::PatRunLog(const std::string& path, const PatRunLogSettings& settings)
    : writer_(std::make_unique<log::McapWriter>()), settings_(settings), path_(path) {
  if (const std::string e = writer_->open(path, "", "rmpwbc pat-sim"); !e.empty()) throw std::runtime_error(e);
  auto channel = [&](PatRunChannel c) {
    const PatRunChannelInfo& info = patRunChannels()[static_cast<std::size_t>(c)];
    const log::schemas::NamedSchema& s = info.schema();
    return writer_->addChannel(writer_->addSchema(s.name, "jsonschema", s.json), info.topic, "json");
  };
  const std::uint16_t description = channel(PatRunChannel::kRobotDescription);
  // Every per-tick channel but /scene, in patRunChannels()' order (the log's channel ids).
  for (const PatRunChannelInfo& info : patRunChannels()) {
    if (info.channel == PatRunChannel::kRobotDescription || info.channel == PatRunChannel::kScene) continue;
    ids_[static_cast<std::size_t>(info.channel)] = channel(info.channel);
  }
  const std::string urdf = settings.urdf_path.empty() ? std::string(RMPWBC_PAT_URDF) : settings.urdf_path;
  writer_->writeMessage(description, 0, 0, robotDescriptionJson(urdf));
}

PatRunLog::~PatRunLog() = default;

std::uint64_t PatRunLog::messageCount() const { return writer_->messageCount(); }

void PatRunLog::record(const PatRunFrame& f) {
  const auto ut = static_cast<std::uint64_t>(f.time_ns);
  for (const PatRunChannelInfo& info : patRunChannels()) {
    if (info.channel == PatRunChannel::kRobotDescription || info.channel == PatRunChannel::kScene) continue;
    writer_->writeMessage(ids_[static_cast<std::size_t>(info.channel)], ut, ut, encodePatRunMessage(info.channel, f));
  }
  const auto scene = static_cast<std::size_t>(PatRunChannel::kScene);
  if (ids_[scene] == 0) {
    // /scene is announced with the first frame, when the stepping region is known; its parameters go into the
    // channel's metadata (the figures draw both regions from them).
    const auto& sc = log::schemas::sceneUpdate();
    ids_[scene] = writer_->addChannel(writer_->addSchema(sc.name, "jsonschema", sc.json), "/scene", "json",
                                      sceneMetadata(f));
  }
  if (settings_.scene_every_ticks > 0 && f.tick % static_cast<std::uint64_t>(settings_.scene_every_ticks) == 0) {
    writer_->writeMessage(ids_[scene], ut, ut, encodePatRunMessage(PatRunChannel::kScene, f));
  }
}

void PatRunLog::close() {
  if (const std::string e = writer_->close(); !e.empty()) {
    throw std::runtime_error(e + "; " + std::to_string(writer_->lostMessages()) + " messages lost, " +
                             std::to_string(writer_->messageCount()) + " in the file (pat-log recover reads them)");
  }
}

}  // namespace rmpwbc::sim

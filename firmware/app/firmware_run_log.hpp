// pat-firmware's log as MCAP (log.path ending in .mcap), written by the non-real-time thread from the control
// thread's TickLogRecords (the tick only fills the fixed-size record; all encoding happens here). The channels
// (firmware_messages.hpp) read like pat-sim's (sim_host/scenarios/pat_run_log.hpp) where the robot has the data,
// and like the live view's (firmware_live_source.hpp): the same encoder.
// One message per channel per logged record (log.every_ticks). Times: the robot clock (ns). Chunk size, chunk
// duration and compression come from the robot configuration (log.chunk_bytes, log.chunk_seconds,
// log.compression); every chunk is flushed and fdatasync'ed, so a power loss keeps all closed chunks.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "firmware/app/firmware_messages.hpp"
#include "firmware/app/tick_log_record.hpp"
#include "firmware/log/mcap_writer.hpp"

namespace rmpwbc::app {

class FirmwareRunLog {
 public:
  // Returns an error sentence, or empty. options.sync_chunks is set here (the robot's log must survive a power
  // loss).
  std::string open(const std::string& path, log::McapWriterOptions options);
  void record(const TickLogRecord& r);
  std::string close();
  [[nodiscard]] bool isOpen() const { return writer_.isOpen(); }
  // The writer's state for the operator's status: messages, chunks, bytes; after a failed write the error and the
  // messages lost since (the log stops; the control thread never notices).
  [[nodiscard]] const log::McapWriter& writer() const { return writer_; }

 private:
  log::McapWriter writer_;
  std::array<std::uint16_t, kFirmwareChannels> ids_{};
  FirmwareMessageEncoder encoder_;
};

}  // namespace rmpwbc::app

// Recovery of a cut or damaged MCAP file (`pat-log recover IN OUT`): every schema, channel and message the scanner
// finds (firmware/log/mcap_scanner.hpp: the complete, CRC-valid chunks and any complete records outside chunks,
// up to the cut or to Data End) is written again by the chunked writer into OUT, with its ids and sequence
// numbers, so OUT is a complete file with message indexes, chunk indexes, statistics and a summary. Indexes, the
// summary and attachments or metadata of IN are not carried over (the writer rebuilds the indexes).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "firmware/log/mcap_scanner.hpp"
#include "firmware/log/mcap_writer.hpp"

namespace rmpwbc::log {

struct RecoveryOptions {
  McapWriterOptions writer;
  bool overwrite = false;  // replace an existing OUT (never IN itself)
};

struct RecoveryReport {
  std::string error;    // empty: OUT was written
  McapScanResult scan;  // what IN held and where its readable part ended
  std::uint64_t messages_written = 0, chunks_written = 0, bytes_written = 0;
  // Messages on a channel the file never defined, or whose schema it never defined (lost with a damaged chunk).
  std::uint64_t orphan_messages = 0;
  std::vector<std::string> notes;  // definitions that conflicted or were incomplete
};

RecoveryReport recoverMcap(const std::string& in, const std::string& out, const RecoveryOptions& options);

}  // namespace rmpwbc::log

// Reads an MCAP file front to back the way a streaming reader does, and keeps going where a strict one would
// stop: a file cut at any byte (no Data End, no summary) yields every record before the cut; a chunk whose
// compressed data or CRC is damaged is dropped whole (none of its messages, even if some would parse) and the
// scan goes on with the record after it, whose position the chunk's length field still gives. The scan stops at
// Data End, at a cut, or at a record whose length cannot be right (longer than the rest of the file or than
// kMaxRecordBytes), and says where and why.
//
// Used by `pat-log recover` and `pat-log info` (firmware/log/mcap_recovery.hpp, tools/pat_log/). Non-real-time
// code: it allocates one buffer per record (the largest record read so far) and one per decompressed chunk.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace rmpwbc::log {

// A record or a chunk's records larger than this is taken as damage, not data (the writer's chunks are at most
// 64 MiB).
inline constexpr std::uint64_t kMaxRecordBytes = 1ull << 30;

class McapScanVisitor {
 public:
  virtual ~McapScanVisitor() = default;
  virtual void header(std::string_view /*profile*/, std::string_view /*library*/) {}
  virtual void schema(std::uint16_t /*id*/, std::string_view /*name*/, std::string_view /*encoding*/,
                      std::string_view /*data*/) {}
  virtual void channel(std::uint16_t /*id*/, std::uint16_t /*schema_id*/, std::string_view /*topic*/,
                       std::string_view /*message_encoding*/, const std::map<std::string, std::string>& /*metadata*/) {}
  virtual void message(std::uint16_t /*channel_id*/, std::uint32_t /*sequence*/, std::uint64_t /*log_time_ns*/,
                       std::uint64_t /*publish_time_ns*/, std::string_view /*data*/) {}
};

struct McapScanResult {
  // Empty when the file is MCAP (the magic, then a Header record); else why not, or why it cannot be read.
  std::string error;
  std::uint64_t file_size = 0;
  std::string profile, library;  // the Header's
  // Where the data section's complete records end (the next byte is the cut, Data End, or the damage).
  std::uint64_t good_end = 0;
  bool data_end = false;  // the scan reached the Data End record
  std::string stop;       // why the scan stopped before Data End ("" when it reached it)
  // A complete summary: the closing magic, a Footer pointing at a summary inside the file.
  bool indexed = false;
  std::uint64_t chunks = 0;          // complete, CRC-valid chunks read
  std::uint64_t dropped_chunks = 0;  // complete but damaged chunks left out
  std::uint64_t messages = 0;        // Message records handed to the visitor (in chunks and outside)
  std::uint64_t compressed_bytes = 0, uncompressed_bytes = 0;  // of the chunks read
  std::map<std::string, std::uint64_t> chunk_compressions;    // chunks read per compression ("" = none)
  std::uint64_t skipped_records = 0;  // attachments, metadata, indexes, unknown opcodes: not handed on
  std::vector<std::string> problems;  // each dropped chunk and skipped unknown record, at most kMaxProblems
  static constexpr std::size_t kMaxProblems = 20;
};

McapScanResult scanMcap(const std::string& path, McapScanVisitor& visitor);
// The same over an open stream of `size` bytes (seekable: the summary check reads the end), e.g. fmemopen's.
McapScanResult scanMcapStream(std::FILE* stream, std::uint64_t size, McapScanVisitor& visitor);

}  // namespace rmpwbc::log

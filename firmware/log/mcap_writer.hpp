// Writes a chunked, indexed MCAP file (https://mcap.dev/spec, version 0) that Foxglove can seek in:
//
//   magic, Header,
//   Schema and Channel records as they are added (outside chunks, so that a damaged chunk loses no definition),
//   Chunk (Message records, compressed with zstd by default), then one Message Index per channel in that chunk,
//   ... more chunks ...,
//   Data End (CRC-32 of the data section),
//   summary: every Schema, every Channel, one Chunk Index per chunk, one Statistics record,
//   one Summary Offset per summary group, Footer (CRC-32 of the summary), magic.
//
// A chunk is closed (compressed, written, flushed to the operating system) when its uncompressed records reach
// chunk_bytes, and before a message whose log time is chunk_duration_ns or more after the chunk's first one. A
// file cut at any byte (killed process, power loss with sync_chunks, full disk) therefore holds every chunk
// closed before the cut intact, and a streaming reader reads them; `pat-log recover` turns such a file into a
// complete indexed one (firmware/log/mcap_recovery.hpp).
//
// Memory, fixed: the open chunk's records (chunk_bytes plus a 64 KiB margin, reserved at open), the compressor's
// output buffer (zstd's bound of the largest chunk) and its context (0.58 MB at level 1), the open chunk's message
// index entries (16 bytes per message), and the summary's Chunk Index records, one per closed chunk (about 150
// bytes with pat-firmware's 7 channels), encoded as they close: up to index_memory_bytes (64 KiB) in memory, the
// rest spilled to an unlinked temporary file beside the log (O_TMPFILE; else tmpfile()) that close() copies into
// the summary. So the memory does not grow with the log's length (an hour of pat-firmware's log is about 9,500
// chunks, 1.4 MB of Chunk Index records, which were once held in memory and made the writer grow 2.5 MB an hour;
// the one-hour soak, docs/results/soak-1h). The file is byte for byte the same whether the index spilled or not.
//
// Not for the control tick: it allocates, compresses and writes a file. Errors: open() returns a sentence. A
// failed write (e.g. ENOSPC) stops the log: error() says why, the messages of a chunk that did not reach the file
// and every later one are counted in lostMessages(), nothing more is written, close() returns the error.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "firmware/log/mcap_compression.hpp"

namespace rmpwbc::log {

struct McapWriterOptions {
  std::uint64_t chunk_bytes = 1u << 20;            // uncompressed records per chunk (1 MiB)
  std::uint64_t chunk_duration_ns = 500'000'000;   // log time per chunk (0.5 s)
  mcap::Compression compression = mcap::Compression::kZstd;
  int zstd_level = mcap::kDefaultZstdLevel;
  // fdatasync after every chunk: what reached the writer survives a power loss, not only a killed process.
  bool sync_chunks = false;
  // The summary's Chunk Index records kept in memory before they spill to a temporary file (0: spill each one).
  std::uint64_t index_memory_bytes = 64u << 10;
};
// The ranges the configuration files and command lines accept: a chunk of at least 4 KiB (smaller ones cost more
// index than they save in seeking), at most 64 MiB (the writer's memory); at least 10 ms, at most 1 s of log
// time (a cut file loses at most that much of the log).
inline constexpr std::uint64_t kMinChunkBytes = 4096, kMaxChunkBytes = 64u << 20;
inline constexpr double kMinChunkSeconds = 0.01, kMaxChunkSeconds = 1.0;

class McapWriter {
 public:
  McapWriter() = default;
  explicit McapWriter(const McapWriterOptions& options) : options_(options) {}
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Takes effect at the next open().
  void setOptions(const McapWriterOptions& options) { options_ = options; }
  [[nodiscard]] const McapWriterOptions& options() const { return options_; }

  // Creates (truncates) `path` and writes the magic and the Header record. Returns an error sentence, or empty.
  std::string open(const std::string& path, std::string_view profile = "", std::string_view library = "rmpwbc");
  // The same on a stream the caller opened (the writer closes it); `name` is used in error sentences. For tests
  // that inject write faults (fopencookie).
  std::string openStream(std::FILE* file, const std::string& name, std::string_view profile = "",
                         std::string_view library = "rmpwbc");
  [[nodiscard]] bool isOpen() const { return file_ != nullptr; }

  // A schema (e.g. name "foxglove.FrameTransforms", encoding "jsonschema", data = the JSON Schema text). Ids start
  // at 1 (0 means "no schema" in MCAP).
  std::uint16_t addSchema(std::string_view name, std::string_view encoding, std::string_view data);
  // A channel on `topic` whose messages use `schema_id` (0: none) and `message_encoding` (e.g. "json").
  std::uint16_t addChannel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                           const std::map<std::string, std::string>& metadata = {});
  // The same with the id given (a recovered file keeps its ids). Returns an error sentence (id 0, or taken), or
  // empty.
  std::string defineSchema(std::uint16_t id, std::string_view name, std::string_view encoding, std::string_view data);
  std::string defineChannel(std::uint16_t id, std::uint16_t schema_id, std::string_view topic,
                            std::string_view message_encoding, const std::map<std::string, std::string>& metadata);

  // One message; times in ns (log time: when it was recorded; publish time: when it was produced). The channel
  // must exist (else the message is refused and counted in refusedMessages()). Sequence numbers count up per
  // channel from 0; writeMessageWithSequence keeps a given one.
  void writeMessage(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                    std::string_view data);
  void writeMessageWithSequence(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                                std::uint64_t publish_time_ns, std::string_view data);

  // Messages a caller dropped without encoding them because error() is set, counted as lost.
  void countLost(std::uint64_t messages) { lost_ += messages; }
  // Closes the open chunk now (it holds messages that should reach the file before a pause). Returns error().
  std::string flush();
  // Closes the open chunk, writes Data End, the summary and the footer, closes the file. Returns an error
  // sentence, or empty.
  std::string close();

  // Messages in the file or in the open chunk; refused: no such channel; lost: not in the file because of error().
  [[nodiscard]] std::uint64_t messageCount() const { return written_messages_ + chunk_messages_; }
  [[nodiscard]] std::uint64_t refusedMessages() const { return refused_; }
  [[nodiscard]] std::uint64_t lostMessages() const { return lost_; }
  [[nodiscard]] std::uint64_t chunkCount() const { return chunk_count_; }
  [[nodiscard]] std::uint64_t bytesWritten() const { return offset_; }
  [[nodiscard]] std::uint64_t uncompressedChunkBytes() const { return uncompressed_bytes_; }
  [[nodiscard]] std::uint64_t compressedChunkBytes() const { return compressed_bytes_; }
  // Chunk Index bytes moved to the temporary file so far (tests).
  [[nodiscard]] std::uint64_t spilledIndexBytes() const { return index_spilled_bytes_; }
  // Empty while every write succeeded.
  [[nodiscard]] const std::string& error() const { return error_; }

 private:
  struct Schema {
    std::uint16_t id = 0;
    std::string name, encoding, data;
  };
  struct Channel {
    std::uint16_t id = 0, schema_id = 0;
    std::string topic, encoding;
    std::map<std::string, std::string> metadata;
    std::uint64_t messages = 0;  // in closed chunks
    std::uint32_t next_sequence = 0;
    std::vector<std::pair<std::uint64_t, std::uint64_t>> chunk_entries;  // (log time, offset) in the open chunk
  };

  std::string start(std::FILE* file, const std::string& name, std::string_view profile, std::string_view library);
  void closeChunk();
  void appendMessage(Channel& c, std::uint32_t sequence, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                     std::string_view data);
  void writeSchemaRecord(const Schema& s);
  void writeChannelRecord(const Channel& c);
  void writeSummary();
  void spillIndex();
  void closeIndexSpill();
  void writeBytes(const void* data, std::size_t size);
  void writeScratch() { writeBytes(scratch_.data(), scratch_.size()); }
  void fail(const std::string& what);

  McapWriterOptions options_;
  std::FILE* file_ = nullptr;
  std::string path_;
  std::string error_;
  std::string scratch_;        // records outside chunks, encoded before they are written
  std::string chunk_records_;  // the open chunk's records, uncompressed
  std::unique_ptr<mcap::ChunkCompressor> compressor_;
  std::uint64_t offset_ = 0;     // bytes written so far
  std::uint32_t crc_state_ = 0;  // running CRC over the data section or the summary (whichever is being written)
  std::vector<Schema> schemas_;    // by id - 1; id 0 = unused slot
  std::vector<Channel> channels_;  // by id - 1; id 0 = unused slot
  std::string spill_dir_;          // where the index spill file goes (the log's directory; empty: tmpfile())
  std::string index_records_;      // encoded Chunk Index records not yet spilled
  std::FILE* index_spill_ = nullptr;
  std::uint64_t index_spilled_bytes_ = 0;
  std::uint64_t chunk_count_ = 0, first_chunk_time_ = 0, last_chunk_time_ = 0;
  std::uint64_t chunk_start_time_ = 0, chunk_end_time_ = 0, chunk_messages_ = 0;
  std::uint64_t written_messages_ = 0, refused_ = 0, lost_ = 0;
  std::uint64_t uncompressed_bytes_ = 0, compressed_bytes_ = 0;
};

}  // namespace rmpwbc::log

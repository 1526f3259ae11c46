// Writes an MCAP file (https://mcap.dev/spec, version 0) without chunks: magic, Header, then Schema, Channel and
// Message records in the data section as they come, Data End (with the data section's CRC-32), a summary section
// (every Schema and Channel again, one Statistics record with the message counts per channel and the time range),
// Summary Offset records pointing at each summary group, the Footer (with the summary's CRC-32) and the closing
// magic. Readers that stream (Foxglove, @mcap/core's McapStreamReader) read it front to back; readers that seek
// find the schemas, channels and counts in the summary.
//
// Not for the control tick: it allocates, buffers and writes a file. Errors: open() returns a sentence; after an
// I/O error every later call is ignored and close() returns the error.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace rmpwbc::log {

class McapWriter {
 public:
  McapWriter() = default;
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Creates (truncates) `path` and writes the magic and the Header record. Returns an error sentence, or empty.
  std::string open(const std::string& path, std::string_view profile = "", std::string_view library = "rmpwbc");
  [[nodiscard]] bool isOpen() const { return file_ != nullptr; }

  // A schema (e.g. name "foxglove.FrameTransforms", encoding "jsonschema", data = the JSON Schema text). Ids start
  // at 1 (0 means "no schema" in MCAP).
  std::uint16_t addSchema(std::string_view name, std::string_view encoding, std::string_view data);
  // A channel on `topic` whose messages use `schema_id` (0: none) and `message_encoding` (e.g. "json").
  std::uint16_t addChannel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                           const std::map<std::string, std::string>& metadata = {});
  // One message; times in ns (log time: when it was recorded; publish time: when it was produced). The channel
  // must exist (else the message is refused and counted in refusedMessages()).
  void writeMessage(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                    std::string_view data);

  // Writes Data End, the summary and the footer, closes the file. Returns an error sentence, or empty.
  std::string close();

  [[nodiscard]] std::uint64_t messageCount() const { return message_count_; }
  [[nodiscard]] std::uint64_t refusedMessages() const { return refused_; }

 private:
  struct Schema {
    std::uint16_t id;
    std::string name, encoding, data;
  };
  struct Channel {
    std::uint16_t id, schema_id;
    std::string topic, encoding;
    std::map<std::string, std::string> metadata;
    std::uint64_t messages = 0;
    std::uint32_t next_sequence = 0;
  };

  // Record encoding into scratch_ (opcode, u64 length, fields, little-endian), then out to the file.
  void beginRecord(std::uint8_t opcode);
  void putU8(std::uint8_t v) { scratch_.push_back(static_cast<char>(v)); }
  void putU16(std::uint16_t v);
  void putU32(std::uint32_t v);
  void putU64(std::uint64_t v);
  void putString(std::string_view s);  // u32 length + bytes (also MCAP's length-prefixed "bytes")
  void putRaw(std::string_view s) { scratch_.append(s.data(), s.size()); }
  void endRecord();  // patches the length and writes the record
  void putSchemaRecord(const Schema& s);
  void putChannelRecord(const Channel& c);
  void writeBytes(const void* data, std::size_t size);

  std::FILE* file_ = nullptr;
  std::string path_;
  std::string error_;
  std::string scratch_;
  std::uint64_t offset_ = 0;      // bytes written so far
  std::uint32_t crc_state_ = 0;   // running CRC over the data section or the summary (whichever is being written)
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::uint64_t message_count_ = 0, refused_ = 0;
  std::uint64_t first_time_ = 0, last_time_ = 0;
};

}  // namespace rmpwbc::log

#include "firmware/log/mcap_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "firmware/log/crc32.hpp"
#include "firmware/log/mcap_format.hpp"
#include "firmware/log/mcap_record_encoding.hpp"

namespace rmpwbc::log {

using namespace mcap;  // the format's opcodes and encoders

McapWriter::~McapWriter() {
  if (file_ != nullptr) close();
}

std::string McapWriter::open(const std::string& path, std::string_view profile, std::string_view library) {
  if (file_ != nullptr) return "mcap " + path + ": the writer is already open (" + path_ + ")";
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) return "mcap " + path + ": " + std::strerror(errno);
  const std::size_t slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
  std::string e = start(file, path, profile, library);
  spill_dir_ = dir;
  return e;
}

std::string McapWriter::openStream(std::FILE* file, const std::string& name, std::string_view profile,
                                   std::string_view library) {
  if (file_ != nullptr) {
    if (file != nullptr) std::fclose(file);
    return "mcap " + name + ": the writer is already open (" + path_ + ")";
  }
  if (file == nullptr) return "mcap " + name + ": no stream";
  return start(file, name, profile, library);
}

std::string McapWriter::start(std::FILE* file, const std::string& name, std::string_view profile,
                              std::string_view library) {
  file_ = file;
  path_ = name;
  error_.clear();
  offset_ = 0;
  schemas_.clear();
  channels_.clear();
  closeIndexSpill();
  spill_dir_.clear();
  index_records_.clear();
  index_records_.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(options_.index_memory_bytes, 1u << 20)) + 1024);
  index_spilled_bytes_ = chunk_count_ = first_chunk_time_ = last_chunk_time_ = 0;
  chunk_records_.clear();
  chunk_messages_ = written_messages_ = refused_ = lost_ = 0;
  uncompressed_bytes_ = compressed_bytes_ = 0;
  options_.chunk_bytes = std::clamp(options_.chunk_bytes, std::uint64_t{1}, kMaxChunkBytes);
  // The chunk buffer is allocated once: a chunk closes as soon as it reaches chunk_bytes, so it only outgrows this
  // by a message larger than the margin.
  chunk_records_.reserve(static_cast<std::size_t>(options_.chunk_bytes) + (64u << 10));
  if (!compressor_ || compressor_->compression() != options_.compression) {
    compressor_ = std::make_unique<ChunkCompressor>(options_.compression, options_.zstd_level);
  }
  // The data section's CRC covers everything before the Data End record, the leading magic included.
  crc_state_ = kCrc32Init;
  writeBytes(kMagic, kMagicSize);
  scratch_.clear();
  const std::size_t header = beginRecord(scratch_, kHeader);
  putString(scratch_, profile);
  putString(scratch_, library);
  endRecord(scratch_, header);
  writeScratch();
  if (error_.empty() && std::fflush(file_) != 0) fail("write failed");
  if (!error_.empty()) {
    std::fclose(file_);  // a file that cannot take its header is not open
    file_ = nullptr;
  }
  return error_;
}

std::uint16_t McapWriter::addSchema(std::string_view name, std::string_view encoding, std::string_view data) {
  if (schemas_.size() >= 0xFFFFu) return 0;
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  defineSchema(id, name, encoding, data);
  return id;
}

std::uint16_t McapWriter::addChannel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                                     const std::map<std::string, std::string>& metadata) {
  if (channels_.size() >= 0xFFFFu) return 0;
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  defineChannel(id, schema_id, topic, message_encoding, metadata);
  return id;
}

std::string McapWriter::defineSchema(std::uint16_t id, std::string_view name, std::string_view encoding,
                                     std::string_view data) {
  if (id == 0) return "schema id 0 is reserved (no schema)";
  if (id <= schemas_.size() && schemas_[id - 1u].id != 0) return "schema id " + std::to_string(id) + " is taken";
  if (schemas_.size() < id) schemas_.resize(id);
  Schema& s = schemas_[id - 1u];
  s = Schema{id, std::string(name), std::string(encoding), std::string(data)};
  if (file_ != nullptr) writeSchemaRecord(s);
  return {};
}

std::string McapWriter::defineChannel(std::uint16_t id, std::uint16_t schema_id, std::string_view topic,
                                      std::string_view message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  if (id == 0) return "channel id 0 is not a channel";
  if (id <= channels_.size() && channels_[id - 1u].id != 0) return "channel id " + std::to_string(id) + " is taken";
  if (channels_.size() < id) channels_.resize(id);
  Channel& c = channels_[id - 1u];
  c = Channel{};
  c.id = id;
  c.schema_id = schema_id;
  c.topic = std::string(topic);
  c.encoding = std::string(message_encoding);
  c.metadata = metadata;
  if (file_ != nullptr) writeChannelRecord(c);
  return {};
}

void McapWriter::writeMessage(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                              std::string_view data) {
  if (channel_id == 0 || channel_id > channels_.size() || channels_[channel_id - 1u].id == 0) {
    ++refused_;
    return;
  }
  Channel& c = channels_[channel_id - 1u];
  writeMessageWithSequence(channel_id, c.next_sequence, log_time_ns, publish_time_ns, data);
}

void McapWriter::writeMessageWithSequence(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                                          std::uint64_t publish_time_ns, std::string_view data) {
  if (file_ == nullptr || channel_id == 0 || channel_id > channels_.size() || channels_[channel_id - 1u].id == 0) {
    ++refused_;
    return;
  }
  if (!error_.empty()) {
    ++lost_;
    return;
  }
  Channel& c = channels_[channel_id - 1u];
  c.next_sequence = sequence + 1;
  // The duration bound closes the chunk before the message that would make it too long: every closed chunk spans
  // less than chunk_duration_ns of log time.
  if (chunk_messages_ > 0 && log_time_ns >= chunk_start_time_ &&
      log_time_ns - chunk_start_time_ >= options_.chunk_duration_ns) {
    closeChunk();
    if (!error_.empty()) {
      ++lost_;
      return;
    }
  }
  appendMessage(c, sequence, log_time_ns, publish_time_ns, data);
  if (chunk_records_.size() >= options_.chunk_bytes) closeChunk();
}

void McapWriter::appendMessage(Channel& c, std::uint32_t sequence, std::uint64_t log_time_ns,
                               std::uint64_t publish_time_ns, std::string_view data) {
  const std::size_t at = beginRecord(chunk_records_, kMessage);
  putU16(chunk_records_, c.id);
  putU32(chunk_records_, sequence);
  putU64(chunk_records_, log_time_ns);
  putU64(chunk_records_, publish_time_ns);
  putRaw(chunk_records_, data);  // the rest of the record: no length prefix
  endRecord(chunk_records_, at);
  c.chunk_entries.emplace_back(log_time_ns, at);
  if (chunk_messages_ == 0 || log_time_ns < chunk_start_time_) chunk_start_time_ = log_time_ns;
  if (chunk_messages_ == 0 || log_time_ns > chunk_end_time_) chunk_end_time_ = log_time_ns;
  ++chunk_messages_;
}

void McapWriter::closeChunk() {
  if (file_ == nullptr || chunk_messages_ == 0) return;
  const std::uint64_t messages = chunk_messages_;
  auto discard = [&] {
    chunk_records_.clear();
    for (Channel& c : channels_) c.chunk_entries.clear();
    chunk_messages_ = 0;
  };
  if (!error_.empty()) {
    lost_ += messages;
    discard();
    return;
  }
  const std::uint32_t records_crc = crc32(chunk_records_.data(), chunk_records_.size());
  std::string compress_error;
  const auto compressed = compressor_->compress(chunk_records_, compress_error);
  if (!compressed) {
    error_ = "mcap " + path_ + ": " + compress_error;
    lost_ += messages;
    discard();
    return;
  }
  const std::string_view name = compressionName(compressor_->compression());

  const std::uint64_t chunk_offset = offset_;
  const std::uint64_t compressed_size = compressed->size(), uncompressed_size = chunk_records_.size();
  // The Chunk record: its fields, then the (compressed) records themselves, written from the compressor's buffer.
  scratch_.clear();
  const std::uint64_t content = 8 + 8 + 8 + 4 + 4 + name.size() + 8 + compressed->size();
  putU8(scratch_, kChunk);
  putU64(scratch_, content);
  putU64(scratch_, chunk_start_time_);
  putU64(scratch_, chunk_end_time_);
  putU64(scratch_, chunk_records_.size());
  putU32(scratch_, records_crc);
  putString(scratch_, name);
  putU64(scratch_, compressed->size());
  writeScratch();
  writeBytes(compressed->data(), compressed->size());
  const std::uint64_t chunk_length = kRecordPrefixSize + content;
  // Out of the process at every chunk, so a killed process loses at most the open chunk; flushed before the
  // message indexes, so that a failure after this point still leaves the chunk (and its messages) in the file.
  if (error_.empty() && std::fflush(file_) != 0) fail("write failed");
  if (!error_.empty()) {
    lost_ += messages;
    discard();
    return;
  }
  for (Channel& c : channels_) c.messages += c.chunk_entries.size();
  written_messages_ += messages;
  uncompressed_bytes_ += uncompressed_size;
  compressed_bytes_ += compressed_size;

  // One Message Index per channel with messages in the chunk, in channel order, right after the chunk; the
  // summary's Chunk Index record for the chunk, encoded beside them.
  scratch_.clear();
  const std::uint64_t indexes_start = offset_;
  const std::size_t index_at = beginRecord(index_records_, kChunkIndex);
  putU64(index_records_, chunk_start_time_);
  putU64(index_records_, chunk_end_time_);
  putU64(index_records_, chunk_offset);
  putU64(index_records_, chunk_length);
  const auto channels_in_chunk =
      std::count_if(channels_.begin(), channels_.end(), [](const Channel& c) { return !c.chunk_entries.empty(); });
  putU32(index_records_, static_cast<std::uint32_t>(channels_in_chunk * (2 + 8)));
  for (const Channel& c : channels_) {
    if (c.chunk_entries.empty()) continue;
    putU16(index_records_, c.id);
    putU64(index_records_, indexes_start + scratch_.size());
    const std::size_t at = beginRecord(scratch_, kMessageIndex);
    putU16(scratch_, c.id);
    putU32(scratch_, static_cast<std::uint32_t>(c.chunk_entries.size() * 16));
    for (const auto& [time, offset] : c.chunk_entries) {
      putU64(scratch_, time);
      putU64(scratch_, offset);
    }
    endRecord(scratch_, at);
  }
  putU64(index_records_, scratch_.size());  // message_index_length
  putString(index_records_, name);
  putU64(index_records_, compressed_size);
  putU64(index_records_, uncompressed_size);
  endRecord(index_records_, index_at);
  if (chunk_count_ == 0 || chunk_start_time_ < first_chunk_time_) first_chunk_time_ = chunk_start_time_;
  if (chunk_count_ == 0 || chunk_end_time_ > last_chunk_time_) last_chunk_time_ = chunk_end_time_;
  ++chunk_count_;
  writeScratch();
  if (error_.empty() && std::fflush(file_) != 0) fail("write failed");
  if (error_.empty() && options_.sync_chunks) {
    const int fd = fileno(file_);
    if (fd >= 0 && ::fdatasync(fd) != 0 && errno != EINVAL) fail("fdatasync failed");
  }
  if (error_.empty() && index_records_.size() > options_.index_memory_bytes) spillIndex();
  discard();
}

// The Chunk Index records so far to the temporary file (created at the first spill), so that the memory they take
// stays bounded however long the log runs. A failed spill write stops the log like a failed log write: the file
// keeps its chunks (pat-log recover rebuilds their indexes).
void McapWriter::spillIndex() {
  if (index_spill_ == nullptr) {
    if (!spill_dir_.empty()) {
      const int fd = ::open(spill_dir_.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
      if (fd >= 0) {
        index_spill_ = ::fdopen(fd, "w+b");
        if (index_spill_ == nullptr) ::close(fd);
      }
    }
    if (index_spill_ == nullptr) index_spill_ = std::tmpfile();
    if (index_spill_ == nullptr) return;  // no temporary file anywhere: the records stay in memory
  }
  if (std::fwrite(index_records_.data(), 1, index_records_.size(), index_spill_) != index_records_.size()) {
    fail("writing the chunk index to a temporary file failed");
    return;
  }
  index_spilled_bytes_ += index_records_.size();
  index_records_.clear();
}

void McapWriter::closeIndexSpill() {
  if (index_spill_ != nullptr) std::fclose(index_spill_);
  index_spill_ = nullptr;
}

std::string McapWriter::flush() {
  closeChunk();
  return error_;
}

std::string McapWriter::close() {
  if (file_ == nullptr) return error_;
  closeChunk();
  if (error_.empty()) writeSummary();
  closeIndexSpill();
  if (std::fclose(file_) != 0 && error_.empty()) error_ = "mcap " + path_ + ": " + std::strerror(errno);
  file_ = nullptr;
  return error_;
}

void McapWriter::writeSummary() {
  scratch_.clear();
  const std::size_t data_end = beginRecord(scratch_, kDataEnd);
  putU32(scratch_, crc32Final(crc_state_));  // computed over the data section, before this record
  endRecord(scratch_, data_end);
  writeScratch();

  // Summary: schema, channel, chunk index and statistics groups; then one Summary Offset per group.
  const std::uint64_t summary_start = offset_;
  crc_state_ = kCrc32Init;
  struct Group {
    std::uint8_t opcode;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](std::uint8_t opcode, auto&& write_records) {
    const std::uint64_t begin = offset_;
    write_records();
    if (offset_ > begin) groups.push_back({opcode, begin, offset_ - begin});
  };
  group(kSchema, [&] {
    for (const Schema& s : schemas_) {
      if (s.id != 0) writeSchemaRecord(s);
    }
  });
  group(kChannel, [&] {
    for (const Channel& c : channels_) {
      if (c.id != 0) writeChannelRecord(c);
    }
  });
  group(kChunkIndex, [&] {
    // The spilled records first (they are the older chunks), read back in blocks, then those still in memory.
    if (index_spill_ != nullptr && index_spilled_bytes_ > 0) {
      if (std::fflush(index_spill_) != 0 || std::fseek(index_spill_, 0, SEEK_SET) != 0) {
        fail("reading the chunk index back from its temporary file failed");
        return;
      }
      std::uint64_t copied = 0;
      scratch_.resize(64u << 10);
      while (copied < index_spilled_bytes_ && error_.empty()) {
        const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(scratch_.size(), index_spilled_bytes_ - copied));
        if (std::fread(scratch_.data(), 1, want, index_spill_) != want) {
          fail("reading the chunk index back from its temporary file failed");
          return;
        }
        writeBytes(scratch_.data(), want);
        copied += want;
      }
    }
    writeBytes(index_records_.data(), index_records_.size());
  });
  group(kStatistics, [&] {
    const std::uint64_t first = first_chunk_time_, last = last_chunk_time_;
    const auto live_schemas = std::count_if(schemas_.begin(), schemas_.end(), [](const Schema& s) { return s.id != 0; });
    const auto live_channels =
        std::count_if(channels_.begin(), channels_.end(), [](const Channel& c) { return c.id != 0; });
    scratch_.clear();
    const std::size_t at = beginRecord(scratch_, kStatistics);
    putU64(scratch_, written_messages_);
    putU16(scratch_, static_cast<std::uint16_t>(live_schemas));
    putU32(scratch_, static_cast<std::uint32_t>(live_channels));
    putU32(scratch_, 0);  // attachments
    putU32(scratch_, 0);  // metadata records
    putU32(scratch_, static_cast<std::uint32_t>(chunk_count_));
    putU64(scratch_, first);
    putU64(scratch_, last);
    // Map<uint16, uint64>: byte length, then the entries.
    putU32(scratch_, static_cast<std::uint32_t>(live_channels * (2 + 8)));
    for (const Channel& c : channels_) {
      if (c.id == 0) continue;
      putU16(scratch_, c.id);
      putU64(scratch_, c.messages);
    }
    endRecord(scratch_, at);
    writeScratch();
  });
  const std::uint64_t summary_offset_start = offset_;
  scratch_.clear();
  for (const Group& g : groups) {
    const std::size_t at = beginRecord(scratch_, kSummaryOffset);
    putU8(scratch_, g.opcode);
    putU64(scratch_, g.start);
    putU64(scratch_, g.length);
    endRecord(scratch_, at);
  }
  // Footer: its summary CRC covers the summary up to and including the footer's summary_offset_start field.
  putU8(scratch_, kFooter);
  putU64(scratch_, kFooterContentSize);
  putU64(scratch_, summary_start);
  putU64(scratch_, summary_offset_start);
  const std::uint32_t summary_crc = crc32Final(crc32Update(crc_state_, scratch_.data(), scratch_.size()));
  putU32(scratch_, summary_crc);
  putRaw(scratch_, std::string_view(kMagic, kMagicSize));
  writeScratch();
}

void McapWriter::writeSchemaRecord(const Schema& s) {
  scratch_.clear();
  const std::size_t at = beginRecord(scratch_, kSchema);
  putU16(scratch_, s.id);
  putString(scratch_, s.name);
  putString(scratch_, s.encoding);
  putString(scratch_, s.data);
  endRecord(scratch_, at);
  writeScratch();
}

void McapWriter::writeChannelRecord(const Channel& c) {
  scratch_.clear();
  const std::size_t at = beginRecord(scratch_, kChannel);
  putU16(scratch_, c.id);
  putU16(scratch_, c.schema_id);
  putString(scratch_, c.topic);
  putString(scratch_, c.encoding);
  std::uint32_t map_bytes = 0;
  for (const auto& [k, v] : c.metadata) map_bytes += static_cast<std::uint32_t>(8 + k.size() + v.size());
  putU32(scratch_, map_bytes);
  for (const auto& [k, v] : c.metadata) {
    putString(scratch_, k);
    putString(scratch_, v);
  }
  endRecord(scratch_, at);
  writeScratch();
}

void McapWriter::writeBytes(const void* data, std::size_t size) {
  if (file_ == nullptr || !error_.empty()) return;
  if (std::fwrite(data, 1, size, file_) != size) {
    fail("write failed");
    return;
  }
  crc_state_ = crc32Update(crc_state_, data, size);
  offset_ += size;
}

void McapWriter::fail(const std::string& what) {
  const int e = errno;
  error_ = "mcap " + path_ + ": " + what + ": " + (e != 0 ? std::strerror(e) : "short write") + " (logging stopped)";
}

}  // namespace rmpwbc::log

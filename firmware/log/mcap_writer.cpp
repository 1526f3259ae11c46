#include "firmware/log/mcap_writer.hpp"

#include <cerrno>
#include <cstring>

#include "firmware/log/crc32.hpp"

namespace rmpwbc::log {
namespace {

// Opcodes of the records this writer emits (MCAP spec, "Records").
constexpr std::uint8_t kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05,
                       kStatistics = 0x0B, kSummaryOffset = 0x0E, kDataEnd = 0x0F;
constexpr char kMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};

}  // namespace

McapWriter::~McapWriter() {
  if (file_ != nullptr) close();
}

std::string McapWriter::open(const std::string& path, std::string_view profile, std::string_view library) {
  if (file_ != nullptr) return "mcap " + path + ": the writer is already open (" + path_ + ")";
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) return "mcap " + path + ": " + std::strerror(errno);
  path_ = path;
  error_.clear();
  offset_ = 0;
  schemas_.clear();
  channels_.clear();
  message_count_ = refused_ = 0;
  first_time_ = last_time_ = 0;
  // The data section's CRC covers everything before the Data End record, the leading magic included.
  crc_state_ = crc32Update(kCrc32Init, kMagic, sizeof kMagic);
  writeBytes(kMagic, sizeof kMagic);
  beginRecord(kHeader);
  putString(profile);
  putString(library);
  endRecord();
  return error_;
}

std::uint16_t McapWriter::addSchema(std::string_view name, std::string_view encoding, std::string_view data) {
  Schema s{static_cast<std::uint16_t>(schemas_.size() + 1), std::string(name), std::string(encoding), std::string(data)};
  schemas_.push_back(s);
  if (file_ != nullptr) putSchemaRecord(s);
  return s.id;
}

std::uint16_t McapWriter::addChannel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                                     const std::map<std::string, std::string>& metadata) {
  Channel c;
  c.id = static_cast<std::uint16_t>(channels_.size() + 1);
  c.schema_id = schema_id;
  c.topic = std::string(topic);
  c.encoding = std::string(message_encoding);
  c.metadata = metadata;
  channels_.push_back(c);
  if (file_ != nullptr) putChannelRecord(c);
  return c.id;
}

void McapWriter::writeMessage(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                              std::string_view data) {
  if (file_ == nullptr || channel_id == 0 || channel_id > channels_.size()) {
    ++refused_;
    return;
  }
  Channel& c = channels_[channel_id - 1u];
  beginRecord(kMessage);
  putU16(channel_id);
  putU32(c.next_sequence++);
  putU64(log_time_ns);
  putU64(publish_time_ns);
  putRaw(data);  // the rest of the record: no length prefix
  endRecord();
  if (message_count_ == 0 || log_time_ns < first_time_) first_time_ = log_time_ns;
  if (message_count_ == 0 || log_time_ns > last_time_) last_time_ = log_time_ns;
  ++message_count_;
  ++c.messages;
}

std::string McapWriter::close() {
  if (file_ == nullptr) return error_;
  beginRecord(kDataEnd);
  putU32(crc32Final(crc_state_));  // computed over the data section, before this record
  endRecord();

  // Summary: schema group, channel group, statistics group; then one Summary Offset per group.
  const std::uint64_t summary_start = offset_;
  crc_state_ = kCrc32Init;
  struct Group {
    std::uint8_t opcode;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  if (!schemas_.empty()) {
    const std::uint64_t start = offset_;
    for (const Schema& s : schemas_) putSchemaRecord(s);
    groups.push_back({kSchema, start, offset_ - start});
  }
  if (!channels_.empty()) {
    const std::uint64_t start = offset_;
    for (const Channel& c : channels_) putChannelRecord(c);
    groups.push_back({kChannel, start, offset_ - start});
  }
  {
    const std::uint64_t start = offset_;
    beginRecord(kStatistics);
    putU64(message_count_);
    putU16(static_cast<std::uint16_t>(schemas_.size()));
    putU32(static_cast<std::uint32_t>(channels_.size()));
    putU32(0);  // attachments
    putU32(0);  // metadata records
    putU32(0);  // chunks
    putU64(first_time_);
    putU64(last_time_);
    // Map<uint16, uint64>: byte length, then the entries.
    putU32(static_cast<std::uint32_t>(channels_.size() * (2 + 8)));
    for (const Channel& c : channels_) {
      putU16(c.id);
      putU64(c.messages);
    }
    endRecord();
    groups.push_back({kStatistics, start, offset_ - start});
  }
  const std::uint64_t summary_offset_start = offset_;
  for (const Group& g : groups) {
    beginRecord(kSummaryOffset);
    putU8(g.opcode);
    putU64(g.start);
    putU64(g.length);
    endRecord();
  }
  // Footer: its summary CRC covers the summary up to and including the footer's summary_offset_start field.
  scratch_.clear();
  putU8(kFooter);
  putU64(8 + 8 + 4);
  putU64(summary_start);
  putU64(summary_offset_start);
  crc_state_ = crc32Update(crc_state_, scratch_.data(), scratch_.size());
  putU32(crc32Final(crc_state_));
  writeBytes(scratch_.data(), scratch_.size());
  writeBytes(kMagic, sizeof kMagic);

  if (std::fclose(file_) != 0 && error_.empty()) error_ = "mcap " + path_ + ": " + std::strerror(errno);
  file_ = nullptr;
  return error_;
}

void McapWriter::putSchemaRecord(const Schema& s) {
  beginRecord(kSchema);
  putU16(s.id);
  putString(s.name);
  putString(s.encoding);
  putString(s.data);
  endRecord();
}

void McapWriter::putChannelRecord(const Channel& c) {
  beginRecord(kChannel);
  putU16(c.id);
  putU16(c.schema_id);
  putString(c.topic);
  putString(c.encoding);
  std::uint32_t map_bytes = 0;
  for (const auto& [k, v] : c.metadata) map_bytes += static_cast<std::uint32_t>(8 + k.size() + v.size());
  putU32(map_bytes);
  for (const auto& [k, v] : c.metadata) {
    putString(k);
    putString(v);
  }
  endRecord();
}

void McapWriter::beginRecord(std::uint8_t opcode) {
  scratch_.clear();
  putU8(opcode);
  putU64(0);  // length, patched by endRecord
}

void McapWriter::endRecord() {
  const std::uint64_t length = scratch_.size() - 9;
  for (int i = 0; i < 8; ++i) scratch_[static_cast<std::size_t>(1 + i)] = static_cast<char>((length >> (8 * i)) & 0xFFu);
  crc_state_ = crc32Update(crc_state_, scratch_.data(), scratch_.size());
  writeBytes(scratch_.data(), scratch_.size());
}

void McapWriter::putU16(std::uint16_t v) {
  for (int i = 0; i < 2; ++i) putU8(static_cast<std::uint8_t>(v >> (8 * i)));
}
void McapWriter::putU32(std::uint32_t v) {
  for (int i = 0; i < 4; ++i) putU8(static_cast<std::uint8_t>(v >> (8 * i)));
}
void McapWriter::putU64(std::uint64_t v) {
  for (int i = 0; i < 8; ++i) putU8(static_cast<std::uint8_t>(v >> (8 * i)));
}
void McapWriter::putString(std::string_view s) {
  putU32(static_cast<std::uint32_t>(s.size()));
  putRaw(s);
}

void McapWriter::writeBytes(const void* data, std::size_t size) {
  if (file_ == nullptr || !error_.empty()) return;
  if (std::fwrite(data, 1, size, file_) != size) {
    error_ = "mcap " + path_ + ": write failed: " + std::strerror(errno);
    return;
  }
  offset_ += size;
}

}  // namespace rmpwbc::log

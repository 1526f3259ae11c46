#include "firmware/log/mcap_scanner.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include "firmware/log/crc32.hpp"
#include "firmware/log/mcap_compression.hpp"
#include "firmware/log/mcap_format.hpp"

namespace rmpwbc::log {
namespace {

using namespace mcap;

// Reads little-endian fields from a byte range; a read past the end sets ok = false and returns zeros, so a
// record's parser checks once at the end.
class ByteCursor {
 public:
  explicit ByteCursor(std::string_view bytes) : bytes_(bytes) {}
  std::uint64_t le(int n) {
    const std::size_t from = at_;
    if (!take(static_cast<std::size_t>(n))) return 0;
    std::uint64_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(bytes_[from + static_cast<std::size_t>(i)]);
    return v;
  }
  std::uint16_t u16() { return static_cast<std::uint16_t>(le(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(le(4)); }
  std::uint64_t u64() { return le(8); }
  std::string_view bytes(std::uint64_t n) {
    const std::size_t from = at_;
    if (n > bytes_.size() || !take(static_cast<std::size_t>(n))) {
      ok_ = false;
      return {};
    }
    return bytes_.substr(from, static_cast<std::size_t>(n));
  }
  std::string_view string() { return bytes(u32()); }
  std::string_view rest() { return bytes(bytes_.size() - at_); }
  [[nodiscard]] bool ok() const { return ok_; }
  [[nodiscard]] bool done() const { return at_ == bytes_.size(); }

 private:
  bool take(std::size_t n) {
    if (!ok_ || n > bytes_.size() - at_) {
      ok_ = false;
      return false;
    }
    at_ += n;
    return true;
  }
  std::string_view bytes_;
  std::size_t at_ = 0;
  bool ok_ = true;
};

struct SchemaFields {
  std::uint16_t id;
  std::string_view name, encoding, data;
};
struct ChannelFields {
  std::uint16_t id, schema_id;
  std::string_view topic, encoding;
  std::map<std::string, std::string> metadata;
};
struct MessageFields {
  std::uint16_t channel;
  std::uint32_t sequence;
  std::uint64_t log_time, publish_time;
  std::string_view data;
};

bool parseSchema(std::string_view content, SchemaFields& s) {
  ByteCursor c(content);
  s.id = c.u16();
  s.name = c.string();
  s.encoding = c.string();
  s.data = c.string();
  return c.ok();
}

bool parseChannel(std::string_view content, ChannelFields& ch) {
  ByteCursor c(content);
  ch.id = c.u16();
  ch.schema_id = c.u16();
  ch.topic = c.string();
  ch.encoding = c.string();
  ByteCursor map(c.bytes(c.u32()));
  ch.metadata.clear();
  while (c.ok() && map.ok() && !map.done()) {
    const std::string_view k = map.string();
    const std::string_view v = map.string();
    if (map.ok()) ch.metadata.emplace(std::string(k), std::string(v));
  }
  return c.ok() && map.ok();
}

bool parseMessage(std::string_view content, MessageFields& m) {
  ByteCursor c(content);
  m.channel = c.u16();
  m.sequence = c.u32();
  m.log_time = c.u64();
  m.publish_time = c.u64();
  m.data = c.rest();
  return c.ok();
}

// Walks the records of a byte range (a chunk's records): calls f(opcode, content) for each; false when a record's
// prefix or content runs past the end.
template <typename F>
bool forEachRecord(std::string_view records, F&& f) {
  ByteCursor c(records);
  while (!c.done()) {
    const auto opcode = static_cast<std::uint8_t>(c.le(1));
    const std::uint64_t length = c.u64();
    const std::string_view content = c.bytes(length);
    if (!c.ok()) return false;
    if (!f(opcode, content)) return false;
  }
  return true;
}

std::string at(std::uint64_t offset) { return "at byte " + std::to_string(offset); }

class Scanner {
 public:
  Scanner(std::FILE* file, McapScanResult& result, McapScanVisitor& visitor)
      : file_(file), r_(result), visitor_(visitor) {}

  void run() {
    char magic[kMagicSize];
    if (std::fread(magic, 1, kMagicSize, file_) != kMagicSize || std::memcmp(magic, kMagic, kMagicSize) != 0) {
      r_.error = r_.file_size < kMagicSize && std::memcmp(magic, kMagic, static_cast<std::size_t>(r_.file_size)) == 0
                     ? "not a complete MCAP file: it ends inside the magic (" + std::to_string(r_.file_size) + " bytes)"
                     : "not an MCAP file: it does not start with the MCAP magic";
      return;
    }
    offset_ = kMagicSize;
    r_.good_end = offset_;
    std::uint8_t opcode = 0;
    std::string_view content;
    if (!next(opcode, content)) {
      r_.error = "not a complete MCAP file: " + r_.stop;
      return;
    }
    if (opcode != kHeader) {
      r_.error = "not an MCAP file: the first record is " + std::string(opcodeName(opcode)) + ", not a Header";
      return;
    }
    ByteCursor h(content);
    r_.profile = std::string(h.string());
    r_.library = std::string(h.string());
    if (!h.ok()) {
      r_.error = "not an MCAP file: the Header record is malformed";
      return;
    }
    visitor_.header(r_.profile, r_.library);
    r_.good_end = offset_;
    while (next(opcode, content)) {
      const std::uint64_t record_start = record_start_;
      if (opcode == kDataEnd) {
        r_.data_end = true;
        r_.good_end = offset_;
        return;
      }
      handle(opcode, content, record_start);
      r_.good_end = offset_;
    }
  }

 private:
  // Reads the next record; false (with r_.stop set) at a cut or an impossible length.
  bool next(std::uint8_t& opcode, std::string_view& content) {
    record_start_ = offset_;
    unsigned char prefix[kRecordPrefixSize];
    const std::size_t n = std::fread(prefix, 1, kRecordPrefixSize, file_);
    if (n == 0 && std::feof(file_) != 0) {
      r_.stop = "the file ends " + at(offset_) + ", after the last complete record (no Data End)";
      return false;
    }
    if (n < kRecordPrefixSize) {
      r_.stop = readFailed() ? readError() : "the file is cut " + at(offset_ + n) + ", inside a record's opcode and length";
      return false;
    }
    opcode = prefix[0];
    std::uint64_t length = 0;
    for (int i = 8; i >= 1; --i) length = (length << 8) | prefix[i];
    const std::uint64_t remaining = r_.file_size - (offset_ + kRecordPrefixSize);
    if (length > remaining) {
      r_.stop = "the file is cut " + at(r_.file_size) + ", inside a " + opcodeName(opcode) + " record that starts " +
                at(offset_) + " (" + std::to_string(length) + " bytes of content, " + std::to_string(remaining) +
                " in the file)";
      return false;
    }
    if (length > kMaxRecordBytes) {
      r_.stop = "a record " + at(offset_) + " claims " + std::to_string(length) + " bytes: damaged";
      return false;
    }
    buffer_.resize(static_cast<std::size_t>(length));
    if (length > 0 && std::fread(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size()) {
      r_.stop = readFailed() ? readError() : "the file ends early " + at(offset_) + " (it changed while being read?)";
      return false;
    }
    offset_ += kRecordPrefixSize + length;
    content = std::string_view(buffer_.data(), buffer_.size());
    return true;
  }

  void handle(std::uint8_t opcode, std::string_view content, std::uint64_t record_start) {
    switch (opcode) {
      case kSchema: {
        SchemaFields s{};
        if (parseSchema(content, s)) {
          visitor_.schema(s.id, s.name, s.encoding, s.data);
        } else {
          problem("a malformed Schema record " + at(record_start) + " was left out");
        }
        break;
      }
      case kChannel: {
        ChannelFields ch{};
        if (parseChannel(content, ch)) {
          visitor_.channel(ch.id, ch.schema_id, ch.topic, ch.encoding, ch.metadata);
        } else {
          problem("a malformed Channel record " + at(record_start) + " was left out");
        }
        break;
      }
      case kMessage: {
        MessageFields m{};
        if (parseMessage(content, m)) {
          visitor_.message(m.channel, m.sequence, m.log_time, m.publish_time, m.data);
          ++r_.messages;
        } else {
          problem("a malformed Message record " + at(record_start) + " was left out");
        }
        break;
      }
      case kChunk:
        chunk(content, record_start);
        break;
      case kHeader:
      case kFooter:
        problem(std::string("a second ") + opcodeName(opcode) + " record " + at(record_start) + " was ignored");
        ++r_.skipped_records;
        break;
      default:
        // Indexes are rebuilt by whoever writes a new file; attachments and metadata are not carried over; an
        // unknown opcode is a later version's record, which the specification says to skip.
        if (opcode < kMessageIndex || opcode > kDataEnd) {
          problem("a record of unknown opcode " + std::to_string(opcode) + " " + at(record_start) + " was skipped");
        }
        ++r_.skipped_records;
        break;
    }
  }

  void chunk(std::string_view content, std::uint64_t record_start) {
    ByteCursor c(content);
    c.u64();  // message start time
    c.u64();  // message end time
    const std::uint64_t uncompressed_size = c.u64();
    const std::uint32_t crc = c.u32();
    const std::string_view compression = c.string();
    const std::string_view records = c.bytes(c.u64());
    const std::string where = "the chunk " + at(record_start);
    if (!c.ok()) return dropChunk(where + " is malformed (its fields overrun the record)");
    if (uncompressed_size > kMaxRecordBytes) {
      return dropChunk(where + " declares " + std::to_string(uncompressed_size) + " uncompressed bytes");
    }
    if (std::string e = decompressChunk(compression, records, uncompressed_size, chunk_); !e.empty()) {
      return dropChunk(where + ": " + e);
    }
    if (crc != 0 && crc32(chunk_.data(), chunk_.size()) != crc) return dropChunk(where + " fails its CRC");
    // All or nothing: the records are checked before any is handed on.
    SchemaFields s{};
    ChannelFields ch{};
    MessageFields m{};
    const bool well_formed = forEachRecord(chunk_, [&](std::uint8_t opcode, std::string_view r) {
      if (opcode == kSchema) return parseSchema(r, s);
      if (opcode == kChannel) return parseChannel(r, ch);
      if (opcode == kMessage) return parseMessage(r, m);
      return true;
    });
    if (!well_formed) return dropChunk(where + " holds a malformed record");
    forEachRecord(chunk_, [&](std::uint8_t opcode, std::string_view r) {
      if (opcode == kSchema && parseSchema(r, s)) visitor_.schema(s.id, s.name, s.encoding, s.data);
      if (opcode == kChannel && parseChannel(r, ch)) visitor_.channel(ch.id, ch.schema_id, ch.topic, ch.encoding, ch.metadata);
      if (opcode == kMessage && parseMessage(r, m)) {
        visitor_.message(m.channel, m.sequence, m.log_time, m.publish_time, m.data);
        ++r_.messages;
      }
      return true;
    });
    ++r_.chunks;
    ++r_.chunk_compressions[std::string(compression)];
    r_.compressed_bytes += records.size();
    r_.uncompressed_bytes += uncompressed_size;
  }

  void dropChunk(const std::string& why) {
    ++r_.dropped_chunks;
    problem(why + ": dropped");
  }
  void problem(const std::string& what) {
    if (r_.problems.size() < McapScanResult::kMaxProblems) r_.problems.push_back(what);
  }
  bool readFailed() const { return std::ferror(file_) != 0; }
  std::string readError() const { return "read error " + at(offset_) + ": " + std::strerror(errno); }

  std::FILE* file_;
  McapScanResult& r_;
  McapScanVisitor& visitor_;
  std::uint64_t offset_ = 0, record_start_ = 0;
  std::string buffer_, chunk_;
};

// The end of a complete file: the Footer record and the closing magic, the footer pointing inside the file.
bool hasSummary(std::FILE* file, std::uint64_t size) {
  constexpr std::size_t kTail = kRecordPrefixSize + kFooterContentSize + kMagicSize;
  if (size < kMagicSize + kTail) return false;
  unsigned char tail[kTail];
  if (std::fseek(file, static_cast<long>(size - kTail), SEEK_SET) != 0 || std::fread(tail, 1, kTail, file) != kTail) {
    return false;
  }
  if (std::memcmp(tail + kTail - kMagicSize, kMagic, kMagicSize) != 0 || tail[0] != kFooter) return false;
  ByteCursor c(std::string_view(reinterpret_cast<const char*>(tail) + 1, kTail - 1));
  const std::uint64_t length = c.u64();
  const std::uint64_t summary_start = c.u64();
  return length == kFooterContentSize && summary_start > kMagicSize && summary_start < size - kTail;
}

}  // namespace

McapScanResult scanMcap(const std::string& path, McapScanVisitor& visitor) {
  McapScanResult r;
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) {
    r.error = path + ": " + std::strerror(errno);
    return r;
  }
  if (!S_ISREG(info.st_mode)) {
    r.error = path + ": not a regular file";
    return r;
  }
  r.file_size = static_cast<std::uint64_t>(info.st_size);
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) {
    r.error = path + ": " + std::strerror(errno);
    return r;
  }
  r = scanMcapStream(file.get(), r.file_size, visitor);
  if (!r.error.empty()) r.error = path + ": " + r.error;
  return r;
}

McapScanResult scanMcapStream(std::FILE* stream, std::uint64_t size, McapScanVisitor& visitor) {
  McapScanResult r;
  r.file_size = size;
  if (size == 0) {
    r.error = "empty file, not MCAP";
    return r;
  }
  Scanner(stream, r, visitor).run();
  if (r.error.empty()) r.indexed = r.data_end && hasSummary(stream, size);
  return r;
}

}  // namespace rmpwbc::log

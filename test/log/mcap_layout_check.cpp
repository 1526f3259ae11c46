#include "test/log/mcap_layout_check.hpp"

#include <zstd.h>

#include <fstream>
#include <iterator>
#include <set>

namespace rmpwbc::log::test {
namespace {

using Bytes = std::vector<unsigned char>;

// Bounds-checked little-endian reads over [at, end); a read past `end` marks the reader bad.
struct Reader {
  const unsigned char* p;
  std::size_t at, end;
  bool bad = false;
  std::uint64_t le(int n) {
    if (at > end || end - at < static_cast<std::size_t>(n)) {
      bad = true;
      at = end;
      return 0;
    }
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(p[at + static_cast<std::size_t>(i)]) << (8 * i);
    at += static_cast<std::size_t>(n);
    return v;
  }
  std::string str(std::uint64_t n) {
    if (at > end || end - at < n) {
      bad = true;
      at = end;
      return {};
    }
    std::string s(reinterpret_cast<const char*>(p + at), static_cast<std::size_t>(n));
    at += static_cast<std::size_t>(n);
    return s;
  }
  std::string prefixed() { return str(le(4)); }
};

struct Record {
  int opcode;
  std::size_t start, content, end;  // record start, content start, one past the content
};

// The records of bytes[from, to): false if one runs past `to`.
bool walk(const unsigned char* p, std::size_t from, std::size_t to, std::vector<Record>& out) {
  std::size_t at = from;
  while (at < to) {
    if (to - at < 9) return false;
    Reader r{p, at + 1, to};
    const std::uint64_t length = r.le(8);
    if (length > to - at - 9) return false;
    out.push_back({p[at], at, at + 9, at + 9 + static_cast<std::size_t>(length)});
    at += 9 + static_cast<std::size_t>(length);
  }
  return true;
}

bool parseMessage(const unsigned char* p, const Record& rec, ParsedMessage& m) {
  Reader r{p, rec.content, rec.end};
  m.channel = static_cast<std::uint16_t>(r.le(2));
  m.sequence = static_cast<std::uint32_t>(r.le(4));
  m.log_time = r.le(8);
  m.publish_time = r.le(8);
  m.data = r.str(rec.end - r.at);
  return !r.bad;
}

std::string num(std::uint64_t v) { return std::to_string(v); }

}  // namespace

std::uint32_t referenceCrc32(const unsigned char* data, std::size_t size) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) {
    c ^= data[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ ((c & 1u) != 0 ? 0xEDB88320u : 0u);
  }
  return c ^ 0xFFFFFFFFu;
}

std::vector<unsigned char> readFileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> checkMcapLayout(const Bytes& b, ParsedMcap& parsed) {
  std::vector<std::string> e;
  const unsigned char magic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
  if (b.size() < 8 + 9 + 8 + 29) return {"file too small: " + num(b.size()) + " bytes"};
  for (std::size_t i = 0; i < 8; ++i) {
    if (b[i] != magic[i]) e.push_back("leading magic byte " + num(i));
    if (b[b.size() - 8 + i] != magic[i]) e.push_back("trailing magic byte " + num(i));
  }
  const unsigned char* p = b.data();
  std::vector<Record> records;
  if (!walk(p, 8, b.size() - 8, records)) return {"the records between the magics do not end at the trailing magic"};
  for (const Record& r : records) parsed.opcodes.push_back(r.opcode);
  if (records.empty() || records.front().opcode != 0x01) e.push_back("the first record is not a Header");
  if (records.back().opcode != 0x02 || records.back().end - records.back().content != 20) {
    e.push_back("the last record is not a 20-byte Footer");
    return e;
  }

  // Data section: up to Data End.
  std::size_t i = 1;
  std::map<std::uint16_t, std::uint64_t> channel_counts;
  std::uint64_t first_time = 0, last_time = 0, message_count = 0;
  auto count = [&](const ParsedMessage& m) {
    if (message_count == 0 || m.log_time < first_time) first_time = m.log_time;
    if (message_count == 0 || m.log_time > last_time) last_time = m.log_time;
    ++message_count;
    ++channel_counts[m.channel];
    parsed.messages.push_back(m);
  };
  for (; i < records.size() && records[i].opcode != 0x0F; ++i) {
    const Record& rec = records[i];
    Reader r{p, rec.content, rec.end};
    if (rec.opcode == 0x03) {
      const auto id = static_cast<std::uint16_t>(r.le(2));
      parsed.schemas[id] = r.prefixed();
    } else if (rec.opcode == 0x04) {
      const auto id = static_cast<std::uint16_t>(r.le(2));
      const auto schema = static_cast<std::uint16_t>(r.le(2));
      if (schema != 0 && parsed.schemas.count(schema) == 0) e.push_back("channel " + num(id) + " before its schema");
      parsed.channels[id] = r.prefixed();
    } else if (rec.opcode == 0x05) {
      ParsedMessage m;
      if (!parseMessage(p, rec, m)) e.push_back("malformed message at " + num(rec.start));
      if (parsed.channels.count(m.channel) == 0) e.push_back("message before its channel at " + num(rec.start));
      count(m);
    } else if (rec.opcode == 0x06) {
      ParsedChunk c;
      c.offset = rec.start;
      c.length = rec.end - rec.start;
      c.start_time = r.le(8);
      c.end_time = r.le(8);
      c.uncompressed_size = r.le(8);
      const auto crc = static_cast<std::uint32_t>(r.le(4));
      c.compression = r.prefixed();
      c.compressed_size = r.le(8);
      if (r.bad || r.at + c.compressed_size != rec.end) {
        e.push_back("chunk at " + num(rec.start) + ": its records do not end with the record");
        continue;
      }
      Bytes data(static_cast<std::size_t>(c.uncompressed_size));
      if (c.compression.empty()) {
        if (c.compressed_size != c.uncompressed_size) e.push_back("uncompressed chunk sizes differ at " + num(rec.start));
        std::copy(p + r.at, p + rec.end, data.begin());
      } else if (c.compression == "zstd") {
        const std::size_t n = ZSTD_decompress(data.data(), data.size(), p + r.at, c.compressed_size);
        if (ZSTD_isError(n) != 0 || n != data.size()) e.push_back("zstd chunk at " + num(rec.start) + " does not decompress");
      } else {
        e.push_back("chunk compression '" + c.compression + "'");
      }
      if (crc != referenceCrc32(data.data(), data.size())) e.push_back("chunk CRC at " + num(rec.start));
      std::vector<Record> inner;
      if (!walk(data.data(), 0, data.size(), inner)) e.push_back("chunk records overrun at " + num(rec.start));
      std::map<std::uint64_t, ParsedMessage> by_offset;
      std::uint64_t lo = 0, hi = 0;
      for (const Record& ir : inner) {
        if (ir.opcode != 0x05) {
          e.push_back("a chunk holds opcode " + num(static_cast<std::uint64_t>(ir.opcode)) + " (this writer keeps definitions outside)");
          continue;
        }
        ParsedMessage m;
        if (!parseMessage(data.data(), ir, m)) e.push_back("malformed message in chunk at " + num(rec.start));
        if (parsed.channels.count(m.channel) == 0) e.push_back("chunked message before its channel");
        if (c.messages.empty() || m.log_time < lo) lo = m.log_time;
        if (c.messages.empty() || m.log_time > hi) hi = m.log_time;
        by_offset[ir.start] = m;
        c.messages.push_back(m);
        count(m);
      }
      if (c.messages.empty()) e.push_back("empty chunk at " + num(rec.start));
      if (lo != c.start_time || hi != c.end_time) e.push_back("chunk times differ from its messages' at " + num(rec.start));
      // The Message Index records right after the chunk: one per channel present, entries in order.
      std::map<std::uint16_t, std::size_t> expected;
      for (const ParsedMessage& m : c.messages) ++expected[m.channel];
      std::size_t j = i + 1;
      for (; j < records.size() && records[j].opcode == 0x07; ++j) {
        Reader mr{p, records[j].content, records[j].end};
        const auto channel = static_cast<std::uint16_t>(mr.le(2));
        const std::uint64_t bytes = mr.le(4);
        if (bytes % 16 != 0 || mr.at + bytes != records[j].end) e.push_back("message index length at " + num(records[j].start));
        if (c.message_index_offsets.count(channel) != 0) e.push_back("two message indexes for channel " + num(channel));
        c.message_index_offsets[channel] = records[j].start;
        c.message_index_length += records[j].end - records[j].start;
        std::size_t n = 0;
        while (mr.at < records[j].end && !mr.bad) {
          const std::uint64_t time = mr.le(8), offset = mr.le(8);
          const auto m = by_offset.find(offset);
          if (m == by_offset.end() || m->second.channel != channel || m->second.log_time != time) {
            e.push_back("message index entry (" + num(time) + ", " + num(offset) + ") of channel " + num(channel) +
                        " does not point at its message");
          }
          ++n;
        }
        if (expected[channel] != n) e.push_back("message index of channel " + num(channel) + " has " + num(n) + " entries");
      }
      if (c.message_index_offsets.size() != expected.size()) e.push_back("chunk at " + num(rec.start) + " lacks message indexes");
      i = j - 1;
      parsed.chunks.push_back(std::move(c));
    } else if (rec.opcode != 0x01) {
      e.push_back("unexpected opcode " + num(static_cast<std::uint64_t>(rec.opcode)) + " in the data section");
    }
  }
  if (i >= records.size()) {
    e.push_back("no Data End");
    return e;
  }
  {
    Reader r{p, records[i].content, records[i].end};
    if (r.le(4) != referenceCrc32(p, records[i].start)) e.push_back("Data End CRC");
  }

  // Footer.
  const Record& footer = records.back();
  Reader fr{p, footer.content, footer.end};
  parsed.summary_start = fr.le(8);
  parsed.summary_offset_start = fr.le(8);
  const std::uint64_t summary_crc = fr.le(4);
  if (parsed.summary_start != records[i].end) e.push_back("summary_start is not right after Data End");
  if (summary_crc != referenceCrc32(p + parsed.summary_start, footer.content + 16 - parsed.summary_start)) {
    e.push_back("summary CRC");
  }

  // Summary groups, then the summary offsets.
  std::map<int, std::pair<std::uint64_t, std::uint64_t>> groups;  // opcode -> (start, end) as found
  std::vector<Record> summary, offsets;
  for (std::size_t k = i + 1; k + 1 < records.size(); ++k) {
    (records[k].start < parsed.summary_offset_start ? summary : offsets).push_back(records[k]);
  }
  int previous = -1;
  for (const Record& r : summary) {
    if (r.opcode != previous) {
      if (groups.count(r.opcode) != 0) e.push_back("summary group of opcode " + num(static_cast<std::uint64_t>(r.opcode)) + " is split");
      groups[r.opcode] = {r.start, r.end};
    }
    groups[r.opcode].second = r.end;
    previous = r.opcode;
  }
  if (!offsets.empty() && offsets.front().start != parsed.summary_offset_start) e.push_back("summary_offset_start");
  for (const Record& r : offsets) {
    Reader sr{p, r.content, r.end};
    if (r.opcode != 0x0E) {
      e.push_back("a non-Summary-Offset record in the summary offset section");
      continue;
    }
    const auto group = static_cast<int>(sr.le(1));
    const std::uint64_t start = sr.le(8), length = sr.le(8);
    parsed.summary_offsets[group] = {start, length};
    const auto g = groups.find(group);
    if (g == groups.end() || g->second.first != start || g->second.second - g->second.first != length) {
      e.push_back("the Summary Offset of opcode " + num(static_cast<std::uint64_t>(group)) + " does not match its group");
    }
  }
  for (const auto& [opcode, range] : groups) {
    if (parsed.summary_offsets.count(opcode) == 0) e.push_back("no Summary Offset for opcode " + num(static_cast<std::uint64_t>(opcode)));
  }

  std::size_t chunk_index = 0;
  bool statistics = false;
  std::set<std::uint16_t> summary_schemas, summary_channels;
  for (const Record& rec : summary) {
    Reader r{p, rec.content, rec.end};
    if (rec.opcode == 0x03) {
      summary_schemas.insert(static_cast<std::uint16_t>(r.le(2)));
    } else if (rec.opcode == 0x04) {
      summary_channels.insert(static_cast<std::uint16_t>(r.le(2)));
    } else if (rec.opcode == 0x08) {
      if (chunk_index >= parsed.chunks.size()) {
        e.push_back("more chunk indexes than chunks");
        continue;
      }
      const ParsedChunk& c = parsed.chunks[chunk_index++];
      const std::string where = "chunk index " + num(chunk_index - 1) + ": ";
      if (r.le(8) != c.start_time) e.push_back(where + "start time");
      if (r.le(8) != c.end_time) e.push_back(where + "end time");
      if (r.le(8) != c.offset) e.push_back(where + "chunk start offset");
      if (r.le(8) != c.length) e.push_back(where + "chunk length");
      const std::uint64_t map_bytes = r.le(4);
      std::map<std::uint16_t, std::uint64_t> offsets_map;
      const std::size_t map_end = r.at + static_cast<std::size_t>(map_bytes);
      while (r.at < map_end && !r.bad) {
        const auto channel = static_cast<std::uint16_t>(r.le(2));
        offsets_map[channel] = r.le(8);
      }
      if (offsets_map != c.message_index_offsets) e.push_back(where + "message index offsets");
      if (r.le(8) != c.message_index_length) e.push_back(where + "message index length");
      if (r.prefixed() != c.compression) e.push_back(where + "compression");
      if (r.le(8) != c.compressed_size) e.push_back(where + "compressed size");
      if (r.le(8) != c.uncompressed_size) e.push_back(where + "uncompressed size");
      if (r.bad) e.push_back(where + "truncated");
    } else if (rec.opcode == 0x0B) {
      statistics = true;
      if (r.le(8) != message_count) e.push_back("statistics: message count");
      if (r.le(2) != parsed.schemas.size()) e.push_back("statistics: schema count");
      if (r.le(4) != parsed.channels.size()) e.push_back("statistics: channel count");
      r.le(4);  // attachments
      r.le(4);  // metadata
      if (r.le(4) != parsed.chunks.size()) e.push_back("statistics: chunk count");
      if (r.le(8) != first_time) e.push_back("statistics: message start time");
      if (r.le(8) != last_time) e.push_back("statistics: message end time");
      const std::uint64_t map_bytes = r.le(4);
      const std::size_t map_end = r.at + static_cast<std::size_t>(map_bytes);
      std::map<std::uint16_t, std::uint64_t> counts;
      while (r.at < map_end && !r.bad) {
        const auto channel = static_cast<std::uint16_t>(r.le(2));
        const std::uint64_t n = r.le(8);
        if (n > 0) counts[channel] = n;
      }
      if (counts != channel_counts) e.push_back("statistics: per-channel counts");
      if (r.bad) e.push_back("statistics: truncated");
    }
  }
  if (chunk_index != parsed.chunks.size()) e.push_back("chunks without a chunk index: " + num(parsed.chunks.size() - chunk_index));
  if (!statistics) e.push_back("no Statistics record");
  std::set<std::uint16_t> data_schemas, data_channels;
  for (const auto& [id, name] : parsed.schemas) data_schemas.insert(id);
  for (const auto& [id, topic] : parsed.channels) data_channels.insert(id);
  if (summary_schemas != data_schemas) e.push_back("the summary's schemas differ from the data section's");
  if (summary_channels != data_channels) e.push_back("the summary's channels differ from the data section's");
  return e;
}

}  // namespace rmpwbc::log::test

#include "tools/pat_log/log_info.hpp"

#include <cstdio>
#include <map>
#include <sstream>

#include "firmware/log/mcap_scanner.hpp"

namespace rmpwbc::log {
namespace {

struct ChannelInfo {
  std::string topic, encoding;
  std::uint16_t schema_id = 0;
  std::uint64_t messages = 0;
};

class InfoVisitor : public McapScanVisitor {
 public:
  void schema(std::uint16_t id, std::string_view name, std::string_view, std::string_view) override {
    schemas.emplace(id, std::string(name));
  }
  void channel(std::uint16_t id, std::uint16_t schema_id, std::string_view topic, std::string_view encoding,
               const std::map<std::string, std::string>&) override {
    channels.emplace(id, ChannelInfo{std::string(topic), std::string(encoding), schema_id, 0});
  }
  void message(std::uint16_t channel_id, std::uint32_t, std::uint64_t log_time_ns, std::uint64_t,
               std::string_view) override {
    auto c = channels.find(channel_id);
    if (c == channels.end()) {
      ++orphans;
    } else {
      ++c->second.messages;
    }
    if (messages == 0 || log_time_ns < first) first = log_time_ns;
    if (messages == 0 || log_time_ns > last) last = log_time_ns;
    ++messages;
  }

  std::map<std::uint16_t, std::string> schemas;
  std::map<std::uint16_t, ChannelInfo> channels;
  std::uint64_t messages = 0, orphans = 0, first = 0, last = 0;
};

std::string seconds(std::uint64_t ns) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6f", 1e-9 * static_cast<double>(ns));
  return text;
}

std::string megabytes(std::uint64_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f MB", 1e-6 * static_cast<double>(bytes));
  return text;
}

}  // namespace

std::string logInfo(const std::string& path, std::string& error) {
  InfoVisitor v;
  const McapScanResult r = scanMcap(path, v);
  if (!r.error.empty()) {
    error = r.error;
    return {};
  }
  std::ostringstream s;
  s << "file: " << path << " (" << r.file_size << " bytes), library '" << r.library << "', profile '" << r.profile
    << "'\n";
  if (r.indexed) {
    s << "state: complete, indexed (summary and footer present)\n";
  } else if (r.data_end) {
    s << "state: complete data section, no usable summary: pat-log recover " << path << " OUT.mcap\n";
  } else {
    s << "state: cut: " << r.stop << "; readable up to byte " << r.good_end << ": pat-log recover " << path
      << " OUT.mcap\n";
  }
  if (v.messages > 0) {
    s << "time: " << seconds(v.first) << " .. " << seconds(v.last) << " s (" << seconds(v.last - v.first) << " s)\n";
  } else {
    s << "time: no messages\n";
  }
  s << "chunks: " << r.chunks;
  for (const auto& [name, n] : r.chunk_compressions) s << ", " << n << " " << (name.empty() ? "uncompressed" : name);
  if (r.dropped_chunks > 0) s << ", " << r.dropped_chunks << " damaged (left out)";
  s << "\n";
  if (r.compressed_bytes > 0) {
    char ratio[32];
    std::snprintf(ratio, sizeof ratio, "%.1f", static_cast<double>(r.uncompressed_bytes) / static_cast<double>(r.compressed_bytes));
    s << "records: " << megabytes(r.uncompressed_bytes) << " in chunks, stored as " << megabytes(r.compressed_bytes)
      << " (compression ratio " << ratio << ")\n";
  }
  s << "messages: " << v.messages;
  if (v.orphans > 0) s << " (" << v.orphans << " on channels the file does not define)";
  s << "\nchannels: " << v.channels.size() << "\n";
  for (const auto& [id, c] : v.channels) {
    const auto schema = v.schemas.find(c.schema_id);
    s << "  " << id << " " << c.topic << " [" << (schema == v.schemas.end() ? "no schema" : schema->second) << ", "
      << c.encoding << "]: " << c.messages << " messages\n";
  }
  for (const std::string& p : r.problems) s << "problem: " << p << "\n";
  return s.str();
}

}  // namespace rmpwbc::log

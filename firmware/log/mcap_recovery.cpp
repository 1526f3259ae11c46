#include "firmware/log/mcap_recovery.hpp"

#include <filesystem>
#include <set>
#include <system_error>

namespace rmpwbc::log {
namespace {

namespace fs = std::filesystem;

// Hands what the scan finds to the writer; the output is opened at the input's Header, so a file that is not
// MCAP leaves no output behind.
class RecoveryVisitor : public McapScanVisitor {
 public:
  RecoveryVisitor(McapWriter& writer, const std::string& out, RecoveryReport& report)
      : writer_(writer), out_(out), report_(report) {}

  void header(std::string_view profile, std::string_view library) override {
    std::string recovered_library(library);
    recovered_library += recovered_library.empty() ? "pat-log recover" : "; recovered by pat-log";
    open_error_ = writer_.open(out_, profile, recovered_library);
  }

  void schema(std::uint16_t id, std::string_view name, std::string_view encoding, std::string_view data) override {
    if (!writer_.isOpen()) return;
    if (schemas_.count(id) != 0) return;  // repeated (e.g. in several chunks): the first one holds
    if (const std::string e = writer_.defineSchema(id, name, encoding, data); !e.empty()) {
      note("schema " + std::string(name) + ": " + e);
      return;
    }
    schemas_.insert(id);
  }

  void channel(std::uint16_t id, std::uint16_t schema_id, std::string_view topic, std::string_view encoding,
               const std::map<std::string, std::string>& metadata) override {
    if (!writer_.isOpen() || channels_.count(id) != 0) return;
    if (schema_id != 0 && schemas_.count(schema_id) == 0) {
      note("channel " + std::string(topic) + " (id " + std::to_string(id) + "): its schema " +
           std::to_string(schema_id) + " is not in the readable part: its messages are left out");
      return;
    }
    if (const std::string e = writer_.defineChannel(id, schema_id, topic, encoding, metadata); !e.empty()) {
      note("channel " + std::string(topic) + ": " + e);
      return;
    }
    channels_.insert(id);
  }

  void message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
               std::uint64_t publish_time_ns, std::string_view data) override {
    if (!writer_.isOpen()) return;
    if (channels_.count(channel_id) == 0) {
      ++report_.orphan_messages;
      return;
    }
    writer_.writeMessageWithSequence(channel_id, sequence, log_time_ns, publish_time_ns, data);
  }

  [[nodiscard]] const std::string& openError() const { return open_error_; }

 private:
  void note(const std::string& what) {
    if (report_.notes.size() < McapScanResult::kMaxProblems) report_.notes.push_back(what);
  }
  McapWriter& writer_;
  const std::string& out_;
  RecoveryReport& report_;
  std::string open_error_;
  std::set<std::uint16_t> schemas_, channels_;
};

bool sameFile(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (fs::weakly_canonical(a, ec) == fs::weakly_canonical(b, ec) && !ec) return true;
  return fs::exists(b, ec) && fs::equivalent(a, b, ec) && !ec;
}

}  // namespace

RecoveryReport recoverMcap(const std::string& in, const std::string& out, const RecoveryOptions& options) {
  RecoveryReport report;
  std::error_code ec;
  if (!fs::exists(in, ec)) {
    report.error = in + ": no such file";
    return report;
  }
  if (sameFile(in, out)) {
    report.error = "the output " + out + " is the input: recovery writes a new file and never changes the input";
    return report;
  }
  if (fs::exists(out, ec) && !options.overwrite) {
    report.error = out + ": exists (choose another output, or --force to replace it)";
    return report;
  }
  if (fs::exists(out, ec) && !fs::is_regular_file(out, ec)) {
    report.error = out + ": exists and is not a regular file";
    return report;
  }
  McapWriter writer(options.writer);
  RecoveryVisitor visitor(writer, out, report);
  report.scan = scanMcap(in, visitor);
  auto discard = [&](const std::string& why) {
    if (writer.isOpen()) writer.close();
    fs::remove(out, ec);
    report.error = why;
  };
  if (!report.scan.error.empty()) {
    discard(report.scan.error);
    return report;
  }
  if (!visitor.openError().empty()) {
    discard(visitor.openError());
    return report;
  }
  report.messages_written = writer.messageCount();
  if (const std::string e = writer.close(); !e.empty()) {
    discard(e);
    return report;
  }
  report.chunks_written = writer.chunkCount();
  report.bytes_written = writer.bytesWritten();
  return report;
}

}  // namespace rmpwbc::log

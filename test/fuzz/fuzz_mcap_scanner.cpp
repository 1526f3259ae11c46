// libFuzzer target: the MCAP scanner (firmware/log/mcap_scanner.hpp) on arbitrary bytes, and the round trip the
// recovery makes of whatever it finds: every schema, channel and message the scan hands on is written by the
// chunked writer into memory, and scanning that must give a complete, indexed file with exactly the messages
// written (channel, sequence, times, bytes). A scan must never crash, hang or read past the input.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <vector>

#include "firmware/log/mcap_scanner.hpp"
#include "firmware/log/mcap_writer.hpp"

namespace {

using rmpwbc::log::McapScanVisitor;

struct Message {
  std::uint16_t channel;
  std::uint32_t sequence;
  std::uint64_t log_time, publish_time;
  std::string data;
  bool operator==(const Message&) const = default;
};

// Copies into a writer, as the recovery does (first definition of an id wins; channels need their schema).
class Copy : public McapScanVisitor {
 public:
  explicit Copy(rmpwbc::log::McapWriter& w) : w_(w) {}
  void schema(std::uint16_t id, std::string_view name, std::string_view encoding, std::string_view data) override {
    if (schemas_.count(id) == 0 && w_.defineSchema(id, name, encoding, data).empty()) schemas_.insert(id);
  }
  void channel(std::uint16_t id, std::uint16_t schema_id, std::string_view topic, std::string_view encoding,
               const std::map<std::string, std::string>& metadata) override {
    if (channels_.count(id) != 0 || (schema_id != 0 && schemas_.count(schema_id) == 0)) return;
    if (w_.defineChannel(id, schema_id, topic, encoding, metadata).empty()) channels_.insert(id);
  }
  void message(std::uint16_t c, std::uint32_t s, std::uint64_t t, std::uint64_t p, std::string_view d) override {
    if (channels_.count(c) == 0) return;
    w_.writeMessageWithSequence(c, s, t, p, d);
    written.push_back({c, s, t, p, std::string(d)});
  }
  std::vector<Message> written;

 private:
  rmpwbc::log::McapWriter& w_;
  std::set<std::uint16_t> schemas_, channels_;
};

struct Collect : McapScanVisitor {
  std::vector<Message> messages;
  void message(std::uint16_t c, std::uint32_t s, std::uint64_t t, std::uint64_t p, std::string_view d) override {
    messages.push_back({c, s, t, p, std::string(d)});
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;  // fmemopen refuses an empty buffer; scanMcap's empty-file error is a unit test
  std::FILE* in = fmemopen(const_cast<std::uint8_t*>(data), size, "rb");
  if (in == nullptr) return 0;
  char* out_bytes = nullptr;
  std::size_t out_size = 0;
  std::FILE* out = open_memstream(&out_bytes, &out_size);
  if (out == nullptr) std::abort();
  rmpwbc::log::McapWriterOptions options;
  options.chunk_bytes = 4096;  // several chunks from small inputs
  rmpwbc::log::McapWriter writer(options);
  bool opened = false;
  struct OpenOnHeader : Copy {
    OpenOnHeader(rmpwbc::log::McapWriter& w, std::FILE* f, bool& opened) : Copy(w), w_(w), f_(f), opened_(opened) {}
    void header(std::string_view profile, std::string_view library) override {
      opened_ = w_.openStream(f_, "memory", profile, library).empty();
    }
    rmpwbc::log::McapWriter& w_;
    std::FILE* f_;
    bool& opened_;
  } copy(writer, out, opened);
  const rmpwbc::log::McapScanResult scan = rmpwbc::log::scanMcapStream(in, size, copy);
  std::fclose(in);
  if (scan.good_end > size || scan.chunks + scan.dropped_chunks > size) std::abort();
  if (!opened) {
    std::fclose(out);
    std::free(out_bytes);
    return 0;
  }
  if (!writer.close().empty()) std::abort();  // memory streams do not fail
  Collect again;
  std::FILE* back = fmemopen(out_bytes, out_size, "rb");
  const rmpwbc::log::McapScanResult rescan = rmpwbc::log::scanMcapStream(back, out_size, again);
  std::fclose(back);
  std::free(out_bytes);
  if (!rescan.error.empty() || !rescan.indexed || rescan.dropped_chunks != 0) std::abort();
  if (again.messages != copy.written) std::abort();
  return 0;
}

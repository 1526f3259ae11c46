// Cut and damaged logs: a log cut at 50 seeded random offsets reads back (the scanner yields exactly the messages
// of the chunks complete before the cut) and recovers into a file that follows the specification
// (mcap_layout_check.hpp) and holds every one of those messages unchanged; a damaged chunk is dropped and the
// others kept; an unchunked log of the earlier writer converts; bad input gives a clear error and no output.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "firmware/log/mcap_recovery.hpp"
#include "firmware/log/mcap_scanner.hpp"
#include "firmware/log/mcap_writer.hpp"
#include "test/log/mcap_layout_check.hpp"

namespace rmpwbc::log {
namespace {

namespace fs = std::filesystem;
using test::checkMcapLayout;
using test::ParsedMcap;
using test::ParsedMessage;
using test::readFileBytes;

// A folder of its own per test, removed at the end.
class McapRecovery : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("rmpwbc_test_mcap_recovery_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

void writeBytes(const std::string& path, const std::vector<unsigned char>& bytes, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(size));
}

std::string join(const std::vector<std::string>& errors) {
  std::string s;
  for (const std::string& e : errors) s += e + "\n";
  return s;
}

struct Collect : McapScanVisitor {
  std::vector<ParsedMessage> messages;
  void message(std::uint16_t c, std::uint32_t s, std::uint64_t t, std::uint64_t p, std::string_view d) override {
    messages.push_back({c, s, t, p, std::string(d)});
  }
};

// A 4 s log on two channels (250 Hz and 25 Hz) in small chunks (0.1 s), so that a cut can fall among ~40 of them.
std::vector<ParsedMessage> writeLog(const std::string& path, std::uint64_t seed) {
  McapWriterOptions o;
  o.chunk_bytes = 4096;
  o.chunk_duration_ns = 100'000'000;
  McapWriter w(o);
  EXPECT_EQ(w.open(path, "", "test"), "");
  const std::uint16_t s = w.addSchema("rmpwbc.Test", "jsonschema", "{}");
  const std::uint16_t a = w.addChannel(s, "/a", "json");
  const std::uint16_t b = w.addChannel(s, "/b", "json", {{"unit", "m"}});
  std::mt19937_64 rng(seed);
  std::vector<ParsedMessage> written;
  std::uint32_t sa = 0, sb = 0;
  for (int tick = 0; tick < 1000; ++tick) {
    const std::uint64_t t = static_cast<std::uint64_t>(tick) * 4'000'000;
    const std::string d = "{\"v\":" + std::to_string(rng() % 100000) + "}";
    w.writeMessage(a, t, t, d);
    written.push_back({a, sa++, t, t, d});
    if (tick % 10 == 0) {
      w.writeMessage(b, t, t, d + d);
      written.push_back({b, sb++, t, t, d + d});
    }
  }
  EXPECT_EQ(w.close(), "");
  return written;
}

TEST_F(McapRecovery, ALogCutAtFiftyRandomOffsetsKeepsEveryCompleteChunk) {
  const std::string original = path("original.mcap");
  const std::vector<ParsedMessage> written = writeLog(original, 3);
  const std::vector<unsigned char> bytes = readFileBytes(original);
  ParsedMcap layout;
  ASSERT_TRUE(checkMcapLayout(bytes, layout).empty());
  ASSERT_EQ(layout.messages, written);
  ASSERT_GE(layout.chunks.size(), 40u);
  const std::uint64_t header_end = 8 + 9 + 8 + 4;  // magic, then a Header with an empty profile and "test"

  const std::uint64_t seed = 20261224;
  std::mt19937_64 rng(seed);
  for (int n = 0; n < 50; ++n) {
    // Half the cuts anywhere, half within the first 200 bytes after a chunk's end (inside its message indexes
    // or the next chunk's prefix: the places a writer is most likely to be cut).
    std::uint64_t cut = rng() % bytes.size();
    if (n % 2 == 1) {
      const test::ParsedChunk& c = layout.chunks[rng() % layout.chunks.size()];
      cut = std::min<std::uint64_t>(bytes.size() - 1, c.offset + c.length + rng() % 200);
    }
    SCOPED_TRACE("cut at byte " + std::to_string(cut) + " of " + std::to_string(bytes.size()) + " (seed " +
                 std::to_string(seed) + ", cut " + std::to_string(n) + ")");
    const std::string cut_file = path("cut.mcap"), out = path("recovered.mcap");
    writeBytes(cut_file, bytes, static_cast<std::size_t>(cut));
    fs::remove(out);

    // Expected: the messages of every chunk that ends at or before the cut.
    std::vector<ParsedMessage> expected;
    for (const test::ParsedChunk& c : layout.chunks) {
      if (c.offset + c.length <= cut) expected.insert(expected.end(), c.messages.begin(), c.messages.end());
    }
    Collect streamed;
    const McapScanResult scan = scanMcap(cut_file, streamed);
    if (cut < header_end) {
      EXPECT_NE(scan.error, "");
      const RecoveryReport r = recoverMcap(cut_file, out, {});
      EXPECT_NE(r.error, "");
      EXPECT_FALSE(fs::exists(out)) << "no output for a file without a complete header";
      continue;
    }
    ASSERT_EQ(scan.error, "");
    // A cut in the summary leaves the data section whole; the summary itself is not read (the cut lost it).
    EXPECT_EQ(scan.data_end, cut >= layout.summary_start);
    EXPECT_EQ(scan.stop.empty(), scan.data_end) << scan.stop;
    EXPECT_FALSE(scan.indexed);
    EXPECT_EQ(streamed.messages, expected);

    const RecoveryReport r = recoverMcap(cut_file, out, {});
    ASSERT_EQ(r.error, "");
    EXPECT_EQ(r.messages_written, expected.size());
    ParsedMcap recovered;
    const auto errors = checkMcapLayout(readFileBytes(out), recovered);
    ASSERT_TRUE(errors.empty()) << join(errors);
    EXPECT_EQ(recovered.messages, expected);
    EXPECT_EQ(recovered.channels.size(), 2u);
  }
}

TEST_F(McapRecovery, ADamagedChunkIsDroppedAndEveryOtherKept) {
  const std::string original = path("original.mcap"), damaged = path("damaged.mcap"), out = path("recovered.mcap");
  const std::vector<ParsedMessage> written = writeLog(original, 5);
  std::vector<unsigned char> bytes = readFileBytes(original);
  ParsedMcap layout;
  ASSERT_TRUE(checkMcapLayout(bytes, layout).empty());
  const test::ParsedChunk& hit = layout.chunks[3];
  bytes[static_cast<std::size_t>(hit.offset + hit.length - hit.compressed_size / 2)] ^= 0x5A;
  writeBytes(damaged, bytes, bytes.size());

  const RecoveryReport r = recoverMcap(damaged, out, {});
  ASSERT_EQ(r.error, "");
  EXPECT_EQ(r.scan.dropped_chunks, 1u);
  EXPECT_EQ(r.scan.chunks, layout.chunks.size() - 1);
  EXPECT_TRUE(r.scan.data_end);
  ASSERT_EQ(r.scan.problems.size(), 1u);
  EXPECT_NE(r.scan.problems[0].find("at byte " + std::to_string(hit.offset)), std::string::npos) << r.scan.problems[0];
  std::vector<ParsedMessage> expected;
  for (std::size_t k = 0; k < layout.chunks.size(); ++k) {
    if (k != 3) expected.insert(expected.end(), layout.chunks[k].messages.begin(), layout.chunks[k].messages.end());
  }
  ParsedMcap recovered;
  const auto errors = checkMcapLayout(readFileBytes(out), recovered);
  ASSERT_TRUE(errors.empty()) << join(errors);
  EXPECT_EQ(recovered.messages, expected);
}

// The earlier writer's format: messages in the data section, no chunks, a summary without chunk indexes.
std::vector<unsigned char> unchunkedLog() {
  std::vector<unsigned char> b = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
  auto u = [&](std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b.push_back(static_cast<unsigned char>(v >> (8 * i)));
  };
  auto s = [&](const std::string& text) {
    u(text.size(), 4);
    b.insert(b.end(), text.begin(), text.end());
  };
  auto record = [&](int opcode, std::uint64_t length) {
    b.push_back(static_cast<unsigned char>(opcode));
    u(length, 8);
  };
  record(0x01, 4 + 0 + 4 + 6);
  s("");
  s("legacy");
  record(0x03, 2 + 4 + 1 + 4 + 10 + 4 + 2);
  u(1, 2);
  s("s");
  s("jsonschema");
  s("{}");
  record(0x04, 2 + 2 + 4 + 2 + 4 + 4 + 4);
  u(1, 2);
  u(1, 2);
  s("/a");
  s("json");
  u(0, 4);
  for (int i = 0; i < 3; ++i) {
    record(0x05, 22 + 2);
    u(1, 2);
    u(static_cast<std::uint64_t>(i), 4);
    u(static_cast<std::uint64_t>(10 * i), 8);
    u(static_cast<std::uint64_t>(10 * i), 8);
    b.push_back('{');
    b.push_back('}');
  }
  record(0x0F, 4);
  u(0, 4);  // no data section CRC
  record(0x02, 20);
  u(0, 8);  // no summary
  u(0, 8);
  u(0, 4);
  const std::vector<unsigned char> magic(b.begin(), b.begin() + 8);
  b.insert(b.end(), magic.begin(), magic.end());
  return b;
}

TEST_F(McapRecovery, AnUnchunkedLogConvertsIntoAChunkedIndexedOne) {
  const std::string in = path("legacy.mcap"), out = path("chunked.mcap");
  const std::vector<unsigned char> bytes = unchunkedLog();
  writeBytes(in, bytes, bytes.size());
  const RecoveryReport r = recoverMcap(in, out, {});
  ASSERT_EQ(r.error, "");
  EXPECT_TRUE(r.scan.data_end);
  EXPECT_FALSE(r.scan.indexed);  // summary_start 0
  EXPECT_EQ(r.scan.library, "legacy");
  ParsedMcap converted;
  const auto errors = checkMcapLayout(readFileBytes(out), converted);
  ASSERT_TRUE(errors.empty()) << join(errors);
  ASSERT_EQ(converted.messages.size(), 3u);
  EXPECT_EQ(converted.messages[2], (ParsedMessage{1, 2, 20, 20, "{}"}));
  EXPECT_EQ(converted.chunks.size(), 1u);
  // The converted file is complete: scanned again, it is indexed.
  Collect again;
  EXPECT_TRUE(scanMcap(out, again).indexed);
}

TEST_F(McapRecovery, BadInputIsAClearErrorAndLeavesNoOutput) {
  const std::string good = path("good.mcap"), out = path("out.mcap");
  writeLog(good, 1);
  auto expectError = [&](const std::string& in, const std::string& output, const std::string& words,
                         const RecoveryOptions& options = {}) {
    const bool existed = fs::exists(output);
    const RecoveryReport r = recoverMcap(in, output, options);
    EXPECT_NE(r.error.find(words), std::string::npos) << "'" << r.error << "' lacks '" << words << "'";
    if (!existed) {
      EXPECT_FALSE(fs::exists(output)) << output;
    }
  };
  expectError(path("missing.mcap"), out, "no such file");
  {
    std::ofstream text(path("notes.txt"));
    text << "these are not the bytes you are looking for\n";
  }
  expectError(path("notes.txt"), out, "not an MCAP file");
  { std::ofstream empty(path("empty.mcap")); }
  expectError(path("empty.mcap"), out, "empty file");
  expectError(dir_.string(), out, "not a regular file");
  expectError(good, good, "is the input");
  expectError(good, (dir_ / "." / "good.mcap").string(), "is the input");
  fs::create_symlink(good, path("link.mcap"));
  expectError(path("link.mcap"), good, "is the input");
  {
    std::ofstream existing(out);
    existing << "keep me";
  }
  expectError(good, out, "exists");
  EXPECT_EQ(fs::file_size(out), 7u) << "an existing output is not touched without overwrite";
  RecoveryOptions overwrite;
  overwrite.overwrite = true;
  EXPECT_EQ(recoverMcap(good, out, overwrite).error, "");
  expectError(good, path("no-such-folder/out.mcap"), "no-such-folder");
  // The magic alone, and the magic with half a header: MCAP, but not complete.
  const std::vector<unsigned char> bytes = readFileBytes(good);
  writeBytes(path("magic.mcap"), bytes, 8);
  expectError(path("magic.mcap"), path("m.mcap"), "not a complete MCAP file");
  writeBytes(path("half.mcap"), bytes, 12);
  expectError(path("half.mcap"), path("h.mcap"), "not a complete MCAP file");
  writeBytes(path("short.mcap"), bytes, 5);
  expectError(path("short.mcap"), path("s.mcap"), "ends inside the magic");
}

}  // namespace
}  // namespace rmpwbc::log

// The MCAP writer checked against the specification's layout by an independent reading of the bytes
// (mcap_layout_check.hpp; the independent reader @mcap/core reads the same files in test_mcap_read_back): chunks,
// message indexes, chunk indexes, statistics, summary offsets and CRCs; when chunks close (size, log time); ids
// and sequence numbers; a full disk mid-run (a stream that fails with ENOSPC after a byte budget). Also the
// CRC-32 against the standard check value and a bit-wise reference.
#include <gtest/gtest.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "firmware/log/crc32.hpp"
#include "firmware/log/mcap_scanner.hpp"
#include "firmware/log/mcap_writer.hpp"
#include "test/log/mcap_layout_check.hpp"

namespace rmpwbc::log {
namespace {

using test::checkMcapLayout;
using test::ParsedMcap;
using test::readFileBytes;

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("rmpwbc_test_mcap_writer_" + name)).string();
}

std::string join(const std::vector<std::string>& errors) {
  std::string s;
  for (const std::string& e : errors) s += e + "\n";
  return s;
}

TEST(Crc32, StandardCheckValue) {
  // The CRC-32 (zlib) of "123456789" is 0xCBF43926; incremental updates give the same value.
  EXPECT_EQ(crc32("123456789", 9), 0xCBF43926u);
  std::uint32_t s = kCrc32Init;
  s = crc32Update(s, "1234", 4);
  s = crc32Update(s, "56789", 5);
  EXPECT_EQ(crc32Final(s), 0xCBF43926u);
  EXPECT_EQ(crc32("", 0), 0u);
}

TEST(Crc32, SlicedEqualsTheBitwiseReference) {
  // Every length 0..200 (the 8-byte loop and the byte tail), at every alignment 0..7, split at a random point.
  const std::uint64_t seed = 20261224;
  std::mt19937_64 rng(seed);
  std::vector<unsigned char> data(216);
  for (auto& c : data) c = static_cast<unsigned char>(rng());
  for (std::size_t length = 0; length <= 200; ++length) {
    for (std::size_t align = 0; align < 8; ++align) {
      const unsigned char* p = data.data() + align;
      const std::size_t split = length == 0 ? 0 : rng() % (length + 1);
      const std::uint32_t s = crc32Update(crc32Update(kCrc32Init, p, split), p + split, length - split);
      ASSERT_EQ(crc32Final(s), test::referenceCrc32(p, length)) << "length " << length << " align " << align << " seed " << seed;
    }
  }
}

TEST(McapWriter, RecordsFollowTheSpecificationLayout) {
  // RMPWBC_MCAP_KEEP=<folder>: keep the file there (test_mcap_read_back reads it with @mcap/core).
  const char* keep = std::getenv("RMPWBC_MCAP_KEEP");
  const std::string path = keep != nullptr ? (std::filesystem::path(keep) / "writer_layout.mcap").string() : tempPath("layout.mcap");
  McapWriter w;
  ASSERT_EQ(w.open(path, "", "test"), "");
  const std::uint16_t schema = w.addSchema("s", "jsonschema", "{}");
  const std::uint16_t channel = w.addChannel(schema, "/a", "json");
  EXPECT_EQ(schema, 1);
  EXPECT_EQ(channel, 1);
  w.writeMessage(channel, 5, 6, "{\"x\":1}");
  w.writeMessage(channel, 7, 7, "{\"x\":2}");
  w.writeMessage(9, 1, 1, "{}");  // no such channel
  EXPECT_EQ(w.messageCount(), 2u);
  EXPECT_EQ(w.refusedMessages(), 1u);
  ASSERT_EQ(w.close(), "");
  EXPECT_EQ(w.chunkCount(), 1u);

  ParsedMcap f;
  const auto errors = checkMcapLayout(readFileBytes(path), f);
  EXPECT_TRUE(errors.empty()) << join(errors);
  // Header, Schema, Channel, Chunk, its Message Index, Data End; summary: Schema, Channel, Chunk Index,
  // Statistics; one Summary Offset per group; Footer.
  EXPECT_EQ(f.opcodes, (std::vector<int>{0x01, 0x03, 0x04, 0x06, 0x07, 0x0F, 0x03, 0x04, 0x08, 0x0B, 0x0E, 0x0E, 0x0E,
                                         0x0E, 0x02}));
  ASSERT_EQ(f.chunks.size(), 1u);
  EXPECT_EQ(f.chunks[0].compression, "zstd");
  EXPECT_EQ(f.chunks[0].start_time, 5u);
  EXPECT_EQ(f.chunks[0].end_time, 7u);
  ASSERT_EQ(f.messages.size(), 2u);
  // The first message: channel 1, sequence 0, log time 5, publish time 6, then the payload.
  EXPECT_EQ(f.messages[0], (test::ParsedMessage{1, 0, 5, 6, "{\"x\":1}"}));
  EXPECT_EQ(f.messages[1], (test::ParsedMessage{1, 1, 7, 7, "{\"x\":2}"}));
  EXPECT_EQ(f.summary_offsets.size(), 4u);
  if (keep == nullptr) std::filesystem::remove(path);
}

// A log of three channels at 100, 50 and 10 Hz with seeded random payloads (JSON-like, so that zstd has
// something to compress), written with `options`.
struct SyntheticLog {
  std::vector<test::ParsedMessage> written;
  std::uint64_t largest_record = 0;
};
SyntheticLog writeSyntheticLog(McapWriter& w, double seconds, std::uint64_t seed) {
  SyntheticLog log;
  std::mt19937_64 rng(seed);
  const std::uint16_t s = w.addSchema("rmpwbc.Test", "jsonschema", R"({"type":"object"})");
  const std::uint16_t ch[3] = {w.addChannel(s, "/fast", "json"), w.addChannel(s, "/mid", "json"),
                               w.addChannel(s, "/slow", "json", {{"k", "v"}})};
  const int every[3] = {1, 2, 10};
  std::uint32_t sequence[3] = {0, 0, 0};
  const int ticks = static_cast<int>(seconds * 100);
  for (int tick = 0; tick < ticks; ++tick) {
    const std::uint64_t t = static_cast<std::uint64_t>(tick) * 10'000'000;
    for (int c = 0; c < 3; ++c) {
      if (tick % every[c] != 0) continue;
      std::string data = "{\"tick\":" + std::to_string(tick) + ",\"values\":[";
      const int n = 5 + static_cast<int>(rng() % 40);
      for (int k = 0; k < n; ++k) {
        if (k > 0) data += ',';
        data += std::to_string(static_cast<int>(rng() % 1000) - 500);
      }
      data += "]}";
      w.writeMessage(ch[c], t, t + 1, data);
      log.written.push_back({ch[c], sequence[c]++, t, t + 1, data});
      log.largest_record = std::max<std::uint64_t>(log.largest_record, 9 + 22 + data.size());
    }
  }
  return log;
}

TEST(McapWriter, ChunksCloseAtTheirSizeOrTheirDurationWhicheverComesFirst) {
  for (const mcap::Compression compression : {mcap::Compression::kNone, mcap::Compression::kZstd}) {
    for (const std::uint64_t chunk_bytes : {std::uint64_t{3000}, std::uint64_t{1} << 20}) {
      SCOPED_TRACE(std::string(mcap::compressionName(compression)) + " chunk_bytes " + std::to_string(chunk_bytes));
      const std::string path = tempPath("chunks.mcap");
      McapWriterOptions o;
      o.compression = compression;
      o.chunk_bytes = chunk_bytes;
      o.chunk_duration_ns = 250'000'000;
      McapWriter w(o);
      ASSERT_EQ(w.open(path), "");
      const SyntheticLog log = writeSyntheticLog(w, 3.0, 7);
      ASSERT_EQ(w.close(), "");
      ParsedMcap f;
      const auto errors = checkMcapLayout(readFileBytes(path), f);
      ASSERT_TRUE(errors.empty()) << join(errors);
      EXPECT_EQ(f.messages, log.written);
      ASSERT_GT(f.chunks.size(), 1u);
      EXPECT_EQ(f.chunks.size(), w.chunkCount());
      for (std::size_t k = 0; k < f.chunks.size(); ++k) {
        const test::ParsedChunk& c = f.chunks[k];
        EXPECT_EQ(c.compression, mcap::compressionName(compression));
        // Within both bounds: less than the duration of log time; at most one record past the size.
        EXPECT_LT(c.end_time - c.start_time, o.chunk_duration_ns) << "chunk " << k;
        EXPECT_LT(c.uncompressed_size, chunk_bytes + log.largest_record) << "chunk " << k;
        if (k + 1 < f.chunks.size()) {
          // And closed for a reason: full, or the next message would have made it too long.
          const bool full = c.uncompressed_size >= chunk_bytes;
          const bool long_enough = f.chunks[k + 1].messages.front().log_time - c.start_time >= o.chunk_duration_ns;
          EXPECT_TRUE(full || long_enough) << "chunk " << k << " closed early";
        }
        // Random digits in JSON: zstd saves about half (the ratio of real logs is measured on pat-sim's).
        if (compression == mcap::Compression::kZstd) {
          EXPECT_LT(c.compressed_size, c.uncompressed_size) << "chunk " << k;
        }
      }
      std::filesystem::remove(path);
    }
  }
}

// The summary's Chunk Index records spill to a temporary file beyond index_memory_bytes (the writer's memory stays
// bounded however long a log runs): the file is byte for byte the one written with them all in memory, whether
// they spill at every chunk, every few chunks, or (a stream the caller opened) to tmpfile().
TEST(McapWriter, TheChunkIndexSpillsToATemporaryFileAndTheLogIsTheSame) {
  const auto write = [](std::uint64_t index_memory_bytes, bool stream, std::uint64_t& spilled) {
    const std::string path = tempPath("spill.mcap");
    McapWriterOptions o;
    o.chunk_bytes = 3000;
    o.chunk_duration_ns = 250'000'000;
    o.index_memory_bytes = index_memory_bytes;
    McapWriter w(o);
    if (stream) {
      EXPECT_EQ(w.openStream(std::fopen(path.c_str(), "wb"), path), "");
    } else {
      EXPECT_EQ(w.open(path), "");
    }
    writeSyntheticLog(w, 3.0, 7);
    EXPECT_EQ(w.close(), "");
    spilled = w.spilledIndexBytes();
    std::vector<unsigned char> bytes = readFileBytes(path);
    std::filesystem::remove(path);
    return bytes;
  };
  std::uint64_t spilled = 0;
  const std::vector<unsigned char> in_memory = write(std::uint64_t{1} << 30, false, spilled);
  EXPECT_EQ(spilled, 0u);
  ParsedMcap f;
  const auto errors = checkMcapLayout(in_memory, f);
  ASSERT_TRUE(errors.empty()) << join(errors);
  ASSERT_GT(f.chunks.size(), 20u);
  for (const std::uint64_t memory : {std::uint64_t{0}, std::uint64_t{500}}) {
    for (const bool stream : {false, true}) {
      SCOPED_TRACE("index_memory_bytes " + std::to_string(memory) + (stream ? ", a stream" : ", a path"));
      const std::vector<unsigned char> spilled_log = write(memory, stream, spilled);
      EXPECT_GT(spilled, 0u);
      EXPECT_TRUE(spilled_log == in_memory) << "the log differs (" << spilled_log.size() << " vs " << in_memory.size() << " bytes)";
    }
  }
}

TEST(McapWriter, KeepsGivenIdsAndSequenceNumbers) {
  const std::string path = tempPath("ids.mcap");
  McapWriter w;
  ASSERT_EQ(w.open(path), "");
  EXPECT_EQ(w.defineSchema(5, "s", "jsonschema", "{}"), "");
  EXPECT_NE(w.defineSchema(5, "t", "jsonschema", "{}"), "");  // taken
  EXPECT_NE(w.defineSchema(0, "t", "jsonschema", "{}"), "");  // reserved
  EXPECT_EQ(w.defineChannel(7, 5, "/b", "json", {}), "");
  EXPECT_NE(w.defineChannel(7, 5, "/c", "json", {}), "");
  EXPECT_EQ(w.addChannel(5, "/next", "json"), 8);  // after the highest id
  w.writeMessageWithSequence(7, 42, 100, 101, "{}");
  w.writeMessage(7, 200, 200, "{}");  // continues from the given sequence
  w.writeMessage(3, 200, 200, "{}");  // an unused slot is no channel
  EXPECT_EQ(w.refusedMessages(), 1u);
  ASSERT_EQ(w.close(), "");
  ParsedMcap f;
  const auto errors = checkMcapLayout(readFileBytes(path), f);
  EXPECT_TRUE(errors.empty()) << join(errors);
  ASSERT_EQ(f.messages.size(), 2u);
  EXPECT_EQ(f.messages[0], (test::ParsedMessage{7, 42, 100, 101, "{}"}));
  EXPECT_EQ(f.messages[1].sequence, 43u);
  EXPECT_EQ(f.schemas.count(5), 1u);
  EXPECT_EQ(f.channels.at(7), "/b");
  std::filesystem::remove(path);
}

// A stream that accepts `budget` bytes, then fails every write with ENOSPC, like a disk that fills up.
struct FullDisk {
  std::string bytes;
  std::size_t budget;
};
ssize_t fullDiskWrite(void* cookie, const char* data, size_t size) {
  auto* disk = static_cast<FullDisk*>(cookie);
  const std::size_t n = std::min(size, disk->budget - disk->bytes.size());
  disk->bytes.append(data, n);
  // A short write reports why, as write(2) does on the call after a partial one (stdio does not retry a cookie).
  if (n < size) errno = ENOSPC;
  return n == 0 && size > 0 ? -1 : static_cast<ssize_t>(n);
}

TEST(McapWriter, AFullDiskStopsTheLogCountsTheLossAndKeepsTheClosedChunks) {
  for (const std::size_t budget : {std::size_t{5000}, std::size_t{20000}, std::size_t{60000}}) {
    SCOPED_TRACE("budget " + std::to_string(budget));
    FullDisk disk{{}, budget};
    cookie_io_functions_t io{};
    io.write = fullDiskWrite;
    std::FILE* stream = fopencookie(&disk, "w", io);
    ASSERT_NE(stream, nullptr);
    McapWriterOptions o;
    o.chunk_bytes = 4096;
    McapWriter w(o);
    ASSERT_EQ(w.openStream(stream, "full-disk"), "");
    const SyntheticLog log = writeSyntheticLog(w, 10.0, 11);
    ASSERT_NE(w.error(), "");
    EXPECT_NE(w.error().find("No space left on device"), std::string::npos) << w.error();
    EXPECT_NE(w.error().find("full-disk"), std::string::npos) << w.error();
    // Every message is either in a closed chunk or counted as lost; nothing is written after the error.
    EXPECT_EQ(w.messageCount() + w.lostMessages(), log.written.size());
    EXPECT_GT(w.lostMessages(), 0u);
    const std::size_t size_at_error = disk.bytes.size();
    w.writeMessage(1, 0, 0, "{}");
    EXPECT_EQ(w.close(), w.error());
    EXPECT_EQ(disk.bytes.size(), size_at_error);
    EXPECT_EQ(w.messageCount() + w.lostMessages(), log.written.size() + 1);

    // What reached the disk reads back: exactly the messages of the closed chunks, in order.
    const std::string path = tempPath("full_disk.mcap");
    {
      std::FILE* out = std::fopen(path.c_str(), "wb");
      ASSERT_NE(out, nullptr);
      ASSERT_EQ(std::fwrite(disk.bytes.data(), 1, disk.bytes.size(), out), disk.bytes.size());
      std::fclose(out);
    }
    struct Collect : McapScanVisitor {
      std::vector<test::ParsedMessage> messages;
      void message(std::uint16_t c, std::uint32_t s, std::uint64_t t, std::uint64_t p, std::string_view d) override {
        messages.push_back({c, s, t, p, std::string(d)});
      }
    } collect;
    const McapScanResult scan = scanMcap(path, collect);
    EXPECT_EQ(scan.error, "");
    EXPECT_FALSE(scan.data_end);
    EXPECT_EQ(scan.chunks, w.chunkCount());
    ASSERT_EQ(collect.messages.size(), w.messageCount());
    EXPECT_TRUE(std::equal(collect.messages.begin(), collect.messages.end(), log.written.begin()));
    std::filesystem::remove(path);
  }
}

TEST(McapWriter, UnwritablePathIsAClearError) {
  McapWriter w;
  const std::string e = w.open("/nonexistent-folder/x.mcap");
  EXPECT_NE(e.find("/nonexistent-folder/x.mcap"), std::string::npos) << e;
  EXPECT_FALSE(w.isOpen());
  w.writeMessage(1, 0, 0, "{}");
  EXPECT_EQ(w.refusedMessages(), 1u);
}

TEST(McapWriter, ADeviceWithNoSpaceFailsAtOpen) {
  // /dev/full: every write fails with ENOSPC; the header cannot be written, open() says so.
  McapWriter w;
  const std::string e = w.open("/dev/full");
  EXPECT_NE(e.find("No space left on device"), std::string::npos) << e;
  w.writeMessage(1, 0, 0, "{}");
  EXPECT_EQ(w.close(), e);
}

}  // namespace
}  // namespace rmpwbc::log

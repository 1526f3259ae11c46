// The MCAP writer checked byte by byte against the specification's layout (an independent reading of the bytes
// here; the independent reader @mcap/core reads the same files in test_mcap_files_read_back), and its CRC-32
// against the standard check value.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "firmware/log/crc32.hpp"
#include "firmware/log/mcap_writer.hpp"

namespace rmpwbc::log {
namespace {

std::vector<unsigned char> readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::uint64_t le(const std::vector<unsigned char>& b, std::size_t at, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | b[at + static_cast<std::size_t>(i)];
  return v;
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

TEST(McapWriter, RecordsFollowTheSpecificationLayout) {
  // RMPWBC_MCAP_KEEP=<folder>: keep the file there (test_mcap_read_back reads it with @mcap/core).
  const char* keep = std::getenv("RMPWBC_MCAP_KEEP");
  const std::filesystem::path folder = keep != nullptr ? std::filesystem::path(keep) : std::filesystem::temp_directory_path();
  const std::string path = (folder / (keep != nullptr ? "writer_layout.mcap" : "rmpwbc_test_mcap_writer.mcap")).string();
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

  const auto b = readAll(path);
  const unsigned char magic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
  ASSERT_GT(b.size(), 16u + 9u + 20u);
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(b[static_cast<std::size_t>(i)], magic[i]);
    EXPECT_EQ(b[b.size() - 8 + static_cast<std::size_t>(i)], magic[i]);
  }
  // Walk the records from the header to the footer: every length lands on the next opcode.
  std::size_t at = 8;
  std::vector<int> opcodes;
  std::size_t data_end = 0, footer = 0;
  while (at < b.size() - 8) {
    opcodes.push_back(b[at]);
    if (b[at] == 0x0F) data_end = at;
    if (b[at] == 0x02) footer = at;
    at += 9 + static_cast<std::size_t>(le(b, at + 1, 8));
  }
  EXPECT_EQ(at, b.size() - 8);
  // Header, Schema, Channel, 2 Messages, Data End, summary (Schema, Channel, Statistics), 3 Summary Offsets, Footer.
  EXPECT_EQ(opcodes, (std::vector<int>{0x01, 0x03, 0x04, 0x05, 0x05, 0x0F, 0x03, 0x04, 0x0B, 0x0E, 0x0E, 0x0E, 0x02}));
  // The first message: channel 1, sequence 0, log time 5, publish time 6, then the payload.
  std::size_t m = 8;
  for (int i = 0; i < 3; ++i) m += 9 + static_cast<std::size_t>(le(b, m + 1, 8));
  EXPECT_EQ(le(b, m + 9, 2), 1u);
  EXPECT_EQ(le(b, m + 11, 4), 0u);
  EXPECT_EQ(le(b, m + 15, 8), 5u);
  EXPECT_EQ(le(b, m + 23, 8), 6u);
  EXPECT_EQ(std::string(b.begin() + static_cast<long>(m + 31), b.begin() + static_cast<long>(m + 38)), "{\"x\":1}");
  // Data End's CRC covers everything before it; the footer's CRC the summary through summary_offset_start.
  EXPECT_EQ(le(b, data_end + 9, 4), crc32(b.data(), data_end));
  const std::size_t summary_start = le(b, footer + 9, 8);
  EXPECT_EQ(summary_start, data_end + 9 + 4);
  EXPECT_EQ(b[le(b, footer + 17, 8)], 0x0E);  // summary_offset_start points at the first Summary Offset
  EXPECT_EQ(le(b, footer + 25, 4), crc32(b.data() + summary_start, footer + 25 - summary_start));
  if (keep == nullptr) std::filesystem::remove(path);
}

TEST(McapWriter, UnwritablePathIsAClearError) {
  McapWriter w;
  const std::string e = w.open("/nonexistent-folder/x.mcap");
  EXPECT_NE(e.find("/nonexistent-folder/x.mcap"), std::string::npos) << e;
  EXPECT_FALSE(w.isOpen());
  w.writeMessage(1, 0, 0, "{}");
  EXPECT_EQ(w.refusedMessages(), 1u);
}

}  // namespace
}  // namespace rmpwbc::log

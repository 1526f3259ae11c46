// An independent reading of an MCAP file's bytes for the log tests, written from the specification
// (https://mcap.dev/spec) and sharing no code with firmware/log/ (its own field decoding and its own bit-wise
// CRC-32; zstd through libzstd directly). checkMcapLayout() walks the whole file and checks every relation the
// specification states between the records: the magic at both ends; Header first; each Chunk's sizes, times and
// uncompressed CRC; the Message Index records after each chunk (one per channel in it, every entry pointing at a
// Message record of that channel and log time); Data End's CRC; the summary's Schema, Channel, Chunk Index
// (offsets, lengths, times, message index offsets and length, compression, sizes) and Statistics records
// against the data section; every Summary Offset against the group it names; the Footer and its CRC.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace rmpwbc::log::test {

struct ParsedMessage {
  std::uint16_t channel = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0, publish_time = 0;
  std::string data;
  bool operator==(const ParsedMessage&) const = default;
};

struct ParsedChunk {
  std::uint64_t offset = 0, length = 0;  // of the Chunk record, in the file
  std::uint64_t start_time = 0, end_time = 0, uncompressed_size = 0, compressed_size = 0;
  std::string compression;
  std::vector<ParsedMessage> messages;
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;  // where each channel's Message Index was found
  std::uint64_t message_index_length = 0;
};

struct ParsedMcap {
  std::vector<int> opcodes;  // every top-level record in file order
  std::map<std::uint16_t, std::string> schemas;   // id -> name
  std::map<std::uint16_t, std::string> channels;  // id -> topic
  std::vector<ParsedChunk> chunks;
  std::vector<ParsedMessage> messages;  // in file order, chunked or not
  std::uint64_t summary_start = 0, summary_offset_start = 0;
  std::map<int, std::pair<std::uint64_t, std::uint64_t>> summary_offsets;  // group opcode -> (start, length)
};

// Reads a file whole.
std::vector<unsigned char> readFileBytes(const std::string& path);
// The problems found (empty: the file follows the specification) and what was read.
std::vector<std::string> checkMcapLayout(const std::vector<unsigned char>& bytes, ParsedMcap& parsed);
// The bit-wise CRC-32 (reflected 0xEDB88320), the slowest and plainest form, as the reference.
std::uint32_t referenceCrc32(const unsigned char* data, std::size_t size);

}  // namespace rmpwbc::log::test

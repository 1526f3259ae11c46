// The constants of the MCAP format (https://mcap.dev/spec, major version 0) that the writer, the scanner and the
// recovery share: the magic and the record opcodes. Every record is <opcode u8><content length u64><content>,
// little-endian; strings and byte fields carry a length prefix (u32 for strings, u64 for a chunk's records).
#pragma once

#include <cstddef>
#include <cstdint>

namespace rmpwbc::log::mcap {

inline constexpr char kMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};
inline constexpr std::size_t kMagicSize = sizeof kMagic;
inline constexpr std::size_t kRecordPrefixSize = 1 + 8;  // opcode + content length

enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// A Message record's fixed fields before its payload: channel id u16, sequence u32, log time u64, publish time u64.
inline constexpr std::size_t kMessageFieldsSize = 2 + 4 + 8 + 8;
// The Footer's content: summary start u64, summary offset start u64, summary CRC u32.
inline constexpr std::size_t kFooterContentSize = 8 + 8 + 4;

const char* opcodeName(std::uint8_t opcode);

}  // namespace rmpwbc::log::mcap

#include "firmware/log/mcap_format.hpp"

namespace rmpwbc::log::mcap {

const char* opcodeName(std::uint8_t opcode) {
  switch (opcode) {
    case kHeader: return "Header";
    case kFooter: return "Footer";
    case kSchema: return "Schema";
    case kChannel: return "Channel";
    case kMessage: return "Message";
    case kChunk: return "Chunk";
    case kMessageIndex: return "Message Index";
    case kChunkIndex: return "Chunk Index";
    case kAttachment: return "Attachment";
    case kAttachmentIndex: return "Attachment Index";
    case kStatistics: return "Statistics";
    case kMetadata: return "Metadata";
    case kMetadataIndex: return "Metadata Index";
    case kSummaryOffset: return "Summary Offset";
    case kDataEnd: return "Data End";
    default: return "unknown";
  }
}

}  // namespace rmpwbc::log::mcap

#include "firmware/log/mcap_compression.hpp"

#include <zstd.h>

namespace rmpwbc::log::mcap {

std::string_view compressionName(Compression c) { return c == Compression::kZstd ? "zstd" : ""; }

std::optional<Compression> parseCompressionOption(std::string_view option) {
  if (option == "none") return Compression::kNone;
  if (option == "zstd") return Compression::kZstd;
  return std::nullopt;
}

ChunkCompressor::ChunkCompressor(Compression compression, int zstd_level)
    : compression_(compression), level_(zstd_level) {
  if (compression_ == Compression::kZstd) context_ = ZSTD_createCCtx();
}

ChunkCompressor::~ChunkCompressor() { ZSTD_freeCCtx(context_); }

std::optional<std::string_view> ChunkCompressor::compress(std::string_view records, std::string& error) {
  if (compression_ == Compression::kNone) return records;
  if (context_ == nullptr) {
    error = "zstd: cannot create a compression context (out of memory)";
    return std::nullopt;
  }
  const std::size_t bound = ZSTD_compressBound(records.size());
  if (buffer_.size() < bound) buffer_.resize(bound);
  const std::size_t n = ZSTD_compressCCtx(context_, buffer_.data(), buffer_.size(), records.data(), records.size(), level_);
  if (ZSTD_isError(n) != 0) {
    error = std::string("zstd: ") + ZSTD_getErrorName(n);
    return std::nullopt;
  }
  return std::string_view(buffer_.data(), n);
}

std::string decompressChunk(std::string_view compression, std::string_view records, std::uint64_t uncompressed_size,
                            std::string& out) {
  if (compression.empty()) {
    if (records.size() != uncompressed_size) {
      return "uncompressed chunk of " + std::to_string(records.size()) + " bytes declares " +
             std::to_string(uncompressed_size);
    }
    out.assign(records.data(), records.size());
    return {};
  }
  if (compression != "zstd") return "compression '" + std::string(compression) + "' is not supported (only zstd)";
  out.resize(static_cast<std::size_t>(uncompressed_size));
  const std::size_t n = ZSTD_decompress(out.data(), out.size(), records.data(), records.size());
  if (ZSTD_isError(n) != 0) return std::string("zstd: ") + ZSTD_getErrorName(n);
  if (n != uncompressed_size) {
    return "zstd: " + std::to_string(n) + " bytes decompressed, the chunk declares " + std::to_string(uncompressed_size);
  }
  return {};
}

}  // namespace rmpwbc::log::mcap

// Compression of MCAP chunks with Debian's libzstd (MCAP's compression names: "" = none, "zstd"). The compressor
// keeps one zstd context and one output buffer for the life of the writer, so a chunk costs no allocation once
// the buffer has grown to the largest chunk's bound.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

struct ZSTD_CCtx_s;

namespace rmpwbc::log::mcap {

enum class Compression : std::uint8_t { kNone, kZstd };

// The name a Chunk record carries ("" or "zstd").
std::string_view compressionName(Compression c);
// The name configuration files and command lines use ("none" or "zstd"); nullopt for anything else.
std::optional<Compression> parseCompressionOption(std::string_view option);
inline constexpr const char* kCompressionOptions = "none | zstd";

// zstd level 1. On a 10 s pat-sim step log in 1 MiB blocks (`zstd -b1 -e9 -B1048576` on the uncompressed
// records, this machine): level 1 5.51x at 503 MB/s, level 3 (zstd's own default) 5.08x at 264 MB/s, level 6
// 5.51x at 69 MB/s, level 9 5.69x at 46 MB/s. The logs are JSON whose doubles print 17 digits: those digits are
// the entropy, and higher levels buy little of it back for the log thread's time.
inline constexpr int kDefaultZstdLevel = 1;

class ChunkCompressor {
 public:
  ChunkCompressor(Compression compression, int zstd_level);
  ~ChunkCompressor();
  ChunkCompressor(const ChunkCompressor&) = delete;
  ChunkCompressor& operator=(const ChunkCompressor&) = delete;

  [[nodiscard]] Compression compression() const { return compression_; }
  // The compressed bytes of `records` (valid until the next call), or `records` itself without compression. On
  // failure returns nullopt and sets `error`.
  std::optional<std::string_view> compress(std::string_view records, std::string& error);

 private:
  Compression compression_;
  int level_;
  ZSTD_CCtx_s* context_ = nullptr;
  std::string buffer_;
};

// Decompresses a chunk's records (`compression` as the Chunk record names it) into `out`, which must end up
// exactly `uncompressed_size` bytes long. Returns an error sentence, or empty.
std::string decompressChunk(std::string_view compression, std::string_view records, std::uint64_t uncompressed_size,
                            std::string& out);

}  // namespace rmpwbc::log::mcap

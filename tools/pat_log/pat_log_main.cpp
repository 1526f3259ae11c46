// pat-log: tools for the MCAP run logs of pat-sim and pat-firmware (firmware/log/).
//   pat-log recover IN OUT   a cut or damaged log -> a complete, indexed one (every complete, CRC-valid chunk)
//   pat-log info FILE        channels, counts, time range, chunks, compression ratio, complete or cut
// Exit codes: 0 done, 1 the input cannot be used or the output cannot be written, 2 usage error.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <string>

#include "firmware/log/mcap_recovery.hpp"
#include "tools/pat_log/log_info.hpp"

namespace {

using rmpwbc::log::McapScanResult;
using rmpwbc::log::RecoveryOptions;
using rmpwbc::log::RecoveryReport;

int recover(const std::string& in, const std::string& out, const RecoveryOptions& options) {
  const RecoveryReport r = rmpwbc::log::recoverMcap(in, out, options);
  if (!r.error.empty()) {
    std::fprintf(stderr, "pat-log recover: %s\n", r.error.c_str());
    return 1;
  }
  const McapScanResult& s = r.scan;
  std::printf("read %s: %llu bytes, %llu complete chunks", in.c_str(), static_cast<unsigned long long>(s.file_size),
              static_cast<unsigned long long>(s.chunks));
  if (s.dropped_chunks > 0) std::printf(", %llu damaged chunks left out", static_cast<unsigned long long>(s.dropped_chunks));
  std::printf(", %llu messages\n", static_cast<unsigned long long>(s.messages));
  if (s.data_end) {
    std::printf("  the data section is complete (Data End reached)\n");
  } else {
    std::printf("  readable up to byte %llu: %s\n", static_cast<unsigned long long>(s.good_end), s.stop.c_str());
  }
  for (const std::string& p : s.problems) std::printf("  problem: %s\n", p.c_str());
  for (const std::string& n : r.notes) std::printf("  note: %s\n", n.c_str());
  if (r.orphan_messages > 0) {
    std::printf("  %llu messages on channels the readable part does not define were left out\n",
                static_cast<unsigned long long>(r.orphan_messages));
  }
  std::printf("wrote %s: %llu messages in %llu chunks, %llu bytes, indexed\n", out.c_str(),
              static_cast<unsigned long long>(r.messages_written), static_cast<unsigned long long>(r.chunks_written),
              static_cast<unsigned long long>(r.bytes_written));
  return 0;
}

int info(const std::string& path) {
  std::string error;
  const std::string report = rmpwbc::log::logInfo(path, error);
  if (!error.empty()) {
    std::fprintf(stderr, "pat-log info: %s\n", error.c_str());
    return 1;
  }
  std::fputs(report.c_str(), stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pat-log: the MCAP run logs of pat-sim and pat-firmware"};
  app.require_subcommand(1);

  std::string in, out, info_path, compression = "zstd";
  double chunk_seconds = 0.5;
  std::uint64_t chunk_bytes = 1u << 20;
  bool force = false;
  CLI::App* rec = app.add_subcommand(
      "recover", "write a complete, indexed copy of a cut or damaged log: every complete, CRC-valid chunk and every "
                 "complete record after them (the input is never changed)");
  rec->add_option("IN", in, "the damaged log")->required();
  rec->add_option("OUT", out, "the new log (must not exist, unless --force)")->required();
  rec->add_flag("--force", force, "replace OUT if it exists");
  rec->add_option("--compression", compression, "the new log's chunk compression: none | zstd (default zstd)")
      ->check(CLI::IsMember({"none", "zstd"}));
  rec->add_option("--chunk-bytes", chunk_bytes, "uncompressed bytes per chunk (default 1 MiB)")
      ->check(CLI::Range(rmpwbc::log::kMinChunkBytes, rmpwbc::log::kMaxChunkBytes));
  rec->add_option("--chunk-seconds", chunk_seconds, "log time per chunk (default 0.5 s)")
      ->check(CLI::Range(rmpwbc::log::kMinChunkSeconds, rmpwbc::log::kMaxChunkSeconds));
  CLI::App* inf = app.add_subcommand("info", "channels, message counts, time range, chunks, compression ratio, and "
                                             "whether the log is complete or cut");
  inf->add_option("FILE", info_path, "the log")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (rec->parsed()) {
    RecoveryOptions options;
    options.overwrite = force;
    options.writer.compression = *rmpwbc::log::mcap::parseCompressionOption(compression);
    options.writer.chunk_bytes = chunk_bytes;
    options.writer.chunk_duration_ns = static_cast<std::uint64_t>(std::llround(chunk_seconds * 1e9));
    return recover(in, out, options);
  }
  return info(info_path);
}

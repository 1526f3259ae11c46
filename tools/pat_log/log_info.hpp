// `pat-log info FILE`: what an MCAP log holds, from reading it whole (firmware/log/mcap_scanner.hpp), so that a
// cut file is described as well as a complete one: channels with schema and message count, the time range, the
// chunks and their compression ratio, and whether the file is complete and indexed (else where it is cut).
#pragma once

#include <string>

namespace rmpwbc::log {

// The report, or an error sentence in `error` (not MCAP, unreadable). A cut or damaged file is a report, not an
// error.
std::string logInfo(const std::string& path, std::string& error);

}  // namespace rmpwbc::log

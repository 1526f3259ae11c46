#include "hal/can/candump_log_writer.hpp"

#include <cerrno>
#include <cstring>

#include "hal/can/candump_format.hpp"

namespace rmpwbc::hal::can {

CandumpLogWriter::~CandumpLogWriter() { close(); }

std::string CandumpLogWriter::open(const std::string& path, const std::string& interface_name) {
  if (isOpen()) return "bus log '" + path + "': a log is already open";
  CandumpLine probe;
  if (formatCandumpLine(CanFrame{}, 0, interface_name.c_str(), probe) == 0) {
    return "bus log '" + path + "': interface name '" + interface_name +
           "' must have 1 to 15 characters, no spaces or '#'";
  }
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) return "bus log '" + path + "': cannot create the file (" + std::strerror(errno) + ")";
  interface_name_ = interface_name;
  frames_written_ = 0;
  failed_ = false;
  return {};
}

bool CandumpLogWriter::write(const CanFrame& frame, std::int64_t timestamp_ns) {
  if (file_ == nullptr) return false;
  CandumpLine line;
  const std::size_t length = formatCandumpLine(frame, timestamp_ns, interface_name_.c_str(), line);
  if (length == 0) return false;
  if (std::fwrite(line.data(), 1, length, file_) != length) {
    failed_ = true;
    return false;
  }
  ++frames_written_;
  return true;
}

bool CandumpLogWriter::close() {
  if (file_ == nullptr) return !failed_;
  const bool flushed = std::fflush(file_) == 0 && std::ferror(file_) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  return flushed && closed && !failed_;
}

}  // namespace rmpwbc::hal::can

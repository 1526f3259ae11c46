#include "sim_host/support/progress_line.hpp"

#include <unistd.h>

#include <cmath>
#include <utility>

namespace rmpwbc::sim {

namespace {

bool isTerminal(std::FILE* stream) { return stream != nullptr && ::isatty(::fileno(stream)) == 1; }

}  // namespace

ProgressLine::ProgressLine(std::FILE* stream, std::string label, ProgressStyle style, double min_interval_s,
                           double lines_interval_s)
    : stream_(stream),
      label_(std::move(label)),
      in_place_(style == ProgressStyle::kInPlace || (style == ProgressStyle::kAuto && isTerminal(stream))),
      min_interval_s_(in_place_ ? min_interval_s : lines_interval_s),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

std::string ProgressLine::formatDuration(double seconds) {
  char b[48];
  if (!std::isfinite(seconds) || seconds < 0.0) return "?";
  if (seconds < 60.0) {
    std::snprintf(b, sizeof b, "%.1f s", seconds);
  } else if (seconds < 3600.0) {
    const auto s = static_cast<long long>(std::llround(seconds));
    std::snprintf(b, sizeof b, "%lldm%02llds", s / 60, s % 60);
  } else {
    const auto m = static_cast<long long>(std::llround(seconds / 60.0));
    std::snprintf(b, sizeof b, "%lldh%02lldm", m / 60, m % 60);
  }
  return b;
}

void ProgressLine::update(std::size_t done, std::size_t total) {
  if (stream_ == nullptr) return;
  const auto now = std::chrono::steady_clock::now();
  const bool finished = done >= total;
  if (!finished && printed_ && std::chrono::duration<double>(now - last_print_).count() < min_interval_s_) return;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  std::string eta = "?";
  if (done > 0) eta = formatDuration(elapsed / static_cast<double>(done) * static_cast<double>(total - done));
  char b[256];
  const int n = std::snprintf(b, sizeof b, "%s: %zu/%zu trials (%.0f%%), elapsed %s, ETA %s", label_.c_str(), done,
                              total, total > 0 ? 100.0 * static_cast<double>(done) / static_cast<double>(total) : 100.0,
                              formatDuration(elapsed).c_str(), eta.c_str());
  std::string line = n > 0 ? std::string(b) : label_;
  if (!in_place_) {
    std::fprintf(stream_, "%s\n", line.c_str());
    std::fflush(stream_);
    last_print_ = now;
    printed_ = true;
    return;
  }
  // Blank out what is left of a longer previous line.
  const std::size_t length = line.size();
  if (length < last_length_) line.append(last_length_ - length, ' ');
  std::fprintf(stream_, "\r%s%s", line.c_str(), finished ? "\n" : "");
  std::fflush(stream_);
  last_length_ = length;
  last_print_ = now;
  printed_ = true;
}

}  // namespace rmpwbc::sim

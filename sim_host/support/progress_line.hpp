// Progress of a long run on a stream (stderr):
//   "<label>: 123/448 trials (27%), elapsed 31.2 s, ETA 1m24s"
// On a terminal one line is rewritten in place with '\r'; into a file or a pipe (a log, CI) whole lines are
// written, less often, so that the log stays readable. Long runs want a sign of life, but a line per trial would
// drown the output, so updates are throttled. Not thread-safe: callers serialise update() (runPushSweep calls
// its progress callback under a lock).
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdio>
#include <string>

namespace rmpwbc::sim {

enum class ProgressStyle : unsigned char {
  kAuto,     // kInPlace if the stream is a terminal, else kLines
  kInPlace,  // one line rewritten with '\r', at most every min_interval_s
  kLines,    // one line per update, at most every lines_interval_s
};

class ProgressLine {
 public:
  ProgressLine(std::FILE* stream, std::string label, ProgressStyle style = ProgressStyle::kAuto,
               double min_interval_s = 0.25, double lines_interval_s = 10.0);

  // Prints when at least min_interval has passed since the last print, and always for done == total (then ends
  // the line with a newline).
  void update(std::size_t done, std::size_t total);

  // "12.3 s", "4m05s", "2h07m".
  static std::string formatDuration(double seconds);

 private:
  std::FILE* stream_;
  std::string label_;
  bool in_place_;
  double min_interval_s_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
  bool printed_ = false;
  std::size_t last_length_ = 0;
};

}  // namespace rmpwbc::sim

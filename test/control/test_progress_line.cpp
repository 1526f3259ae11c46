// The sweep's progress output: in place on a terminal, whole throttled lines into files and pipes, and the
// duration format.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "sim_host/support/progress_line.hpp"

namespace rmpwbc::sim {
namespace {

std::string capture(ProgressStyle style, double min_interval_s, double lines_interval_s, int updates, int total) {
  std::FILE* f = std::tmpfile();
  EXPECT_NE(f, nullptr);
  if (f == nullptr) return {};
  {
    ProgressLine p(f, "sweep", style, min_interval_s, lines_interval_s);
    for (int i = 1; i <= updates; ++i) p.update(static_cast<std::size_t>(i), static_cast<std::size_t>(total));
  }
  std::rewind(f);
  std::string out;
  for (int c = std::fgetc(f); c != EOF; c = std::fgetc(f)) out.push_back(static_cast<char>(c));
  std::fclose(f);
  return out;
}

TEST(ProgressLine, IntoAFileWritesWholeLinesWithoutCarriageReturns) {
  // kAuto on a file (not a terminal) is kLines; no throttling here so every update is a line.
  const std::string out = capture(ProgressStyle::kAuto, 0.0, 0.0, 3, 3);
  EXPECT_EQ(out.find('\r'), std::string::npos) << out;
  EXPECT_EQ(out.rfind("sweep: 1/3 trials (33%), elapsed ", 0), 0u) << out;
  EXPECT_NE(out.find("\nsweep: 2/3 trials (67%)"), std::string::npos) << out;
  int lines = 0;
  for (char c : out) lines += c == '\n' ? 1 : 0;
  EXPECT_EQ(lines, 3);
  EXPECT_NE(out.find("sweep: 3/3 trials (100%)"), std::string::npos) << out;
}

TEST(ProgressLine, LinesAreThrottledButTheLastOneIsAlwaysWritten) {
  const std::string out = capture(ProgressStyle::kLines, 0.0, 3600.0, 50, 50);
  int lines = 0;
  for (char c : out) lines += c == '\n' ? 1 : 0;
  EXPECT_EQ(lines, 2) << out;  // the first update and the final one
  EXPECT_NE(out.find("sweep: 50/50 trials (100%)"), std::string::npos) << out;
}

TEST(ProgressLine, InPlaceRewritesOneLineAndEndsIt) {
  const std::string out = capture(ProgressStyle::kInPlace, 0.0, 0.0, 3, 3);
  EXPECT_EQ(out.front(), '\r');
  int returns = 0, newlines = 0;
  for (char c : out) {
    returns += c == '\r' ? 1 : 0;
    newlines += c == '\n' ? 1 : 0;
  }
  EXPECT_EQ(returns, 3);
  EXPECT_EQ(newlines, 1);
  EXPECT_EQ(out.back(), '\n');
}

TEST(ProgressLine, FormatsDurations) {
  EXPECT_EQ(ProgressLine::formatDuration(12.34), "12.3 s");
  EXPECT_EQ(ProgressLine::formatDuration(245.0), "4m05s");
  EXPECT_EQ(ProgressLine::formatDuration(7620.0), "2h07m");
  EXPECT_EQ(ProgressLine::formatDuration(-1.0), "?");
}

}  // namespace
}  // namespace rmpwbc::sim

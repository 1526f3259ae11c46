// Runs a command line through the shell for tests of the command-line tools: exit code, whether a signal ended it,
// and stdout+stderr together. A time limit (coreutils `timeout`, exit 124 when it fired) turns a hang into a failed
// test instead of a stuck test suite.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace rmpwbc::test {

struct CommandResult {
  int exit_code = -1;       // 124: the time limit fired
  bool signalled = false;   // ended by a signal (a crash)
  std::string output;       // stdout and stderr
};

inline CommandResult runCommand(const std::string& command, int timeout_seconds = 60) {
  const std::string line =
      "timeout --kill-after=5 " + std::to_string(timeout_seconds) + " " + command + " 2>&1";
  CommandResult r;
  FILE* p = popen(line.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), static_cast<int>(buf.size()), p) != nullptr) r.output += buf.data();
  const int status = pclose(p);
  r.signalled = WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) > 128);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace rmpwbc::test

// Positional arguments and environment variables of the development probes (test/control/*_probe.cpp). A probe
// is still a program people type numbers into: a typo stops it with exit 2 and the usage line, instead of running
// on atof's silent 0 (the strict rules of every other command line: firmware/config/strict_number.hpp).
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "firmware/config/strict_number.hpp"

namespace rmpwbc::test {

class ProbeArguments {
 public:
  // `usage` is the line printed after any error; more than `max_positional` arguments, or fewer than
  // `min_positional`, is an error.
  ProbeArguments(int argc, char** argv, const char* name, const char* usage, int min_positional, int max_positional)
      : argc_(argc), argv_(argv), name_(name), usage_(usage) {
    if (argc - 1 < min_positional) fail("too few arguments");
    if (argc - 1 > max_positional) fail("too many arguments");
  }

  [[noreturn]] void fail(const std::string& why) const {
    std::fprintf(stderr, "%s: %s\nusage: %s %s\n", name_, why.c_str(), name_, usage_);
    std::exit(2);
  }

  bool has(int index) const { return index < argc_; }
  const char* text(int index, const char* fallback) const { return has(index) ? argv_[index] : fallback; }

  double real(int index, double fallback, const char* what) const {
    return has(index) ? parseReal(argv_[index], what) : fallback;
  }

  std::uint64_t integer(int index, std::uint64_t fallback, const char* what) const {
    if (!has(index)) return fallback;
    std::string why;
    const std::optional<std::uint64_t> v = config::parseStrictInteger<std::uint64_t>(argv_[index], why);
    if (!v) fail(std::string(what) + ": " + why);
    return *v;
  }

  double environment(const char* variable, double fallback) const {
    const char* value = std::getenv(variable);
    return value != nullptr ? parseReal(value, variable) : fallback;
  }

 private:
  double parseReal(const char* value, const char* what) const {
    std::string why;
    const std::optional<double> v = config::parseStrictDouble(value, why);
    if (!v) fail(std::string(what) + ": " + why);
    return *v;
  }

  int argc_;
  char** argv_;
  const char* name_;
  const char* usage_;
};

}  // namespace rmpwbc::test

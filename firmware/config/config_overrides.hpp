// Command-line overrides of a configuration file's values (`--set section.key=value`), applied to the file's text
// before it is parsed, so that what a run used is still one complete file (a sweep writes it beside its results)
// and the strict reader checks an overridden value exactly like one typed into the file. Start-up only.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace rmpwbc::config {

struct ValueOverride {
  std::string key;    // section.key, as the reader names it
  std::string value;  // the new value, verbatim
};

// "section.key=value" -> {key, value}. Throws ConfigError for a malformed assignment.
ValueOverride parseValueOverride(const std::string& assignment);

// The text with each key's value replaced (its comment kept, marked "(set on the command line)"). Throws
// ConfigError naming `origin` when a key is not in the text or is given twice.
std::string applyValueOverrides(const std::string& text, const std::vector<ValueOverride>& overrides,
                                const std::string& origin);

}  // namespace rmpwbc::config

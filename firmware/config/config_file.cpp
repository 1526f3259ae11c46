#include "firmware/config/config_file.hpp"

#include <sys/stat.h>

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

#include "firmware/config/strict_number.hpp"

namespace rmpwbc::config {
namespace {

std::string trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return {};
  const auto end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}

bool validKey(const std::string& key) {
  if (key.empty()) return false;
  for (char c : key) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '.' || c == '-';
    if (!ok) return false;
  }
  return true;
}

}  // namespace

ConfigFile ConfigFile::parse(const std::string& text, const std::string& origin) {
  ConfigFile file;
  file.origin_ = origin;
  std::istringstream in(text);
  std::string raw;
  std::string section;
  int line_number = 0;
  while (std::getline(in, raw)) {
    ++line_number;
    const auto hash = raw.find('#');
    const std::string line = trim(hash == std::string::npos ? raw : raw.substr(0, hash));
    if (line.empty()) continue;
    const std::string where = origin + ":" + std::to_string(line_number) + ": ";
    if (line.front() == '[') {
      if (line.back() != ']') throw ConfigError(where + "section header is missing its closing ']'");
      section = trim(line.substr(1, line.size() - 2));
      if (!validKey(section)) throw ConfigError(where + "invalid section name '" + section + "'");
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos) throw ConfigError(where + "expected 'key = value', got '" + line + "'");
    const std::string key = trim(line.substr(0, eq));
    const std::string value = trim(line.substr(eq + 1));
    if (!validKey(key)) throw ConfigError(where + "invalid key '" + key + "'");
    if (value.empty()) throw ConfigError(where + "key '" + key + "' has no value");
    const std::string full_key = section.empty() ? key : section + "." + key;
    if (file.entries_.count(full_key) != 0) {
      throw ConfigError(where + "key '" + full_key + "' is repeated (first on line " +
                        std::to_string(file.entries_.at(full_key).line) + ")");
    }
    file.entries_[full_key] = Entry{value, line_number, false};
  }
  return file;
}

ConfigFile ConfigFile::load(const std::string& path, std::string* text_out) {
  // stat first: opening a directory "succeeds" with an empty read, /dev/zero never ends, a FIFO may block.
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) throw ConfigError(path + ": cannot open configuration file");
  if (S_ISDIR(info.st_mode)) throw ConfigError(path + ": is a directory, not a configuration file");
  if (!S_ISREG(info.st_mode)) {
    throw ConfigError(path + ": is not a regular file (a device, pipe or socket), not a configuration file");
  }
  if (static_cast<std::size_t>(info.st_size) > kMaxFileBytes) {
    throw ConfigError(path + ": " + std::to_string(info.st_size) + " bytes, more than a configuration file's limit of " +
                      std::to_string(kMaxFileBytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open configuration file");
  // Bounded read even if the file grew after stat.
  std::string text(kMaxFileBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxFileBytes) throw ConfigError(path + ": larger than " + std::to_string(kMaxFileBytes) + " bytes");
  if (text.find('\0') != std::string::npos) throw ConfigError(path + ": contains NUL bytes, not a text file");
  ConfigFile file = parse(text, path);
  if (file.entries_.empty()) throw ConfigError(path + ": the file is empty (no 'key = value' lines)");
  if (text_out != nullptr) *text_out = std::move(text);
  return file;
}

bool ConfigFile::has(const std::string& key) const { return entries_.count(key) != 0; }

const ConfigFile::Entry* ConfigFile::find(const std::string& key) const {
  const auto it = entries_.find(key);
  if (it == entries_.end()) return nullptr;
  it->second.consumed = true;
  return &it->second;
}

void ConfigFile::recordMissing(const std::string& key, const std::string& fallback) {
  for (const MissingKey& m : missing_) {
    if (m.key == key) return;
  }
  missing_.push_back(MissingKey{key, fallback});
}

void ConfigFile::fail(const Entry& entry, const std::string& key, const std::string& problem) const {
  throw ConfigError(origin_ + ":" + std::to_string(entry.line) + ": " + key + ": " + problem);
}

double ConfigFile::getDouble(const std::string& key, double fallback, double min, double max) {
  const Entry* entry = find(key);
  if (entry == nullptr) {
    // Shortest text that reads back as the same double, so the message shows the default exactly.
    std::array<char, 32> text{};
    const auto written = std::to_chars(text.data(), text.data() + text.size(), fallback);
    recordMissing(key, std::string(text.data(), written.ptr));
    return fallback;
  }
  std::string why;
  const std::optional<double> parsed = parseStrictDouble(entry->value, why);
  if (!parsed) fail(*entry, key, why);
  const double value = *parsed;
  if (value < min || value > max) {
    std::ostringstream msg;
    msg << entry->value << " is outside the allowed range [" << min << ", " << max << "]";
    fail(*entry, key, msg.str());
  }
  return value;
}

int ConfigFile::getInt(const std::string& key, int fallback, int min, int max) {
  const Entry* entry = find(key);
  if (entry == nullptr) {
    recordMissing(key, std::to_string(fallback));
    return fallback;
  }
  std::string why;
  const std::optional<long> parsed = parseStrictInteger<long>(entry->value, why);
  if (!parsed) fail(*entry, key, why);
  const long value = *parsed;
  if (value < min || value > max) {
    fail(*entry, key,
         entry->value + " is outside the allowed range [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  return static_cast<int>(value);
}

bool ConfigFile::getBool(const std::string& key, bool fallback) {
  const Entry* entry = find(key);
  if (entry == nullptr) {
    recordMissing(key, fallback ? "true" : "false");
    return fallback;
  }
  if (entry->value == "true") return true;
  if (entry->value == "false") return false;
  fail(*entry, key, "'" + entry->value + "' is not a boolean (true or false)");
}

std::string ConfigFile::getChoice(const std::string& key, const std::string& fallback,
                                  std::initializer_list<const char*> choices) {
  const Entry* entry = find(key);
  if (entry == nullptr) {
    recordMissing(key, fallback);
    return fallback;
  }
  std::string allowed;
  for (const char* choice : choices) {
    if (entry->value == choice) return entry->value;
    allowed += allowed.empty() ? choice : std::string(", ") + choice;
  }
  fail(*entry, key, "'" + entry->value + "' is not one of: " + allowed);
}

std::string ConfigFile::getString(const std::string& key, const std::string& fallback) {
  const Entry* entry = find(key);
  if (entry == nullptr) recordMissing(key, fallback);
  return entry == nullptr ? fallback : entry->value;
}

void ConfigFile::requireAllConsumed() const {
  std::string unknown;
  for (const auto& [key, entry] : entries_) {
    if (!entry.consumed) unknown += "\n  line " + std::to_string(entry.line) + ": " + key;
  }
  if (!unknown.empty()) throw ConfigError(origin_ + ": unknown keys (misspelt?):" + unknown);
}

void ConfigFile::requireAllPresent() const {
  if (missing_.empty()) return;
  std::string list;
  for (const MissingKey& m : missing_) list += "\n  " + m.key + " (the default would be " + m.fallback + ")";
  throw ConfigError(origin_ + ": " + std::to_string(missing_.size()) +
                    " key(s) missing; a configuration must name every key the controller reads:" + list);
}

}  // namespace rmpwbc::config

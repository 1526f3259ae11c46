#include "firmware/config/config_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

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

ConfigFile ConfigFile::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open configuration file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse(buffer.str(), path);
}

bool ConfigFile::has(const std::string& key) const { return entries_.count(key) != 0; }

const ConfigFile::Entry* ConfigFile::find(const std::string& key) const {
  const auto it = entries_.find(key);
  if (it == entries_.end()) return nullptr;
  it->second.consumed = true;
  return &it->second;
}

void ConfigFile::fail(const Entry& entry, const std::string& key, const std::string& problem) const {
  throw ConfigError(origin_ + ":" + std::to_string(entry.line) + ": " + key + ": " + problem);
}

double ConfigFile::getDouble(const std::string& key, double fallback, double min, double max) {
  const Entry* entry = find(key);
  if (entry == nullptr) return fallback;
  const char* begin = entry->value.c_str();
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(begin, &end);
  if (end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(value)) {
    fail(*entry, key, "'" + entry->value + "' is not a finite number");
  }
  if (value < min || value > max) {
    std::ostringstream msg;
    msg << entry->value << " is outside the allowed range [" << min << ", " << max << "]";
    fail(*entry, key, msg.str());
  }
  return value;
}

int ConfigFile::getInt(const std::string& key, int fallback, int min, int max) {
  const Entry* entry = find(key);
  if (entry == nullptr) return fallback;
  const char* begin = entry->value.c_str();
  char* end = nullptr;
  errno = 0;
  const long value = std::strtol(begin, &end, 10);
  if (end == begin || *end != '\0' || errno == ERANGE) fail(*entry, key, "'" + entry->value + "' is not an integer");
  if (value < min || value > max) {
    fail(*entry, key,
         entry->value + " is outside the allowed range [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  return static_cast<int>(value);
}

bool ConfigFile::getBool(const std::string& key, bool fallback) {
  const Entry* entry = find(key);
  if (entry == nullptr) return fallback;
  if (entry->value == "true") return true;
  if (entry->value == "false") return false;
  fail(*entry, key, "'" + entry->value + "' is not a boolean (true or false)");
}

std::string ConfigFile::getChoice(const std::string& key, const std::string& fallback,
                                  std::initializer_list<const char*> choices) {
  const Entry* entry = find(key);
  if (entry == nullptr) return fallback;
  std::string allowed;
  for (const char* choice : choices) {
    if (entry->value == choice) return entry->value;
    allowed += allowed.empty() ? choice : std::string(", ") + choice;
  }
  fail(*entry, key, "'" + entry->value + "' is not one of: " + allowed);
}

std::string ConfigFile::getString(const std::string& key, const std::string& fallback) {
  const Entry* entry = find(key);
  return entry == nullptr ? fallback : entry->value;
}

void ConfigFile::requireAllConsumed() const {
  std::string unknown;
  for (const auto& [key, entry] : entries_) {
    if (!entry.consumed) unknown += "\n  line " + std::to_string(entry.line) + ": " + key;
  }
  if (!unknown.empty()) throw ConfigError(origin_ + ": unknown keys (misspelt?):" + unknown);
}

}  // namespace rmpwbc::config

// A small, strict configuration-file reader for start-up (it allocates and throws; never use it on the tick).
//
// Format: INI-like, one `key = value` per line, `[section]` headers prefix keys as `section.key`, `#` starts a
// comment. Values are numbers, booleans (true/false) or bare words. Why strict: a tuned gain that silently falls
// back to its default because of a typo is the worst kind of configuration bug, so every key must be consumed by
// the program (`requireAllConsumed`), every number must parse completely and lie in its documented range, and
// every error names the file, the line and the key. A key the program asks for but the file does not name is
// recorded (`missingKeys`): `requireAllPresent` refuses such a file, so a deleted line cannot silently bring back a
// default the robot was never tuned with. `load` refuses what is not a regular, non-empty file of bounded size
// (a directory, /dev/null, /dev/zero, a pipe), so no read can hang or grow without limit.
#pragma once

#include <cstddef>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace rmpwbc::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ConfigFile {
 public:
  // Parses `text`; `origin` names it in error messages (usually the path).
  static ConfigFile parse(const std::string& text, const std::string& origin);
  // Reads and parses the file at `path`; if `text` is given it receives the file's text (a sweep keeps a copy).
  static ConfigFile load(const std::string& path, std::string* text = nullptr);
  // The largest file `load` reads: configuration files are a few kilobytes; anything bigger is not one.
  static constexpr std::size_t kMaxFileBytes = 1 << 20;

  // A key some getter asked for that the file does not contain, with the default the getter returned.
  struct MissingKey {
    std::string key;
    std::string fallback;
  };

  [[nodiscard]] bool has(const std::string& key) const;
  // Reads a number and checks it lies in [min, max]; returns `fallback` if the key is absent.
  double getDouble(const std::string& key, double fallback, double min, double max);
  int getInt(const std::string& key, int fallback, int min, int max);
  bool getBool(const std::string& key, bool fallback);
  // Reads a word that must be one of `choices` (comma-separated in the message), e.g. "conservative|extended".
  std::string getChoice(const std::string& key, const std::string& fallback,
                        std::initializer_list<const char*> choices);
  // Reads a value as written (a path, a device name); returns `fallback` if the key is absent.
  std::string getString(const std::string& key, const std::string& fallback);
  // Throws naming every key present in the file that no getter asked for (catches misspelt keys).
  void requireAllConsumed() const;
  // Keys asked for but absent, in the order first asked (each once).
  [[nodiscard]] const std::vector<MissingKey>& missingKeys() const { return missing_; }
  // Throws naming every missing key and the default it would have taken (catches deleted lines).
  void requireAllPresent() const;
  [[nodiscard]] const std::string& origin() const { return origin_; }

 private:
  struct Entry {
    std::string value;
    int line = 0;
    mutable bool consumed = false;
  };
  const Entry* find(const std::string& key) const;
  [[noreturn]] void fail(const Entry& entry, const std::string& key, const std::string& problem) const;
  void recordMissing(const std::string& key, const std::string& fallback);

  std::string origin_;
  std::map<std::string, Entry> entries_;
  std::vector<MissingKey> missing_;
};

}  // namespace rmpwbc::config

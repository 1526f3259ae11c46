#include "firmware/config/config_overrides.hpp"

#include <cctype>
#include <set>
#include <sstream>

#include "firmware/config/config_file.hpp"

namespace rmpwbc::config {
namespace {

std::string trim(const std::string& s) {
  std::size_t b = 0;
  std::size_t e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b])) != 0) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1])) != 0) --e;
  return s.substr(b, e - b);
}

bool validName(const std::string& key) {
  if (key.empty()) return false;
  for (char c : key) {
    if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '_' && c != '.') return false;
  }
  return true;
}

}  // namespace

ValueOverride parseValueOverride(const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos) throw ConfigError("--set " + assignment + ": expected section.key=value");
  ValueOverride o{trim(assignment.substr(0, eq)), trim(assignment.substr(eq + 1))};
  if (!validName(o.key) || o.key.find('.') == std::string::npos) {
    throw ConfigError("--set " + assignment + ": the key must be section.key (letters, digits, _ and .)");
  }
  if (o.value.empty() || o.value.find_first_of("#\n\r") != std::string::npos) {
    throw ConfigError("--set " + assignment + ": the value must be non-empty, without # or line breaks");
  }
  return o;
}

std::string applyValueOverrides(const std::string& text, const std::vector<ValueOverride>& overrides,
                                const std::string& origin) {
  std::set<std::string> wanted;
  for (const ValueOverride& o : overrides) {
    if (!wanted.insert(o.key).second) throw ConfigError(origin + ": --set " + o.key + " given twice");
  }
  std::set<std::string> done;
  std::istringstream in(text);
  std::string out;
  std::string line;
  std::string section;
  while (std::getline(in, line)) {
    const std::string body = trim(line.substr(0, line.find('#')));
    if (!body.empty() && body.front() == '[' && body.back() == ']') {
      section = trim(body.substr(1, body.size() - 2));
    } else if (const std::size_t eq = body.find('='); eq != std::string::npos) {
      const std::string name = trim(body.substr(0, eq));
      const std::string key = section.empty() ? name : section + "." + name;
      for (const ValueOverride& o : overrides) {
        if (o.key != key) continue;
        const std::size_t hash = line.find('#');
        // Built by appending: GCC 12 warns (-Wrestrict, a known false positive) on the equivalent chain of +.
        std::string replaced = name;
        replaced.append(" = ").append(o.value).append("  # (set on the command line)");
        if (hash != std::string::npos) replaced.append(" ").append(line, hash + 1, std::string::npos);
        line = replaced;
        done.insert(key);
      }
    }
    out += line;
    out += '\n';
  }
  for (const ValueOverride& o : overrides) {
    if (done.count(o.key) == 0) throw ConfigError(origin + ": --set " + o.key + ": no such key in the file");
  }
  return out;
}

}  // namespace rmpwbc::config

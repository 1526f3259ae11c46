#include "sim_host/hil/hil_operator_script.hpp"

#include <linux/input-event-codes.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "firmware/app/operator_channel.hpp"
#include "hal/gamepad/input_event_codes.hpp"

namespace rmpwbc::sim {
namespace {

[[noreturn]] void fail(const std::string& origin, int line, const std::string& problem) {
  throw std::runtime_error(origin + ":" + std::to_string(line) + ": " + problem);
}

bool integer(const std::string& text, long long min, long long max, long long& out) {
  if (text.empty()) return false;
  char* end = nullptr;
  out = std::strtoll(text.c_str(), &end, 10);
  return end == text.c_str() + text.size() && out >= min && out <= max;
}

HilPadEvent padEvent(const std::string& item, const std::string& origin, int line) {
  const auto eq = item.find('=');
  if (eq == std::string::npos) fail(origin, line, "pad: '" + item + "' is not CODE=value");
  const std::string name = item.substr(0, eq);
  HilPadEvent e;
  int code = hal::gamepad::parseEventCode(name, hal::gamepad::CodeKind::kAxis);
  long long value = 0;
  if (name.rfind("ABS_", 0) == 0 && code >= 0) {
    e.type = EV_ABS;
    if (!integer(item.substr(eq + 1), INT32_MIN, INT32_MAX, value)) fail(origin, line, "pad: bad axis value in '" + item + "'");
  } else if ((code = hal::gamepad::parseEventCode(name, hal::gamepad::CodeKind::kButton)) >= 0) {
    e.type = EV_KEY;
    if (!integer(item.substr(eq + 1), 0, 2, value)) fail(origin, line, "pad: a button is 0, 1 or 2 in '" + item + "'");
  } else {
    fail(origin, line, "pad: unknown code '" + name + "' (ABS_* or BTN_* names, or a button number)");
  }
  e.code = static_cast<std::uint16_t>(code);
  e.value = static_cast<std::int32_t>(value);
  return e;
}

}  // namespace

std::vector<HilAction> parseHilScript(const std::string& text, const std::string& origin) {
  std::vector<HilAction> actions;
  std::istringstream in(text);
  std::string raw;
  int line = 0;
  while (std::getline(in, raw)) {
    ++line;
    const std::string content = raw.substr(0, raw.find('#'));
    std::istringstream words(content);
    std::string time_text, verb;
    if (!(words >> time_text)) continue;  // blank or a comment
    HilAction a;
    a.line = line;
    a.text = content.substr(0, content.find_last_not_of(" \t\r") + 1);
    char* end = nullptr;
    a.time = std::strtod(time_text.c_str(), &end);
    if (end != time_text.c_str() + time_text.size() || !std::isfinite(a.time) || a.time < 0.0 || a.time > 3600.0 ||
        time_text.find_first_of("xXpP") != std::string::npos) {
      fail(origin, line, "'" + time_text + "' is not a time in [0, 3600] s");
    }
    if (!(words >> verb)) fail(origin, line, "a time needs an action (ctl ... or pad ...)");
    if (verb == "ctl") {
      a.kind = HilActionKind::kOperator;
      std::string word;
      while (words >> word) a.command += (a.command.empty() ? "" : " ") + word;
      app::OperatorMessage message;
      std::string error;
      if (a.command == "status" || !app::parseOperatorCommand(a.command, message, error)) {
        fail(origin, line, "ctl: " + (a.command == "status" ? std::string("status is not an action") : error));
      }
    } else if (verb == "pad") {
      std::string first;
      if (!(words >> first)) fail(origin, line, "pad needs CODE=value ..., garbage <bytes> or unplug");
      if (first == "unplug") {
        a.kind = HilActionKind::kPadUnplug;
      } else if (first == "garbage") {
        a.kind = HilActionKind::kPadGarbage;
        std::string n;
        long long bytes = 0;
        if (!(words >> n) || !integer(n, 1, 1 << 20, bytes)) fail(origin, line, "pad garbage needs 1..1048576 bytes");
        a.garbage_bytes = static_cast<int>(bytes);
      } else {
        a.kind = HilActionKind::kPadReport;
        a.events.push_back(padEvent(first, origin, line));
        std::string item;
        while (words >> item) a.events.push_back(padEvent(item, origin, line));
        if (a.events.size() > 32) fail(origin, line, "pad: at most 32 events in one report");
      }
      std::string rest;
      if (a.kind != HilActionKind::kPadReport && (words >> rest)) fail(origin, line, "pad: unexpected '" + rest + "'");
    } else {
      fail(origin, line, "unknown action '" + verb + "' (ctl or pad)");
    }
    actions.push_back(std::move(a));
  }
  std::stable_sort(actions.begin(), actions.end(), [](const HilAction& x, const HilAction& y) { return x.time < y.time; });
  // An unplugged pad does not come back in this run (the firmware would look for it again only every 0.5 s of
  // wall time, which a lockstep simulator cannot wait for deterministically).
  bool unplugged = false;
  for (const HilAction& a : actions) {
    if (a.kind == HilActionKind::kOperator) continue;
    if (unplugged) fail(origin, a.line, "pad: the pad is unplugged before this time (it does not come back)");
    unplugged = a.kind == HilActionKind::kPadUnplug;
  }
  return actions;
}

std::vector<HilAction> loadHilScript(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the script");
  std::stringstream text;
  text << in.rdbuf();
  if (text.str().size() > (1 << 20)) throw std::runtime_error(path + ": larger than 1 MiB: not a script");
  return parseHilScript(text.str(), path);
}

}  // namespace rmpwbc::sim

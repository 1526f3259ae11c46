// `pat-sim hil --script FILE`: what the operator does during a run, at simulated times after `step`, so that a run
// driven through pat-ctl and a gamepad is as deterministic as one that only steps. One action per line:
//
//   <time s>  ctl <pat-ctl command>        e.g. "2.0 ctl walk 0.2 0 0", "6 ctl walk 0 0 0.4 --for 2", "9 ctl step"
//   <time s>  pad <CODE>=<value> ...       one report of the pad (--gamepad): e.g. "3 pad BTN_TL=1 ABS_Y=-16384"
//   <time s>  pad garbage <bytes>          that many bytes that are not input events (seeded from --seed)
//   <time s>  pad unplug                   the pad goes away (its FIFO is closed and removed): for good in this run
//   # comments and blank lines
//
// Codes are the kernel's names (ABS_*, BTN_*) or numbers; values integers. Times need not be sorted (actions at
// one time keep their order). Errors name the line; `pat-sim hil` then exits 2.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rmpwbc::sim {

enum class HilActionKind : std::uint8_t { kOperator, kPadReport, kPadGarbage, kPadUnplug };

struct HilPadEvent {
  std::uint16_t type = 0;   // EV_KEY or EV_ABS
  std::uint16_t code = 0;
  std::int32_t value = 0;
};

struct HilAction {
  double time = 0.0;          // s after the release (controller time)
  HilActionKind kind = HilActionKind::kOperator;
  std::string command;        // kOperator: the pat-ctl command line ("walk 0.2 0 0")
  std::vector<HilPadEvent> events;  // kPadReport
  int garbage_bytes = 0;      // kPadGarbage
  int line = 0;               // in the script
  std::string text;           // the line as written (for the summary)
};

// Reads a script; throws std::runtime_error("<file>:<line>: <problem>").
std::vector<HilAction> loadHilScript(const std::string& path);
std::vector<HilAction> parseHilScript(const std::string& text, const std::string& origin);

}  // namespace rmpwbc::sim

// Start-up of the robot's real-time control thread: lock memory, SCHED_FIFO priority, CPU affinity, prefault
// the stack. Each step reports what it did; a step the process is not permitted to do (no root, no
// CAP_SYS_NICE / CAP_IPC_LOCK, rtprio or memlock limits) does not abort: the report says so in plain words and
// the caller decides (RealtimeSettings::require = true makes the robot refuse to start; a desktop run goes on
// without real-time guarantees).
//
// Start-up code: allocates (the report's strings), never on the tick.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace rmpwbc::hal::rt {

struct RealtimeSettings {
  bool lock_memory = true;                      // mlockall(MCL_CURRENT | MCL_FUTURE): no page faults later
  int fifo_priority = 80;                       // SCHED_FIFO priority 1..99 for the calling thread; 0: leave it
  int cpu = -1;                                 // pin the calling thread to this CPU; -1: leave it
  std::size_t prefault_stack_bytes = 256 * 1024;  // touch this much stack now so later growth never faults
  bool require = false;                         // the caller should refuse to run unless all steps succeeded
};

enum class RealtimeStep : std::uint8_t { kLockMemory, kScheduler, kAffinity, kPrefaultStack };
const char* toString(RealtimeStep step);

struct RealtimeStepResult {
  RealtimeStep step = RealtimeStep::kLockMemory;
  bool ok = false;
  bool not_permitted = false;   // EPERM/EACCES/ENOMEM-by-limit: degraded, not broken
  int system_errno = 0;
  std::string message;          // one line for the operator
};

struct RealtimeReport {
  std::vector<RealtimeStepResult> steps;  // only the steps that were requested
  [[nodiscard]] bool allOk() const;
  // The caller's verdict: true unless a required set-up failed.
  [[nodiscard]] bool acceptable(const RealtimeSettings& settings) const { return !settings.require || allOk(); }
  [[nodiscard]] std::string summary() const;  // one line per step
};

// Applies the settings to the calling thread (and, for mlockall, the process).
RealtimeReport configureRealtime(const RealtimeSettings& settings);

// The operator's message for a failed step (exposed so tests can check the wording for EPERM without needing
// an unprivileged process).
std::string describeFailure(RealtimeStep step, int system_errno, const RealtimeSettings& settings);

// Touches `bytes` of stack below the caller's frame.
void prefaultStack(std::size_t bytes);

}  // namespace rmpwbc::hal::rt

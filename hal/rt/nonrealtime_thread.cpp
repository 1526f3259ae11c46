#include "hal/rt/nonrealtime_thread.hpp"

#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace rmpwbc::hal::rt {

namespace {
// Read once at load time, in the main thread, before main() and before the control thread pins itself.
const cpu_set_t g_start_affinity = [] {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof(set), &set) != 0) CPU_ZERO(&set);
  return set;
}();
}  // namespace

cpu_set_t startAffinity() { return g_start_affinity; }

std::string leaveRealtimeScheduling(int avoid_cpu) {
  std::string problems;
  sched_param param{};
  param.sched_priority = 0;
  if (const int err = ::pthread_setschedparam(::pthread_self(), SCHED_OTHER, &param); err != 0) {
    problems += std::string("SCHED_OTHER: ") + std::strerror(err);
  }
  // The CPUs the process was started on (e.g. systemd's CPUAffinity=), taken before any thread pinned itself: a
  // non-real-time thread stays inside them, only off the control thread's CPU.
  cpu_set_t set = startAffinity();
  if (avoid_cpu >= 0 && avoid_cpu < CPU_SETSIZE && CPU_COUNT(&set) > 1) CPU_CLR(static_cast<std::size_t>(avoid_cpu), &set);
  if (CPU_COUNT(&set) > 0) {
    if (const int err = ::pthread_setaffinity_np(::pthread_self(), sizeof(set), &set); err != 0) {
      if (!problems.empty()) problems += "; ";
      problems += std::string("CPU affinity: ") + std::strerror(err);
    }
  }
  return problems;
}

}  // namespace rmpwbc::hal::rt

#include "hal/rt/nonrealtime_thread.hpp"

#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace rmpwbc::hal::rt {

std::string leaveRealtimeScheduling(int avoid_cpu) {
  std::string problems;
  sched_param param{};
  param.sched_priority = 0;
  if (const int err = ::pthread_setschedparam(::pthread_self(), SCHED_OTHER, &param); err != 0) {
    problems += std::string("SCHED_OTHER: ") + std::strerror(err);
  }
  const long cpus = ::sysconf(_SC_NPROCESSORS_CONF);
  if (cpus > 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (long c = 0; c < cpus && c < CPU_SETSIZE; ++c) {
      if (c != avoid_cpu || cpus == 1) CPU_SET(static_cast<std::size_t>(c), &set);
    }
    // The kernel keeps only the CPUs the process may use (cpusets); EINVAL if that leaves none: then every CPU.
    int err = ::pthread_setaffinity_np(::pthread_self(), sizeof(set), &set);
    if (err == EINVAL && avoid_cpu >= 0 && avoid_cpu < CPU_SETSIZE) {
      CPU_SET(static_cast<std::size_t>(avoid_cpu), &set);
      err = ::pthread_setaffinity_np(::pthread_self(), sizeof(set), &set);
    }
    if (err != 0) {
      if (!problems.empty()) problems += "; ";
      problems += std::string("CPU affinity: ") + std::strerror(err);
    }
  }
  return problems;
}

}  // namespace rmpwbc::hal::rt

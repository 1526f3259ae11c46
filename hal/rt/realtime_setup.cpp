#include "hal/rt/realtime_setup.hpp"

#include <cerrno>
#include <cstring>

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

namespace rmpwbc::hal::rt {
namespace {

bool isPermissionProblem(RealtimeStep step, int err) {
  // mlockall beyond RLIMIT_MEMLOCK fails with ENOMEM for unprivileged processes: a permission problem too.
  return err == EPERM || err == EACCES || (step == RealtimeStep::kLockMemory && err == ENOMEM);
}

RealtimeStepResult success(RealtimeStep step, std::string message) {
  RealtimeStepResult r;
  r.step = step;
  r.ok = true;
  r.message = std::move(message);
  return r;
}

RealtimeStepResult failed(RealtimeStep step, int err, const RealtimeSettings& settings) {
  RealtimeStepResult r;
  r.step = step;
  r.ok = false;
  r.system_errno = err;
  r.not_permitted = isPermissionProblem(step, err);
  r.message = describeFailure(step, err, settings);
  return r;
}

}  // namespace

const char* toString(RealtimeStep step) {
  switch (step) {
    case RealtimeStep::kLockMemory: return "lock memory";
    case RealtimeStep::kScheduler: return "SCHED_FIFO priority";
    case RealtimeStep::kAffinity: return "CPU affinity";
    case RealtimeStep::kPrefaultStack: return "prefault stack";
  }
  return "unknown step";
}

std::string describeFailure(RealtimeStep step, int err, const RealtimeSettings& settings) {
  std::string m = std::string(toString(step)) + ": failed (" + std::strerror(err) + ")";
  if (isPermissionProblem(step, err)) {
    switch (step) {
      case RealtimeStep::kLockMemory:
        m += "; not permitted: run as root, grant CAP_IPC_LOCK, or raise 'memlock' in "
             "/etc/security/limits.conf";
        break;
      case RealtimeStep::kScheduler:
        m += "; not permitted: run as root, grant CAP_SYS_NICE, or raise 'rtprio' to at least " +
             std::to_string(settings.fifo_priority) +
             " in /etc/security/limits.conf (in a container, real-time runtime may be disabled)";
        break;
      default:
        m += "; not permitted";
        break;
    }
  } else if (step == RealtimeStep::kAffinity && err == EINVAL) {
    m += "; CPU " + std::to_string(settings.cpu) + " does not exist or is not allowed for this process";
  } else if (step == RealtimeStep::kScheduler && err == EINVAL) {
    m += "; priority " + std::to_string(settings.fifo_priority) + " is outside SCHED_FIFO's 1..99";
  }
  m += settings.require ? " - required, refusing to run" : " - continuing WITHOUT real-time guarantees";
  return m;
}

void prefaultStack(std::size_t bytes) {
  // A volatile buffer the compiler cannot elide; touched once per page.
  constexpr std::size_t kChunk = 4096;
  constexpr std::size_t kMax = 8u * 1024u * 1024u;
  const std::size_t n = bytes < kMax ? bytes : kMax;
  volatile unsigned char* stack = static_cast<volatile unsigned char*>(__builtin_alloca(n == 0 ? 1 : n));
  for (std::size_t i = 0; i < n; i += kChunk) stack[i] = 0;
}

bool RealtimeReport::allOk() const {
  for (const auto& s : steps) {
    if (!s.ok) return false;
  }
  return true;
}

std::string RealtimeReport::summary() const {
  std::string out;
  for (const auto& s : steps) {
    out += s.ok ? "[ok]   " : "[FAIL] ";
    out += s.message;
    out += '\n';
  }
  return out;
}

RealtimeReport configureRealtime(const RealtimeSettings& settings) {
  RealtimeReport report;
  if (settings.lock_memory) {
    if (::mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      report.steps.push_back(success(RealtimeStep::kLockMemory, "lock memory: current and future pages locked"));
    } else {
      report.steps.push_back(failed(RealtimeStep::kLockMemory, errno, settings));
    }
  }
  if (settings.fifo_priority != 0) {
    sched_param param{};
    param.sched_priority = settings.fifo_priority;
    const int err = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &param);
    if (err == 0) {
      report.steps.push_back(success(RealtimeStep::kScheduler,
                                     "SCHED_FIFO priority: " + std::to_string(settings.fifo_priority)));
    } else {
      report.steps.push_back(failed(RealtimeStep::kScheduler, err, settings));
    }
  }
  if (settings.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    int err = EINVAL;
    if (settings.cpu < CPU_SETSIZE) {
      CPU_SET(static_cast<std::size_t>(settings.cpu), &set);
      err = ::pthread_setaffinity_np(::pthread_self(), sizeof(set), &set);
    }
    if (err == 0) {
      report.steps.push_back(success(RealtimeStep::kAffinity, "CPU affinity: CPU " + std::to_string(settings.cpu)));
    } else {
      report.steps.push_back(failed(RealtimeStep::kAffinity, err, settings));
    }
  }
  if (settings.prefault_stack_bytes > 0) {
    prefaultStack(settings.prefault_stack_bytes);
    report.steps.push_back(success(RealtimeStep::kPrefaultStack,
                                   "prefault stack: " + std::to_string(settings.prefault_stack_bytes / 1024) +
                                       " KiB touched"));
  }
  return report;
}

}  // namespace rmpwbc::hal::rt

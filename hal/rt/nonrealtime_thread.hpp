// Makes the calling thread an ordinary one again. A thread started by the real-time control thread inherits its
// SCHED_FIFO priority and its CPU pinning (pthread's default: PTHREAD_INHERIT_SCHED), so pat-firmware's log writer
// or live-view server would otherwise compete with the control tick at the tick's own priority, on the tick's CPU.
// Sets SCHED_OTHER (nice 0) and lets the thread run on the CPUs the process started with (systemd's CPUAffinity=,
// taskset) except `avoid_cpu` (the control thread's, -1: none; all of them if that would leave none). Start-up code of such a thread; returns an empty string or what failed.
#pragma once

#include <sched.h>

#include <string>

namespace rmpwbc::hal::rt {

std::string leaveRealtimeScheduling(int avoid_cpu);

// The CPU affinity the process started with (read at load time, before any thread pinned itself).
cpu_set_t startAffinity();

}  // namespace rmpwbc::hal::rt

// Process-wide ODE initialisation and per-thread ODE data.
//
// ODE must be initialised once per process (dInitODE2) and every thread that calls into ODE needs its own
// thread-local data (dAllocateODEDataForThread), in particular for collision detection. The simulator may create
// a world on one thread and step it on another (experiment runners hand worlds to worker threads), so every
// entry point of OdeWorld calls ensureOdeThreadData(): after the first call on a thread it is one thread_local
// test. The thread data is released by ODE itself when the thread exits (we do not use manual cleanup), and the
// library is closed at process exit.
#pragma once

namespace rmpwbc::sim {

// Initialises ODE for the process (thread-safe, idempotent). Throws std::runtime_error if ODE refuses.
void ensureOdeInitialized();

// Initialises ODE if needed and allocates the calling thread's ODE data (idempotent per thread).
// Throws std::runtime_error if ODE refuses (start-up only; afterwards the call never fails).
void ensureOdeThreadData();

// A short description of the ODE build (dGetConfiguration), e.g. to check double precision.
const char* odeConfiguration();

}  // namespace rmpwbc::sim

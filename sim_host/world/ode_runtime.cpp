#include "sim_host/world/ode_runtime.hpp"

#include <ode/ode.h>

#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>

namespace rmpwbc::sim {
namespace {

std::once_flag g_init_once;
bool g_init_ok = false;

// Closes ODE at process exit, after every world (owned by objects with automatic or static storage created later)
// has been destroyed.
struct OdeCloser {
  ~OdeCloser() {
    if (g_init_ok) {
      dCloseODE();
    }
  }
};

}  // namespace

void ensureOdeInitialized() {
  std::call_once(g_init_once, [] {
    if (dInitODE2(0) == 0) {
      return;
    }
    const char* config = dGetConfiguration();
    if (std::strstr(config, "ODE_double_precision") == nullptr) {
      throw std::runtime_error("ODE is not built in double precision (configuration: " + std::string(config) +
                               "); the simulator requires it");
    }
    static OdeCloser closer;
    g_init_ok = true;
  });
  if (!g_init_ok) {
    throw std::runtime_error("dInitODE2 failed");
  }
}

void ensureOdeThreadData() {
  thread_local bool allocated = false;
  if (allocated) {
    return;
  }
  ensureOdeInitialized();
  if (dAllocateODEDataForThread(dAllocateMaskAll) == 0) {
    throw std::runtime_error("dAllocateODEDataForThread failed");
  }
  allocated = true;
}

const char* odeConfiguration() {
  ensureOdeInitialized();
  return dGetConfiguration();
}

}  // namespace rmpwbc::sim

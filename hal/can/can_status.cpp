#include "hal/can/can_transport.hpp"

namespace rmpwbc::hal::can {

const char* toString(CanStatus status) {
  switch (status) {
    case CanStatus::kOk: return "ok";
    case CanStatus::kTimeout: return "timeout";
    case CanStatus::kBusError: return "bus error";
    case CanStatus::kBadFrame: return "bad frame";
  }
  return "unknown CAN status";
}

}  // namespace rmpwbc::hal::can

// A CanTransport decorator for running the robot program against a lockstep simulator: the first receive() after
// any send() first sends one SYNC frame (id kLockstepSyncId, no data), which tells the simulator that this tick's
// commands are complete, so it can advance its world by one control period and answer. The driver code above it
// is unchanged, and on the robot (realtime loop) this decorator is simply not used. The emulated motors ignore the
// id; a real motor would too (ids 1..255 are motors).
#pragma once

#include <cstdint>

#include "hal/can/can_transport.hpp"

namespace rmpwbc::hal::can {

inline constexpr std::uint16_t kLockstepSyncId = 0x7FF;

class LockstepTransport final : public CanTransport {
 public:
  explicit LockstepTransport(CanTransport& inner) : inner_(inner) {}

  CanStatus send(const CanFrame& frame) override {
    const CanStatus status = inner_.send(frame);
    if (status == CanStatus::kOk) pending_sync_ = true;
    return status;
  }

  CanStatus receive(CanFrame& frame, std::chrono::microseconds timeout) override {
    if (pending_sync_) {
      const CanStatus status = flush();
      if (status != CanStatus::kOk) return status;
    }
    return inner_.receive(frame, timeout);
  }

  // Ends the current batch now (a tick that sent commands but reads nothing still advances the simulator).
  CanStatus flush() {
    CanFrame sync;
    sync.id = kLockstepSyncId;
    sync.dlc = 0;
    const CanStatus status = inner_.send(sync);
    if (status == CanStatus::kOk) {
      pending_sync_ = false;
      ++syncs_;
    }
    return status;
  }

  [[nodiscard]] bool pendingSync() const { return pending_sync_; }
  // Control periods the simulator has been told to run.
  [[nodiscard]] std::uint64_t syncs() const { return syncs_; }

 private:
  CanTransport& inner_;
  bool pending_sync_ = false;
  std::uint64_t syncs_ = 0;
};

}  // namespace rmpwbc::hal::can

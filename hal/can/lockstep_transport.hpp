// A CanTransport decorator for running the robot program against a lockstep simulator. A lockstep tick is a
// batch exchange:
//   program -> simulator   this tick's commands, then one SYNC frame (id kLockstepSyncId, no data): "complete"
//   simulator -> program   after advancing its world one control period, the motors' replies, then one SYNC
// The first receive() after any send() sends the SYNC and then collects the simulator's whole answer up to its
// SYNC into a buffer, which later receive() calls hand out; when it is empty they time out at once, as a real
// bus does when every reply is in. So the driver above it always sees exactly one period's replies, never a
// mix of two (which would make a run depend on thread timing), and its code is the robot's unchanged. On the
// robot (real-time loop) this decorator is not used. Ids 1..255 are motors, so the SYNC id is never a motor's.
#pragma once

#include <cstdint>

#include "hal/can/can_transport.hpp"
#include "hal/can/frame_ring.hpp"

namespace rmpwbc::hal::can {

inline constexpr std::uint16_t kLockstepSyncId = 0x7FF;

inline bool isLockstepSync(const CanFrame& frame) { return frame.id == kLockstepSyncId && frame.dlc == 0; }

class LockstepTransport final : public CanTransport {
 public:
  static constexpr std::size_t kMaxBatch = 128;

  explicit LockstepTransport(CanTransport& inner) : inner_(inner) {}

  CanStatus send(const CanFrame& frame) override {
    const CanStatus status = inner_.send(frame);
    if (status == CanStatus::kOk) pending_sync_ = true;
    return status;
  }

  // `timeout` bounds the wait for each frame of the simulator's answer.
  CanStatus receive(CanFrame& frame, std::chrono::microseconds timeout) override {
    if (pending_sync_) {
      if (const CanStatus s = flush(); s != CanStatus::kOk) return s;
    }
    while (answer_open_) {
      CanFrame f;
      const CanStatus s = inner_.receive(f, timeout);
      if (s != CanStatus::kOk) return s;  // a timeout here is a simulator that stopped answering
      if (isLockstepSync(f)) {
        answer_open_ = false;
        break;
      }
      if (!batch_.push(f)) ++overflows_;
    }
    return batch_.pop(frame) ? CanStatus::kOk : CanStatus::kTimeout;
  }

  // Ends the current batch now (the last frames before closing the bus must reach the simulator too).
  CanStatus flush() {
    CanFrame sync;
    sync.id = kLockstepSyncId;
    sync.dlc = 0;
    const CanStatus status = inner_.send(sync);
    if (status == CanStatus::kOk) {
      pending_sync_ = false;
      answer_open_ = true;
      batch_.clear();
      ++syncs_;
    }
    return status;
  }

  // A closed bus forgets the exchange in progress.
  void reset() {
    pending_sync_ = false;
    answer_open_ = false;
    batch_.clear();
  }

  [[nodiscard]] bool pendingSync() const { return pending_sync_; }
  // Control periods the simulator has been told to run.
  [[nodiscard]] std::uint64_t syncs() const { return syncs_; }
  [[nodiscard]] std::uint64_t overflows() const { return overflows_; }

 private:
  CanTransport& inner_;
  FrameRing<kMaxBatch> batch_;
  bool pending_sync_ = false;
  bool answer_open_ = false;
  std::uint64_t syncs_ = 0;
  std::uint64_t overflows_ = 0;
};

}  // namespace rmpwbc::hal::can

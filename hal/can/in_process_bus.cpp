#include "hal/can/in_process_bus.hpp"

namespace rmpwbc::hal::can {

InProcessBus::InProcessBus()
    : host_(*this, to_device_, to_host_, statistics_.host_to_device, BusSide::kHost),
      device_(*this, to_host_, to_device_, statistics_.device_to_host, BusSide::kDevice) {}

void InProcessBus::clear() {
  to_device_.clear();
  to_host_.clear();
}

CanStatus InProcessBus::Endpoint::send(const CanFrame& frame) {
  if (bus_.bus_off_) return CanStatus::kBusError;
  if (!isWellFormed(frame)) {
    ++bus_.statistics_.bad_frames;
    return CanStatus::kBadFrame;
  }
  if (!outgoing_.push(frame)) {
    ++bus_.statistics_.overruns;
    return CanStatus::kBusError;
  }
  ++sent_counter_;
  if (bus_.tap_ != nullptr) bus_.tap_->onFrame(frame, side_);
  return CanStatus::kOk;
}

CanStatus InProcessBus::Endpoint::receive(CanFrame& frame, std::chrono::microseconds /*timeout*/) {
  // Lockstep: the other side cannot run while we wait, so waiting would change nothing. Report the timeout now.
  if (bus_.bus_off_) return CanStatus::kBusError;
  return incoming_.pop(frame) ? CanStatus::kOk : CanStatus::kTimeout;
}

}  // namespace rmpwbc::hal::can

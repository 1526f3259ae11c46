// An observer of the frames on a bus, e.g. a log writer on the simulator's in-process bus (InProcessBus::setTap).
// Called for every frame the bus accepts, in the order they were sent, with the side that sent it.
#pragma once

#include "hal/can/can_frame.hpp"

namespace rmpwbc::hal::can {

enum class BusSide : std::uint8_t { kHost, kDevice };

class BusTap {
 public:
  BusTap() = default;
  BusTap(const BusTap&) = delete;
  BusTap& operator=(const BusTap&) = delete;
  virtual ~BusTap() = default;
  virtual void onFrame(const CanFrame& frame, BusSide sender) = 0;
};

}  // namespace rmpwbc::hal::can

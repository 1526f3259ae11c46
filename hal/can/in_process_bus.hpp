// A deterministic CAN bus inside one process: the simulator's stand-in for the wire between the motor driver
// (host side) and the emulated motor controllers (device side).
//
// Two fixed-capacity FIFOs, one per direction. Nothing runs by itself: frames move only when one side sends and
// the other receives, so the simulator steps driver and motors in lockstep and every run is bit-reproducible.
// Consequently receive() never waits: an empty queue returns kTimeout at once, which is what a real timeout
// would report, only without the wall-clock wait. Not thread-safe by design (one simulated world, one thread).
//
// Fault injection for tests and experiments: a bus-off state (every send and receive reports kBusError). A motor
// that stops answering is the emulated motor's business (sim_host/motors), not the wire's.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>

#include "hal/can/bus_tap.hpp"
#include "hal/can/can_transport.hpp"
#include "hal/can/frame_ring.hpp"

namespace rmpwbc::hal::can {

class InProcessBus {
 public:
  // Enough for several rounds of one frame per motor for a 12-motor robot; overflow is reported, never silent.
  static constexpr std::size_t kQueueCapacity = 64;

  struct Statistics {
    std::uint64_t host_to_device = 0;   // frames accepted from the host side
    std::uint64_t device_to_host = 0;   // frames accepted from the device side
    std::uint64_t overruns = 0;         // frames refused because a queue was full
    std::uint64_t bad_frames = 0;       // frames refused as malformed
  };

  InProcessBus();
  InProcessBus(const InProcessBus&) = delete;
  InProcessBus& operator=(const InProcessBus&) = delete;

  CanTransport& host() { return host_; }      // the motor driver's side
  CanTransport& device() { return device_; }  // the emulated motor controllers' side

  // Bus-off: while set, every send and receive on both sides reports kBusError and queued frames are kept.
  void setBusOff(bool bus_off) { bus_off_ = bus_off; }
  [[nodiscard]] bool busOff() const { return bus_off_; }

  // An observer of every accepted frame (a bus log); nullptr removes it. Not owned.
  void setTap(BusTap* tap) { tap_ = tap; }

  // Empties both directions (a bus reset).
  void clear();

  [[nodiscard]] std::size_t pendingToDevice() const { return to_device_.size(); }
  [[nodiscard]] std::size_t pendingToHost() const { return to_host_.size(); }
  [[nodiscard]] const Statistics& statistics() const { return statistics_; }

 private:
  using Queue = FrameRing<kQueueCapacity>;

  class Endpoint final : public CanTransport {
   public:
    Endpoint(InProcessBus& bus, Queue& outgoing, Queue& incoming, std::uint64_t& sent_counter, BusSide side)
        : bus_(bus), outgoing_(outgoing), incoming_(incoming), sent_counter_(sent_counter), side_(side) {}
    CanStatus send(const CanFrame& frame) override;
    CanStatus receive(CanFrame& frame, std::chrono::microseconds timeout) override;

   private:
    InProcessBus& bus_;
    Queue& outgoing_;
    Queue& incoming_;
    std::uint64_t& sent_counter_;
    BusSide side_;
  };

  Queue to_device_;
  Queue to_host_;
  Statistics statistics_;
  bool bus_off_ = false;
  BusTap* tap_ = nullptr;
  Endpoint host_;
  Endpoint device_;
};

}  // namespace rmpwbc::hal::can

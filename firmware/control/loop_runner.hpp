// The control loop runner: the one piece that, each tick, gathers the sensor frame from a hardware interface,
// runs the controller and sends the joint commands. The same code runs on the robot (driven by the real-time
// clock) and in the simulator (driven in lockstep by the physics); only `Hardware` and who calls tick() differ.
//
//   Hardware:   Status read(io::SensorFrame<N>&);  Status write(const io::CommandFrame<N>&);
//   Controller: Status update(const io::SensorFrame<N>&, io::CommandFrame<N>&);
//   Clock:      std::int64_t nowNs();   (optional; NullClock for the simulator: phases are then not timed)
//   Observer:   void onTick(const TickRecord&);   (optional; e.g. a histogram on the robot, a logger in the sim)
//
// Status types are the components' own enums; the convention is that the value-initialised enum (0) means
// success (or a bool where true means success). The runner calls update() even when read() failed: the fault
// flags in the sensor frame tell the controller's safety supervisor, which decides on the safe reaction; and
// it calls write() even when update() failed, because the supervisor's safe command must still reach the motors.
//
// The runner owns the frames (no allocation, nothing on the heap) and counts everything.
#pragma once

#include <concepts>
#include <cstdint>
#include <type_traits>

#include "firmware/io/command_frame.hpp"
#include "firmware/io/sensor_frame.hpp"

namespace rmpwbc::control {

// True when a component's status value means success.
template <typename Status>
constexpr bool statusOk(Status status) {
  if constexpr (std::is_same_v<Status, bool>) {
    return status;
  } else {
    return status == Status{};
  }
}

template <typename Hardware, int kJoints>
concept JointHardware = requires(Hardware& hw, io::SensorFrame<kJoints>& sensors,
                                 const io::CommandFrame<kJoints>& commands) {
  hw.read(sensors);
  hw.write(commands);
};

template <typename Controller, int kJoints>
concept JointController = requires(Controller& c, const io::SensorFrame<kJoints>& sensors,
                                   io::CommandFrame<kJoints>& commands) {
  c.update(sensors, commands);
};

// No clock: all phase durations read 0. For lockstep simulation, where wall time is irrelevant.
struct NullClock {
  static constexpr std::int64_t nowNs() { return 0; }
};

// What one tick did, handed to the observer.
struct TickRecord {
  std::uint64_t tick = 0;            // index of this tick, from 0
  std::int64_t tick_time_ns = 0;     // the time the tick was scheduled for (the caller's clock)
  std::int64_t read_ns = 0;          // durations of the phases on the runner's Clock
  std::int64_t update_ns = 0;
  std::int64_t write_ns = 0;
  std::int64_t total_ns = 0;
  bool read_ok = true;
  bool update_ok = true;
  bool write_ok = true;
};

struct NullObserver {
  void onTick(const TickRecord& /*record*/) {}
};

struct LoopCounters {
  std::uint64_t ticks = 0;
  std::uint64_t read_failures = 0;
  std::uint64_t update_failures = 0;
  std::uint64_t write_failures = 0;
};

template <int kJoints, typename Hardware, typename Controller, typename Clock = NullClock,
          typename Observer = NullObserver>
  requires JointHardware<Hardware, kJoints> && JointController<Controller, kJoints>
class LoopRunner {
 public:
  using Sensors = io::SensorFrame<kJoints>;
  using Commands = io::CommandFrame<kJoints>;

  LoopRunner(Hardware& hardware, Controller& controller, Clock clock = {}, Observer observer = {})
      : hardware_(hardware), controller_(controller), clock_(clock), observer_(observer) {}

  // One control tick at `tick_time_ns` (the robot's period start or the simulation time). Returns the record.
  const TickRecord& tick(std::int64_t tick_time_ns) {
    record_ = TickRecord{};
    record_.tick = counters_.ticks;
    record_.tick_time_ns = tick_time_ns;

    const std::int64_t t0 = clock_.nowNs();
    // The tick's timestamp is the scheduled time; a hardware interface that knows better may overwrite it.
    sensors_.timestamp_ns = tick_time_ns;
    record_.read_ok = statusOk(hardware_.read(sensors_));
    const std::int64_t t1 = clock_.nowNs();
    record_.update_ok = statusOk(controller_.update(sensors_, commands_));
    const std::int64_t t2 = clock_.nowNs();
    commands_.timestamp_ns = tick_time_ns;
    record_.write_ok = statusOk(hardware_.write(commands_));
    const std::int64_t t3 = clock_.nowNs();

    record_.read_ns = t1 - t0;
    record_.update_ns = t2 - t1;
    record_.write_ns = t3 - t2;
    record_.total_ns = t3 - t0;
    ++counters_.ticks;
    if (!record_.read_ok) ++counters_.read_failures;
    if (!record_.update_ok) ++counters_.update_failures;
    if (!record_.write_ok) ++counters_.write_failures;
    observer_.onTick(record_);
    return record_;
  }

  [[nodiscard]] const LoopCounters& counters() const { return counters_; }
  [[nodiscard]] const Sensors& sensors() const { return sensors_; }
  [[nodiscard]] const Commands& commands() const { return commands_; }
  [[nodiscard]] const TickRecord& lastTick() const { return record_; }
  Observer& observer() { return observer_; }
  Clock& clock() { return clock_; }

 private:
  Hardware& hardware_;
  Controller& controller_;
  Clock clock_;
  Observer observer_;
  Sensors sensors_{};
  Commands commands_{};
  TickRecord record_{};
  LoopCounters counters_{};
};

}  // namespace rmpwbc::control

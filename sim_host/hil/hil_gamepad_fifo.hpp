// `pat-sim hil --gamepad PATH`: the operator's pad as a FIFO the firmware reads (its robot configuration's
// gamepad.device = PATH), written with the kernel's struct input_event records at simulated times. The simulator
// keeps the FIFO open for reading and writing itself, so that the firmware never reads end of file while the pad
// is "plugged in"; unplugging closes it and removes the path (the firmware reads end of file, then cannot open it
// again). Each report is written in two pieces cut at an odd byte, so the firmware's reader must put records back
// together on every report, as it must for any pipe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "sim_host/hil/hil_operator_script.hpp"

namespace rmpwbc::sim {

class HilGamepadFifo {
 public:
  // Creates the FIFO (replacing what is at the path) and opens it. Throws std::runtime_error naming the path.
  explicit HilGamepadFifo(std::string path);
  ~HilGamepadFifo();
  HilGamepadFifo(const HilGamepadFifo&) = delete;
  HilGamepadFifo& operator=(const HilGamepadFifo&) = delete;

  // One report at `time` s (the events' timestamp): its events and a SYN_REPORT.
  void report(const std::vector<HilPadEvent>& events, double time);
  // `n` bytes that are not a record stream.
  void garbage(int n, std::mt19937_64& rng);
  void unplug();

  [[nodiscard]] bool plugged() const { return fd_ >= 0; }
  [[nodiscard]] std::uint64_t bytesWritten() const { return written_; }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  void write(const std::uint8_t* bytes, std::size_t n);

  std::string path_;
  int fd_ = -1;
  std::uint64_t written_ = 0;
};

}  // namespace rmpwbc::sim

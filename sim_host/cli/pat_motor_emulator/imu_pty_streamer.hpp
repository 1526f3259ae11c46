// An IMU for benches without one: a pseudo-terminal that carries MicroStrain MIP packets (the 3DM-GX5's serial
// protocol, hal/imu) of a robot standing still and upright, at a fixed rate. pat-motor-emulator offers it
// (--imu-pty <path>) so that pat-firmware, which reads its IMU from a serial device, runs on the kernel test
// bench with `imu.device = <path>`. Host code (a pty, a file link, the clock's time given by the caller).
#pragma once

#include <cstdint>
#include <string>

namespace rmpwbc::sim::app {

class ImuPtyStreamer {
 public:
  ImuPtyStreamer() = default;
  ImuPtyStreamer(const ImuPtyStreamer&) = delete;
  ImuPtyStreamer& operator=(const ImuPtyStreamer&) = delete;
  ~ImuPtyStreamer();

  // Creates the pty (raw mode, so no byte of a packet is translated) and a symbolic link at link_path to its
  // device, replacing an old link. Returns an empty string on success, else a sentence.
  std::string open(const std::string& link_path, double rate_hz);
  // Writes one packet when a period has passed since the last (call it often). A reader that is not keeping up
  // loses packets rather than stalling us (non-blocking; counted).
  void publish(std::int64_t now_ns);
  // Removes the link and closes the pty.
  void close();

  [[nodiscard]] bool isOpen() const { return master_ >= 0; }
  [[nodiscard]] std::uint64_t packetsWritten() const { return packets_written_; }
  [[nodiscard]] std::uint64_t packetsDropped() const { return packets_dropped_; }

 private:
  int master_ = -1;
  int slave_ = -1;  // kept open: the pty stays valid (and raw) while the firmware opens and closes it
  std::string link_path_;
  std::int64_t period_ns_ = 2'000'000;
  std::int64_t next_ns_ = 0;
  std::uint64_t packets_written_ = 0;
  std::uint64_t packets_dropped_ = 0;
};

}  // namespace rmpwbc::sim::app

// pat-firmware's records for the live view (firmware/telemetry/): the non-real-time thread offers every record it
// drains from the control thread's ring (offer(): one copy into a second lock-free ring, never waiting; a full
// ring drops the record and counts it, so a stalled server thread costs the log nothing), and the telemetry
// server's thread takes them every poll and encodes, for each channel some client subscribes to and at the
// channel's rate (live.rate.*, per second of robot time), the same JSON as the MCAP log (FirmwareMessageEncoder).
// While nobody subscribes, offer() does not even copy.
#pragma once

#include <array>
#include <atomic>
#include <memory>
#include <vector>

#include "firmware/app/firmware_messages.hpp"
#include "firmware/app/tick_log_record.hpp"
#include "firmware/telemetry/telemetry_source.hpp"
#include "hal/rt/spsc_ring.hpp"

namespace rmpwbc::app {

class FirmwareLiveSource final : public telemetry::TelemetrySource {
 public:
  // 0.25 s of ticks at 500 Hz: the server polls every 10 ms.
  using LiveRing = hal::rt::SpscRing<TickLogRecord, 128>;

  explicit FirmwareLiveSource(const std::array<double, kFirmwareChannels>& rates_hz);

  // The non-real-time thread (the ring's producer).
  void offer(const TickLogRecord& record);

  [[nodiscard]] const std::vector<telemetry::TelemetryChannel>& channels() const override { return channels_; }
  void poll(telemetry::TelemetryPublisher& publisher) override;  // the server's thread (the ring's consumer)
  [[nodiscard]] std::uint64_t droppedRecords() const override { return ring_->dropped(); }

 private:
  std::vector<telemetry::TelemetryChannel> channels_;  // firmwareChannels() order
  std::unique_ptr<LiveRing> ring_;
  std::atomic<bool> wanted_{false};
  FirmwareMessageEncoder encoder_;
  TickLogRecord scratch_{};  // the record being encoded (the server's thread only)
};

}  // namespace rmpwbc::app

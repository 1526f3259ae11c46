// What the telemetry server streams, supplied by its user (pat-firmware: the control thread's tick records;
// pat-sim: the simulation's frames). The producer hands its records to the source through a lock-free ring of its
// own (never waiting on the server); the server calls poll() on its own thread, where the source takes those
// records and, for each channel the publisher admits (a client subscribes and the channel's rate allows one now),
// encodes the message and publishes it. So encoding costs the server's thread, only for what some client wants,
// and neither the producer nor the log writer ever waits for a client.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "firmware/telemetry/telemetry_channel.hpp"

namespace rmpwbc::telemetry {

// The server's side, given to TelemetrySource::poll. `channel` is an index into the source's channels().
class TelemetryPublisher {
 public:
  virtual ~TelemetryPublisher() = default;
  // True when some client subscribes to the channel and its rate admits a message stamped time_ns (the admission
  // is then used up: the caller publishes that message).
  virtual bool admit(std::size_t channel, std::int64_t time_ns) = 0;
  // Queues the message to every subscriber of the channel (each client's queue is bounded: a full one drops it).
  virtual void publish(std::size_t channel, std::int64_t time_ns, std::string payload) = 0;
  // Whether any client subscribes to anything (a source may skip its work otherwise).
  [[nodiscard]] virtual bool anySubscriber() const = 0;
};

class TelemetrySource {
 public:
  virtual ~TelemetrySource() = default;
  // Fixed for the server's lifetime (advertised to every client on connect).
  [[nodiscard]] virtual const std::vector<TelemetryChannel>& channels() const = 0;
  // On the server's thread, every poll period (settings.poll_period), subscribers or not.
  virtual void poll(TelemetryPublisher& publisher) = 0;
  // Records the producer could not hand over (its ring was full: the server's thread fell behind).
  [[nodiscard]] virtual std::uint64_t droppedRecords() const { return 0; }
};

}  // namespace rmpwbc::telemetry

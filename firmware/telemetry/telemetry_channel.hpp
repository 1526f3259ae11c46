// One channel a telemetry source offers (telemetry_source.hpp): what the Foxglove WebSocket server advertises to
// every client on connect (topic, message encoding, schema) and how often it may send on it. The same topics and
// JSON Schemas as the MCAP run logs (firmware/log/log_schemas.hpp), so a live view and a log read alike.
#pragma once

#include <string>

namespace rmpwbc::telemetry {

struct TelemetryChannel {
  std::string topic;                         // e.g. "/tf"
  std::string schema_name;                   // e.g. "foxglove.FrameTransforms"
  std::string schema;                        // the JSON Schema text
  std::string encoding = "json";             // message encoding
  std::string schema_encoding = "jsonschema";
  // Messages per second of the source's clock (robot or simulated time, not wall time: a lockstep run that goes
  // faster than real time sends more per wall second). 0: the channel is not served (not advertised) unless it
  // has a latched message.
  double rate_hz = 0.0;
  // If not empty: sent to each client once, when it subscribes (e.g. /robot_description, whose only message is
  // at the start of a run that a live client joins later).
  std::string latched;
};

// The highest rate a channel may ask for: one message per control tick at Pat's 500 Hz.
inline constexpr double kMaxChannelRateHz = 500.0;

}  // namespace rmpwbc::telemetry

// The messages waiting to be written to one client, bounded in count and in bytes: a client that reads slower
// than the server produces (a slow link, a stuck or malicious client) loses the newest messages, counted, instead
// of growing the server's memory. The payload of a data message is shared between the clients it goes to (one
// encoding per message, not per client); the bound counts it in full for each client, so a client's share of the
// server's memory is at most max_bytes whatever the others do.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>

#include "firmware/telemetry/foxglove_protocol.hpp"

namespace rmpwbc::telemetry {

struct OutgoingMessage {
  bool binary = false;
  std::array<std::uint8_t, foxglove::kMessageDataHeaderSize> header{};  // binary: Message Data's header
  std::size_t header_size = 0;
  std::shared_ptr<const std::string> payload;

  [[nodiscard]] std::size_t size() const { return header_size + (payload ? payload->size() : 0); }
  static OutgoingMessage text(std::string json);
  static OutgoingMessage data(std::uint32_t subscription_id, std::uint64_t timestamp_ns,
                              std::shared_ptr<const std::string> payload);
};

struct SendQueueLimits {
  std::size_t max_messages = 512;
  std::size_t max_bytes = 1u << 20;  // 1 MiB
};

class SendQueue {
 public:
  explicit SendQueue(SendQueueLimits limits = {}) : limits_(limits) {}

  // False (and the message counted as dropped) when it would exceed either bound. A message larger than
  // max_bytes on its own is never queued.
  bool push(OutgoingMessage message);
  [[nodiscard]] bool empty() const { return queue_.empty(); }
  [[nodiscard]] const OutgoingMessage& front() const { return queue_.front(); }
  void pop();
  void clear();

  [[nodiscard]] std::size_t messages() const { return queue_.size(); }
  [[nodiscard]] std::size_t bytes() const { return bytes_; }
  [[nodiscard]] std::uint64_t dropped() const { return dropped_; }
  [[nodiscard]] const SendQueueLimits& limits() const { return limits_; }

 private:
  SendQueueLimits limits_;
  std::deque<OutgoingMessage> queue_;
  std::size_t bytes_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace rmpwbc::telemetry

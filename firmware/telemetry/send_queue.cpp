#include "firmware/telemetry/send_queue.hpp"

#include <utility>

namespace rmpwbc::telemetry {

OutgoingMessage OutgoingMessage::text(std::string json) {
  OutgoingMessage m;
  m.binary = false;
  m.payload = std::make_shared<const std::string>(std::move(json));
  return m;
}

OutgoingMessage OutgoingMessage::data(std::uint32_t subscription_id, std::uint64_t timestamp_ns,
                                      std::shared_ptr<const std::string> payload) {
  OutgoingMessage m;
  m.binary = true;
  m.header = foxglove::messageDataHeader(subscription_id, timestamp_ns);
  m.header_size = m.header.size();
  m.payload = std::move(payload);
  return m;
}

bool SendQueue::push(OutgoingMessage message) {
  const std::size_t size = message.size();
  if (queue_.size() >= limits_.max_messages || size > limits_.max_bytes || bytes_ > limits_.max_bytes - size) {
    ++dropped_;
    return false;
  }
  bytes_ += size;
  queue_.push_back(std::move(message));
  return true;
}

void SendQueue::pop() {
  bytes_ -= queue_.front().size();
  queue_.pop_front();
}

void SendQueue::clear() {
  queue_.clear();
  bytes_ = 0;
}

}  // namespace rmpwbc::telemetry

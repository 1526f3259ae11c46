#include "hal/gamepad/gamepad_reader.hpp"

#include <utility>

namespace rmpwbc::hal::gamepad {

GrabStatus GamepadReader::attach(EvdevDevice&& device, bool grab) {
  device_ = std::move(device);
  stream_.reset();
  ++counters_.attaches;
  for (int a = 0; a < kAxisCount; ++a) state_.setRange(a, AxisRange{});
  readDeviceState();
  if (!grab) return device_.isEvdev() ? GrabStatus::kNotAsked : GrabStatus::kNotEvdev;
  return device_.grab();
}

void GamepadReader::detach() {
  device_.close();
  stream_.reset();
}

void GamepadReader::readDeviceState() {
  // Ranges first (clear() puts every axis at its range's centre), then what the device says it holds now.
  for (int a = 0; a < kAxisCount; ++a) {
    AxisRange range;
    std::int32_t value = 0;
    if (device_.axisInfo(a, range, value)) state_.setRange(a, range);
  }
  state_.clear();
  for (int a = 0; a < kAxisCount; ++a) {
    AxisRange range;
    std::int32_t value = 0;
    if (device_.axisInfo(a, range, value)) state_.setAxisValue(a, value);
  }
  std::bitset<kKeyCount> keys;
  if (device_.keysHeld(keys)) {
    for (int k = 0; k < kKeyCount; ++k) state_.setKeyHeld(k, keys.test(static_cast<std::size_t>(k)));
  }
}

void GamepadReader::onFrame(const InputEventRecord* events, std::size_t n, const InputEventRecord& sync) {
  state_.apply(events, n, sync);
}

void GamepadReader::onDropped() {
  if (!device_.isEvdev()) {
    ++counters_.unrecovered_drops;
    return;
  }
  // The kernel's advice after SYN_DROPPED: re-read the state. Keys held through the gap stay held (no new press);
  // a key that went down in it counts as a press.
  ++counters_.state_rereads;
  for (int a = 0; a < kAxisCount; ++a) {
    AxisRange range;
    std::int32_t value = 0;
    if (device_.axisInfo(a, range, value)) state_.setAxisValue(a, value);
  }
  std::bitset<kKeyCount> keys;
  if (device_.keysHeld(keys)) {
    for (int k = 0; k < kKeyCount; ++k) state_.setKeyHeld(k, keys.test(static_cast<std::size_t>(k)));
  }
}

PollOutcome GamepadReader::poll(std::size_t max_bytes, ReadStatus* removal) {
  if (!device_.isOpen()) return PollOutcome::kIdle;
  std::size_t total = 0;
  PollOutcome outcome = PollOutcome::kIdle;
  while (total < max_bytes) {
    std::size_t want = stream_.writableSize();
    if (want > max_bytes - total) want = max_bytes - total;
    const ReadResult r = device_.read(stream_.writable(), want);
    if (r.status == ReadStatus::kWouldBlock) break;
    if (r.status != ReadStatus::kData) {
      if (removal != nullptr) *removal = r.status;
      ++counters_.removals;
      detach();
      return PollOutcome::kRemoved;
    }
    stream_.commit(r.bytes, *this);
    total += r.bytes;
    outcome = PollOutcome::kRead;
    if (r.bytes < want) break;  // drained
  }
  if (total >= max_bytes) {
    ++counters_.limited_polls;
    return PollOutcome::kLimited;
  }
  return outcome;
}

}  // namespace rmpwbc::hal::gamepad

// libFuzzer target: the gamepad's input-event stream (hal/gamepad/input_event_stream.hpp) and the pad's state, fed
// in pieces whose sizes come from the input itself (as reads of a pipe would cut it). Beyond "no crash": every byte
// is accounted for (records, garbage, at most one record pending), no more than the stream's buffer is left pending,
// and every axis normalises into [-1, 1].
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "hal/gamepad/gamepad_state.hpp"
#include "hal/gamepad/input_event_stream.hpp"

namespace {

struct Apply : rmpwbc::hal::gamepad::InputFrameHandler {
  void onFrame(const rmpwbc::hal::gamepad::InputEventRecord* events, std::size_t n,
               const rmpwbc::hal::gamepad::InputEventRecord& sync) override {
    state.apply(events, n, sync);
  }
  void onDropped() override {}
  rmpwbc::hal::gamepad::GamepadState state;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rmpwbc::hal::gamepad;
  if (size < 1) return 0;
  // The first byte sets the piece size (1..256 bytes).
  const std::size_t piece = static_cast<std::size_t>(data[0]) + 1;
  InputEventStream stream;
  Apply apply;
  apply.state.clear();
  for (std::size_t at = 1; at < size; at += piece) {
    const std::size_t n = at + piece <= size ? piece : size - at;
    stream.feed(data + at, n, apply);
  }
  const auto& k = stream.counters();
  if (k.bytes != size - 1) std::abort();
  if (k.records * kInputEventSize + k.garbage_bytes + stream.pendingBytes() != k.bytes) std::abort();
  if (stream.pendingBytes() >= kInputEventSize) std::abort();
  for (int a = 0; a < kAxisCount; ++a) {
    const double v = apply.state.axis(a);
    if (!(v >= -1.0 && v <= 1.0)) std::abort();
  }
  return 0;
}

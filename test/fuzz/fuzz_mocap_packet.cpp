// libFuzzer target: the motion-capture datagram decoder and receiver. An accepted sample must be finite.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "hal/mocap/mocap_packet.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  rmpwbc::hal::mocap::MocapPacket packet{};
  (void)rmpwbc::hal::mocap::decodeMocapPacket(data, size, packet);
  static rmpwbc::hal::mocap::MocapReceiver receiver;
  rmpwbc::io::MocapSample sample{};
  if (receiver.receive(data, size, 5000, sample) == rmpwbc::hal::mocap::MocapParseError{}) {
    if (!sample.position.allFinite() || !sample.velocity.allFinite()) std::abort();
  }
  return 0;
}

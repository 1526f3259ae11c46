// libFuzzer target: the MIT-mode codec and the motor-bus receive path. The input is a stream of CAN frames
// (2 bytes id, 1 byte dlc, 8 data bytes each) arriving at the driver from the wire. Checks beyond "no crash":
// a reply the codec accepts re-encodes to the same quantized fields, and MotorBus::read never hands the
// controller a non-finite joint value.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "hal/can/in_process_bus.hpp"
#include "hal/motor/joint_mapping.hpp"
#include "hal/motor/mit_protocol.hpp"
#include "hal/motor/motor_bus.hpp"

using namespace rmpwbc::hal;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  constexpr std::size_t kRecord = 11;
  can::InProcessBus bus;
  motor::MotorBus<motor::kPatJointCount> driver(bus.host(), motor::patJointMapping());
  driver.configure();
  driver.activate();
  bus.clear();  // the motor-mode frames activate() sent
  const motor::MitRanges& ranges = motor::mitRanges(motor::MotorType::kAk80_9);
  for (std::size_t at = 0; at + kRecord <= size; at += kRecord) {
    can::CanFrame f{};
    f.id = static_cast<std::uint16_t>((data[at] | (data[at + 1] << 8)) & 0x7FF);
    f.dlc = static_cast<std::uint8_t>(data[at + 2] % 16);  // also lengths above 8: the codec must refuse them
    for (std::size_t i = 0; i < 8; ++i) f.data[i] = data[at + 3 + i];
    motor::MitReply reply{};
    if (motor::unpackReply(f, ranges, reply) == motor::CodecError{}) {
      can::CanFrame again{};
      if (motor::packReply(reply, ranges, again) == motor::CodecError{}) {
        motor::MitReply twice{};
        if (motor::unpackReply(again, ranges, twice) != motor::CodecError{}) std::abort();
        if (twice.position != reply.position || twice.velocity != reply.velocity || twice.torque != reply.torque) {
          std::abort();  // decode(encode(decode(x))) must equal decode(x)
        }
      }
    }
    motor::MitCommand command{};
    (void)motor::unpackCommand(f, ranges, command);
    (void)motor::classifySpecial(f);
    std::uint8_t id = 0;
    (void)motor::replyMotorId(f, id);
    bus.device().send(f);  // refused frames (dlc > 8) are counted by the bus
  }
  rmpwbc::io::SensorFrame<motor::kPatJointCount> frame{};
  (void)driver.read(frame);
  if (!frame.joint_position.allFinite() || !frame.joint_velocity.allFinite() || !frame.joint_torque.allFinite()) {
    std::abort();
  }
  return 0;
}

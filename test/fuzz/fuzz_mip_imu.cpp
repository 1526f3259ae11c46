// libFuzzer target: the MIP IMU framer (byte stream) and packet parser. Beyond "no crash": an accepted sample is
// finite and its quaternion has unit norm.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "hal/imu/mip_imu_parser.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  rmpwbc::hal::imu::MipFramer framer;
  const rmpwbc::hal::imu::MipImuSettings settings{};
  auto check = [&](const std::uint8_t* packet, std::size_t n) {
    rmpwbc::io::ImuSample sample{};
    if (rmpwbc::hal::imu::parseMipImuPacket(packet, n, settings, 1000, sample) == rmpwbc::hal::imu::ImuParseError{}) {
      if (!sample.angular_velocity.allFinite() || !sample.linear_acceleration.allFinite() ||
          !(std::abs(sample.orientation.norm() - 1.0) < 1e-6)) {
        std::abort();
      }
    }
  };
  check(data, size);  // the whole input as one packet
  for (std::size_t i = 0; i < size; ++i) {
    if (framer.push(data[i])) check(framer.packet(), framer.packetSize());
  }
  return 0;
}

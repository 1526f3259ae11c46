// Parser for MicroStrain MIP packets (3DM-GX5 family) carrying the IMU data set, filling io::ImuSample.
//
// Packet: 0x75 0x65 | descriptor set | payload length n | n payload bytes | checksum MSB, LSB
//   The payload is a sequence of fields: field length L (including its 2 header bytes) | field descriptor |
//   L - 2 data bytes. Multi-byte values are big-endian, floats IEEE-754 single, doubles IEEE-754 double.
//   Checksum: Fletcher-style 8-bit sums over every byte from the first sync byte to the last payload byte:
//   a += byte; b += a; sent as a then b.
// Subset used (descriptor set 0x80, IMU/sensor data):
//   0x04 scaled accelerometer  3 floats, g            (required)
//   0x05 scaled gyroscope      3 floats, rad/s        (required)
//   0x0A complementary-filter quaternion (w, x, y, z): the sensor's orientation relative to the local NED
//        frame, v_ned = q v_sensor q^-1               (required)
//   0x12 GPS-correlation timestamp: time of week (double, s), week (u16), valid flags (u16)   (optional)
//   Other fields of the set are skipped; other descriptor sets are rejected.
//
// Conversion to io::ImuSample (body x forward, y left, z up; world z up):
//   orientation = world_from_ned * q * sensor_from_body, angular_velocity = body_from_sensor * gyro,
//   linear_acceleration = body_from_sensor * accel * g0 (specific force, m/s^2).
//   Defaults: sensor mounted x forward, y right, z down, i.e. body_from_sensor = 180 deg about x;
//   world = (north, west, up), i.e. world_from_ned = 180 deg about x.
//
// Validation: sync, set, lengths (packet and every field), checksum, all values finite, quaternion norm within
// a tolerance of 1 (then normalised), rates and accelerations within the sensor's range. Every rejection names
// its reason; the sample is written only on success. No allocation, no exceptions.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/io/sensor_frame.hpp"

namespace rmpwbc::hal::imu {

inline constexpr std::uint8_t kMipSync1 = 0x75;
inline constexpr std::uint8_t kMipSync2 = 0x65;
inline constexpr std::uint8_t kMipImuDescriptorSet = 0x80;
inline constexpr std::uint8_t kMipScaledAccel = 0x04;
inline constexpr std::uint8_t kMipScaledGyro = 0x05;
inline constexpr std::uint8_t kMipQuaternion = 0x0A;
inline constexpr std::uint8_t kMipGpsTimestamp = 0x12;
inline constexpr std::size_t kMipHeaderSize = 4;
inline constexpr std::size_t kMipChecksumSize = 2;
inline constexpr std::size_t kMipMaxPacketSize = kMipHeaderSize + 255 + kMipChecksumSize;
inline constexpr double kStandardGravity = 9.80665;

enum class ImuParseError : std::uint8_t {
  kNone = 0,
  kTooShort,              // fewer bytes than a header and checksum
  kBadSync,               // not 0x75 0x65
  kWrongDescriptorSet,    // not the IMU data set 0x80
  kLengthMismatch,        // header's payload length disagrees with the packet size
  kBadChecksum,
  kBadFieldLength,        // a field shorter than its header, running past the payload, or of the wrong size
  kDuplicateField,
  kMissingField,          // accelerometer, gyroscope or quaternion absent
  kNonFinite,             // NaN or infinity in a value
  kNotUnitQuaternion,     // |q| not within tolerance of 1
  kOutOfRange,            // rate or acceleration beyond the sensor's range
};
const char* toString(ImuParseError error);

struct MipImuSettings {
  double max_angular_rate = 35.0;          // rad/s; the GX5's gyro range is up to 2000 deg/s (34.9 rad/s)
  double max_acceleration_g = 20.0;        // the GX5's largest accelerometer range option
  double quaternion_tolerance = 1e-3;      // floats: the device's own normalisation error is ~1e-7
  Eigen::Quaterniond world_from_ned{0.0, 1.0, 0.0, 0.0};     // 180 deg about x
  Eigen::Quaterniond body_from_sensor{0.0, 1.0, 0.0, 0.0};   // 180 deg about x
};

struct MipImuExtra {
  bool has_gps_time = false;
  double gps_time_of_week = 0.0;  // s
  std::uint16_t gps_week = 0;
  std::uint16_t gps_flags = 0;
};

// Computes the MIP checksum over `size` bytes (as sent: first byte in the high half).
std::uint16_t mipChecksum(const std::uint8_t* data, std::size_t size);

// Parses one complete packet. On success fills `sample` (valid = true, timestamp = receive_time_ns) and `extra`.
ImuParseError parseMipImuPacket(const std::uint8_t* data, std::size_t size, const MipImuSettings& settings,
                                std::int64_t receive_time_ns, io::ImuSample& sample, MipImuExtra* extra = nullptr);

// Cuts a serial byte stream into MIP packets (fixed buffer; resynchronises on garbage). push() takes bytes one
// by one and returns true when a complete packet (by its length field; the checksum is the parser's job) is in
// packet()/packetSize(); the next push() starts over.
class MipFramer {
 public:
  bool push(std::uint8_t byte);
  [[nodiscard]] const std::uint8_t* packet() const { return buffer_.data(); }
  [[nodiscard]] std::size_t packetSize() const { return size_; }
  [[nodiscard]] std::uint64_t discardedBytes() const { return discarded_; }

 private:
  std::array<std::uint8_t, kMipMaxPacketSize> buffer_{};
  std::size_t size_ = 0;
  bool complete_ = false;
  std::uint64_t discarded_ = 0;
};

// Builds a packet of the supported subset (for tests, tools and the simulator's IMU model).
std::size_t encodeMipImuPacket(const Eigen::Vector3f& accel_g, const Eigen::Vector3f& gyro,
                               const Eigen::Vector4f& quaternion_wxyz, const MipImuExtra* extra,
                               std::uint8_t* out, std::size_t capacity);

// The inverse of the parser's conversion: the packet a sensor mounted as `settings` says would send for `sample`
// (body-frame rates and specific force, body-to-world orientation), in single precision as the device sends it.
// Used by the simulator so that the controller's IMU input passes through the same bytes and parser as on the
// robot. Returns the packet size, 0 if `capacity` is too small or the sample is not finite.
std::size_t encodeImuSample(const io::ImuSample& sample, const MipImuSettings& settings, std::uint8_t* out,
                            std::size_t capacity);

}  // namespace rmpwbc::hal::imu

#include "hal/imu/mip_imu_parser.hpp"

#include <bit>
#include <cmath>
#include <cstring>

namespace rmpwbc::hal::imu {
namespace {

std::uint32_t readU32(const std::uint8_t* p) {
  return (static_cast<std::uint32_t>(p[0]) << 24) | (static_cast<std::uint32_t>(p[1]) << 16) |
         (static_cast<std::uint32_t>(p[2]) << 8) | static_cast<std::uint32_t>(p[3]);
}
std::uint16_t readU16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>((static_cast<std::uint32_t>(p[0]) << 8) | p[1]);
}
float readFloat(const std::uint8_t* p) { return std::bit_cast<float>(readU32(p)); }
double readDouble(const std::uint8_t* p) {
  const std::uint64_t bits = (static_cast<std::uint64_t>(readU32(p)) << 32) | readU32(p + 4);
  return std::bit_cast<double>(bits);
}
void writeU32(std::uint32_t v, std::uint8_t* p) {
  p[0] = static_cast<std::uint8_t>(v >> 24);
  p[1] = static_cast<std::uint8_t>(v >> 16);
  p[2] = static_cast<std::uint8_t>(v >> 8);
  p[3] = static_cast<std::uint8_t>(v);
}
void writeFloat(float v, std::uint8_t* p) { writeU32(std::bit_cast<std::uint32_t>(v), p); }

bool readVector3(const std::uint8_t* p, Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) v[i] = static_cast<double>(readFloat(p + 4 * i));
  return v.allFinite();
}

}  // namespace

const char* toString(ImuParseError error) {
  switch (error) {
    case ImuParseError::kNone: return "ok";
    case ImuParseError::kTooShort: return "packet too short";
    case ImuParseError::kBadSync: return "bad sync bytes (expected 0x75 0x65)";
    case ImuParseError::kWrongDescriptorSet: return "not the IMU data descriptor set 0x80";
    case ImuParseError::kLengthMismatch: return "payload length field disagrees with packet size";
    case ImuParseError::kBadChecksum: return "checksum mismatch";
    case ImuParseError::kBadFieldLength: return "field length invalid";
    case ImuParseError::kDuplicateField: return "field present twice";
    case ImuParseError::kMissingField: return "accelerometer, gyroscope or quaternion field missing";
    case ImuParseError::kNonFinite: return "non-finite value";
    case ImuParseError::kNotUnitQuaternion: return "quaternion is not of unit norm";
    case ImuParseError::kOutOfRange: return "rate or acceleration beyond the sensor range";
  }
  return "unknown IMU parse error";
}

std::uint16_t mipChecksum(const std::uint8_t* data, std::size_t size) {
  std::uint8_t a = 0;
  std::uint8_t b = 0;
  for (std::size_t i = 0; i < size; ++i) {
    a = static_cast<std::uint8_t>(a + data[i]);
    b = static_cast<std::uint8_t>(b + a);
  }
  return static_cast<std::uint16_t>((a << 8) | b);
}

ImuParseError parseMipImuPacket(const std::uint8_t* data, std::size_t size, const MipImuSettings& settings,
                                std::int64_t receive_time_ns, io::ImuSample& sample, MipImuExtra* extra) {
  if (data == nullptr || size < kMipHeaderSize + kMipChecksumSize) return ImuParseError::kTooShort;
  if (data[0] != kMipSync1 || data[1] != kMipSync2) return ImuParseError::kBadSync;
  if (data[2] != kMipImuDescriptorSet) return ImuParseError::kWrongDescriptorSet;
  const std::size_t payload = data[3];
  if (size != kMipHeaderSize + payload + kMipChecksumSize) return ImuParseError::kLengthMismatch;
  const std::uint16_t expected = readU16(data + kMipHeaderSize + payload);
  if (mipChecksum(data, kMipHeaderSize + payload) != expected) return ImuParseError::kBadChecksum;

  Eigen::Vector3d accel = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();
  Eigen::Vector4d q = Eigen::Vector4d::Zero();
  bool has_accel = false, has_gyro = false, has_quat = false;
  MipImuExtra found;

  const std::uint8_t* p = data + kMipHeaderSize;
  const std::uint8_t* end = p + payload;
  while (p < end) {
    if (end - p < 2) return ImuParseError::kBadFieldLength;
    const std::size_t length = p[0];
    const std::uint8_t descriptor = p[1];
    if (length < 2 || length > static_cast<std::size_t>(end - p)) return ImuParseError::kBadFieldLength;
    const std::uint8_t* field = p + 2;
    const std::size_t data_length = length - 2;
    switch (descriptor) {
      case kMipScaledAccel:
      case kMipScaledGyro: {
        if (data_length != 12) return ImuParseError::kBadFieldLength;
        bool& seen = descriptor == kMipScaledAccel ? has_accel : has_gyro;
        if (seen) return ImuParseError::kDuplicateField;
        seen = true;
        if (!readVector3(field, descriptor == kMipScaledAccel ? accel : gyro)) return ImuParseError::kNonFinite;
        break;
      }
      case kMipQuaternion:
        if (data_length != 16) return ImuParseError::kBadFieldLength;
        if (has_quat) return ImuParseError::kDuplicateField;
        has_quat = true;
        for (int i = 0; i < 4; ++i) q[i] = static_cast<double>(readFloat(field + 4 * i));
        if (!q.allFinite()) return ImuParseError::kNonFinite;
        break;
      case kMipGpsTimestamp:
        if (data_length != 12) return ImuParseError::kBadFieldLength;
        if (found.has_gps_time) return ImuParseError::kDuplicateField;
        found.has_gps_time = true;
        found.gps_time_of_week = readDouble(field);
        found.gps_week = readU16(field + 8);
        found.gps_flags = readU16(field + 10);
        if (!std::isfinite(found.gps_time_of_week)) return ImuParseError::kNonFinite;
        break;
      default:
        break;  // a field of the set we do not use
    }
    p += length;
  }
  if (!has_accel || !has_gyro || !has_quat) return ImuParseError::kMissingField;
  const double norm = q.norm();
  if (std::abs(norm - 1.0) > settings.quaternion_tolerance) return ImuParseError::kNotUnitQuaternion;
  if (gyro.cwiseAbs().maxCoeff() > settings.max_angular_rate ||
      accel.cwiseAbs().maxCoeff() > settings.max_acceleration_g) {
    return ImuParseError::kOutOfRange;
  }

  const Eigen::Quaterniond ned_from_sensor(q[0] / norm, q[1] / norm, q[2] / norm, q[3] / norm);
  const Eigen::Quaterniond sensor_from_body = settings.body_from_sensor.conjugate();
  sample.orientation = (settings.world_from_ned * ned_from_sensor * sensor_from_body).normalized();
  sample.angular_velocity = settings.body_from_sensor * gyro;
  sample.linear_acceleration = settings.body_from_sensor * (accel * kStandardGravity);
  sample.timestamp_ns = receive_time_ns;
  sample.valid = true;
  if (extra != nullptr) *extra = found;
  return ImuParseError::kNone;
}

bool MipFramer::push(std::uint8_t byte) {
  if (complete_) {
    size_ = 0;
    complete_ = false;
  }
  // Hunt for the two sync bytes; anything else before them is line noise.
  if (size_ == 0 && byte != kMipSync1) {
    ++discarded_;
    return false;
  }
  if (size_ == 1 && byte != kMipSync2) {
    ++discarded_;
    size_ = 0;
    if (byte == kMipSync1) buffer_[size_++] = byte;  // could be the start of the real packet
    return false;
  }
  buffer_[size_++] = byte;
  if (size_ >= kMipHeaderSize) {
    const std::size_t total = kMipHeaderSize + buffer_[3] + kMipChecksumSize;
    if (size_ == total) {
      complete_ = true;
      return true;
    }
  }
  return false;
}

std::size_t encodeMipImuPacket(const Eigen::Vector3f& accel_g, const Eigen::Vector3f& gyro,
                               const Eigen::Vector4f& quaternion_wxyz, const MipImuExtra* extra,
                               std::uint8_t* out, std::size_t capacity) {
  const std::size_t payload = 14 + 14 + 18 + (extra != nullptr && extra->has_gps_time ? 14 : 0);
  const std::size_t total = kMipHeaderSize + payload + kMipChecksumSize;
  if (out == nullptr || capacity < total) return 0;
  out[0] = kMipSync1;
  out[1] = kMipSync2;
  out[2] = kMipImuDescriptorSet;
  out[3] = static_cast<std::uint8_t>(payload);
  std::uint8_t* p = out + kMipHeaderSize;
  p[0] = 14;
  p[1] = kMipScaledAccel;
  for (int i = 0; i < 3; ++i) writeFloat(accel_g[i], p + 2 + 4 * i);
  p += 14;
  p[0] = 14;
  p[1] = kMipScaledGyro;
  for (int i = 0; i < 3; ++i) writeFloat(gyro[i], p + 2 + 4 * i);
  p += 14;
  p[0] = 18;
  p[1] = kMipQuaternion;
  for (int i = 0; i < 4; ++i) writeFloat(quaternion_wxyz[i], p + 2 + 4 * i);
  p += 18;
  if (extra != nullptr && extra->has_gps_time) {
    p[0] = 14;
    p[1] = kMipGpsTimestamp;
    const auto bits = std::bit_cast<std::uint64_t>(extra->gps_time_of_week);
    writeU32(static_cast<std::uint32_t>(bits >> 32), p + 2);
    writeU32(static_cast<std::uint32_t>(bits), p + 6);
    p[10] = static_cast<std::uint8_t>(extra->gps_week >> 8);
    p[11] = static_cast<std::uint8_t>(extra->gps_week);
    p[12] = static_cast<std::uint8_t>(extra->gps_flags >> 8);
    p[13] = static_cast<std::uint8_t>(extra->gps_flags);
    p += 14;
  }
  const std::uint16_t checksum = mipChecksum(out, kMipHeaderSize + payload);
  p[0] = static_cast<std::uint8_t>(checksum >> 8);
  p[1] = static_cast<std::uint8_t>(checksum);
  return total;
}

std::size_t encodeImuSample(const io::ImuSample& sample, const MipImuSettings& settings, std::uint8_t* out,
                            std::size_t capacity) {
  if (!sample.orientation.coeffs().allFinite() || !sample.angular_velocity.allFinite() ||
      !sample.linear_acceleration.allFinite()) {
    return 0;
  }
  const Eigen::Quaterniond sensor_from_body = settings.body_from_sensor.conjugate();
  const Eigen::Quaterniond ned_from_sensor =
      (settings.world_from_ned.conjugate() * sample.orientation.normalized() * settings.body_from_sensor).normalized();
  const Eigen::Vector3f gyro = (sensor_from_body * sample.angular_velocity).cast<float>();
  const Eigen::Vector3f accel_g = (sensor_from_body * sample.linear_acceleration / kStandardGravity).cast<float>();
  const Eigen::Vector4f q(static_cast<float>(ned_from_sensor.w()), static_cast<float>(ned_from_sensor.x()),
                          static_cast<float>(ned_from_sensor.y()), static_cast<float>(ned_from_sensor.z()));
  return encodeMipImuPacket(accel_g, gyro, q, nullptr, out, capacity);
}

}  // namespace rmpwbc::hal::imu

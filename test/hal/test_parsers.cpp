// IMU (MIP subset) and mocap packet parsers: known-answer conversion, every rejection reason, and fuzz-style
// robustness (random bytes and mutated packets always give a status, never a crash or a bad sample).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "hal/imu/mip_imu_parser.hpp"
#include "hal/mocap/mocap_packet.hpp"
#include "test/support/allocation_counter.hpp"

namespace {

using namespace rmpwbc::hal::imu;
using namespace rmpwbc::hal::mocap;
namespace io = rmpwbc::io;
constexpr std::uint64_t kSeed = 424242;

std::vector<std::uint8_t> imuPacket(const Eigen::Vector3f& accel, const Eigen::Vector3f& gyro,
                                    const Eigen::Vector4f& q, const MipImuExtra* extra = nullptr) {
  std::vector<std::uint8_t> bytes(kMipMaxPacketSize);
  bytes.resize(encodeMipImuPacket(accel, gyro, q, extra, bytes.data(), bytes.size()));
  return bytes;
}

void refreshChecksum(std::vector<std::uint8_t>& p) {
  const std::uint16_t c = mipChecksum(p.data(), p.size() - 2);
  p[p.size() - 2] = static_cast<std::uint8_t>(c >> 8);
  p[p.size() - 1] = static_cast<std::uint8_t>(c);
}

TEST(MipImu, ChecksumIsTheFletcherPairOverHeaderAndPayload) {
  // A hand-computed case: bytes 1, 2, 3 -> a = 6, b = 1 + 3 + 6 = 10.
  const std::uint8_t bytes[3] = {1, 2, 3};
  EXPECT_EQ(mipChecksum(bytes, 3), (6 << 8) | 10);
}

TEST(MipImu, LevelSensorAtRestGivesGravityUpAndIdentityAttitude) {
  // Sensor frame x forward, y right, z down; at rest level and facing north, the accelerometer reads -1 g on z
  // and the NED quaternion is the identity.
  MipImuExtra extra;
  extra.has_gps_time = true;
  extra.gps_time_of_week = 345600.25;
  extra.gps_week = 2300;
  extra.gps_flags = 0x1F;
  const auto packet = imuPacket({0.0f, 0.0f, -1.0f}, {0.1f, 0.2f, 0.3f}, {1.0f, 0.0f, 0.0f, 0.0f}, &extra);
  ASSERT_EQ(packet.size(), 4u + 60u + 2u);
  io::ImuSample sample;
  MipImuExtra got;
  ASSERT_EQ(parseMipImuPacket(packet.data(), packet.size(), MipImuSettings{}, 1234, sample, &got),
            ImuParseError::kNone);
  EXPECT_TRUE(sample.valid);
  EXPECT_EQ(sample.timestamp_ns, 1234);
  EXPECT_NEAR(sample.linear_acceleration.z(), kStandardGravity, 1e-5);
  EXPECT_NEAR(sample.linear_acceleration.head<2>().norm(), 0.0, 1e-9);
  // World (north, west, up) from body (forward, left, up): identity when facing north, level.
  EXPECT_NEAR(sample.orientation.angularDistance(Eigen::Quaterniond::Identity()), 0.0, 1e-6);
  // Body rates: roll rate keeps its sign, the y and z axes flip.
  EXPECT_NEAR(sample.angular_velocity.x(), 0.1, 1e-6);
  EXPECT_NEAR(sample.angular_velocity.y(), -0.2, 1e-6);
  EXPECT_NEAR(sample.angular_velocity.z(), -0.3, 1e-6);
  EXPECT_TRUE(got.has_gps_time);
  EXPECT_DOUBLE_EQ(got.gps_time_of_week, 345600.25);
  EXPECT_EQ(got.gps_week, 2300);
  EXPECT_EQ(got.gps_flags, 0x1F);
}

TEST(MipImu, YawInNedIsYawInTheWorldWithTheSenseFlipped) {
  // Heading 90 deg east in NED (rotation about down) is yaw -90 deg about up in (north, west, up).
  const double h = M_PI / 2.0;
  const Eigen::Vector4f q(static_cast<float>(std::cos(h / 2)), 0.0f, 0.0f, static_cast<float>(std::sin(h / 2)));
  const auto packet = imuPacket({0.0f, 0.0f, -1.0f}, {0.0f, 0.0f, 0.0f}, q);
  io::ImuSample sample;
  ASSERT_EQ(parseMipImuPacket(packet.data(), packet.size(), MipImuSettings{}, 0, sample), ImuParseError::kNone);
  const Eigen::Quaterniond expected(Eigen::AngleAxisd(-h, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(sample.orientation.angularDistance(expected), 0.0, 1e-6);
  // The body's forward axis points east = -y in (north, west, up).
  EXPECT_TRUE((sample.orientation * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitY(), 1e-6));
}

TEST(MipImu, EveryRejectionHasItsReason) {
  const auto good = imuPacket({0.0f, 0.0f, -1.0f}, {0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f, 0.0f});
  const MipImuSettings settings;
  io::ImuSample sample;
  auto parse = [&](const std::vector<std::uint8_t>& p) {
    return parseMipImuPacket(p.data(), p.size(), settings, 0, sample);
  };
  EXPECT_EQ(parse({0x75, 0x65, 0x80}), ImuParseError::kTooShort);
  auto p = good;
  p[1] = 0x66;
  EXPECT_EQ(parse(p), ImuParseError::kBadSync);
  p = good;
  p[2] = 0x82;
  EXPECT_EQ(parse(p), ImuParseError::kWrongDescriptorSet);
  p = good;
  p.push_back(0);
  EXPECT_EQ(parse(p), ImuParseError::kLengthMismatch);
  p = good;
  p[10] ^= 0x01;
  EXPECT_EQ(parse(p), ImuParseError::kBadChecksum);
  p = good;
  p[4] = 13;  // accelerometer field one byte short
  refreshChecksum(p);
  EXPECT_EQ(parse(p), ImuParseError::kBadFieldLength);
  p = good;
  p[4] = 1;  // a field shorter than its own header
  refreshChecksum(p);
  EXPECT_EQ(parse(p), ImuParseError::kBadFieldLength);
  p = good;
  p[4 + 14 + 1] = kMipScaledAccel;  // the gyro field relabelled: accelerometer twice
  refreshChecksum(p);
  EXPECT_EQ(parse(p), ImuParseError::kDuplicateField);
  p = good;
  p[4 + 28 + 1] = 0x06;  // quaternion relabelled as the (skipped) magnetometer: quaternion missing
  p[4 + 28] = 18;
  refreshChecksum(p);
  EXPECT_EQ(parse(p), ImuParseError::kMissingField);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(parse(imuPacket({0.0f, nan, -1.0f}, {0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f, 0.0f})),
            ImuParseError::kNonFinite);
  EXPECT_EQ(parse(imuPacket({0.0f, 0.0f, -1.0f}, {0.0f, 0.0f, 0.0f}, {1.1f, 0.0f, 0.0f, 0.0f})),
            ImuParseError::kNotUnitQuaternion);
  EXPECT_EQ(parse(imuPacket({0.0f, 0.0f, -1.0f}, {40.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f, 0.0f})),
            ImuParseError::kOutOfRange);
  EXPECT_EQ(parse(imuPacket({0.0f, 25.0f, -1.0f}, {0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f, 0.0f})),
            ImuParseError::kOutOfRange);
  EXPECT_FALSE(sample.valid);  // never written by a rejected packet
  EXPECT_STRNE(toString(ImuParseError::kBadChecksum), toString(ImuParseError::kNone));
}

TEST(MipImu, RandomBytesAndMutationsNeverCrashAndNeverPassWithBadValues) {
  std::mt19937_64 rng(kSeed);
  SCOPED_TRACE(testing::Message() << "seed " << kSeed);
  std::uniform_int_distribution<int> byte(0, 255), len(0, 300);
  const MipImuSettings settings;
  std::vector<std::uint8_t> buffer(400);
  int accepted = 0;
  for (int i = 0; i < 20000; ++i) {
    const auto n = static_cast<std::size_t>(len(rng));
    for (std::size_t k = 0; k < n; ++k) buffer[k] = static_cast<std::uint8_t>(byte(rng));
    if (i % 2 == 0 && n >= 4) {  // give half of them a plausible header so deeper checks are exercised
      buffer[0] = kMipSync1;
      buffer[1] = kMipSync2;
      buffer[2] = kMipImuDescriptorSet;
      buffer[3] = static_cast<std::uint8_t>(n >= 6 ? n - 6 : 0);
      if (n >= 6) {
        const std::uint16_t c = mipChecksum(buffer.data(), n - 2);
        buffer[n - 2] = static_cast<std::uint8_t>(c >> 8);
        buffer[n - 1] = static_cast<std::uint8_t>(c);
      }
    }
    io::ImuSample sample;
    if (parseMipImuPacket(buffer.data(), n, settings, 0, sample) == ImuParseError::kNone) {
      ++accepted;
      EXPECT_TRUE(sample.orientation.coeffs().allFinite());
      EXPECT_NEAR(sample.orientation.norm(), 1.0, 1e-9);
    }
  }
  // Mutations of a valid packet: every single-byte change is caught (by the checksum or a later check).
  const auto good = imuPacket({0.1f, 0.2f, -1.0f}, {0.3f, -0.2f, 0.1f}, {1.0f, 0.0f, 0.0f, 0.0f});
  for (std::size_t k = 0; k < good.size(); ++k) {
    for (int bit = 0; bit < 8; ++bit) {
      auto p = good;
      p[k] ^= static_cast<std::uint8_t>(1 << bit);
      io::ImuSample sample;
      EXPECT_NE(parseMipImuPacket(p.data(), p.size(), settings, 0, sample), ImuParseError::kNone)
          << "byte " << k << " bit " << bit;
    }
  }
  RecordProperty("random_accepted", accepted);
}

TEST(MipImu, FramerFindsPacketsInANoisyStream) {
  const auto packet = imuPacket({0.0f, 0.0f, -1.0f}, {0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f, 0.0f});
  std::mt19937_64 rng(kSeed + 1);
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<std::uint8_t> stream;
  for (int rep = 0; rep < 20; ++rep) {
    for (int k = 0; k < 7; ++k) stream.push_back(static_cast<std::uint8_t>(byte(rng) & 0x3F));  // no sync bytes
    stream.insert(stream.end(), packet.begin(), packet.end());
  }
  MipFramer framer;
  int good = 0;
  for (std::uint8_t b : stream) {
    if (framer.push(b)) {
      io::ImuSample sample;
      if (parseMipImuPacket(framer.packet(), framer.packetSize(), MipImuSettings{}, 0, sample) ==
          ImuParseError::kNone) {
        ++good;
      }
    }
  }
  EXPECT_EQ(good, 20);
  EXPECT_EQ(framer.discardedBytes(), 140u);
  // Pure noise never overruns the framer's fixed buffer.
  for (int i = 0; i < 100000; ++i) static_cast<void>(framer.push(static_cast<std::uint8_t>(byte(rng))));
  EXPECT_LE(framer.packetSize(), kMipMaxPacketSize);
}

MocapPacket samplePacket(std::uint32_t sequence) {
  MocapPacket p;
  p.body_id = 3;
  p.sequence = sequence;
  p.sender_time_ns = 1'000'000'000LL + sequence;
  p.position = {0.1, -0.2, 0.45};
  p.velocity = {0.5, 0.0, -0.1};
  return p;
}

TEST(Mocap, Crc32IsTheIeeeCheckValue) {
  const char* text = "123456789";
  EXPECT_EQ(crc32(reinterpret_cast<const std::uint8_t*>(text), 9), 0xCBF43926u);
}

TEST(Mocap, RoundTripAndSequenceTracking) {
  MocapReceiverSettings settings;
  settings.body_id = 3;
  MocapReceiver receiver(settings);
  std::array<std::uint8_t, kMocapPacketSize> bytes{};
  io::MocapSample sample;
  encodeMocapPacket(samplePacket(10), bytes.data());
  ASSERT_EQ(receiver.receive(bytes.data(), bytes.size(), 77, sample), MocapParseError::kNone);
  EXPECT_TRUE(sample.valid);
  EXPECT_EQ(sample.timestamp_ns, 77);
  EXPECT_EQ(sample.position, Eigen::Vector3d(0.1, -0.2, 0.45));
  EXPECT_EQ(sample.velocity, Eigen::Vector3d(0.5, 0.0, -0.1));
  // Duplicate and older are stale; a gap is accepted and counted.
  EXPECT_EQ(receiver.receive(bytes.data(), bytes.size(), 78, sample), MocapParseError::kStaleSequence);
  encodeMocapPacket(samplePacket(9), bytes.data());
  EXPECT_EQ(receiver.receive(bytes.data(), bytes.size(), 79, sample), MocapParseError::kStaleSequence);
  encodeMocapPacket(samplePacket(13), bytes.data());
  EXPECT_EQ(receiver.receive(bytes.data(), bytes.size(), 80, sample), MocapParseError::kNone);
  EXPECT_EQ(receiver.lostPackets(), 2u);
  // Wrap-around of the 32-bit sequence is "newer".
  MocapReceiver wrap(settings);
  encodeMocapPacket(samplePacket(0xFFFFFFFFu), bytes.data());
  ASSERT_EQ(wrap.receive(bytes.data(), bytes.size(), 0, sample), MocapParseError::kNone);
  encodeMocapPacket(samplePacket(0), bytes.data());
  EXPECT_EQ(wrap.receive(bytes.data(), bytes.size(), 0, sample), MocapParseError::kNone);
  EXPECT_EQ(receiver.accepted(), 2u);
  EXPECT_EQ(receiver.rejected(), 2u);
}

TEST(Mocap, EveryRejectionHasItsReason) {
  MocapReceiverSettings settings;
  settings.body_id = 3;
  std::array<std::uint8_t, kMocapPacketSize> bytes{};
  io::MocapSample sample;
  auto check = [&](MocapPacket p, MocapParseError expected, auto&& mutate) {
    MocapReceiver receiver(settings);
    encodeMocapPacket(p, bytes.data());
    mutate(bytes);
    EXPECT_EQ(receiver.receive(bytes.data(), bytes.size(), 0, sample), expected) << toString(expected);
  };
  auto none = [](auto&) {};
  auto recrc = [](std::array<std::uint8_t, kMocapPacketSize>& b) {
    const std::uint32_t c = crc32(b.data(), 68);
    for (int i = 0; i < 4; ++i) b[static_cast<std::size_t>(68 + i)] = static_cast<std::uint8_t>(c >> (8 * i));
  };
  MocapReceiver receiver(settings);
  EXPECT_EQ(receiver.receive(bytes.data(), 71, 0, sample), MocapParseError::kWrongSize);
  check(samplePacket(1), MocapParseError::kBadMagic, [](auto& b) { b[0] = 'X'; });
  check(samplePacket(1), MocapParseError::kUnsupportedVersion, [](auto& b) { b[4] = 2; });
  check(samplePacket(1), MocapParseError::kBadChecksum, [](auto& b) { b[30] ^= 0x10; });
  check(samplePacket(1), MocapParseError::kReservedFlags, [&](auto& b) {
    b[5] = 0x81;
    recrc(b);
  });
  MocapPacket p = samplePacket(1);
  p.velocity[1] = std::numeric_limits<double>::infinity();
  check(p, MocapParseError::kNonFinite, none);
  p = samplePacket(1);
  p.position[0] = 1e6;
  check(p, MocapParseError::kOutOfBounds, none);
  p = samplePacket(1);
  p.flags = 0;
  check(p, MocapParseError::kNotTracked, none);
  p = samplePacket(1);
  p.body_id = 4;
  check(p, MocapParseError::kWrongBody, none);
  EXPECT_FALSE(sample.valid);
}

TEST(Mocap, RandomAndMutatedDatagramsAreRejectedSafely) {
  std::mt19937_64 rng(kSeed + 2);
  SCOPED_TRACE(testing::Message() << "seed " << kSeed + 2);
  std::uniform_int_distribution<int> byte(0, 255), len(0, 100);
  MocapReceiver receiver;
  std::array<std::uint8_t, 128> buffer{};
  io::MocapSample sample;
  for (int i = 0; i < 20000; ++i) {
    const auto n = static_cast<std::size_t>(i % 3 == 0 ? kMocapPacketSize : static_cast<std::size_t>(len(rng)));
    for (std::size_t k = 0; k < n; ++k) buffer[k] = static_cast<std::uint8_t>(byte(rng));
    EXPECT_NE(receiver.receive(buffer.data(), n, 0, sample), MocapParseError::kNone);
  }
  EXPECT_FALSE(sample.valid);
  std::array<std::uint8_t, kMocapPacketSize> good{};
  encodeMocapPacket(samplePacket(5), good.data());
  for (std::size_t k = 0; k < good.size(); ++k) {
    for (int bit = 0; bit < 8; ++bit) {
      auto p = good;
      p[k] ^= static_cast<std::uint8_t>(1 << bit);
      MocapReceiver fresh;
      EXPECT_NE(fresh.receive(p.data(), p.size(), 0, sample), MocapParseError::kNone) << k << ":" << bit;
    }
  }
}

TEST(Parsers, AllocateNothing) {
  if (!rmpwbc::test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable";
  const auto imu = imuPacket({0.0f, 0.0f, -1.0f}, {0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f, 0.0f});
  std::array<std::uint8_t, kMocapPacketSize> mocap{};
  MocapReceiver receiver;
  io::ImuSample imu_sample;
  io::MocapSample mocap_sample;
  MipFramer framer;
  const MipImuSettings settings;
  Eigen::internal::set_is_malloc_allowed(false);
  std::size_t allocations = 0;
  {
    rmpwbc::test::AllocationScope scope;
    for (std::uint32_t i = 0; i < 200; ++i) {
      for (std::uint8_t b : imu) {
        if (framer.push(b)) {
          static_cast<void>(parseMipImuPacket(framer.packet(), framer.packetSize(), settings, i, imu_sample));
        }
      }
      MocapPacket p;
      p.sequence = i;
      encodeMocapPacket(p, mocap.data());
      static_cast<void>(receiver.receive(mocap.data(), mocap.size(), i, mocap_sample));
    }
    allocations = scope.allocations();
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(receiver.accepted(), 200u);
}

}  // namespace

#include "sim_host/cli/pat_motor_emulator/imu_pty_streamer.hpp"

#include <Eigen/Core>
#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include "hal/imu/mip_imu_parser.hpp"

namespace rmpwbc::sim::app {

ImuPtyStreamer::~ImuPtyStreamer() { close(); }

std::string ImuPtyStreamer::open(const std::string& link_path, double rate_hz) {
  if (isOpen()) return "IMU pty: already open";
  if (!(rate_hz > 0.0 && rate_hz <= 10000.0)) return "IMU pty: rate must be in (0, 10000] Hz";
  const auto fail = [this](const std::string& what) {
    const std::string message = "IMU pty: " + what + " (" + std::strerror(errno) + ")";
    close();
    return message;
  };
  master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (master_ < 0) return fail("posix_openpt failed (is /dev/pts mounted?)");
  if (::grantpt(master_) != 0 || ::unlockpt(master_) != 0) return fail("grantpt/unlockpt failed");
  char name[128];
  if (::ptsname_r(master_, name, sizeof(name)) != 0) return fail("ptsname failed");
  slave_ = ::open(name, O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (slave_ < 0) return fail(std::string("cannot open ") + name);
  termios mode{};
  if (::tcgetattr(slave_, &mode) != 0) return fail("tcgetattr failed");
  ::cfmakeraw(&mode);
  if (::tcsetattr(slave_, TCSANOW, &mode) != 0) return fail("tcsetattr failed");
  ::unlink(link_path.c_str());
  if (::symlink(name, link_path.c_str()) != 0) return fail("cannot link " + link_path + " to " + name);
  link_path_ = link_path;
  period_ns_ = static_cast<std::int64_t>(1e9 / rate_hz);
  next_ns_ = 0;
  return {};
}

void ImuPtyStreamer::publish(std::int64_t now_ns) {
  if (!isOpen() || now_ns < next_ns_) return;
  next_ns_ = (next_ns_ == 0 || now_ns - next_ns_ > period_ns_) ? now_ns + period_ns_ : next_ns_ + period_ns_;
  // Standing still and upright, facing north, the sensor mounted as hal/imu assumes (x forward, y right, z down):
  // the sensor frame is NED, the specific force is 1 g up, i.e. -1 g along the sensor's z.
  std::array<std::uint8_t, hal::imu::kMipMaxPacketSize> packet{};
  const std::size_t size = hal::imu::encodeMipImuPacket(Eigen::Vector3f(0.0f, 0.0f, -1.0f), Eigen::Vector3f::Zero(),
                                                        Eigen::Vector4f(1.0f, 0.0f, 0.0f, 0.0f), nullptr,
                                                        packet.data(), packet.size());
  if (size > 0 && ::write(master_, packet.data(), size) == static_cast<ssize_t>(size)) {
    ++packets_written_;
  } else {
    ++packets_dropped_;
  }
}

void ImuPtyStreamer::close() {
  if (!link_path_.empty()) ::unlink(link_path_.c_str());
  link_path_.clear();
  if (slave_ >= 0) ::close(slave_);
  if (master_ >= 0) ::close(master_);
  slave_ = master_ = -1;
}

}  // namespace rmpwbc::sim::app

#include "hal/imu/serial_imu_port.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "hal/rt/wait_readable.hpp"

namespace rmpwbc::hal::imu {
namespace {

bool baudConstant(int baud, speed_t& speed) {
  switch (baud) {
    case 115200: speed = B115200; return true;
    case 230400: speed = B230400; return true;
    case 460800: speed = B460800; return true;
    case 921600: speed = B921600; return true;
    default: return false;
  }
}

// Bounds one poll: at 921600 baud a 2 ms tick brings about 185 bytes, so 16 reads of 256 cover any backlog a
// late tick can build up without letting a flooding device hold the tick.
constexpr int kMaxReadsPerPoll = 16;

}  // namespace

const char* toString(ImuPollStatus status) {
  switch (status) {
    case ImuPollStatus::kNewSample: return "new sample";
    case ImuPollStatus::kNothing: return "no packet";
    case ImuPollStatus::kInvalid: return "invalid packets only";
    case ImuPollStatus::kPortError: return "serial port error";
  }
  return "unknown";
}

bool isSupportedBaudRate(int baud) {
  speed_t s;
  return baudConstant(baud, s);
}

SerialImuPort::~SerialImuPort() { close(); }

std::string SerialImuPort::open(const std::string& device, int baud, const MipImuSettings& settings) {
  close();
  speed_t speed;
  if (!baudConstant(baud, speed)) {
    return "IMU " + device + ": baud rate " + std::to_string(baud) + " is not one of 115200, 230400, 460800, 921600";
  }
  const int fd = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return "IMU " + device + ": open() failed: " + std::strerror(errno);
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) {
    const int err = errno;
    ::close(fd);
    return "IMU " + device + ": not a serial port (tcgetattr: " + std::strerror(err) + ")";
  }
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | CRTSCTS);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  ::cfsetispeed(&tio, speed);
  ::cfsetospeed(&tio, speed);
  if (::tcsetattr(fd, TCSANOW, &tio) != 0) {
    const int err = errno;
    ::close(fd);
    return "IMU " + device + ": tcsetattr() failed: " + std::strerror(err);
  }
  fd_ = fd;
  settings_ = settings;
  framer_ = MipFramer{};
  have_sample_ = false;
  packets_ = rejected_ = 0;
  last_error_ = ImuParseError::kNone;
  return {};
}

void SerialImuPort::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool SerialImuPort::waitReadable(std::int64_t timeout_us) const { return rt::waitReadable(fd_, timeout_us); }

ImuPollStatus SerialImuPort::poll(std::int64_t now_ns, io::ImuSample& sample) {
  if (fd_ < 0) return ImuPollStatus::kPortError;
  bool got_valid = false;
  bool got_invalid = false;
  for (int r = 0; r < kMaxReadsPerPoll; ++r) {
    const ssize_t n = ::read(fd_, buffer_.data(), buffer_.size());
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) break;
      return ImuPollStatus::kPortError;
    }
    if (n == 0) break;  // a pty whose writer closed reads 0; the age check reports the loss
    for (ssize_t i = 0; i < n; ++i) {
      if (!framer_.push(buffer_[static_cast<std::size_t>(i)])) continue;
      ++packets_;
      io::ImuSample parsed;
      const ImuParseError e = parseMipImuPacket(framer_.packet(), framer_.packetSize(), settings_, now_ns, parsed);
      if (e == ImuParseError::kNone) {
        sample = parsed;
        got_valid = true;
      } else {
        ++rejected_;
        last_error_ = e;
        got_invalid = true;
      }
    }
    if (n < static_cast<ssize_t>(buffer_.size())) break;
  }
  if (got_valid) {
    have_sample_ = true;
    last_sample_ns_ = now_ns;
    return ImuPollStatus::kNewSample;
  }
  return got_invalid ? ImuPollStatus::kInvalid : ImuPollStatus::kNothing;
}

}  // namespace rmpwbc::hal::imu

#include "hal/gamepad/evdev_device.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstring>
#include <utility>

namespace rmpwbc::hal::gamepad {
namespace {

constexpr std::size_t kBitsPerLong = sizeof(unsigned long) * CHAR_BIT;

template <std::size_t N>
bool readBits(int fd, unsigned long request, std::bitset<N>& out) {
  unsigned long words[(N + kBitsPerLong - 1) / kBitsPerLong] = {};
  if (::ioctl(fd, request, words) < 0) return false;
  out.reset();
  for (std::size_t i = 0; i < N; ++i) {
    if ((words[i / kBitsPerLong] >> (i % kBitsPerLong)) & 1UL) out.set(i);
  }
  return true;
}

}  // namespace

const char* toString(ReadStatus s) {
  switch (s) {
    case ReadStatus::kData: return "data";
    case ReadStatus::kWouldBlock: return "nothing to read";
    case ReadStatus::kEndOfFile: return "end of file (the writer closed)";
    case ReadStatus::kRemoved: return "device removed (ENODEV)";
    case ReadStatus::kError: return "read error";
  }
  return "unknown";
}

const char* toString(GrabStatus s) {
  switch (s) {
    case GrabStatus::kGrabbed: return "grabbed";
    case GrabStatus::kNotEvdev: return "not an evdev device (nothing to grab)";
    case GrabStatus::kBusy: return "grabbed by another process (EBUSY)";
    case GrabStatus::kFailed: return "EVIOCGRAB failed";
    case GrabStatus::kNotAsked: return "not grabbed (gamepad.grab = false)";
  }
  return "unknown";
}

EvdevDevice::~EvdevDevice() { close(); }

EvdevDevice::EvdevDevice(EvdevDevice&& other) noexcept { *this = std::move(other); }

EvdevDevice& EvdevDevice::operator=(EvdevDevice&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = std::exchange(other.fd_, -1);
    path_ = std::move(other.path_);
    name_ = std::move(other.name_);
    evdev_ = std::exchange(other.evdev_, false);
    grabbed_ = std::exchange(other.grabbed_, false);
    axes_ = other.axes_;
    keys_ = other.keys_;
  }
  return *this;
}

std::string EvdevDevice::open(const std::string& path) {
  close();
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return path + ": " + std::strerror(errno);
  // A regular file or a folder is never a pad: it would read as garbage and end of file every retry.
  struct stat info {};
  if (::fstat(fd, &info) == 0 && (S_ISREG(info.st_mode) || S_ISDIR(info.st_mode))) {
    ::close(fd);
    return path + (S_ISDIR(info.st_mode) ? ": a folder" : ": a regular file") + ", not an input device";
  }
  fd_ = fd;
  path_ = path;
  query();
  return {};
}

void EvdevDevice::adopt(int fd, const std::string& label) {
  close();
  fd_ = fd;
  path_ = label;
  const int flags = ::fcntl(fd_, F_GETFL, 0);
  if (flags >= 0) ::fcntl(fd_, F_SETFL, flags | O_NONBLOCK);
  query();
}

void EvdevDevice::query() {
  int version = 0;
  evdev_ = ::ioctl(fd_, EVIOCGVERSION, &version) == 0;
  name_.clear();
  axes_.set();
  keys_.set();
  if (!evdev_) return;
  char name[256] = {};
  if (::ioctl(fd_, EVIOCGNAME(sizeof name - 1), name) >= 0) name_ = name;
  if (!readBits(fd_, EVIOCGBIT(EV_ABS, sizeof(unsigned long) * ((ABS_CNT + kBitsPerLong - 1) / kBitsPerLong)), axes_)) {
    axes_.reset();
  }
  if (!readBits(fd_, EVIOCGBIT(EV_KEY, sizeof(unsigned long) * ((kKeyCount + kBitsPerLong - 1) / kBitsPerLong)), keys_)) {
    keys_.reset();
  }
}

void EvdevDevice::close() {
  if (fd_ >= 0) {
    // Closing releases a grab too; said explicitly so that the order is plain.
    if (grabbed_) ::ioctl(fd_, EVIOCGRAB, 0);
    ::close(fd_);
  }
  fd_ = -1;
  grabbed_ = false;
  evdev_ = false;
}

bool EvdevDevice::hasAxis(int code) const {
  return code >= 0 && code < ABS_CNT && axes_.test(static_cast<std::size_t>(code));
}

bool EvdevDevice::hasKey(int code) const {
  return code >= 0 && code < kKeyCount && keys_.test(static_cast<std::size_t>(code));
}

bool EvdevDevice::axisInfo(int code, AxisRange& range, std::int32_t& value) const {
  if (!evdev_ || !hasAxis(code)) return false;
  struct input_absinfo info {};
  if (::ioctl(fd_, EVIOCGABS(code), &info) < 0) return false;
  range.minimum = info.minimum;
  range.maximum = info.maximum;
  range.flat = info.flat;
  range.from_device = true;
  value = info.value;
  return true;
}

bool EvdevDevice::keysHeld(std::bitset<kKeyCount>& keys) const {
  if (!evdev_) return false;
  return readBits(fd_, EVIOCGKEY(sizeof(unsigned long) * ((kKeyCount + kBitsPerLong - 1) / kBitsPerLong)), keys);
}

GrabStatus EvdevDevice::grab() {
  if (!evdev_) return GrabStatus::kNotEvdev;
  if (::ioctl(fd_, EVIOCGRAB, 1) == 0) {
    grabbed_ = true;
    return GrabStatus::kGrabbed;
  }
  return errno == EBUSY ? GrabStatus::kBusy : GrabStatus::kFailed;
}

ReadResult EvdevDevice::read(std::uint8_t* buffer, std::size_t n) {
  ReadResult r;
  if (fd_ < 0) {
    r.status = ReadStatus::kError;
    r.error = EBADF;
    return r;
  }
  const ssize_t got = ::read(fd_, buffer, n);
  if (got > 0) {
    r.status = ReadStatus::kData;
    r.bytes = static_cast<std::size_t>(got);
  } else if (got == 0) {
    r.status = ReadStatus::kEndOfFile;
  } else if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) {
    r.status = ReadStatus::kWouldBlock;
  } else if (errno == ENODEV) {
    r.status = ReadStatus::kRemoved;
    r.error = ENODEV;
  } else {
    r.status = ReadStatus::kError;
    r.error = errno;
  }
  return r;
}

int EvdevDevice::wait(int timeout_ms) const {
  if (fd_ < 0) return -1;
  pollfd p{fd_, POLLIN, 0};
  const int ready = ::poll(&p, 1, timeout_ms);
  if (ready < 0) return errno == EINTR ? 0 : -1;
  if (ready == 0) return 0;
  if ((p.revents & POLLIN) != 0) return 1;  // read what is there first; the read then says whether it is gone
  return (p.revents & (POLLHUP | POLLERR | POLLNVAL)) != 0 ? -1 : 0;
}

std::vector<std::string> listEventDevices(const std::string& folder) {
  std::vector<std::pair<long, std::string>> found;
  if (DIR* dir = ::opendir(folder.c_str())) {
    while (const dirent* entry = ::readdir(dir)) {
      const char* n = entry->d_name;
      if (std::strncmp(n, "event", 5) != 0 || n[5] == '\0') continue;
      char* end = nullptr;
      const long number = std::strtol(n + 5, &end, 10);
      if (*end != '\0' || number < 0) continue;
      found.emplace_back(number, folder + "/" + n);
    }
    ::closedir(dir);
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> paths;
  for (auto& f : found) paths.push_back(std::move(f.second));
  return paths;
}

std::string openEvdevByName(const std::string& name, const std::string& folder, EvdevDevice& device) {
  std::string seen;
  for (const std::string& path : listEventDevices(folder)) {
    EvdevDevice candidate;
    const std::string e = candidate.open(path);
    const std::string node = path.substr(path.rfind('/') + 1);
    if (!e.empty()) {
      seen += (seen.empty() ? "" : ", ") + node + ": " + e.substr(path.size() + 2);
      continue;
    }
    if (candidate.isEvdev() && candidate.name() == name) {
      device = std::move(candidate);
      return {};
    }
    seen += (seen.empty() ? "" : ", ") + node + " '" + candidate.name() + "'";
  }
  return "no input device named '" + name + "' in " + folder + (seen.empty() ? " (no event devices)" : " (" + seen + ")");
}

}  // namespace rmpwbc::hal::gamepad

#include "firmware/app/operator_channel.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>

namespace rmpwbc::app {
namespace {

// A plain decimal number ("0.3", "-.15", "1e-1"): no hex, no inf or nan, nothing after it.
bool decimal(const std::string& text, double& value) {
  if (text.empty() || text.find_first_of("xXpP") != std::string::npos || text.find_first_of("iInN") != std::string::npos) {
    return false;
  }
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(value);
}

bool parseWalk(std::istringstream& in, OperatorMessage& message, std::string& error) {
  const char* names[3] = {"VX", "VY", "WZ"};
  double* values[3] = {&message.vx, &message.vy, &message.wz};
  for (int i = 0; i < 3; ++i) {
    std::string word;
    if (!(in >> word)) {
      error = "walk needs VX VY WZ (m/s forward, m/s left, rad/s counter-clockwise) [--for SECONDS]";
      return false;
    }
    if (!decimal(word, *values[i])) {
      error = std::string("walk: ") + names[i] + " '" + word + "' is not a decimal number";
      return false;
    }
    if (std::fabs(*values[i]) > kWalkLargestRequest) {
      error = std::string("walk: ") + names[i] + " " + word + " is beyond +-10 (m/s or rad/s): not a walking speed";
      return false;
    }
  }
  message.duration = std::numeric_limits<double>::infinity();
  std::string option;
  if (in >> option) {
    std::string seconds;
    if (option != "--for" || !(in >> seconds)) {
      error = "walk: expected --for SECONDS after VX VY WZ, got '" + option + "'";
      return false;
    }
    if (!decimal(seconds, message.duration) || message.duration <= 0.0 || message.duration > kWalkLongestDuration) {
      error = "walk: --for needs seconds in (0, 3600], got '" + seconds + "'";
      return false;
    }
  }
  return true;
}

}  // namespace

bool parseOperatorCommand(const std::string& text, OperatorMessage& message, std::string& error) {
  std::istringstream in(text);
  std::string word;
  in >> word;
  message = OperatorMessage{};
  if (word == "hold") message.command = OperatorCommand::kHold;
  else if (word == "step") message.command = OperatorCommand::kStep;
  else if (word == "stop") message.command = OperatorCommand::kStop;
  else if (word == "damp") message.command = OperatorCommand::kDamp;
  else if (word == "off") message.command = OperatorCommand::kOff;
  else if (word == "zero") {
    message.command = OperatorCommand::kZero;
    std::string joint;
    if (!(in >> joint) || joint.size() != 1 || joint[0] < '0' || joint[0] > '5') {
      error = "zero needs a joint index 0..5";
      return false;
    }
    message.joint = joint[0] - '0';
  } else if (word == "walk") {
    message.command = OperatorCommand::kWalk;
    if (!parseWalk(in, message, error)) return false;
  } else {
    error = "unknown command '" + word + "'";
    return false;
  }
  std::string rest;
  if (in >> rest) {
    error = "unexpected '" + rest + "' after " + word;
    return false;
  }
  return true;
}

bool operatorRequest(const std::string& path, const std::string& request, int timeout_ms, std::string& reply) {
  sockaddr_un server{};
  server.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof(server.sun_path)) {
    reply = "socket path is empty or too long: " + path;
    return false;
  }
  std::memcpy(server.sun_path, path.c_str(), path.size());
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    reply = std::string("socket(): ") + std::strerror(errno);
    return false;
  }
  // Autobind to an abstract address so the firmware can answer us.
  sockaddr_un self{};
  self.sun_family = AF_UNIX;
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&self), sizeof(sa_family_t)) != 0) {
    reply = std::string("bind(): ") + std::strerror(errno);
    ::close(fd);
    return false;
  }
  if (::sendto(fd, request.data(), request.size(), 0, reinterpret_cast<const sockaddr*>(&server), sizeof(server)) < 0) {
    reply = "cannot reach pat-firmware at " + path + ": " + std::strerror(errno);
    ::close(fd);
    return false;
  }
  pollfd p{fd, POLLIN, 0};
  const int ready = ::poll(&p, 1, timeout_ms);
  if (ready <= 0) {
    reply = "no answer from pat-firmware at " + path + " within " + std::to_string(timeout_ms) + " ms";
    ::close(fd);
    return false;
  }
  char buffer[8192];
  const ssize_t n = ::recv(fd, buffer, sizeof(buffer), 0);
  ::close(fd);
  if (n < 0) {
    reply = std::string("recv(): ") + std::strerror(errno);
    return false;
  }
  reply.assign(buffer, static_cast<std::size_t>(n));
  return true;
}

}  // namespace rmpwbc::app

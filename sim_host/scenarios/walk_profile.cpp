#include "sim_host/scenarios/walk_profile.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace rmpwbc::sim {
namespace {

double number(const std::string& text, const std::string& where) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end == text.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v) ||
      text.find_first_of("xX") != std::string::npos) {
    throw std::runtime_error(where + ": '" + text + "' is not a finite decimal number");
  }
  return v;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

}  // namespace

WalkProfile readWalkProfile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  WalkProfile profile;
  std::string line;
  int number_of_line = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++number_of_line;
    const std::string where = path + ":" + std::to_string(number_of_line);
    line = trim(line);
    if (line.empty() || line.front() == '#') continue;
    if (!header) {
      if (line != "time_s,vx_mps,vy_mps,yaw_rate_radps") {
        throw std::runtime_error(where + ": expected the header time_s,vx_mps,vy_mps,yaw_rate_radps");
      }
      header = true;
      continue;
    }
    std::stringstream fields(line);
    std::string f[4];
    int n = 0;
    for (std::string field; std::getline(fields, field, ',');) {
      if (n == 4) throw std::runtime_error(where + ": more than 4 fields");
      f[n++] = trim(field);
    }
    if (n != 4) throw std::runtime_error(where + ": expected 4 fields (time_s,vx_mps,vy_mps,yaw_rate_radps)");
    WalkSetpoint s{number(f[0], where), number(f[1], where), number(f[2], where), number(f[3], where)};
    if (s.time < 0.0 || s.time > 3600.0) throw std::runtime_error(where + ": time must lie in [0, 3600] s");
    if (!profile.empty() && !(s.time > profile.back().time)) {
      throw std::runtime_error(where + ": times must increase strictly");
    }
    if (std::abs(s.vx) > 10.0 || std::abs(s.vy) > 10.0 || std::abs(s.yaw_rate) > 20.0) {
      throw std::runtime_error(where + ": |v| <= 10 m/s and |yaw rate| <= 20 rad/s (the controller clamps to its "
                               "configured limits)");
    }
    if (profile.size() == 10000) throw std::runtime_error(where + ": more than 10,000 setpoints");
    profile.push_back(s);
  }
  if (!header) throw std::runtime_error(path + ": empty (no header time_s,vx_mps,vy_mps,yaw_rate_radps)");
  if (profile.empty()) throw std::runtime_error(path + ": no setpoint");
  return profile;
}

const WalkSetpoint& walkSetpointAt(const WalkProfile& profile, double t) {
  std::size_t i = 0;
  while (i + 1 < profile.size() && profile[i + 1].time <= t) ++i;
  return profile[i];
}

}  // namespace rmpwbc::sim

#include "sim_host/experiments/self_collision/mc_collision_config_file.hpp"

#include <charconv>
#include <sstream>

#include "firmware/config/config_file.hpp"

namespace rmpwbc::sim::mc {
namespace {

struct ManoeuvreKey {
  const char* key;
  double Manoeuvre::*field;
  double min, max;
  const char* unit;
  const char* meaning;
};

const ManoeuvreKey kManoeuvreKeys[] = {
    {"manoeuvre.period", &Manoeuvre::period, 0.01, 10.0, "s", "one cycle (the paper: 0.05 s)"},
    {"manoeuvre.cx", &Manoeuvre::cx, 0.0, 0.2, "m", "circle centre from the body's middle, forward / backward"},
    {"manoeuvre.cy", &Manoeuvre::cy, 0.0, 0.2, "m", "circle centre from the body's middle, left / right"},
    {"manoeuvre.ax", &Manoeuvre::ax, 0.0, 0.2, "m", "amplitude along x"},
    {"manoeuvre.ay", &Manoeuvre::ay, 0.0, 0.2, "m", "amplitude along y"},
    {"manoeuvre.height", &Manoeuvre::height, 0.1, 0.45, "m", "feet below the upright body frame"},
    {"manoeuvre.start_phase", &Manoeuvre::start_phase, -10.0, 10.0, "rad", "phase at t = 0 (5 pi/4: every pair apart)"},
};

std::string shortest(double v) {
  char text[32];
  const auto written = std::to_chars(text, text + sizeof text, v);
  return std::string(text, written.ptr);
}

void read(config::ConfigFile& file, MethodParams& p, Manoeuvre& m) {
  readMethodParams(file, p);
  // Ask for every method key, so that an absent one is recorded as missing.
  for (const ParamKey& k : methodParamKeys())
    if (!file.has(k.key)) (void)file.getString(k.key, methodParamText(p, k.key));
  for (const ManoeuvreKey& k : kManoeuvreKeys) m.*k.field = file.getDouble(k.key, m.*k.field, k.min, k.max);
  file.requireAllConsumed();
  file.requireAllPresent();
  validateMethodParams(p);
}

}  // namespace

void parseExperimentConfig(const std::string& text, const std::string& origin, MethodParams& p, Manoeuvre& m) {
  config::ConfigFile file = config::ConfigFile::parse(text, origin);
  MethodParams p2 = p;
  Manoeuvre m2 = m;
  read(file, p2, m2);
  p = p2;
  m = m2;
}

void loadExperimentConfig(const std::string& path, MethodParams& p, Manoeuvre& m) {
  config::ConfigFile file = config::ConfigFile::load(path);
  MethodParams p2 = p;
  Manoeuvre m2 = m;
  read(file, p2, m2);
  p = p2;
  m = m2;
}

std::string experimentConfigText(const MethodParams& p, const Manoeuvre& m) {
  std::ostringstream o;
  std::string section;
  for (const ParamKey& k : methodParamKeys()) {
    const std::string key = k.key;
    const std::string sec = key.substr(0, key.find('.'));
    if (sec != section) {
      o << (section.empty() ? "" : "\n") << "[" << sec << "]\n";
      section = sec;
    }
    o << key.substr(key.find('.') + 1) << " = " << methodParamText(p, key) << "    # " << k.unit;
    if (k.kind == ParamKey::Kind::kReal || k.kind == ParamKey::Kind::kRealOrOff)
      o << " [" << shortest(k.min) << ", " << shortest(k.max) << "]" << (k.kind == ParamKey::Kind::kRealOrOff ? " or off" : "");
    o << ". " << k.meaning << "\n";
  }
  o << "\n[manoeuvre]\n";
  for (const ManoeuvreKey& k : kManoeuvreKeys) {
    const std::string key = k.key;
    o << key.substr(key.find('.') + 1) << " = " << shortest(m.*k.field) << "    # " << k.unit << " [" << shortest(k.min)
      << ", " << shortest(k.max) << "]. " << k.meaning << "\n";
  }
  return o.str();
}

}  // namespace rmpwbc::sim::mc

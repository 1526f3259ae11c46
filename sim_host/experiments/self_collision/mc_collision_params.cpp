#include "sim_host/experiments/self_collision/mc_collision_params.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "firmware/config/strict_number.hpp"

namespace rmpwbc::sim::mc {
namespace {

using Kind = ParamKey::Kind;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The table. Ranges are sanity bounds (a value outside cannot be meant: negative gains, lengths beyond the robot),
// not the tuning's search ranges (mc_collision_tuning.cpp).
const std::vector<ParamKey> kKeys = {
    {"rmp.kp", Kind::kReal, 0.0, 1e6, "m/s^2", "collision RMP: repulsive acceleration at contact"},
    {"rmp.lp", Kind::kReal, 1e-4, 1.0, "m", "collision RMP: length scale of the repulsion's decay"},
    {"rmp.kd", Kind::kReal, 0.0, 1e5, "1/s", "collision RMP: approach damping gain"},
    {"rmp.ld", Kind::kReal, 1e-4, 1.0, "m", "collision RMP: length scale of the damping's growth"},
    {"rmp.eps_d", Kind::kReal, 1e-6, 100.0, "-", "collision RMP: offset of the damping denominator"},
    {"rmp.mu", Kind::kReal, 0.0, 1e4, "kg", "collision RMP: priority (metric scale)"},
    {"rmp.lm", Kind::kReal, 1e-4, 1.0, "m", "collision RMP: length scale of the metric's growth"},
    {"rmp.eps_m", Kind::kReal, 1e-6, 100.0, "-", "collision RMP: offset of the metric denominator"},
    {"rmp.r", Kind::kReal, 1e-3, 1.0, "m", "collision RMP: switch-off distance (metric zero beyond)"},
    {"rmp.vd", Kind::kReal, 1e-4, 100.0, "m/s", "collision RMP: velocity scale of the approach gate"},
    {"apf.kp", Kind::kReal, 0.0, 1e6, "m/s^2", "APF: repulsive acceleration at contact"},
    {"apf.range", Kind::kReal, 1e-3, 1.0, "m", "APF: activation distance (no force beyond)"},
    {"cbf.alpha", Kind::kReal, 0.0, 1e5, "1/s", "CBF: a1 = a2 = alpha of the exponential barrier"},
    {"cbf.slack", Kind::kBool, 0, 0, "-", "CBF: a penalised slack per barrier row (true) or hard rows (false)"},
    {"cbf.slack_linear", Kind::kReal, 0.0, 1e12, "N", "CBF: linear slack penalty (exact above the multipliers)"},
    {"cbf.slack_quadratic", Kind::kReal, 1e-9, 1e9, "kg", "CBF: quadratic slack penalty (strict convexity)"},
    {"cbf.activation_distance", Kind::kRealOrOff, 1e-3, 10.0, "m",
     "CBF: rows only for pairs closer than this (off: every pair at every distance)"},
    {"wbc.torque_limits", Kind::kChoice, 0, 0, "-",
     "which methods know the torque limits: cbf-only (original), all, none"},
    {"wbc.attractor_metric", Kind::kChoice, 0, 0, "-",
     "the feet attractors' metric: floating (base free, the paper's) or fixed (base welded)"},
    {"wbc.attractor_kp", Kind::kReal, 0.0, 1e6, "1/s^2", "feet attractors: position gain"},
    {"wbc.attractor_kd", Kind::kReal, 0.0, 1e4, "1/s", "feet attractors: velocity gain"},
};

double* realField(MethodParams& p, const std::string& key) {
  if (key == "rmp.kp") return &p.rmp.kp;
  if (key == "rmp.lp") return &p.rmp.lp;
  if (key == "rmp.kd") return &p.rmp.kd;
  if (key == "rmp.ld") return &p.rmp.ld;
  if (key == "rmp.eps_d") return &p.rmp.eps_d;
  if (key == "rmp.mu") return &p.rmp.mu;
  if (key == "rmp.lm") return &p.rmp.lm;
  if (key == "rmp.eps_m") return &p.rmp.eps_m;
  if (key == "rmp.r") return &p.rmp.r;
  if (key == "rmp.vd") return &p.rmp.vd;
  if (key == "apf.kp") return &p.apf.kp;
  if (key == "apf.range") return &p.apf.range;
  if (key == "cbf.alpha") return &p.cbf_alpha;
  if (key == "cbf.slack_linear") return &p.cbf_slack.linear;
  if (key == "cbf.slack_quadratic") return &p.cbf_slack.quadratic;
  if (key == "cbf.activation_distance") return &p.cbf_activation_distance;
  if (key == "wbc.attractor_kp") return &p.attractor_kp;
  if (key == "wbc.attractor_kd") return &p.attractor_kd;
  return nullptr;
}

const ParamKey* findKey(const std::string& key) {
  for (const ParamKey& k : kKeys)
    if (key == k.key) return &k;
  return nullptr;
}

std::string shortest(double v) {
  std::array<char, 32> text{};
  const auto written = std::to_chars(text.data(), text.data() + text.size(), v);
  return std::string(text.data(), written.ptr);
}

std::string fourDigits(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

[[noreturn]] void refuse(const std::string& origin, const std::string& key, const std::string& why) {
  throw std::invalid_argument(origin + ": " + key + ": " + why);
}

void setChoice(MethodParams& p, const std::string& key, const std::string& value, const std::string& origin) {
  if (key == "wbc.torque_limits") {
    if (!collision::parseTorqueLimitMode(value, p.torque_limits))
      refuse(origin, key, "'" + value + "' is not one of: cbf-only, all, none");
    return;
  }
  if (value == "floating" || value == "fixed") {
    p.attractor_metric_fixed_base = value == "fixed";
    return;
  }
  refuse(origin, key, "'" + value + "' is not one of: floating, fixed");
}

}  // namespace

MethodParams paramsFromAlpha(double alpha, MethodParams base) {
  base.cbf_alpha = alpha;
  base.rmp.kp = 2.0 * alpha;
  base.apf.kp = 2.0 * alpha;
  return base;
}

collision::FixedBaseCollisionConfig controllerConfig(collision::CollisionMethod method, const MethodParams& p) {
  collision::FixedBaseCollisionConfig c;
  c.method = method;
  c.wbc.swing_foot.kp = Eigen::Vector3d::Constant(p.attractor_kp);
  c.wbc.swing_foot.kd = Eigen::Vector3d::Constant(p.attractor_kd);
  c.wbc.attractor_metric_fixed_base = p.attractor_metric_fixed_base;
  c.wbc.collision = p.rmp;
  c.apf = p.apf;
  c.cbf = collision::cbfFromAlpha(p.cbf_alpha);
  c.cbf_slack = p.cbf_slack;
  c.cbf_activation_distance = p.cbf_activation_distance;
  c.torque_limits = p.torque_limits;
  return c;
}

collision::FixedBaseCollisionConfig controllerConfig(collision::CollisionMethod method, double alpha) {
  return controllerConfig(method, paramsFromAlpha(alpha));
}

const std::vector<ParamKey>& methodParamKeys() { return kKeys; }

bool isMethodParamKey(const std::string& key) { return findKey(key) != nullptr; }

void setMethodParam(MethodParams& p, const std::string& key, const std::string& value, const std::string& origin) {
  const ParamKey* k = findKey(key);
  if (k == nullptr) refuse(origin, key, "unknown parameter (mc-sim --help lists them)");
  switch (k->kind) {
    case Kind::kBool:
      if (value != "true" && value != "false") refuse(origin, key, "'" + value + "' is not a boolean (true or false)");
      p.cbf_slack.enabled = value == "true";
      return;
    case Kind::kChoice: setChoice(p, key, value, origin); return;
    case Kind::kRealOrOff:
      if (value == "off") {
        *realField(p, key) = kInf;
        return;
      }
      [[fallthrough]];
    case Kind::kReal: {
      std::string why;
      const std::optional<double> v = config::parseStrictDouble(value, why);
      if (!v) refuse(origin, key, why);
      if (*v < k->min || *v > k->max)
        refuse(origin, key, "'" + value + "' is outside the allowed range [" + shortest(k->min) + ", " +
                                shortest(k->max) + "] " + k->unit);
      *realField(p, key) = *v;
      return;
    }
  }
}

std::string methodParamText(const MethodParams& p, const std::string& key) {
  const ParamKey* k = findKey(key);
  if (k == nullptr) throw std::invalid_argument(key + ": unknown parameter");
  if (k->kind == Kind::kBool) return p.cbf_slack.enabled ? "true" : "false";
  if (key == "wbc.torque_limits") return collision::toString(p.torque_limits);
  if (key == "wbc.attractor_metric") return p.attractor_metric_fixed_base ? "fixed" : "floating";
  MethodParams copy = p;
  const double v = *realField(copy, key);
  if (k->kind == Kind::kRealOrOff && std::isinf(v)) return "off";
  return shortest(v);
}

void readMethodParams(config::ConfigFile& file, MethodParams& p) {
  for (const ParamKey& k : kKeys) {
    const std::string key = k.key;
    if (!file.has(key)) continue;
    switch (k.kind) {
      case Kind::kBool: p.cbf_slack.enabled = file.getBool(key, p.cbf_slack.enabled); break;
      case Kind::kChoice: {
        const std::string v = key == "wbc.torque_limits"
                                  ? file.getChoice(key, "", {"cbf-only", "all", "none"})
                                  : file.getChoice(key, "", {"floating", "fixed"});
        setChoice(p, key, v, file.origin());
        break;
      }
      case Kind::kRealOrOff:
        if (file.getString(key, "") == "off") {
          *realField(p, key) = kInf;
          break;
        }
        [[fallthrough]];
      case Kind::kReal: *realField(p, key) = file.getDouble(key, 0.0, k.min, k.max); break;
    }
  }
}

void validateMethodParams(const MethodParams& p) {
  // Each key's range is checked where it is set; these are the relations the controller needs between them, and
  // a guard for values set in code.
  MethodParams copy = p;
  for (const ParamKey& k : kKeys) {
    if (k.kind != Kind::kReal && k.kind != Kind::kRealOrOff) continue;
    const double v = *realField(copy, k.key);
    const bool off = k.kind == Kind::kRealOrOff && std::isinf(v) && v > 0.0;
    if (!off && !(v >= k.min && v <= k.max))
      throw std::invalid_argument(std::string(k.key) + ": " + shortest(v) + " is outside the allowed range [" +
                                  shortest(k.min) + ", " + shortest(k.max) + "] " + k.unit);
  }
}

std::vector<std::string> variantKeys(const std::string& variant) {
  if (variant == "apf") return {"apf.kp", "apf.range"};
  if (variant == "cbf" || variant == "cbf-slack") return {"cbf.alpha", "cbf.slack", "cbf.activation_distance"};
  if (variant == "rmp" || variant == "rmp-fixed-metric")
    return {"rmp.kp", "rmp.lp", "rmp.kd", "rmp.ld", "rmp.vd", "rmp.mu", "rmp.lm", "rmp.eps_d", "rmp.eps_m", "rmp.r",
            "wbc.attractor_metric"};
  return {};
}

std::string settingText(const std::string& variant, const MethodParams& p) {
  std::string out;
  for (const std::string& k : variantKeys(variant)) {
    std::string v = methodParamText(p, k);
    // Four significant digits are what a reader can use; the JSON and CSV keep every digit.
    if (k != "cbf.slack" && k != "wbc.attractor_metric" && v != "off") v = fourDigits(std::stod(v));
    // Appended piece by piece: GCC 12 reports a false -Wrestrict on "literal" + std::string.
    if (!out.empty()) out += ' ';
    out.append(k, k.find('.') + 1);
    out += '=';
    out += v;
  }
  return out.empty() ? "-" : out;
}

}  // namespace rmpwbc::sim::mc

// Every parameter of the four collision-avoidance methods for one Mini Cheetah run, settable per run: from
// mc-sim's command line (`--rmp.kd 60`) and from the experiment's configuration file (sim_host/config/
// mc-collision.cfg, `[rmp] kd = 60`), both through one table of keys with units and ranges, so that a key means
// the same thing in both places and a typo or an out-of-range value is refused with the key's name.
//
// Defaults are the original (untuned) experiment's: the collision RMP's parameters are Pat's starting values with
// the switch-off distance r = 0.05 m, APF range 0.05 m, the hard CBF with a row for every pair at every distance,
// torque limits known to the CBF only. paramsFromAlpha() applies the paper's coupling (CBF a1 = a2 = alpha,
// APF and RMP kp = 2 alpha).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "firmware/collision/fixed_base_collision_controller.hpp"
#include "firmware/config/config_file.hpp"

namespace rmpwbc::sim::mc {

struct MethodParams {
  rmp::CollisionRmpParams rmp = defaultRmp();
  collision::ApfParams apf{40.0, 0.05};
  double cbf_alpha = 20.0;  // 1/s, a1 = a2
  collision::CbfSlackParams cbf_slack{};
  double cbf_activation_distance = std::numeric_limits<double>::infinity();  // m; infinity: every pair
  collision::TorqueLimitMode torque_limits = collision::TorqueLimitMode::kCbfOnly;
  bool attractor_metric_fixed_base = false;  // the attractors' (and so the RMP root's) metric, see wbc_config.hpp
  // The feet's attractors: a critically damped 50 rad/s PD around the feed-forward acceleration (the cycle's
  // 126 rad/s is carried by the feed-forward; higher gains only amplify the torque saturation).
  double attractor_kp = 2500.0;  // 1/s^2
  double attractor_kd = 100.0;   // 1/s

  static rmp::CollisionRmpParams defaultRmp() {
    rmp::CollisionRmpParams p;
    p.r = 0.05;  // = the APF's range, so both see the same pairs
    return p;
  }
};

// The paper's coupling on top of `base`: CBF alpha, APF and RMP kp = 2 alpha.
MethodParams paramsFromAlpha(double alpha, MethodParams base = {});

// The controller settings of a run (the method's, from `p`).
collision::FixedBaseCollisionConfig controllerConfig(collision::CollisionMethod method, const MethodParams& p);
// Legacy form used by the tests and the original sweep: paramsFromAlpha(alpha).
collision::FixedBaseCollisionConfig controllerConfig(collision::CollisionMethod method, double alpha);

// One settable key. Kinds: a real number in [min, max]; a real number or the word "off" (infinity); a boolean;
// a choice among words.
struct ParamKey {
  enum class Kind { kReal, kRealOrOff, kBool, kChoice };
  const char* key;   // "section.name", e.g. "rmp.kd"
  Kind kind;
  double min, max;   // kReal, kRealOrOff
  const char* unit;
  const char* meaning;
};
const std::vector<ParamKey>& methodParamKeys();

// Sets one key from its text. Throws std::invalid_argument "<origin>: <key>: <why>" for an unknown key, a
// malformed value or one outside the key's range.
void setMethodParam(MethodParams& p, const std::string& key, const std::string& value, const std::string& origin);
// The key's value as text (what setMethodParam reads back to the same value).
std::string methodParamText(const MethodParams& p, const std::string& key);
bool isMethodParamKey(const std::string& key);

// Reads every key of methodParamKeys() present in `file` (with the file's line numbers in errors). Does not check
// for unknown or missing keys: the caller does, after reading its other sections.
void readMethodParams(config::ConfigFile& file, MethodParams& p);

// The keys that describe a variant's setting ("apf": apf.kp, apf.range; "cbf", "cbf-slack": cbf.*; "rmp",
// "rmp-fixed-metric": rmp.* and wbc.attractor_metric; "none": none), and "name=value ..." of a setting (four
// significant digits: the CSV and JSON outputs keep every digit).
std::vector<std::string> variantKeys(const std::string& variant);
std::string settingText(const std::string& variant, const MethodParams& p);

// Cross-key checks beyond each key's range (e.g. the RMP's r must exceed 0). Throws std::invalid_argument.
void validateMethodParams(const MethodParams& p);

}  // namespace rmpwbc::sim::mc

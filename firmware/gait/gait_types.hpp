// Plain data exchanged with the gait scheduler: feet, phases, commands, parameters, the per-tick gait state and
// the contact schedule over a prediction horizon.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

namespace rmpwbc::gait {

inline constexpr int kNumFeet = 2;
// Feet are indexed like the legs of the robot description: left first.
enum class Foot : std::uint8_t { kLeft = 0, kRight = 1 };

constexpr int index(Foot foot) { return static_cast<int>(foot); }
constexpr Foot otherFoot(Foot foot) { return foot == Foot::kLeft ? Foot::kRight : Foot::kLeft; }

// The kind of the current phase. Every cycle is
//   dual support, unload(first), swing(first), load(first), dual support, unload(second), swing(second), load(second)
// where "first" is GaitParameters::first_swing_foot. During unload/load the named foot is still (or already) on the
// ground and its normal-force bounds ramp between zero and their full values. Stepping from standing begins with
// a weight shift (GaitParameters::weight_shift_duration, both feet down) in which the controller moves the CoM
// toward the first stance foot, so that the first swing does not start from rest between the feet.
enum class PhaseKind : std::uint8_t { kStand, kWeightShift, kDualSupport, kUnload, kSwing, kLoad };

constexpr const char* toString(PhaseKind kind) {
  switch (kind) {
    case PhaseKind::kStand: return "stand";
    case PhaseKind::kWeightShift: return "weight shift";
    case PhaseKind::kDualSupport: return "dual support";
    case PhaseKind::kUnload: return "unload";
    case PhaseKind::kSwing: return "swing";
    case PhaseKind::kLoad: return "load";
  }
  return "unknown";
}

// Shape of the normal-force bound ramp during the transition phases.
enum class RampShape : std::uint8_t {
  kCosine,  // s = (1 - cos(pi tau)) / 2: continuous value and zero slope at both ends (default)
  kLinear,  // s = tau: continuous value, slope jumps at the ends
};

struct GaitParameters {
  double period = 0.6;                 // s, one full cycle (two steps)
  double dual_support_duration = 0.024;  // s, each of the two dual-support phases
  double unload_duration = 0.024;      // s, each of the two unload transitions
  double load_duration = 0.024;        // s, each of the two load transitions
  // The swing duration is derived: period / 2 - dual_support - unload - load (0.228 s with the defaults).
  double max_normal_force = 150.0;     // N, upper bound of a fully loaded foot (about 2.8 m g for Pat)
  double min_normal_force = 2.0;       // N, lower bound of a fully loaded foot (keeps contact; WBIC uses 2 N)
  RampShape ramp_shape = RampShape::kCosine;
  Foot first_swing_foot = Foot::kRight;  // the paper's T2 is the right swing
  double footstep_plan_fraction = 0.5; // swing progress at which the footstep planner is due (mid-swing)
  double max_speed = 1.3;              // m/s, commanded walking speeds are clamped to this norm
  double min_swing_duration = 0.05;    // s, anything shorter is rejected as a configuration error
  // s, from a step command given while standing to the first cycle: both feet stay down while the controller
  // shifts the CoM toward the first stance foot (0: the first cycle starts at the command).
  double weight_shift_duration = 0.0;

  [[nodiscard]] double swingDuration() const {
    return 0.5 * period - dual_support_duration - unload_duration - load_duration;
  }
};

enum class ConfigError : std::uint8_t {
  kNone,
  kNonFinite,
  kNonPositiveTransition,
  kNegativeDualSupport,
  kSwingTooShort,
  kBadForceBounds,
  kBadPlanFraction,
  kBadMaxSpeed,
  kBadWeightShift,
  kBusy,  // parameters may only change while standing
};

constexpr const char* toString(ConfigError error) {
  switch (error) {
    case ConfigError::kNone: return "ok";
    case ConfigError::kNonFinite: return "a gait parameter is NaN or infinite";
    case ConfigError::kNonPositiveTransition:
      return "unload and load durations must be > 0 (a zero transition makes the force bound jump)";
    case ConfigError::kNegativeDualSupport: return "dual_support_duration must be >= 0";
    case ConfigError::kSwingTooShort:
      return "period/2 - dual_support - unload - load (the swing duration) is below min_swing_duration";
    case ConfigError::kBadForceBounds: return "need 0 <= min_normal_force <= max_normal_force and max > 0";
    case ConfigError::kBadPlanFraction: return "footstep_plan_fraction must lie in [0, 1)";
    case ConfigError::kBadMaxSpeed: return "max_speed must be >= 0";
    case ConfigError::kBadWeightShift: return "weight_shift_duration must lie in [0, 10] s";
    case ConfigError::kBusy: return "gait parameters can only be changed while standing";
  }
  return "unknown";
}

enum class CommandType : std::uint8_t {
  kNone,         // keep doing what was commanded last
  kStand,        // stand at the next dual-support phase (the swing in progress is finished first)
  kStepInPlace,  // step with zero commanded velocity
  kWalk,         // step with GaitCommand::velocity
  kStop,         // finish the current cycle, then stand
};

struct GaitCommand {
  CommandType type = CommandType::kNone;
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // m/s, world frame (x, y); used by kWalk only
  double yaw_rate = 0.0; // rad/s, kWalk only
};

// One foot's contact information at one instant.
struct FootContact {
  bool in_contact = true;
  double load_factor = 1.0;        // in [0, 1]: 1 fully loaded, ramps during unload/load, 0 in swing
  double max_normal_force = 0.0;   // N, load_factor * max_normal_force parameter (0 in swing)
  double min_normal_force = 0.0;   // N, load_factor * min_normal_force parameter (0 in swing)
  double swing_progress = 0.0;     // in [0, 1] during this foot's swing, 0 otherwise
};

// What the scheduler publishes each tick.
struct GaitState {
  double time = 0.0;                 // s, the tick's time given to update()
  bool stepping = false;             // false while standing
  PhaseKind phase = PhaseKind::kStand;
  Foot phase_foot = Foot::kRight;    // the foot that unloads/swings/loads (dual support, weight shift: the next to swing)
  int cycle_segment = -1;            // 0..7 within a cycle, -1 standing
  double phase_progress = 0.0;       // in [0, 1) within the current phase (0 standing)
  double phase_duration = 0.0;       // s
  std::array<FootContact, kNumFeet> feet{};
  double time_to_touchdown = 0.0;    // s until the current or next swing lands (0 standing)
  double swing_duration = 0.0;       // s
  double step_duration = 0.0;        // s, touchdown to touchdown = period / 2
  bool footstep_plan_due = false;    // true on exactly one tick per swing, when progress first reaches the fraction
  bool stop_pending = false;
  std::int64_t swing_count = 0;      // swings started since stepping began (identifies the current swing)
  Eigen::Vector2d commanded_velocity = Eigen::Vector2d::Zero();  // m/s, world (x, y); zero when not walking
};

// Per horizon step and per foot: the bounds the MPC must respect.
struct FootScheduleSample {
  bool in_contact = true;
  double max_normal_force = 0.0;  // N, 0 in swing
  double min_normal_force = 0.0;  // N, 0 in swing
  // Touchdowns of this foot between the schedule's start and this sample: 0 means the foot still stands where it
  // stands now, k > 0 means it stands on its k-th upcoming footstep (for a foot in swing: the one it will land on
  // minus one).
  int touchdowns_ahead = 0;
};

// The contact schedule over a horizon of num_steps steps of dt, sampled at t0 + k dt.
template <int kMaxSteps>
struct ContactSchedule {
  static_assert(kMaxSteps > 0, "horizon must have at least one step");
  static constexpr int kCapacity = kMaxSteps;
  double start_time = 0.0;  // s
  double dt = 0.0;          // s
  int num_steps = 0;
  std::array<std::array<FootScheduleSample, kNumFeet>, kMaxSteps> steps{};
};

struct GaitStatus {
  ConfigError last_config_error = ConfigError::kNone;
  std::int64_t rejected_time_updates = 0;  // updates whose time was NaN or went backwards (state held)
  std::int64_t rejected_commands = 0;      // commands with a non-finite velocity (treated as no command)
  std::int64_t clamped_speed_commands = 0; // walk commands whose speed exceeded max_speed
};

}  // namespace rmpwbc::gait

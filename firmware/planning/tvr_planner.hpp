// Time-to-velocity-reversal (TVR) footstep planner (Kim et al., IJRR 2016), with a nominal-orbit feed-forward so that
// walking at the commanded velocity and stepping with the nominal width are fixed points. Derivation and defaults:
// firmware/planning/README.md.
//
// Called once in the middle of each swing: it predicts the CoM state at the switching time (touchdown) on the LIP
// about the current stance foot, chooses the next footstep, clamps it to the active stepping region, and rolls the
// LIP forward to propose the following footsteps for the MPC horizon.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "firmware/gait/gait_types.hpp"
#include "firmware/planning/linear_inverted_pendulum.hpp"
#include "firmware/planning/stepping_region.hpp"

namespace rmpwbc::planning {

struct TvrParameters {
  double reversal_time = 0.21;                       // s, t': the CoM velocity reverses t' after the switch
  Eigen::Vector2d kappa = Eigen::Vector2d(-0.16, -0.16);  // (-), gain on (reference - CoM) at the switch; < 0 pulls
  double max_position_error = 0.25;                  // m, |reference - CoM| is saturated to this per axis
  double nominal_step_width = 0.18;                  // m, lateral foot separation of the nominal stepping orbit
  double gravity = 9.81;                             // m/s^2
  SteppingRegionParameters region{};
};

enum class TvrError : std::uint8_t {
  kNone,
  kNonFinite,
  kBadReversalTime,
  kBadKappa,     // kappa must be <= 0 (positive values push away from the reference)
  kBadSaturation,
  kBadGravity,
  kBadRegion,    // see validate(SteppingRegionParameters)
};

constexpr const char* toString(TvrError error) {
  switch (error) {
    case TvrError::kNone: return "ok";
    case TvrError::kNonFinite: return "a TVR parameter is NaN or infinite";
    case TvrError::kBadReversalTime: return "reversal_time must be > 0";
    case TvrError::kBadKappa: return "kappa must be <= 0 per axis (negative pulls toward the reference)";
    case TvrError::kBadSaturation: return "max_position_error and nominal_step_width must be >= 0";
    case TvrError::kBadGravity: return "gravity must be > 0";
    case TvrError::kBadRegion: return "invalid stepping region (see planning::validate)";
  }
  return "unknown";
}

struct TvrInput {
  Eigen::Vector2d com_position = Eigen::Vector2d::Zero();  // m, world (x, y), now
  Eigen::Vector2d com_velocity = Eigen::Vector2d::Zero();  // m/s, world, now
  double com_height = 0.45;                // m, pendulum height = commanded body height
  Eigen::Vector2d stance_foot = Eigen::Vector2d::Zero();  // m, world, pivot until the switch
  gait::Foot swing_foot = gait::Foot::kRight;
  double time_to_switch = 0.0;             // s, until the swing foot lands (>= 0)
  double step_duration = 0.3;              // s, touchdown to touchdown (half the gait period)
  Eigen::Vector2d reference_position = Eigen::Vector2d::Zero();  // m, world, desired CoM position now
  Eigen::Vector2d commanded_velocity = Eigen::Vector2d::Zero();  // m/s, world; the reference moves with it
  double heading = 0.0;                    // rad, yaw of the heading frame the region is defined in
};

inline constexpr int kMaxPlannedSteps = 3;

struct PlannedStep {
  gait::Foot foot = gait::Foot::kRight;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // m, world
  double touchdown_time = 0.0;                         // s from now
  bool clamped = false;
};

enum class TvrStatus : std::uint8_t { kOk, kInvalidInput, kNotConfigured };

struct TvrOutput {
  TvrStatus status = TvrStatus::kNotConfigured;
  LipState switch_state{};                // predicted CoM state at the switch (world)
  Eigen::Vector2d unclamped_footstep = Eigen::Vector2d::Zero();  // m, world, before the region clamp
  // steps[0] is the footstep of the current swing; the others alternate feet, each planned from the LIP rolled
  // forward about the previous one (for the MPC's future foot positions).
  std::array<PlannedStep, kMaxPlannedSteps> steps{};
  int num_steps = 0;
};

class TvrPlanner {
 public:
  TvrPlanner();  // default parameters
  [[nodiscard]] static TvrError validate(const TvrParameters& parameters);
  TvrError setParameters(const TvrParameters& parameters);  // keeps the old set on error
  [[nodiscard]] const TvrParameters& parameters() const { return parameters_; }
  void reset() {}

  // Plans `num_steps` (1..kMaxPlannedSteps) footsteps. On invalid input the output holds a safe fallback (the
  // swing foot at the nominal width beside the stance foot) and status kInvalidInput.
  TvrStatus plan(const TvrInput& input, TvrOutput& output, int num_steps = kMaxPlannedSteps) const;

  // The unclamped TVR footstep for a given switch state, in world coordinates (exposed for tests):
  //   p = s + n + (coth(w t') / w) (v - v*) + kappa .* sat(d - s)   (heading frame, per axis)
  [[nodiscard]] Eigen::Vector2d footstepAtSwitch(const LipState& switch_state, const Eigen::Vector2d& reference,
                                                 const Eigen::Vector2d& commanded_velocity, gait::Foot swing_foot,
                                                 double omega, double step_duration, double heading) const;

 private:
  TvrParameters parameters_{};
};

}  // namespace rmpwbc::planning

// Time-scripted gait state machine of a point-foot biped (paper section IV-B, after Kim et al. IJRR 2016).
//
// Every cycle: dual support, unload, swing, load of the first foot, then dual support, unload, swing, load of the
// other foot. The phases are a pure function of the time since the cycle started, so the scheduler can also say
// what the phases will be over an MPC horizon. Time comes in with each update (the tick's time); the scheduler has
// no clock. Allocation-free; copying the object copies the whole state.
#pragma once

#include <array>
#include <cstdint>
#include <limits>

#include "firmware/gait/force_ramp.hpp"
#include "firmware/gait/gait_types.hpp"

namespace rmpwbc::gait {

class GaitScheduler {
 public:
  static constexpr int kSegmentsPerCycle = 8;

  GaitScheduler();  // default parameters, standing

  // Checks a parameter set without applying it.
  [[nodiscard]] static ConfigError validate(const GaitParameters& parameters);
  // Applies the parameters if they are valid and the robot is standing; otherwise keeps the old ones and returns
  // why (also recorded in status().last_config_error).
  ConfigError setParameters(const GaitParameters& parameters);
  [[nodiscard]] const GaitParameters& parameters() const { return parameters_; }

  // Back to standing; forgets the time. Parameters are kept.
  void reset();

  // Advances to `time` (s, monotone non-decreasing) and applies `command`. Returns the state at `time`.
  // A NaN time or one that goes backwards is rejected: the previous state is returned (with footstep_plan_due
  // cleared) and status().rejected_time_updates counts it.
  const GaitState& update(double time, const GaitCommand& command);

  [[nodiscard]] const GaitState& state() const { return state_; }
  [[nodiscard]] const GaitStatus& status() const { return status_; }

  // The contact schedule from the last update's time over num_steps steps of dt (sampled at t + k dt, k = 0 is now).
  // Returns false (and leaves `out` with num_steps = 0) for dt <= 0, non-finite dt or num_steps outside
  // [1, kMaxSteps].
  template <int kMaxSteps>
  bool contactSchedule(double dt, int num_steps, ContactSchedule<kMaxSteps>& out) const;

  // The state the schedule predicts at an arbitrary time >= the last update's time, assuming no new command.
  // footstep_plan_due is always false here.
  [[nodiscard]] GaitState predict(double time) const;

 private:
  struct Sample {
    bool stepping = false;
    int segment = -1;
    double progress = 0.0;
    std::int64_t cycle = 0;
    double offset = 0.0;  // time since the start of the cycle
  };

  void computeSegments();
  [[nodiscard]] Sample sample(double time) const;
  [[nodiscard]] GaitState stateAt(double time) const;
  [[nodiscard]] std::int64_t touchdownsUpTo(Foot foot, double time) const;
  [[nodiscard]] double nextCycleBoundary(double time) const;
  [[nodiscard]] double nextDualSupportStart(double time) const;
  void applyCommand(double time, const GaitCommand& command);

  GaitParameters parameters_{};
  std::array<double, kSegmentsPerCycle + 1> segment_start_{};  // offsets within the cycle, last one = period
  std::array<PhaseKind, kSegmentsPerCycle> segment_kind_{};
  std::array<Foot, kSegmentsPerCycle> segment_foot_{};

  bool stepping_ = false;
  bool has_time_ = false;
  double last_time_ = 0.0;
  double cycle_start_ = 0.0;  // the first cycle's start: the step command's time plus the weight shift
  double shift_start_ = 0.0;  // the step command's time
  double stop_time_ = std::numeric_limits<double>::infinity();
  std::int64_t last_planned_swing_ = -1;
  Eigen::Vector2d velocity_ = Eigen::Vector2d::Zero();
  GaitState state_{};
  GaitStatus status_{};
};

template <int kMaxSteps>
bool GaitScheduler::contactSchedule(double dt, int num_steps, ContactSchedule<kMaxSteps>& out) const {
  out.num_steps = 0;
  if (!(dt > 0.0) || !(dt < std::numeric_limits<double>::infinity()) || num_steps < 1 || num_steps > kMaxSteps) {
    return false;
  }
  const double t0 = has_time_ ? last_time_ : 0.0;
  out.start_time = t0;
  out.dt = dt;
  std::array<std::int64_t, kNumFeet> touchdowns_now{};
  for (int f = 0; f < kNumFeet; ++f) {
    touchdowns_now[static_cast<std::size_t>(f)] = touchdownsUpTo(static_cast<Foot>(f), t0);
  }
  for (int k = 0; k < num_steps; ++k) {
    const double t = t0 + dt * k;
    const GaitState s = stateAt(t);
    for (int f = 0; f < kNumFeet; ++f) {
      const auto fi = static_cast<std::size_t>(f);
      FootScheduleSample& sample = out.steps[static_cast<std::size_t>(k)][fi];
      sample.in_contact = s.feet[fi].in_contact;
      sample.max_normal_force = s.feet[fi].max_normal_force;
      sample.min_normal_force = s.feet[fi].min_normal_force;
      sample.touchdowns_ahead = static_cast<int>(touchdownsUpTo(static_cast<Foot>(f), t) - touchdowns_now[fi]);
    }
  }
  out.num_steps = num_steps;
  return true;
}

}  // namespace rmpwbc::gait

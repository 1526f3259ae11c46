#include "firmware/gait/gait_scheduler.hpp"

#include <algorithm>
#include <cmath>

namespace rmpwbc::gait {
namespace {

bool finite(double x) { return std::isfinite(x); }

}  // namespace

GaitScheduler::GaitScheduler() {
  computeSegments();
  reset();
}

ConfigError GaitScheduler::validate(const GaitParameters& p) {
  for (double x : {p.period, p.dual_support_duration, p.unload_duration, p.load_duration, p.max_normal_force,
                   p.min_normal_force, p.footstep_plan_fraction, p.max_speed, p.min_swing_duration,
                   p.weight_shift_duration}) {
    if (!finite(x)) return ConfigError::kNonFinite;
  }
  if (p.unload_duration <= 0.0 || p.load_duration <= 0.0) return ConfigError::kNonPositiveTransition;
  if (p.dual_support_duration < 0.0) return ConfigError::kNegativeDualSupport;
  if (!(p.swingDuration() >= p.min_swing_duration) || p.min_swing_duration <= 0.0) return ConfigError::kSwingTooShort;
  if (!(p.max_normal_force > 0.0) || p.min_normal_force < 0.0 || p.min_normal_force > p.max_normal_force) {
    return ConfigError::kBadForceBounds;
  }
  if (p.footstep_plan_fraction < 0.0 || p.footstep_plan_fraction >= 1.0) return ConfigError::kBadPlanFraction;
  if (p.max_speed < 0.0) return ConfigError::kBadMaxSpeed;
  if (p.weight_shift_duration < 0.0 || p.weight_shift_duration > 10.0) return ConfigError::kBadWeightShift;
  return ConfigError::kNone;
}

ConfigError GaitScheduler::setParameters(const GaitParameters& parameters) {
  ConfigError error = validate(parameters);
  if (error == ConfigError::kNone && stepping_) error = ConfigError::kBusy;
  status_.last_config_error = error;
  if (error != ConfigError::kNone) return error;
  parameters_ = parameters;
  computeSegments();
  state_ = stateAt(has_time_ ? last_time_ : 0.0);
  return ConfigError::kNone;
}

void GaitScheduler::computeSegments() {
  const GaitParameters& p = parameters_;
  const Foot first = p.first_swing_foot;
  const Foot second = otherFoot(first);
  const std::array<double, kSegmentsPerCycle> durations = {
      p.dual_support_duration, p.unload_duration, p.swingDuration(), p.load_duration,
      p.dual_support_duration, p.unload_duration, p.swingDuration(), p.load_duration};
  segment_kind_ = {PhaseKind::kDualSupport, PhaseKind::kUnload, PhaseKind::kSwing, PhaseKind::kLoad,
                   PhaseKind::kDualSupport, PhaseKind::kUnload, PhaseKind::kSwing, PhaseKind::kLoad};
  // Dual support is labelled with the foot that swings next.
  segment_foot_ = {first, first, first, first, second, second, second, second};
  segment_start_[0] = 0.0;
  for (std::size_t i = 0; i < durations.size(); ++i) segment_start_[i + 1] = segment_start_[i] + durations[i];
  // Pin the end exactly to the period so rounding in the sum cannot open a gap.
  segment_start_[kSegmentsPerCycle] = p.period;
}

void GaitScheduler::reset() {
  stepping_ = false;
  has_time_ = false;
  last_time_ = 0.0;
  cycle_start_ = 0.0;
  shift_start_ = 0.0;
  stop_time_ = std::numeric_limits<double>::infinity();
  last_planned_swing_ = -1;
  velocity_.setZero();
  state_ = stateAt(0.0);
}

GaitScheduler::Sample GaitScheduler::sample(double time) const {
  Sample s;
  if (!stepping_ || time >= stop_time_ || time < cycle_start_) return s;
  const double period = parameters_.period;
  const double elapsed = time - cycle_start_;
  s.cycle = static_cast<std::int64_t>(std::floor(elapsed / period));
  s.offset = std::clamp(elapsed - static_cast<double>(s.cycle) * period, 0.0, period);
  if (s.offset >= period) {  // rounding put us on the boundary: it belongs to the next cycle
    s.offset = 0.0;
    ++s.cycle;
  }
  int segment = 0;
  for (int i = 0; i < kSegmentsPerCycle; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    if (s.offset >= segment_start_[iu] && s.offset < segment_start_[iu + 1]) {
      segment = i;
      break;
    }
  }
  const auto su = static_cast<std::size_t>(segment);
  const double duration = segment_start_[su + 1] - segment_start_[su];
  s.stepping = true;
  s.segment = segment;
  s.progress = duration > 0.0 ? std::clamp((s.offset - segment_start_[su]) / duration, 0.0, 1.0) : 0.0;
  return s;
}

std::int64_t GaitScheduler::touchdownsUpTo(Foot foot, double time) const {
  if (!stepping_) return 0;
  const double t = std::min(time, stop_time_);
  if (t < cycle_start_) return 0;
  const double period = parameters_.period;
  const double elapsed = t - cycle_start_;
  const auto cycles = static_cast<std::int64_t>(std::floor(elapsed / period));
  const double offset = elapsed - static_cast<double>(cycles) * period;
  // The first foot lands at the end of segment 2, the second at the end of segment 6.
  const double landing = foot == parameters_.first_swing_foot ? segment_start_[3] : segment_start_[7];
  return cycles + (offset >= landing ? 1 : 0);
}

double GaitScheduler::nextCycleBoundary(double time) const {
  if (time < cycle_start_) return time;  // in the weight shift: nothing to finish
  const double period = parameters_.period;
  const double cycles = std::floor((time - cycle_start_) / period);
  return cycle_start_ + (cycles + 1.0) * period;
}

double GaitScheduler::nextDualSupportStart(double time) const {
  if (time < cycle_start_) return time;  // in the weight shift: both feet are already down
  const Sample s = sample(time);
  if (s.stepping && segment_kind_[static_cast<std::size_t>(s.segment)] == PhaseKind::kDualSupport) return time;
  const double cycle_begin = cycle_start_ + static_cast<double>(s.cycle) * parameters_.period;
  const double second_dual = cycle_begin + segment_start_[4];
  return s.offset < segment_start_[4] ? second_dual : cycle_begin + parameters_.period;
}

void GaitScheduler::applyCommand(double time, const GaitCommand& command) {
  switch (command.type) {
    case CommandType::kNone: return;
    case CommandType::kStand:
      if (stepping_) stop_time_ = std::min(stop_time_, nextDualSupportStart(time));
      return;
    case CommandType::kStop:
      if (stepping_) stop_time_ = std::min(stop_time_, nextCycleBoundary(time));
      return;
    case CommandType::kStepInPlace:
    case CommandType::kWalk: {
      Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
      if (command.type == CommandType::kWalk) {
        if (!command.velocity.allFinite()) {
          ++status_.rejected_commands;
          return;
        }
        velocity = command.velocity;
        const double speed = velocity.norm();
        if (speed > parameters_.max_speed) {
          velocity *= parameters_.max_speed / speed;
          ++status_.clamped_speed_commands;
        }
      }
      velocity_ = velocity;
      stop_time_ = std::numeric_limits<double>::infinity();
      if (!stepping_) {
        stepping_ = true;
        shift_start_ = time;
        cycle_start_ = time + parameters_.weight_shift_duration;
        last_planned_swing_ = -1;
      }
      return;
    }
  }
}

GaitState GaitScheduler::stateAt(double time) const {
  GaitState out;
  out.time = time;
  out.swing_duration = parameters_.swingDuration();
  out.step_duration = 0.5 * parameters_.period;
  const Sample s = sample(time);
  for (auto& foot : out.feet) {
    foot.in_contact = true;
    foot.load_factor = 1.0;
    foot.max_normal_force = parameters_.max_normal_force;
    foot.min_normal_force = parameters_.min_normal_force;
    foot.swing_progress = 0.0;
  }
  if (!s.stepping) {
    out.phase_foot = parameters_.first_swing_foot;
    if (stepping_ && time >= shift_start_ && time < cycle_start_ && time < stop_time_) {
      out.stepping = true;
      out.phase = PhaseKind::kWeightShift;
      out.phase_duration = cycle_start_ - shift_start_;
      out.phase_progress = std::clamp((time - shift_start_) / out.phase_duration, 0.0, 1.0);
      out.commanded_velocity = velocity_;
      out.time_to_touchdown = cycle_start_ - time + segment_start_[3];
    }
    return out;
  }
  const auto su = static_cast<std::size_t>(s.segment);
  out.stepping = true;
  out.stop_pending = stop_time_ < std::numeric_limits<double>::infinity();
  out.phase = segment_kind_[su];
  out.phase_foot = segment_foot_[su];
  out.cycle_segment = s.segment;
  out.phase_progress = s.progress;
  out.phase_duration = segment_start_[su + 1] - segment_start_[su];
  out.commanded_velocity = velocity_;
  out.swing_count = 2 * s.cycle + (s.offset >= segment_start_[2] ? 1 : 0) + (s.offset >= segment_start_[6] ? 1 : 0);

  FootContact& active = out.feet[static_cast<std::size_t>(index(out.phase_foot))];
  double load = 1.0;
  switch (out.phase) {
    case PhaseKind::kUnload: load = 1.0 - risingRamp(s.progress, parameters_.ramp_shape); break;
    case PhaseKind::kSwing: load = 0.0; break;
    case PhaseKind::kLoad: load = risingRamp(s.progress, parameters_.ramp_shape); break;
    case PhaseKind::kStand:
    case PhaseKind::kWeightShift:
    case PhaseKind::kDualSupport: load = 1.0; break;
  }
  active.load_factor = load;
  active.max_normal_force = load * parameters_.max_normal_force;
  active.min_normal_force = load * parameters_.min_normal_force;
  if (out.phase == PhaseKind::kSwing) {
    active.in_contact = false;
    active.swing_progress = s.progress;
  }
  // Time until the current or the next swing lands.
  const double swing_end = s.segment <= 2 ? segment_start_[3] : (s.segment <= 6 ? segment_start_[7] : -1.0);
  const double to_touchdown =
      swing_end >= 0.0 ? swing_end - s.offset : parameters_.period - s.offset + segment_start_[3];
  out.time_to_touchdown = std::max(0.0, to_touchdown);
  return out;
}

GaitState GaitScheduler::predict(double time) const { return stateAt(time); }

const GaitState& GaitScheduler::update(double time, const GaitCommand& command) {
  if (!finite(time) || (has_time_ && time < last_time_)) {
    ++status_.rejected_time_updates;
    state_.footstep_plan_due = false;
    return state_;
  }
  has_time_ = true;
  last_time_ = time;
  applyCommand(time, command);
  if (stepping_ && time >= stop_time_) {
    stepping_ = false;
    stop_time_ = std::numeric_limits<double>::infinity();
    velocity_.setZero();
  }
  state_ = stateAt(time);
  if (state_.phase == PhaseKind::kSwing && state_.phase_progress >= parameters_.footstep_plan_fraction &&
      state_.swing_count - 1 > last_planned_swing_) {
    state_.footstep_plan_due = true;
    last_planned_swing_ = state_.swing_count - 1;
  }
  return state_;
}

}  // namespace rmpwbc::gait

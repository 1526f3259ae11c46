// The whole controller of a point-foot biped, as the paper's Fig. 3 wires it, as one function of plain frames:
//
//   sensors -> estimator -> gait state machine -> TVR footstep planner (mid-swing) -> minimum-jerk swing
//           -> convex MPC (every few ticks) -> whole-body controller (contact, body orientation, body position,
//              RMP swing leg with collision RMPs, WBIC, inverse dynamics, kinematics-level WBC)
//           -> joint commands -> safety supervisor -> command frame
//
// update(sensors, commands) is what the loop runner calls, on the robot and in the simulator alike. It allocates
// nothing, makes no system call and has no loop with a run-time bound; the whole controller is a value (copy it to
// branch an experiment from a saved state). Configuration happens at start-up (setConfig), never on the tick.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "firmware/control/locomotion_config.hpp"
#include "firmware/control/mpc_handoff.hpp"
#include "firmware/control/velocity_command.hpp"
#include "firmware/control/walk_command.hpp"
#include "firmware/estimation/euler_zyx.hpp"
#include "firmware/estimation/state_estimator.hpp"
#include "firmware/gait/gait_scheduler.hpp"
#include "firmware/io/command_frame.hpp"
#include "firmware/io/sensor_frame.hpp"
#include "firmware/mpc/convex_mpc.hpp"
#include "firmware/planning/quintic_polynomial.hpp"
#include "firmware/planning/swing_trajectory.hpp"
#include "firmware/planning/tvr_planner.hpp"
#include "firmware/safety/safety_supervisor.hpp"
#include "firmware/safety/sensor_monitor.hpp"
#include "firmware/wbc/whole_body_controller.hpp"

namespace rmpwbc::control {

enum class ControllerResult : std::uint8_t { kOk, kWbcFailed, kSafetyStop };

// Everything a log or a plot wants to know about one tick.
template <int kFeet>
struct LocomotionStatus {
  ControllerResult result = ControllerResult::kOk;
  double time = 0.0;                                  // s
  gait::PhaseKind phase = gait::PhaseKind::kStand;
  std::array<bool, kFeet> in_contact{};
  std::array<Eigen::Vector3d, kFeet> swing_target{};  // the current swing's landing point (world)
  std::array<Eigen::Vector3d, kFeet> swing_reference{};
  bool footstep_planned = false;                      // TVR ran this tick
  bool footstep_clamped = false;                      // ... and the stepping region moved its footstep
  bool footstep_replanned = false;                    // ... and it was a disturbance replan (not the swing's plan)
  int swing_plans = 0;                                // footstep plans in the current swing so far
  double plan_deviation = 0.0;  // m/s, |planner CoM velocity - the last plan's prediction| (swing, after a plan)
  Eigen::Vector2d unclamped_footstep = Eigen::Vector2d::Zero();
  mpc::MpcStatus mpc = mpc::MpcStatus::kDisabled;    // of the last result applied
  bool mpc_solved = false;                            // an MPC request was posted this tick (solved inline or not)
  bool mpc_applied = false;                           // an MPC result was applied this tick
  std::uint64_t mpc_sequence = 0;                     // the last request posted
  std::uint64_t mpc_late_results = 0;                 // results that were not there when due (external solves)
  std::array<Eigen::Vector3d, kFeet> mpc_force{};
  std::array<Eigen::Vector3d, kFeet> wbc_force{};
  double min_collision_distance = 0.0;                // m, over the capsule pairs given to the RMPs
  int active_collision_rmps = 0;
  int qp_iterations = 0;
  double floating_base_residual = 0.0;
  safety::SafetyState safety = safety::SafetyState::kRunning;
  safety::FaultReason fault = safety::FaultReason::kNone;
  std::int64_t swing_count = 0;
  // Walking: the shaped body-frame command the reference integrates, and the reference's heading.
  ShapedVelocityCommand walk{};
  VelocityCommandStatus walk_status{};
  double reference_yaw = 0.0;                         // rad
  Eigen::Vector2d reference_position = Eigen::Vector2d::Zero();  // m, world
};

template <class Robot, int kMaxCollisionPairs = 4, int kMpcHorizon = mpc::kDefaultHorizon>
class BipedLocomotionController {
 public:
  static_assert(Robot::kNumFeet == 2, "a biped");
  static constexpr int kJoints = Robot::kNumJoints;
  static constexpr int kFeet = 2;
  using Wbc = wbc::WholeBodyController<Robot, kMaxCollisionPairs>;
  using Mpc = mpc::ConvexMpc<kMpcHorizon>;
  using Sensors = io::SensorFrame<kJoints>;
  using Commands = io::CommandFrame<kJoints>;
  using Status = LocomotionStatus<kFeet>;
  using Estimate = estimation::StateEstimate<Robot>;
  using MpcRequest = control::MpcRequest<kMpcHorizon>;

  BipedLocomotionController() { applyConfig(LocomotionConfig{}); }

  // Start-up only. Returns a message naming the first invalid part, or nullptr when everything was applied.
  const char* setConfig(const LocomotionConfig& config) { return applyConfig(config); }
  [[nodiscard]] const LocomotionConfig& config() const { return config_; }

  // Operator commands (stand, step in place, walk, stop), taken on the next tick. kWalk's velocity is the body-frame
  // command (vx forward, vy left; yaw rate in GaitCommand::yaw_rate), held until the next command; the others
  // end walking.
  void command(const gait::GaitCommand& command) {
    pending_command_ = command;
    constexpr double kForever = std::numeric_limits<double>::infinity();
    if (command.type == gait::CommandType::kWalk) {
      walk_input_ = VelocityCommandInput{command.velocity.x(), command.velocity.y(), command.yaw_rate, kForever};
    } else if (command.type != gait::CommandType::kNone) {
      walk_input_ = VelocityCommandInput{0.0, 0.0, 0.0, kForever};
    }
  }
  // A streamed velocity command (gamepad, pat-ctl walk --for): valid until its time on the controller clock, then
  // the controller ramps to stepping in place. Does not start stepping by itself.
  void setVelocityCommand(const VelocityCommandInput& command) { walk_input_ = command; }
  // Comparison runs: use this state instead of the estimator's on the next tick (e.g. the simulator's truth).
  void overrideState(const typename Robot::ConfigVector& q, const typename Robot::TangentVector& v) {
    override_q_ = q;
    override_v_ = v;
    override_pending_ = true;
  }
  void resetSafety() { supervisor_.reset(); }
  // The whole-body controller's QP settings, between ticks (no allocation). A QP that fails is tolerated for
  // SafetyLimits::max_controller_fault_ticks ticks (the WBIC keeps the MPC forces), then the supervisor stops
  // with kControllerFault; the fault injection (pat-sim faults qp-failing) uses this to make every solve fail.
  void setWbcQpSettings(const qp::QpSettings& settings) { wbc_.setQpSettings(settings); }
  [[nodiscard]] const qp::QpSettings& wbcQpSettings() const { return wbc_.qpSettings(); }

  // Start-up only: who solves the MPC (mpc_handoff.hpp). With kExternal, after each update() a caller takes
  // newMpcRequest() (non-null on the tick a request was posted), solves it with solveMpcRequest() on an MPC
  // configured like this one (config().mpc, config().srb) and hands the result back with offerMpcResult()
  // before the tick it is due (mpcResultAwaited() tells a lockstep caller to wait for it).
  void setMpcExecution(MpcExecution execution) { mpc_execution_ = execution; }
  [[nodiscard]] MpcExecution mpcExecution() const { return mpc_execution_; }
  [[nodiscard]] const MpcRequest* newMpcRequest() const { return request_posted_ ? &mpc_request_ : nullptr; }
  // Takes a result that answers the outstanding request; returns false (and ignores it) otherwise.
  bool offerMpcResult(const MpcResult& result) {
    if (!mpc_outstanding_ || result.sequence != mpc_request_.sequence || held_valid_) return false;
    held_result_ = result;
    held_valid_ = true;
    return true;
  }
  // True when the next update() is due to apply a result that has not been handed back yet.
  [[nodiscard]] bool mpcResultAwaited() const {
    return started_ && mpc_outstanding_ && !held_valid_ && tick_ >= mpc_due_tick_;
  }

  // One control tick (defined below the class: see the comment there).
  ControllerResult update(const Sensors& sensors_in, Commands& commands);

  [[nodiscard]] const Status& status() const { return status_; }
  // The sensor frame as this tick's update() used it: the sensor monitor's fault bits added, untrusted values
  // replaced by the last good ones (a log shows what the controller judged, not only what the drivers read).
  [[nodiscard]] const Sensors& checkedSensors() const { return checked_sensors_; }
  [[nodiscard]] const Estimate& stateEstimate() const { return estimate_used_; }
  [[nodiscard]] const gait::GaitState& gaitState() const { return gait_.state(); }
  [[nodiscard]] const typename Wbc::Output& wbcOutput() const { return wbc_output_; }
  // The whole-body controller and the command it got this tick, for probes that re-evaluate its RMP tree.
  [[nodiscard]] const Wbc& wholeBodyController() const { return wbc_; }
  [[nodiscard]] const typename Wbc::Command& wholeBodyCommand() const { return wbc_command_; }
  [[nodiscard]] const typename Robot::Data& modelData() const { return data_; }
  [[nodiscard]] const planning::TvrOutput& lastFootstepPlan() const { return tvr_output_; }
  [[nodiscard]] const Eigen::Vector2d& referencePosition() const { return reference_xy_; }

 private:
  // A tick after a latched fault. Only the safe state runs (the supervisor's joint damping, then motors off):
  // estimation, gait, MPC and WBC stop, because their state no longer describes the robot (safety_supervisor.hpp)
  // and nothing they compute reaches the motors. On a fallen robot that is most of the tick's CPU. The status
  // keeps the values of the tick that tripped, except time, safety state and result.
  ControllerResult holdSafeState(const Sensors& sensors, Commands& commands) {
    Status& st = status_;
    st.safety = supervisor_.update(sensors, safety::SafetyInputs<kFeet>{}, commands);
    st.fault = supervisor_.status().reason;
    st.result = ControllerResult::kSafetyStop;
    ++tick_;
    return st.result;
  }

  const char* applyConfig(const LocomotionConfig& c);

  // First tick: the base height from the legs (both feet on flat ground), or motion capture when present.
  void start(const Sensors& sensors) {
    typename Robot::ConfigVector q = Robot::ConfigVector::Zero();
    q[6] = 1.0;
    q.template tail<kJoints>() = sensors.joint_position;
    typename Robot::Data d{};
    Robot::updateKinematics(d, q, Robot::TangentVector::Zero());
    Robot::computeFootKinematics(d);
    const Eigen::Matrix3d R = sensors.imu.orientation.normalized().toRotationMatrix();
    Eigen::Vector3d base(0.0, 0.0, 0.0);
    base.z() = -0.5 * ((R * d.foot_position[0]).z() + (R * d.foot_position[1]).z());
    if (sensors.mocap.valid) base = sensors.mocap.position;
    estimator_.reset(base);
    gait_.reset();
    for (auto& s : swing_) s.reset();
    mpc_.reset();
    mpc_forces_ = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    ticks_since_mpc_ = config_.mpc_period_ticks;  // solve on the first tick
    tick_ = 0;
    mpc_request_ = MpcRequest{};
    mpc_outstanding_ = false;
    held_valid_ = false;
    request_posted_ = false;
    status_.mpc_sequence = 0;
    status_.mpc_late_results = 0;
    reference_initialized_ = false;
    walk_.reset();
    walk_input_ = VelocityCommandInput{0.0, 0.0, 0.0, std::numeric_limits<double>::infinity()};
    reference_yaw_ = 0.0;
    ground_height_ = 0.0;
    was_in_contact_ = {true, true};
    swing_reference_active_ = {false, false};
    weight_shift_active_ = false;
    started_ = true;
  }

  const Estimate& estimate(const Sensors& sensors, const std::array<bool, kFeet>& contact) {
    const Estimate& e = estimator_.update(sensors, contact);
    estimate_used_ = e;
    if (override_pending_) {
      estimate_used_.q = override_q_;
      estimate_used_.v = override_v_;
      const Eigen::Quaterniond quat(override_q_[6], override_q_[3], override_q_[4], override_q_[5]);
      estimate_used_.base_rotation = quat.normalized().toRotationMatrix();
      estimate_used_.base_position = override_q_.template head<3>();
      estimate_used_.base_velocity = estimate_used_.base_rotation * override_v_.template head<3>();
      estimate_used_.angular_velocity = override_v_.template segment<3>(3);
      const Eigen::Vector3d euler = estimation::eulerZyx(estimate_used_.base_rotation);
      estimate_used_.yaw = euler.x();
      estimate_used_.pitch = euler.y();
      estimate_used_.roll = euler.z();
      if (!sensors.mocap.valid) estimate_used_.planner_com_velocity = estimate_used_.base_velocity;
      override_pending_ = false;
    }
    return estimate_used_;
  }

  // The walking reference: the shaped command (only while stepping, after the weight shift) turns the heading and
  // moves the position; both are held within the configured lead of the measured state, so a robot that cannot
  // keep up is not asked to catch up with a reference that ran away.
  void updateWalkReference(const gait::GaitState& gs, const Estimate& e) {
    const double dt = config_.estimator.dt;
    // Walking starts after the weight shift: until then the command waits (the shaper is not advanced, so its
    // output starts from rest when stepping does).
    const bool walking = gs.stepping && gs.phase != gait::PhaseKind::kWeightShift;
    const ShapedVelocityCommand& v = walking ? walk_.update(walk_input_, gs.time, dt) : walk_.output();
    status_.walk = v;
    status_.walk_status = walk_.status();
    reference_yaw_ += dt * v.yaw_rate;
    const double yaw_lead = std::remainder(reference_yaw_ - e.yaw, 2.0 * 3.14159265358979323846);
    const double max_yaw_lead = config_.walk_reference.max_yaw_lead;
    if (std::abs(yaw_lead) > max_yaw_lead) reference_yaw_ = e.yaw + std::copysign(max_yaw_lead, yaw_lead);
    const double cy = std::cos(reference_yaw_);
    const double sy = std::sin(reference_yaw_);
    walk_velocity_world_ = Eigen::Vector2d(cy * v.vx - sy * v.vy, sy * v.vx + cy * v.vy);
    reference_xy_ += dt * walk_velocity_world_;
    // While walking, the reference may lead the robot along the command's direction by at most max_reference_lead
    // (a robot that falls behind is not asked to catch up), but lag it by up to max_reference_lag (a robot that
    // runs ahead is slowed down by the planner's position feedback: a symmetric limit would drag the reference
    // along with it); across the direction, max_reference_lead. Stepping in place (and a push) keeps the fixed
    // reference the robot returns to.
    const double speed = walk_velocity_world_.norm();
    if (speed > 0.0 || v.yaw_rate != 0.0) {
      const Eigen::Vector2d along = speed > 0.0 ? Eigen::Vector2d(walk_velocity_world_ / speed) : Eigen::Vector2d(cy, sy);
      const Eigen::Vector2d across(-along.y(), along.x());
      const Eigen::Vector2d com = data_.com_position.template head<2>();
      const Eigen::Vector2d d = reference_xy_ - com;
      const double a = std::clamp(d.dot(along), -config_.walk_reference.max_lag, config_.walk_reference.max_lead);
      const double b = std::clamp(d.dot(across), -config_.walk_reference.max_lead, config_.walk_reference.max_lead);
      reference_xy_ = com + a * along + b * across;
    }
    status_.reference_yaw = reference_yaw_;
    status_.reference_position = reference_xy_;
  }

  // Lift-off starts a minimum-jerk swing toward a nominal footstep; mid-swing the TVR planner re-targets it.
  void updateSwings(const gait::GaitState& gs, double t, const Estimate& e) {
    if (!reference_initialized_) {
      reference_xy_ = data_.com_position.template head<2>();
      reference_yaw_ = e.yaw;
      // The MPC's CoM height: the body-height command plus the CoM's current offset from the base.
      com_height_command_ = config_.body_height + (data_.com_position.z() - e.base_position.z());
      ground_height_ = 0.5 * (data_.foot_position[0].z() + data_.foot_position[1].z());
      reference_initialized_ = true;
    }
    updateWalkReference(gs, e);
    for (int f = 0; f < kFeet; ++f) {
      const bool contact = gs.feet[f].in_contact;
      if (was_in_contact_[f] && !contact) {
        const int stance = 1 - f;
        const double side = f == 0 ? 1.0 : -1.0;
        // Targets are foot-centre points: the ground is where the stance foot's centre is (one foot radius up),
        // not z = 0, or every swing ends by driving the foot a radius into the ground before the contact switch.
        ground_height_ = data_.foot_position[stance].z();
        // Beside the stance foot at the nominal width and, walking, one step length (commanded velocity times the
        // step duration) further: where the walking orbit puts the next foot. The mid-swing plan refines it; a
        // target that ignored the step length would leave the second half of the swing to cover it.
        Eigen::Vector3d target = data_.foot_position[stance];
        const double heading = config_.tvr_heading_from_yaw ? e.yaw : 0.0;
        target.x() -= std::sin(heading) * side * config_.tvr.nominal_step_width;
        target.y() += std::cos(heading) * side * config_.tvr.nominal_step_width;
        target.template head<2>() += gs.step_duration * walk_velocity_world_;
        target.z() = ground_height_;
        const Eigen::Vector3d liftoff = data_.foot_position[f];
        swing_[f].start(liftoff, target, t, gs.swing_duration);
        status_.swing_target[f] = target;
      }
      was_in_contact_[f] = contact;
    }
    if (gs.phase != gait::PhaseKind::kSwing) {
      status_.swing_plans = 0;
      return;
    }
    status_.plan_deviation = status_.swing_plans > 0 ? planDeviation(gs, e) : 0.0;
    const bool replan = status_.swing_plans > 0 && config_.tvr_replan_velocity_error > 0.0 &&
                        gs.time_to_touchdown >= config_.tvr_replan_min_time &&
                        status_.plan_deviation > config_.tvr_replan_velocity_error;
    if (gs.footstep_plan_due || replan) {
      const int f = gait::index(gs.phase_foot);
      planning::TvrInput in;
      in.com_position = data_.com_position.template head<2>();
      // The paper feeds the planner the (low-passed) motion-capture base velocity; the model's CoM velocity is
      // consistent with the CoM position the planner also gets (the swing leg moves the CoM against the base).
      in.com_velocity = config_.tvr_model_com_velocity ? Eigen::Vector2d(data_.com_velocity.template head<2>())
                                                       : Eigen::Vector2d(e.planner_com_velocity.template head<2>());
      in.com_height = std::max(0.1, data_.com_position.z() - data_.foot_position[1 - f].z());
      in.stance_foot = data_.foot_position[1 - f].template head<2>();
      in.swing_foot = gs.phase_foot;
      in.time_to_switch = gs.time_to_touchdown;
      in.step_duration = gs.step_duration;
      in.reference_position = reference_xy_;
      in.commanded_velocity = walk_velocity_world_;
      // The stepping region (forward limits, crossing, keep-out) is a property of the legs, so it turns with the
      // body; a world-fixed region would let a yawed robot "cross" without knowing it.
      in.heading = config_.tvr_heading_from_yaw ? e.yaw : 0.0;
      tvr_.plan(in, tvr_output_);
      if (tvr_output_.status == planning::TvrStatus::kOk || tvr_output_.num_steps > 0) {
        const Eigen::Vector3d target(tvr_output_.steps[0].position.x(), tvr_output_.steps[0].position.y(),
                                     ground_height_);
        swing_[f].retarget(target, t);
        status_.swing_target[f] = swing_[f].target();
        status_.footstep_planned = true;
        status_.footstep_replanned = replan;
        status_.footstep_clamped = tvr_output_.steps[0].clamped;
        status_.unclamped_footstep = tvr_output_.unclamped_footstep;
        ++status_.swing_plans;
        // What the next ticks' velocity is compared with: this plan's pendulum, from the state it was planned on.
        plan_state_ = planning::LipState{in.com_position, in.com_velocity};
        plan_stance_ = in.stance_foot;
        plan_omega_ = planning::lipOmega(config_.tvr.gravity, in.com_height);
        plan_time_ = t;
      }
    }
  }

  // A swing tick after a plan: how far has the CoM left the plan's pendulum (a push)? The planner's velocity
  // against the velocity the plan's LIP, rolled about the same stance foot, predicts for now.
  [[nodiscard]] double planDeviation(const gait::GaitState& gs, const Estimate& e) const {
    const Eigen::Vector2d velocity = config_.tvr_model_com_velocity
                                         ? Eigen::Vector2d(data_.com_velocity.template head<2>())
                                         : Eigen::Vector2d(e.planner_com_velocity.template head<2>());
    const planning::LipState predicted =
        planning::propagateLip(plan_state_, plan_stance_, plan_omega_, gs.time - plan_time_);
    return (velocity - predicted.velocity).norm();
  }

  // Posts an MPC request once per mpc_period_ticks and applies each result mpc_latency_ticks later (solved inline,
  // or handed back by an external solver; a result that is late is applied when it arrives and counted).
  void updateMpc(const gait::GaitState& gs, const Estimate& e, Status& st) {
    if (!config_.mpc.enabled) {
      st.mpc = mpc::MpcStatus::kDisabled;
      mpc_forces_ = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
      st.mpc_force = mpc_forces_;
      return;
    }
    if (++ticks_since_mpc_ >= config_.mpc_period_ticks) {
      ticks_since_mpc_ = 0;
      if (gait_.contactSchedule(config_.mpc.dt, config_.mpc.horizon_steps, mpc_request_.schedule)) {
        postMpcRequest(gs, e);
        st.mpc_solved = true;
        st.mpc_sequence = mpc_request_.sequence;
      }
    }
    applyDueMpcResult(st);
    if (!st.mpc_applied) {
      // Between results, a foot that has left the ground gets no force.
      for (int f = 0; f < kFeet; ++f) {
        if (!gs.feet[f].in_contact) mpc_forces_[f].setZero();
      }
    }
    st.mpc_force = mpc_forces_;
  }

  void postMpcRequest(const gait::GaitState& gs, const Estimate& e) {
    MpcRequest& r = mpc_request_;
    ++r.sequence;
    mpc::SrbState& s = r.state;
    s.position = data_.com_position;
    s.rpy = Eigen::Vector3d(e.roll, e.pitch, e.yaw);
    s.angular_velocity = e.base_rotation * e.angular_velocity;
    s.linear_velocity = data_.com_velocity;
    mpc::MpcCommand& c = r.command;
    c = mpc::MpcCommand{};
    // x/y carry no weight in the MPC (foot placement steers the CoM), but the reference CoM is where the lever
    // arms are linearised: the current CoM is a far better point than a fixed one the body sways +-10 cm about.
    c.position = config_.mpc_reference_at_com ? Eigen::Vector2d(data_.com_position.template head<2>()) : reference_xy_;
    c.velocity = walk_velocity_world_;
    c.height = com_height_command_;
    c.yaw = reference_yaw_;
    c.yaw_rate = status_.walk.yaw_rate;
    mpc::MpcFootholds& footholds = r.footholds;
    footholds.num_planned = {0, 0};  // (planned entries past num_planned are never read)
    for (int f = 0; f < kFeet; ++f) {
      footholds.current[f] = gs.feet[f].in_contact ? data_.foot_position[f] : status_.swing_target[f];
      footholds.current[f].z() = ground_height_;
    }
    // Upcoming footholds from the last plan (alternating feet), so the MPC knows where it will push next.
    for (int i = 0; i < tvr_output_.num_steps; ++i) {
      const planning::PlannedStep& p = tvr_output_.steps[i];
      const int f = gait::index(p.foot);
      if (footholds.num_planned[f] < mpc::kMaxPlannedFootholds) {
        footholds.planned[f][footholds.num_planned[f]++] =
            Eigen::Vector3d(p.position.x(), p.position.y(), ground_height_);
      }
    }
    mpc_outstanding_ = true;
    held_valid_ = false;
    mpc_due_tick_ = tick_ + config_.mpc_latency_ticks;
    if (mpc_execution_ == MpcExecution::kInline) {
      solveMpcRequest(mpc_, r, mpc_output_, held_result_);
      held_valid_ = true;
    } else {
      request_posted_ = true;
    }
  }

  void applyDueMpcResult(Status& st) {
    if (!mpc_outstanding_ || tick_ < mpc_due_tick_) return;
    if (!held_valid_) {
      if (tick_ == mpc_due_tick_) ++st.mpc_late_results;
      return;
    }
    mpc_forces_ = held_result_.forces;
    st.mpc = held_result_.status;
    st.mpc_applied = true;
    mpc_outstanding_ = false;
    held_valid_ = false;
  }

  void buildWbcCommand(const gait::GaitState& gs, const Estimate& e, double t) {
    typename Wbc::Command& c = wbc_command_;
    c = wbc_.defaultCommand();
    double load_sum = 0.0;
    Eigen::Vector2d support = Eigen::Vector2d::Zero();
    for (int f = 0; f < kFeet; ++f) {
      const gait::FootContact& fc = gs.feet[f];
      c.in_contact[f] = fc.in_contact;
      c.reaction_force_mpc[f] = fc.in_contact ? mpc_forces_[f] : Eigen::Vector3d::Zero();
      // Standing uses the configured bounds; stepping uses the gait's ramped ones.
      c.normal_force_min[f] = gs.stepping ? fc.min_normal_force : config_.wbc.normal_force_min;
      c.normal_force_max[f] = gs.stepping ? fc.max_normal_force : config_.wbc.normal_force_max;
      if (fc.in_contact) {
        support += fc.load_factor * data_.foot_position[f].template head<2>();
        load_sum += fc.load_factor;
      } else {
        const planning::SwingSample sample = swing_[f].evaluate(t);
        c.swing_foot[f].position = sample.position;
        c.swing_foot[f].velocity = sample.velocity;
        c.swing_foot[f].acceleration = sample.acceleration;
        status_.swing_reference[f] = sample.position;
      }
    }
    if (load_sum > 0.0) support /= load_sum;
    // Body orientation: upright, at the reference heading, turning with the commanded yaw rate.
    c.body_orientation.rotation = Eigen::AngleAxisd(reference_yaw_, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    c.body_orientation.angular_velocity = Eigen::Vector3d(0.0, 0.0, status_.walk.yaw_rate);
    // Body position: the height is servoed; horizontally the base follows the pendulum about the support point
    // (feed-forward g/h (x - p)), because a point-foot stance cannot hold it elsewhere - foot placement steers it.
    const double h = std::max(0.1, data_.com_position.z());
    const Eigen::Vector2d lip_accel = (config_.srb.gravity / h) * (data_.com_position.template head<2>() - support);
    // Horizontal position gains are small (pat.cfg): the reference sits on the base so only the feed-forward and
    // a weak pull toward the CoM-over-support posture act.
    c.body_position.position = e.base_position;
    // The kinematics-level WBC turns this position error into q_des; pulling the CoM over the support there
    // fights the fall toward the next foothold that stepping needs, so it is optional (config).
    if (config_.body_xy_servo_to_support) {
      c.body_position.position.template head<2>() += support - data_.com_position.template head<2>();
    }
    c.body_position.position.z() = config_.body_height;
    c.body_position.velocity.setZero();
    c.body_position.velocity.template head<2>() = e.base_velocity.template head<2>();
    c.body_position.acceleration.template head<2>() = config_.body_lip_feedforward ? lip_accel : Eigen::Vector2d::Zero();
    if (gs.phase == gait::PhaseKind::kWeightShift) {
      c.body_position.acceleration.template head<2>() = weightShiftAcceleration(gs, t);
    }
    weight_shift_active_ = gs.phase == gait::PhaseKind::kWeightShift;
    // Collision RMPs between the capsules of the configured pairs.
    c.num_collision_pairs = config_.collision_avoidance ? config_.num_collision_pairs : 0;
    for (int i = 0; i < c.num_collision_pairs; ++i) {
      c.collision_pairs[i].capsule_a = config_.collision_pairs[i].first;
      c.collision_pairs[i].capsule_b = config_.collision_pairs[i].second;
    }
  }

  // The base's horizontal reference acceleration in the weight shift: the CoM's minimum-jerk path (planned on the
  // shift's first tick from the CoM's state to the target, ending at rest) plus a PD on the CoM's deviation.
  Eigen::Vector2d weightShiftAcceleration(const gait::GaitState& gs, double t) {
    const Eigen::Vector2d com = data_.com_position.template head<2>();
    const Eigen::Vector2d com_velocity = data_.com_velocity.template head<2>();
    if (!weight_shift_active_) {
      const int next_swing = gait::index(gs.phase_foot);
      const Eigen::Vector2d stance = data_.foot_position[1 - next_swing].template head<2>();
      const Eigen::Vector2d toward = data_.foot_position[next_swing].template head<2>() - stance;
      const double width = toward.norm();
      // Feet on top of each other have no "toward": then the target is the stance foot itself.
      const Eigen::Vector2d target =
          width > 1e-6 ? Eigen::Vector2d(stance + std::min(config_.weight_shift_com_offset, width) / width * toward)
                       : stance;
      // The path takes the first kWeightShiftPathFraction of the shift; the PD then holds the target, so that the
      // tracking lag has died out and the CoM is at rest when the first foot unloads (a CoM still moving toward
      // the stance foot at lift-off carries on past it: the robot then falls to the outside).
      const double remaining =
          std::max(config_.estimator.dt, kWeightShiftPathFraction * (1.0 - gs.phase_progress) * gs.phase_duration);
      for (int a = 0; a < 2; ++a) {
        weight_shift_path_[a] = planning::QuinticPolynomial({com[a], com_velocity[a], 0.0}, {target[a], 0.0, 0.0},
                                                            remaining);
      }
      weight_shift_start_ = t;
    }
    Eigen::Vector2d acceleration;
    for (int a = 0; a < 2; ++a) {
      const planning::ScalarMotion m = weight_shift_path_[a].evaluate(t - weight_shift_start_);
      acceleration[a] = m.acceleration + config_.weight_shift_kp * (m.position - com[a]) +
                        config_.weight_shift_kd * (m.velocity - com_velocity[a]);
    }
    return acceleration;
  }

  void writeJointCommands(const gait::GaitState& gs, const Estimate& e, Commands& commands) {
    const double h = config_.estimator.dt;
    const double max_step = config_.wbc.max_joint_position_step;
    for (int j = 0; j < kJoints; ++j) {
      const int leg = j / (kJoints / kFeet);
      const bool swing = !gs.feet[leg].in_contact;
      io::JointCommand& jc = commands.joints[j];
      const double q = e.q[7 + j];
      const double qd = e.v[6 + j];
      if (swing && config_.swing_joint_targets == SwingJointTargets::kAcceleration) {
        // The swing leg's joint reference integrates the WBC's resolved acceleration (hierarchy + RMPs) from the
        // state at lift-off; clipped to max_joint_position_step about the measured position so that a blocked
        // leg cannot wind the reference up.
        if (!swing_reference_active_[leg]) {
          joint_reference_q_[j] = q;
          joint_reference_qd_[j] = qd;
        }
        joint_reference_qd_[j] += h * wbc_output_.qdd[6 + j];
        joint_reference_q_[j] += h * joint_reference_qd_[j];
        joint_reference_q_[j] = std::clamp(joint_reference_q_[j], q - max_step, q + max_step);
        jc.q_des = joint_reference_q_[j];
        jc.qd_des = joint_reference_qd_[j];
      } else {
        jc.q_des = wbc_output_.q_des[j];
        jc.qd_des = wbc_output_.qd_des[j];
      }
      jc.kp = swing ? config_.swing_joint_kp : config_.stance_joint_kp;
      jc.kd = swing ? config_.swing_joint_kd : config_.stance_joint_kd;
      jc.tau_ff = wbc_output_.tau[j];
      jc.enable = true;
    }
    for (int f = 0; f < kFeet; ++f) {
      swing_reference_active_[f] =
          !gs.feet[f].in_contact && config_.swing_joint_targets == SwingJointTargets::kAcceleration;
    }
  }

  LocomotionConfig config_{};
  gait::GaitScheduler gait_{};
  planning::TvrPlanner tvr_{};
  std::array<planning::SwingTrajectory, kFeet> swing_{};
  Mpc mpc_{};
  Wbc wbc_{};
  estimation::StateEstimator<Robot> estimator_{};
  safety::SafetySupervisor<kJoints, kFeet> supervisor_{};
  safety::SensorMonitor<kJoints> sensor_monitor_{};
  Sensors checked_sensors_{};

  typename Robot::Data data_{};
  Estimate estimate_used_{};
  typename Wbc::Command wbc_command_{};
  typename Wbc::Output wbc_output_{};
  typename Mpc::Output mpc_output_{};
  // MPC hand-off (mpc_handoff.hpp): the request in flight, the result held until its tick.
  MpcExecution mpc_execution_ = MpcExecution::kInline;
  MpcRequest mpc_request_{};
  MpcResult held_result_{};
  bool mpc_outstanding_ = false;   // a request was posted and its result not yet applied
  bool held_valid_ = false;        // held_result_ answers it
  bool request_posted_ = false;    // this tick (external execution)
  std::int64_t mpc_due_tick_ = 0;
  std::int64_t tick_ = 0;          // controller ticks since start
  planning::TvrOutput tvr_output_{};
  // The last footstep plan's pendulum (disturbance replanning): state, pivot, omega and time it was planned at.
  planning::LipState plan_state_{};
  Eigen::Vector2d plan_stance_ = Eigen::Vector2d::Zero();
  double plan_omega_ = 1.0;
  double plan_time_ = 0.0;
  std::array<Eigen::Vector3d, kFeet> mpc_forces_{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  Status status_{};

  gait::GaitCommand pending_command_{};
  typename Robot::ConfigVector override_q_ = Robot::ConfigVector::Zero();
  typename Robot::TangentVector override_v_ = Robot::TangentVector::Zero();
  bool override_pending_ = false;
  bool started_ = false;
  bool reference_initialized_ = false;
  std::array<bool, kFeet> was_in_contact_{true, true};
  // Swing legs' joint references (SwingJointTargets::kAcceleration): integrated from lift-off.
  std::array<bool, kFeet> swing_reference_active_{false, false};
  std::array<double, kJoints> joint_reference_q_{};
  std::array<double, kJoints> joint_reference_qd_{};
  Eigen::Vector2d reference_xy_ = Eigen::Vector2d::Zero();
  double reference_yaw_ = 0.0;                                  // rad, the walking reference's heading
  VelocityCommandShaper walk_{};
  VelocityCommandInput walk_input_{0.0, 0.0, 0.0, std::numeric_limits<double>::infinity()};
  Eigen::Vector2d walk_velocity_world_ = Eigen::Vector2d::Zero();  // m/s, the shaped command in the world frame
  // The weight shift before the first step (its path is planned on its first tick).
  static constexpr double kWeightShiftPathFraction = 0.6;
  bool weight_shift_active_ = false;
  double weight_shift_start_ = 0.0;
  std::array<planning::QuinticPolynomial, 2> weight_shift_path_{};
  double com_height_command_ = 0.35;
  double ground_height_ = 0.0;  // m, foot-centre height of a foot on the ground (the stance foot's, at lift-off)
  int ticks_since_mpc_ = 0;
};


// update() and applyConfig() are defined outside the class so that they are not inline: a translation unit that
// sees an explicit instantiation declaration (pat_locomotion_controller.hpp) then instantiates neither them nor
// the estimator, MPC and whole-body controller they call, and the controller is compiled once per robot.
template <class Robot, int kMaxCollisionPairs, int kMpcHorizon>
ControllerResult BipedLocomotionController<Robot, kMaxCollisionPairs, kMpcHorizon>::update(const Sensors& sensors_in,
                                                                                         Commands& commands) {
  const double t = 1e-9 * static_cast<double>(sensors_in.timestamp_ns);
  Status& st = status_;
  st.time = t;
  st.footstep_planned = false;
  st.footstep_replanned = false;
  st.mpc_solved = false;
  st.mpc_applied = false;
  request_posted_ = false;
  commands.timestamp_ns = sensors_in.timestamp_ns;

  // Untrusted sensor values are flagged and replaced by the last good ones before anything reads them.
  checked_sensors_ = sensors_in;
  sensor_monitor_.check(checked_sensors_);
  const Sensors& sensors = checked_sensors_;
  if (supervisor_.status().state != safety::SafetyState::kRunning) return holdSafeState(sensors, commands);
  if (!started_) start(sensors);
  const gait::GaitState& gs = gait_.update(t, pending_command_);
  pending_command_ = gait::GaitCommand{};
  std::array<bool, kFeet> contact{};
  for (int f = 0; f < kFeet; ++f) contact[f] = gs.feet[f].in_contact;

  const Estimate& e = estimate(sensors, contact);
  Wbc::computeModel(data_, e.q, e.v);
  Robot::computeCenterOfMass(data_);

  updateSwings(gs, t, e);
  updateMpc(gs, e, st);
  buildWbcCommand(gs, e, t);
  wbc_.update(data_, wbc_command_, wbc_output_);
  const bool wbc_ok = wbc_output_.status.result == Wbc::Result::kOk;
  writeJointCommands(gs, e, commands);

  safety::SafetyInputs<kFeet> inputs;
  inputs.base_height = e.base_position.z();
  inputs.roll = e.roll;
  inputs.pitch = e.pitch;
  for (int f = 0; f < kFeet; ++f) {
    // Only a fully loaded foot must be on the ground; in transitions the foot may still be lifting or landing.
    inputs.foot_should_be_in_contact[f] = gs.feet[f].in_contact && gs.feet[f].load_factor >= 1.0;
    inputs.foot_height[f] = data_.foot_position[f].z();
  }
  inputs.controller_ok = wbc_ok;
  inputs.estimate_finite = e.base_position.allFinite() && e.base_velocity.allFinite() && e.q.allFinite() &&
                           e.v.allFinite();
  inputs.base_speed = e.base_velocity.norm();
  const safety::SafetyState safety = supervisor_.update(sensors, inputs, commands);

  for (int f = 0; f < kFeet; ++f) {
    st.in_contact[f] = contact[f];
    st.wbc_force[f] = wbc_output_.reaction_force[f];
  }
  st.phase = gs.phase;
  st.swing_count = gs.swing_count;
  st.min_collision_distance = wbc_output_.status.min_collision_distance;
  st.active_collision_rmps = wbc_output_.status.active_collision_pairs;
  st.qp_iterations = wbc_output_.status.qp_iterations;
  st.floating_base_residual = wbc_output_.status.floating_base_residual;
  st.safety = safety;
  st.fault = supervisor_.status().reason;
  st.result = safety != safety::SafetyState::kRunning ? ControllerResult::kSafetyStop
              : wbc_ok                                ? ControllerResult::kOk
                                                      : ControllerResult::kWbcFailed;
  ++tick_;
  return st.result;
}

template <class Robot, int kMaxCollisionPairs, int kMpcHorizon>
const char* BipedLocomotionController<Robot, kMaxCollisionPairs, kMpcHorizon>::applyConfig(const LocomotionConfig& c) {
  if (gait::GaitScheduler::validate(c.gait) != gait::ConfigError::kNone) {
    return gait::toString(gait::GaitScheduler::validate(c.gait));
  }
  if (const planning::TvrError e = planning::TvrPlanner::validate(c.tvr); e != planning::TvrError::kNone) {
    // Name the region's own problem: "invalid stepping region" alone does not say which limit is wrong.
    return e == planning::TvrError::kBadRegion ? planning::toString(planning::validate(c.tvr.region))
                                               : planning::toString(e);
  }
  if (!planning::SwingTrajectory::validate(c.swing)) return "invalid swing trajectory parameters";
  if (!(c.body_height > 0.1 && c.body_height < 1.0)) return "body_height must lie in (0.1, 1.0) m";
  if (!(c.weight_shift_com_offset >= 0.0 && c.weight_shift_kp >= 0.0 && c.weight_shift_kd >= 0.0)) {
    return "weight_shift_offset, weight_shift_kp and weight_shift_kd must be finite and >= 0";
  }
  if (!(c.tvr_replan_velocity_error >= 0.0 && c.tvr_replan_min_time >= 0.0) ||
      !std::isfinite(c.tvr_replan_velocity_error) || !std::isfinite(c.tvr_replan_min_time)) {
    return "tvr replan_velocity_error and replan_min_time must be finite and >= 0";
  }
  if (const char* e = c.walk.validate()) return e;
  if (const char* e = c.walk_reference.validate()) return e;
  if (c.mpc_period_ticks < 1) return "mpc_period_ticks must be >= 1";
  // One request in flight at a time: a result must be due before the next request is posted.
  if (c.mpc_latency_ticks < 0 || c.mpc_latency_ticks >= c.mpc_period_ticks) {
    return "mpc latency_ticks must lie in [0, period_ticks - 1]";
  }
  if (c.num_collision_pairs < 0 || c.num_collision_pairs > kMaxCollisionPairs) {
    return "too many collision pairs for this build";
  }
  // Validated without building a controller or an MPC on the stack (the MPC alone is about 1 MB).
  if (c.wbc.hierarchy_size < 0 || c.wbc.hierarchy_size > wbc::kMaxHierarchyLevels) {
    return "invalid whole-body controller configuration (hierarchy size)";
  }
  if (const mpc::MpcConfigError e = Mpc::validate(c.mpc, c.srb); e != mpc::MpcConfigError::kNone) {
    return mpc::toString(e);
  }
  config_ = c;
  gait_.reset();
  gait_.setParameters(c.gait);
  tvr_.setParameters(c.tvr);
  for (auto& s : swing_) s.setParameters(c.swing);
  wbc_.setConfig(c.wbc);
  mpc_.setParameters(c.mpc, c.srb);
  estimator_.setSettings(c.estimator);
  walk_.setLimits(c.walk);
  walk_.reset();
  walk_input_ = VelocityCommandInput{0.0, 0.0, 0.0, std::numeric_limits<double>::infinity()};
  supervisor_.setLimits(c.safety);
  std::array<double, kJoints> velocity_limits{};
  for (int j = 0; j < kJoints; ++j) {
    velocity_limits[j] = c.safety_velocity_margin * Robot::kDescription.bodies[j + 1].velocity_limit;
  }
  supervisor_.setJointVelocityLimits(velocity_limits);
  std::array<double, kJoints> lower{}, upper{}, effort{};
  for (int j = 0; j < kJoints; ++j) {
    lower[j] = Robot::kDescription.bodies[j + 1].position_lower;
    upper[j] = Robot::kDescription.bodies[j + 1].position_upper;
    effort[j] = Robot::kDescription.bodies[j + 1].effort_limit;
  }
  supervisor_.setJointPositionLimits(lower, upper);
  supervisor_.setJointEffortLimits(effort);
  sensor_monitor_.reset();
  started_ = false;
  return nullptr;
}

}  // namespace rmpwbc::control

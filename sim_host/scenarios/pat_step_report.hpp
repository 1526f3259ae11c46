// The steps of one run, one record per swing (lift-off to touchdown): what the footstep planner asked for, what the
// robot did, and the margins it had, so that a fall can be traced to the step that lost it. Built tick by tick
// from the controller's status and the simulator's truth (StepReportRecorder); pat-sim step|push write it as
// steps.csv and print it with --steps.
//
// Per step: the plans (the swing's plan and any disturbance replans), the last plan's CoM state and predicted
// switch state, the footstep before and after the stepping-region clamp and its offset from the stance foot in
// the heading frame, where the foot landed; at touchdown the true CoM state relative to the new stance foot (its
// capture point and lateral orbital energy: a negative energy means the CoM turns back before it passes over the
// foot, a positive one that it passes); and over the swing the closest capsule distance, the ticks with an active
// collision RMP, the friction use of the stance foot's MPC and WBC forces (largest tangential / (mu normal) per
// axis: 1 = on the pyramid's edge), the largest joint torque against its limit, the closest joint to its position
// limit, the swing foot's largest tracking error and the lowest base height.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "firmware/control/locomotion_config.hpp"
#include "sim_host/scenarios/pat_stepping_setup.hpp"

namespace rmpwbc::sim {

struct StepRecord {
  int foot = 0;                                  // swinging foot: 0 left, 1 right
  double liftoff_time = 0.0;                     // s
  double touchdown_time = -1.0;                  // s, -1 while the swing has not landed
  Eigen::Vector2d stance = Eigen::Vector2d::Zero();  // m, the stance foot at lift-off (world, true)
  double heading = 0.0;                          // rad, the heading frame of the last plan (estimated yaw)
  // Footstep plans.
  int plans = 0;                                 // the swing's plan plus disturbance replans
  double plan_time = -1.0;                       // s, of the last plan
  Eigen::Vector2d plan_com = Eigen::Vector2d::Zero();           // m, the planner's CoM at the last plan
  Eigen::Vector2d plan_com_velocity = Eigen::Vector2d::Zero();  // m/s
  Eigen::Vector2d predicted_switch_com = Eigen::Vector2d::Zero();
  Eigen::Vector2d predicted_switch_velocity = Eigen::Vector2d::Zero();
  Eigen::Vector2d unclamped_footstep = Eigen::Vector2d::Zero();  // m, world
  Eigen::Vector2d footstep = Eigen::Vector2d::Zero();           // m, world, after the region clamp
  bool clamped = false;
  Eigen::Vector2d footstep_offset = Eigen::Vector2d::Zero();    // heading frame, from the stance foot; y to own side
  // Touchdown.
  Eigen::Vector2d landed = Eigen::Vector2d::Zero();             // m, world, true foot centre
  double landing_error = 0.0;                                   // m, |landed - footstep|
  double own_side_offset = 0.0;  // m, landed foot's lateral offset to its own side of the stance foot (< 0: crossed)
  bool crossed = false;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();                // m, true CoM at touchdown
  Eigen::Vector2d com_velocity = Eigen::Vector2d::Zero();       // m/s
  Eigen::Vector2d capture_offset = Eigen::Vector2d::Zero();     // heading frame: CoM + v/omega - landed foot
  double lateral_energy = 0.0;  // (m/s)^2: v_y^2/2 - omega^2 y^2/2 about the landed foot, heading frame
  // Over the swing.
  double min_capsule_distance = 1e9;             // m, the shanks' (true kinematics)
  int collision_rmp_ticks = 0;
  double mpc_friction_use = 0.0;                 // stance foot, largest |f_t| / (mu f_n) per axis
  double wbc_friction_use = 0.0;
  double torque_use = 0.0;                       // largest |applied torque| / effort limit
  int torque_joint = -1;
  double joint_limit_margin = 1e9;               // rad, closest approach to a position limit
  int limit_joint = -1;
  double max_swing_error = 0.0;                  // m, |swing reference - foot|
  double min_base_height = 1e9;                  // m
  double max_plan_deviation = 0.0;  // m/s, planner CoM velocity vs the last plan's pendulum (what replans compare)
};

class StepReportRecorder {
 public:
  explicit StepReportRecorder(const control::LocomotionConfig& config) : config_(config) {}
  // Once per control tick, after the controller's update; `truth` has the true kinematics, centre of mass
  // included. Steps are recorded while the robot stands and the controller runs.
  void observe(const PatSimulation& sim, const PatController& controller, const Pat::Data& truth);
  [[nodiscard]] const std::vector<StepRecord>& steps() const { return steps_; }

 private:
  control::LocomotionConfig config_;
  std::vector<StepRecord> steps_;
  std::array<int, 2> open_{-1, -1};              // index of each foot's swing in progress
  std::array<bool, 2> was_contact_{true, true};
};

// steps.csv: one row per step, column names with units in the header.
void writeStepReportCsv(const std::vector<StepRecord>& steps, const std::string& path);
// The table pat-sim prints with --steps: steps that touched down at or after `from` (s), one line each.
void printStepReport(const std::vector<StepRecord>& steps, double from, std::FILE* out);

}  // namespace rmpwbc::sim

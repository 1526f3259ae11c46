// A Pat simulation run as an MCAP file for Foxglove (firmware/log/): the robot's transforms, joint states,
// sensors, estimate vs truth, controller status, feet, timing, and a 3D scene (capsules, footholds, the active
// stepping region, the push). Channels (schema in brackets; every channel but /robot_description has one
// message per control tick, /scene one per `scene_every_ticks` ticks):
//   /robot_description [rmpwbc.RobotDescription]  the URDF text, once at t = 0
//   /tf                [foxglove.FrameTransforms] world -> body (true base pose), parent link -> link (URDF tree),
//                                                 shank -> foot
//   /joint_states      [rmpwbc.JointStates]       measured q, qd, tau and the sent q_des, qd_des, kp, kd, tau_ff
//   /sensors           [rmpwbc.SensorFrame]       IMU and motion capture as the controller read them
//   /base_state        [rmpwbc.BaseState]         the estimator's base position/velocity vs the simulator's truth
//   /controller/status [rmpwbc.ControllerStatus]  phase, contacts, touchdowns, MPC/WBC forces, footstep targets,
//                                                 capsule distance, active collision RMPs, safety state
//   /feet              [rmpwbc.Feet]              true foot positions and ground reaction forces
//   /timing            [rmpwbc.Timing]            the controller tick's durations
//   /scene             [foxglove.SceneUpdate]     the base box, capsules (red while two overlap), footstep targets, the stepping
//                                                 region of the swing foot around the stance foot, the push arrow
// Times: simulated time in ns from the run's start (log and publish time alike).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "sim_host/scenarios/pat_run_frame.hpp"

namespace rmpwbc::log {
class McapWriter;
}

namespace rmpwbc::sim {

struct PatRunLogSettings {
  std::string urdf_path;  // published on /robot_description; empty: the source tree's codegen/robots/pat.urdf
  int scene_every_ticks = 5;                       // 100 Hz at Pat's 500 Hz control
};

class PatRunLog {
 public:
  // Opens `path` and writes the schemas, channels and the robot description. Throws std::runtime_error.
  PatRunLog(const std::string& path, const PatRunLogSettings& settings);
  ~PatRunLog();
  PatRunLog(const PatRunLog&) = delete;
  PatRunLog& operator=(const PatRunLog&) = delete;

  void record(const PatRunFrame& frame);
  // Writes the summary and closes; throws std::runtime_error on an I/O error.
  void close();
  [[nodiscard]] std::uint64_t messageCount() const;

 private:
  void writeScene(const PatRunFrame& f);

  std::unique_ptr<log::McapWriter> writer_;
  PatRunLogSettings settings_;
  std::string path_;
  std::uint16_t tf_ = 0, joints_ = 0, sensors_ = 0, base_ = 0, status_ = 0, feet_ = 0, timing_ = 0, scene_ = 0;
};

}  // namespace rmpwbc::sim

// The JSON messages of a Pat simulation run, one function per channel, from the tick's PatRunFrame: shared by the
// MCAP run log (pat_run_log.hpp) and pat-sim's live view (pat_run_live_source.hpp), so that a log and a live
// client see the same JSON. Channels, in the log's order (topic [schema]; firmware/log/log_schemas.hpp):
//   /robot_description [rmpwbc.RobotDescription]  the URDF text (the log: once at t = 0; live: to each subscriber
//                                                 when it subscribes)
//   /tf                [foxglove.FrameTransforms] world -> body (true base pose), parent link -> link (URDF tree),
//                                                 shank -> foot
//   /joint_states      [rmpwbc.JointStates]       measured q, qd, tau and the sent q_des, qd_des, kp, kd, tau_ff
//   /sensors           [rmpwbc.SensorFrame]       IMU and motion capture as the controller read them
//   /base_state        [rmpwbc.BaseState]         the estimator's base position/velocity vs the simulator's truth
//   /controller/status [rmpwbc.ControllerStatus]  phase, contacts, touchdowns, MPC/WBC forces, footstep targets,
//                                                 capsule distance, active collision RMPs, safety state
//   /feet              [rmpwbc.Feet]              true foot positions and ground reaction forces
//   /timing            [rmpwbc.Timing]            the controller tick's durations
//   /scene             [foxglove.SceneUpdate]     the base box, capsules (red while two overlap), footstep targets, the
//                                                 stepping region of the swing foot around the stance foot, the push
// Every function is stateless (the frame carries the touchdowns). Non-real-time code (allocates).
#pragma once

#include <array>
#include <cstddef>
#include <map>
#include <string>

#include "firmware/log/log_schemas.hpp"
#include "sim_host/scenarios/pat_run_frame.hpp"

namespace rmpwbc::sim {

enum class PatRunChannel : std::uint8_t {
  kRobotDescription, kTf, kJointStates, kSensors, kBaseState, kControllerStatus, kFeet, kTiming, kScene
};
inline constexpr std::size_t kPatRunChannels = 9;

struct PatRunChannelInfo {
  PatRunChannel channel;
  const char* topic;
  const log::schemas::NamedSchema& (*schema)();
};
const std::array<PatRunChannelInfo, kPatRunChannels>& patRunChannels();

// {"data": <the URDF text>}; throws std::runtime_error when the file cannot be read.
std::string robotDescriptionJson(const std::string& urdf_path);
// The message of `channel` (not kRobotDescription) for the frame.
std::string encodePatRunMessage(PatRunChannel channel, const PatRunFrame& frame);
// /scene's channel metadata in the log: the stepping region's parameters (the figures draw both regions from them).
std::map<std::string, std::string> sceneMetadata(const PatRunFrame& frame);

}  // namespace rmpwbc::sim

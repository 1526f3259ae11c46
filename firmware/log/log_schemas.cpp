#include "firmware/log/log_schemas.hpp"

namespace rmpwbc::log::schemas {
namespace {

// Building blocks (JSON text), so that each schema below reads like the message it describes.
#define RMPWBC_TIME R"({"type":"object","properties":{"sec":{"type":"integer"},"nsec":{"type":"integer"}},"required":["sec","nsec"]})"
#define RMPWBC_VEC3 R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}},"required":["x","y","z"]})"
#define RMPWBC_QUAT R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}},"required":["x","y","z","w"]})"
#define RMPWBC_POSE R"({"type":"object","properties":{"position":)" RMPWBC_VEC3 R"(,"orientation":)" RMPWBC_QUAT R"(},"required":["position","orientation"]})"
#define RMPWBC_COLOR R"({"type":"object","properties":{"r":{"type":"number"},"g":{"type":"number"},"b":{"type":"number"},"a":{"type":"number"}},"required":["r","g","b","a"]})"
#define RMPWBC_NUMBERS R"({"type":"array","items":{"type":"number"}})"
#define RMPWBC_STRINGS R"({"type":"array","items":{"type":"string"}})"
#define RMPWBC_BOOLS R"({"type":"array","items":{"type":"boolean"}})"

const NamedSchema kFrameTransforms{"foxglove.FrameTransforms", R"({"title":"foxglove.FrameTransforms","type":"object","properties":{"transforms":{"type":"array","items":{"type":"object","properties":{"timestamp":)" RMPWBC_TIME R"(,"parent_frame_id":{"type":"string"},"child_frame_id":{"type":"string"},"translation":)" RMPWBC_VEC3 R"(,"rotation":)" RMPWBC_QUAT R"(},"required":["timestamp","parent_frame_id","child_frame_id","translation","rotation"]}}},"required":["transforms"]})"};

const NamedSchema kSceneUpdate{"foxglove.SceneUpdate", R"({"title":"foxglove.SceneUpdate","type":"object","properties":{"deletions":{"type":"array","items":{"type":"object","properties":{"timestamp":)" RMPWBC_TIME R"(,"type":{"type":"integer"},"id":{"type":"string"}},"required":["timestamp","type","id"]}},"entities":{"type":"array","items":{"type":"object","properties":{"timestamp":)" RMPWBC_TIME R"(,"frame_id":{"type":"string"},"id":{"type":"string"},"lifetime":)" RMPWBC_TIME R"(,"frame_locked":{"type":"boolean"},"metadata":{"type":"array"},"arrows":{"type":"array","items":{"type":"object","properties":{"pose":)" RMPWBC_POSE R"(,"shaft_length":{"type":"number"},"shaft_diameter":{"type":"number"},"head_length":{"type":"number"},"head_diameter":{"type":"number"},"color":)" RMPWBC_COLOR R"(},"required":["pose","shaft_length","shaft_diameter","head_length","head_diameter","color"]}},"cubes":{"type":"array"},"spheres":{"type":"array","items":{"type":"object","properties":{"pose":)" RMPWBC_POSE R"(,"size":)" RMPWBC_VEC3 R"(,"color":)" RMPWBC_COLOR R"(},"required":["pose","size","color"]}},"cylinders":{"type":"array","items":{"type":"object","properties":{"pose":)" RMPWBC_POSE R"(,"size":)" RMPWBC_VEC3 R"(,"bottom_scale":{"type":"number"},"top_scale":{"type":"number"},"color":)" RMPWBC_COLOR R"(},"required":["pose","size","bottom_scale","top_scale","color"]}},"lines":{"type":"array","items":{"type":"object","properties":{"type":{"type":"integer"},"pose":)" RMPWBC_POSE R"(,"thickness":{"type":"number"},"scale_invariant":{"type":"boolean"},"points":{"type":"array","items":)" RMPWBC_VEC3 R"(},"color":)" RMPWBC_COLOR R"(,"colors":{"type":"array"},"indices":{"type":"array"}},"required":["type","pose","thickness","scale_invariant","points","color","colors","indices"]}},"triangles":{"type":"array"},"texts":{"type":"array"},"models":{"type":"array"}},"required":["timestamp","frame_id","id","lifetime","frame_locked","metadata","arrows","cubes","spheres","cylinders","lines","triangles","texts","models"]}}},"required":["deletions","entities"]})"};

const NamedSchema kJointStates{"rmpwbc.JointStates", R"({"title":"rmpwbc.JointStates: measured joint state and the command sent [rad, rad/s, N m; kp in N m/rad, kd in N m s/rad]","type":"object","properties":{"timestamp":)" RMPWBC_TIME R"(,"name":)" RMPWBC_STRINGS R"(,"position":)" RMPWBC_NUMBERS R"(,"velocity":)" RMPWBC_NUMBERS R"(,"effort":)" RMPWBC_NUMBERS R"(,"position_desired":)" RMPWBC_NUMBERS R"(,"velocity_desired":)" RMPWBC_NUMBERS R"(,"kp":)" RMPWBC_NUMBERS R"(,"kd":)" RMPWBC_NUMBERS R"(,"effort_feedforward":)" RMPWBC_NUMBERS R"(},"required":["timestamp","name","position","velocity","effort","position_desired","velocity_desired","kp","kd","effort_feedforward"]})"};

const NamedSchema kBaseState{"rmpwbc.BaseState", R"({"title":"rmpwbc.BaseState: the estimator's base position and velocity [world, m and m/s] beside the truth [simulator] or motion capture [robot]","type":"object","properties":{"timestamp":)" RMPWBC_TIME R"(,"estimate_position":)" RMPWBC_VEC3 R"(,"estimate_velocity":)" RMPWBC_VEC3 R"(,"reference_source":{"type":"string"},"reference_position":)" RMPWBC_VEC3 R"(,"reference_velocity":)" RMPWBC_VEC3 R"(,"position_error":{"type":"number"}},"required":["timestamp","estimate_position","estimate_velocity","reference_source","reference_position","reference_velocity","position_error"]})"};

const NamedSchema kControllerStatus{"rmpwbc.ControllerStatus", R"({"title":"rmpwbc.ControllerStatus: one control tick of the locomotion controller [forces in N, world frame; distances in m]","type":"object","properties":{"timestamp":)" RMPWBC_TIME R"(,"phase":{"type":"string"},"in_contact":)" RMPWBC_BOOLS R"(,"touchdown":)" RMPWBC_BOOLS R"(,"mpc_status":{"type":"string"},"mpc_force":{"type":"array","items":)" RMPWBC_VEC3 R"(},"wbc_force":{"type":"array","items":)" RMPWBC_VEC3 R"(},"footstep_target":{"type":"array","items":)" RMPWBC_VEC3 R"(},"footstep_planned":{"type":"boolean"},"footstep_clamped":{"type":"boolean"},"min_capsule_distance":{"type":["number","null"],"description":"null: no capsule pair evaluated [collision RMPs off]"},"active_collision_rmps":{"type":"integer"},"qp_iterations":{"type":"integer"},"safety_state":{"type":"string"},"safety_reason":{"type":"string"},"mpc_sequence":{"type":"integer"},"mpc_late_results":{"type":"integer"}},"required":["timestamp","phase","in_contact","touchdown","mpc_status","mpc_force","wbc_force","footstep_target","footstep_planned","footstep_clamped","min_capsule_distance","active_collision_rmps","qp_iterations","safety_state","safety_reason","mpc_sequence","mpc_late_results"]})"};

const NamedSchema kSensorFrame{"rmpwbc.SensorFrame", R"({"title":"rmpwbc.SensorFrame: what the controller read [IMU in the body frame: rad/s, m/s^2; motion capture in the world: m, m/s]","type":"object","properties":{"timestamp":)" RMPWBC_TIME R"(,"imu_orientation":)" RMPWBC_QUAT R"(,"imu_angular_velocity":)" RMPWBC_VEC3 R"(,"imu_acceleration":)" RMPWBC_VEC3 R"(,"imu_fresh":{"type":"boolean"},"mocap_position":)" RMPWBC_VEC3 R"(,"mocap_velocity":)" RMPWBC_VEC3 R"(,"mocap_fresh":{"type":"boolean"}},"required":["timestamp","imu_orientation","imu_angular_velocity","imu_acceleration","imu_fresh","mocap_position","mocap_velocity","mocap_fresh"]})"};

const NamedSchema kTiming{"rmpwbc.Timing", R"({"title":"rmpwbc.Timing: one tick's durations in microseconds [simulator: wall time of the controller update]","type":"object","properties":{"timestamp":)" RMPWBC_TIME R"(,"tick":{"type":"integer"},"wake_latency_us":{"type":"number"},"read_us":{"type":"number"},"control_us":{"type":"number"},"write_us":{"type":"number"},"total_us":{"type":"number"},"overrun":{"type":"boolean"}},"required":["timestamp","tick","wake_latency_us","read_us","control_us","write_us","total_us","overrun"]})"};

const NamedSchema kFeet{"rmpwbc.Feet", R"({"title":"rmpwbc.Feet: the true foot centres [world, m], their ground reaction forces [N], whether two capsules overlap, the push on the base [N]","type":"object","properties":{"timestamp":)" RMPWBC_TIME R"(,"position":{"type":"array","items":)" RMPWBC_VEC3 R"(},"force":{"type":"array","items":)" RMPWBC_VEC3 R"(},"in_collision":{"type":"boolean"},"push_force":)" RMPWBC_VEC3 R"(},"required":["timestamp","position","force","in_collision","push_force"]})"};

const NamedSchema kLifecycle{"rmpwbc.Lifecycle", R"({"title":"rmpwbc.Lifecycle: pat-firmware's lifecycle state and its bus and sensor counters [cumulative]","type":"object","properties":{"timestamp":)" RMPWBC_TIME R"(,"state":{"type":"string"},"reason":{"type":"string"},"fault_latched":{"type":"boolean"},"fault_flags":{"type":"integer"},"frames_sent":{"type":"integer"},"replies_received":{"type":"integer"},"stale_joint_reads":{"type":"integer"},"transport_errors":{"type":"integer"},"imu_packets":{"type":"integer"},"mocap_accepted":{"type":"integer"}},"required":["timestamp","state","reason","fault_latched","fault_flags","frames_sent","replies_received","stale_joint_reads","transport_errors","imu_packets","mocap_accepted"]})"};

const NamedSchema kRobotDescription{"rmpwbc.RobotDescription", R"({"title":"rmpwbc.RobotDescription: the URDF text [as std_msgs/String carries robot_description]","type":"object","properties":{"data":{"type":"string"}},"required":["data"]})"};

}  // namespace

const NamedSchema& frameTransforms() { return kFrameTransforms; }
const NamedSchema& sceneUpdate() { return kSceneUpdate; }
const NamedSchema& jointStates() { return kJointStates; }
const NamedSchema& baseState() { return kBaseState; }
const NamedSchema& controllerStatus() { return kControllerStatus; }
const NamedSchema& sensorFrame() { return kSensorFrame; }
const NamedSchema& timing() { return kTiming; }
const NamedSchema& feet() { return kFeet; }
const NamedSchema& lifecycle() { return kLifecycle; }
const NamedSchema& robotDescription() { return kRobotDescription; }

}  // namespace rmpwbc::log::schemas

#include "firmware/app/firmware_messages.hpp"

#include <Eigen/Geometry>
#include <vector>

#include "firmware/gait/gait_types.hpp"
#include "firmware/log/log_messages.hpp"
#include "firmware/mpc/convex_mpc.hpp"
#include "firmware/safety/safety_supervisor.hpp"
#include "rmpwbc/robots/pat_model.hpp"

namespace rmpwbc::app {
namespace {

using log::Json;
using Pat = robots::Pat;

Json vec3s(const std::array<std::array<double, 3>, 2>& v) { return Json::array({log::vec3Json(v[0]), log::vec3Json(v[1])}); }

double us(std::int64_t ns) { return 1e-3 * static_cast<double>(ns); }

// The robot as the controller believes it is: estimated base pose (before STEP: the IMU's attitude at the
// origin), measured joints, through the model's kinematics.
Json transforms(const TickLogRecord& r) {
  const auto& desc = Pat::kDescription;
  Pat::ConfigVector q = Pat::ConfigVector::Zero();
  Eigen::Matrix3d R;
  for (int i = 0; i < 9; ++i) R(i / 3, i % 3) = r.estimated_base_rotation[static_cast<std::size_t>(i)];
  Eigen::Quaterniond base = R.isZero() ? Eigen::Quaterniond(r.imu_quaternion[0], r.imu_quaternion[1],
                                                            r.imu_quaternion[2], r.imu_quaternion[3])
                                       : Eigen::Quaterniond(R);
  if (base.norm() < 1e-9) base = Eigen::Quaterniond::Identity();
  base.normalize();
  for (int i = 0; i < 3; ++i) q[i] = r.estimated_base_position[static_cast<std::size_t>(i)];
  q[3] = base.x();
  q[4] = base.y();
  q[5] = base.z();
  q[6] = base.w();
  for (int j = 0; j < kLogJoints; ++j) q[7 + j] = r.q[static_cast<std::size_t>(j)];
  Pat::Data d{};
  Pat::updateKinematics(d, q, Pat::TangentVector::Zero());
  std::array<const char*, Pat::kNumBodies> names{};
  std::array<int, Pat::kNumBodies> parents{};
  std::array<std::array<double, 3>, Pat::kNumBodies> positions{};
  std::array<std::array<double, 4>, Pat::kNumBodies> rotations{};
  for (std::size_t b = 0; b < names.size(); ++b) {
    names[b] = desc.bodies[b].name;
    parents[b] = desc.bodies[b].parent;
    const Eigen::Quaterniond qb(d.body_rotation[b]);
    positions[b] = {d.body_position[b].x(), d.body_position[b].y(), d.body_position[b].z()};
    rotations[b] = {qb.x(), qb.y(), qb.z(), qb.w()};
  }
  return log::linkTransformsJson(r.time_ns, {names, parents, positions, rotations});
}

Json jointStates(const TickLogRecord& r) {
  const auto& desc = Pat::kDescription;
  std::vector<std::string> joint_names;
  for (int j = 0; j < kLogJoints; ++j) joint_names.emplace_back(desc.bodies[static_cast<std::size_t>(j + 1)].joint_name);
  return log::jointStatesJson(r.time_ns, {joint_names, r.q, r.qd, r.tau, r.q_des, r.qd_des, r.kp, r.kd, r.tau_ff});
}

Json sensors(const TickLogRecord& r) {
  const auto& iq = r.imu_quaternion;  // w, x, y, z
  return Json{{"timestamp", log::timeJson(r.time_ns)},
              {"imu_orientation", log::quatJson(iq[1], iq[2], iq[3], iq[0])},
              {"imu_angular_velocity", log::vec3Json(r.imu_gyro)},
              {"imu_acceleration", log::vec3Json(r.imu_accel)},
              {"imu_fresh", r.imu_fresh},
              {"mocap_position", log::vec3Json(r.mocap_position)},
              {"mocap_velocity", log::vec3Json(r.mocap_velocity)},
              {"mocap_fresh", r.mocap_fresh}};
}

Json baseState(const TickLogRecord& r) {
  const Eigen::Vector3d error =
      Eigen::Vector3d(r.estimated_base_position.data()) - Eigen::Vector3d(r.mocap_position.data());
  return Json{{"timestamp", log::timeJson(r.time_ns)},
              {"estimate_position", log::vec3Json(r.estimated_base_position)},
              {"estimate_velocity", log::vec3Json(r.estimated_base_velocity)},
              {"reference_source", "motion capture"},
              {"reference_position", log::vec3Json(r.mocap_position)},
              {"reference_velocity", log::vec3Json(r.mocap_velocity)},
              {"position_error", error.norm()}};
}

Json controllerStatus(const TickLogRecord& r, const std::array<bool, 2>& touchdown) {
  return Json{{"timestamp", log::timeJson(r.time_ns)},
              {"phase", gait::toString(static_cast<gait::PhaseKind>(r.gait_phase))},
              {"in_contact", r.in_contact},
              {"touchdown", touchdown},
              {"mpc_status", mpc::toString(static_cast<mpc::MpcStatus>(r.mpc_status))},
              {"mpc_force", vec3s(r.mpc_force)},
              {"wbc_force", vec3s(r.wbc_force)},
              {"footstep_target", vec3s(r.footstep_target)},
              {"footstep_planned", r.footstep_planned},
              {"footstep_clamped", r.footstep_clamped},
              {"min_capsule_distance", r.min_collision_distance},
              {"active_collision_rmps", r.active_collision_rmps},
              {"qp_iterations", r.qp_iterations},
              {"safety_state", safety::toString(static_cast<safety::SafetyState>(r.safety_state))},
              {"safety_reason", safety::toString(static_cast<safety::FaultReason>(r.safety_reason))},
              {"mpc_sequence", r.mpc_sequence},
              {"mpc_late_results", r.mpc_late_results}};
}

Json timing(const TickLogRecord& r) {
  return Json{{"timestamp", log::timeJson(r.time_ns)},
              {"tick", r.tick},
              {"wake_latency_us", us(r.wake_latency_ns)},
              {"read_us", us(r.read_ns)},
              {"control_us", us(r.control_ns)},
              {"write_us", us(r.write_ns)},
              {"total_us", us(r.total_ns)},
              {"overrun", r.overrun}};
}

Json lifecycle(const TickLogRecord& r) {
  return Json{{"timestamp", log::timeJson(r.time_ns)},
              {"state", toString(r.state)},
              {"reason", std::string(r.reason.data())},
              {"fault_latched", r.fault_latched},
              {"fault_flags", r.fault_flags},
              {"frames_sent", r.frames_sent},
              {"replies_received", r.replies_received},
              {"stale_joint_reads", r.stale_joint_reads},
              {"transport_errors", r.transport_errors},
              {"imu_packets", r.imu_packets},
              {"mocap_accepted", r.mocap_accepted},
              {"safe_off", hal::motor::toString(r.safe_off_phase)},
              {"safe_off_attempts", r.safe_off_attempts},
              {"safe_off_confirmed", r.safe_off_confirmed}};
}

}  // namespace

const std::array<FirmwareChannelInfo, kFirmwareChannels>& firmwareChannels() {
  namespace s = log::schemas;
  static const std::array<FirmwareChannelInfo, kFirmwareChannels> kChannels{{
      {FirmwareChannel::kTf, "/tf", &s::frameTransforms, "tf"},
      {FirmwareChannel::kJointStates, "/joint_states", &s::jointStates, "joint_states"},
      {FirmwareChannel::kSensors, "/sensors", &s::sensorFrame, "sensors"},
      {FirmwareChannel::kBaseState, "/base_state", &s::baseState, "base_state"},
      {FirmwareChannel::kControllerStatus, "/controller/status", &s::controllerStatus, "controller_status"},
      {FirmwareChannel::kTiming, "/timing", &s::timing, "timing"},
      {FirmwareChannel::kLifecycle, "/lifecycle", &s::lifecycle, "lifecycle"},
  }};
  return kChannels;
}

std::string FirmwareMessageEncoder::encode(FirmwareChannel channel, const TickLogRecord& r) {
  switch (channel) {
    case FirmwareChannel::kTf: return transforms(r).dump();
    case FirmwareChannel::kJointStates: return jointStates(r).dump();
    case FirmwareChannel::kSensors: return sensors(r).dump();
    case FirmwareChannel::kBaseState: return baseState(r).dump();
    case FirmwareChannel::kControllerStatus: {
      std::array<bool, 2> touchdown{};
      for (std::size_t f = 0; f < 2; ++f) {
        touchdown[f] = !was_in_contact_[f] && r.in_contact[f];
        was_in_contact_[f] = r.in_contact[f];
      }
      return controllerStatus(r, touchdown).dump();
    }
    case FirmwareChannel::kTiming: return timing(r).dump();
    case FirmwareChannel::kLifecycle: return lifecycle(r).dump();
  }
  return "{}";
}

}  // namespace rmpwbc::app

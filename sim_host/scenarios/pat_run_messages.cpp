#include "sim_host/scenarios/pat_run_messages.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "firmware/log/log_messages.hpp"
#include "rmpwbc/robots/pat_model.hpp"

namespace rmpwbc::sim {
namespace {

using log::Json;
using log::Rgba;
using Pat = robots::Pat;

constexpr Rgba kBaseColor{1.00, 0.53, 0.00, 1.0};
constexpr Rgba kCapsuleColor{0.20, 0.45, 0.85, 0.9};
constexpr Rgba kCollisionColor{0.90, 0.10, 0.10, 0.95};
constexpr Rgba kTargetColor{1.00, 0.60, 0.00, 1.0};
constexpr Rgba kRegionColor{0.10, 0.70, 0.30, 1.0};
constexpr Rgba kKeepOutColor{0.85, 0.20, 0.20, 1.0};
constexpr Rgba kPushColor{0.80, 0.00, 0.80, 1.0};

Json vec3Array(const std::array<Vec3, 2>& v) { return Json::array({log::vec3Json(v[0]), log::vec3Json(v[1])}); }

Eigen::Quaterniond quat(const Quat& q) { return Eigen::Quaterniond(q[3], q[0], q[1], q[2]); }

// The rectangle [x0, x1] x [y0, y1] of the heading frame around `origin`, in the world at height z.
std::vector<Vec3> rectangle(const Vec3& origin, double heading, double x0, double x1, double y0, double y1) {
  const double c = std::cos(heading), s = std::sin(heading);
  std::vector<Vec3> p;
  for (const auto& [x, y] : {std::pair{x0, y0}, std::pair{x1, y0}, std::pair{x1, y1}, std::pair{x0, y1}}) {
    p.push_back({origin[0] + c * x - s * y, origin[1] + s * x + c * y, origin[2]});
  }
  return p;
}

Json transforms(const PatRunFrame& f) {
  const std::int64_t t = f.time_ns;
  const auto& desc = Pat::kDescription;
  std::array<const char*, kRunBodies> names{};
  std::array<int, kRunBodies> parents{};
  for (std::size_t b = 0; b < names.size(); ++b) {
    names[b] = desc.bodies[b].name;
    parents[b] = desc.bodies[b].parent;
  }
  Json tf = log::linkTransformsJson(t, {names, parents, f.body_position, f.body_rotation});
  for (int foot = 0; foot < 2; ++foot) {
    const auto& fr = desc.frames[static_cast<std::size_t>(desc.foot_frames[static_cast<std::size_t>(foot)])];
    tf["transforms"].push_back(log::frameTransformJson(t, desc.bodies[static_cast<std::size_t>(fr.body)].name,
                                                       fr.name, fr.position, {0, 0, 0, 1}));
  }
  return tf;
}

Json jointStates(const PatRunFrame& f) {
  const auto& desc = Pat::kDescription;
  std::vector<std::string> joint_names;
  for (int j = 0; j < kRunJoints; ++j) joint_names.emplace_back(desc.bodies[static_cast<std::size_t>(j + 1)].joint_name);
  log::JointStateView js{joint_names, f.joint_position, f.joint_velocity, f.joint_torque, f.q_des, f.qd_des, f.kp, f.kd,
                         f.tau_ff};
  return log::jointStatesJson(f.time_ns, js);
}

Json sensors(const PatRunFrame& f) {
  return Json{{"timestamp", log::timeJson(f.time_ns)},
              {"imu_orientation", log::quatJson(f.imu_orientation[0], f.imu_orientation[1], f.imu_orientation[2],
                                                f.imu_orientation[3])},
              {"imu_angular_velocity", log::vec3Json(f.imu_angular_velocity)},
              {"imu_acceleration", log::vec3Json(f.imu_acceleration)},
              {"imu_fresh", f.imu_valid},
              {"mocap_position", log::vec3Json(f.mocap_position)},
              {"mocap_velocity", log::vec3Json(f.mocap_velocity)},
              {"mocap_fresh", f.mocap_valid}};
}

Json baseState(const PatRunFrame& f) {
  const Eigen::Quaterniond base_q = quat(f.body_rotation[0]).normalized();
  const Eigen::Vector3d true_velocity = base_q * Eigen::Vector3d(f.v[0], f.v[1], f.v[2]);
  const Eigen::Vector3d error = Eigen::Vector3d(f.estimate_position.data()) - Eigen::Vector3d(f.q[0], f.q[1], f.q[2]);
  return Json{{"timestamp", log::timeJson(f.time_ns)},
              {"estimate_position", log::vec3Json(f.estimate_position)},
              {"estimate_velocity", log::vec3Json(f.estimate_velocity)},
              {"reference_source", "simulator truth"},
              {"reference_position", log::vec3Json(f.q[0], f.q[1], f.q[2])},
              {"reference_velocity", log::vec3Json(true_velocity.x(), true_velocity.y(), true_velocity.z())},
              {"position_error", error.norm()}};
}

Json controllerStatus(const PatRunFrame& f) {
  return Json{{"timestamp", log::timeJson(f.time_ns)},
              {"phase", f.phase},
              {"in_contact", f.in_contact},
              {"touchdown", f.touchdown},
              {"mpc_status", f.mpc_status},
              {"mpc_force", vec3Array(f.mpc_force)},
              {"wbc_force", vec3Array(f.wbc_force)},
              {"footstep_target", vec3Array(f.footstep_target)},
              {"footstep_planned", f.footstep_planned},
              {"footstep_clamped", f.footstep_clamped},
              {"min_capsule_distance", f.min_capsule_distance},
              {"active_collision_rmps", f.active_collision_rmps},
              {"qp_iterations", f.qp_iterations},
              {"safety_state", f.safety_state},
              {"safety_reason", f.safety_reason},
              {"mpc_sequence", f.mpc_sequence},
              {"mpc_late_results", f.mpc_late_results}};
}

Json feet(const PatRunFrame& f) {
  return Json{{"timestamp", log::timeJson(f.time_ns)},
              {"position", vec3Array(f.foot_position)},
              {"force", vec3Array(f.foot_force)},
              {"in_collision", f.in_collision},
              {"push_force", log::vec3Json(f.push_force)}};
}

Json timing(const PatRunFrame& f) {
  auto us = [](std::int64_t ns) { return 1e-3 * static_cast<double>(ns); };
  return Json{{"timestamp", log::timeJson(f.time_ns)},
              {"tick", f.tick},
              {"wake_latency_us", 0.0},
              {"read_us", us(f.read_ns)},
              {"control_us", us(f.control_ns)},
              {"write_us", us(f.write_ns)},
              {"total_us", us(f.total_ns)},
              {"overrun", false}};
}

Json scene(const PatRunFrame& f) {
  const std::int64_t t = f.time_ns;
  Json entities = Json::array();
  Json robot = log::sceneEntityJson(t, "world", "capsules");
  // The base: Pat's URDF body box (0.08 x 0.09 x 0.30 m) at the base origin.
  log::appendCube(robot, f.body_position[0], f.body_rotation[0], {0.08, 0.09, 0.30}, kBaseColor);
  for (const RunCapsule& c : f.capsules) {
    log::appendCapsule(robot, c.p0, c.p1, c.radius, f.in_collision ? kCollisionColor : kCapsuleColor);
  }
  entities.push_back(robot);

  Json plan = log::sceneEntityJson(t, "world", "footsteps");
  for (int foot = 0; foot < 2; ++foot) {
    if (!f.in_contact[static_cast<std::size_t>(foot)]) {
      log::appendSphere(plan, f.footstep_target[static_cast<std::size_t>(foot)], 0.04, kTargetColor);
    }
  }
  // The active stepping region: the swing foot's, around the stance foot (one foot in the air).
  if (f.in_contact[0] != f.in_contact[1]) {
    const int stance = f.in_contact[0] ? 0 : 1;
    const double side = stance == 1 ? 1.0 : -1.0;  // the swing foot's own side: left (+y) when the right foot stands
    const auto& r = f.region;
    const Vec3& o = f.foot_position[static_cast<std::size_t>(stance)];
    double y_own_min = 0.0, y_other = 0.0;
    if (r.type == planning::SteppingRegionType::kConservative) {
      y_own_min = r.conservative_min_width;
      y_other = 0.0;
      const auto box = rectangle(o, f.heading, r.min_forward, r.max_forward, std::min(side * y_own_min, side * r.max_outward),
                                 std::max(side * y_own_min, side * r.max_outward));
      log::appendLine(plan, box, true, 0.005, kRegionColor);
    } else {
      y_other = r.max_crossing;
      const auto box = rectangle(o, f.heading, r.min_forward, r.max_forward, std::min(-side * y_other, side * r.max_outward),
                                 std::max(-side * y_other, side * r.max_outward));
      log::appendLine(plan, box, true, 0.005, kRegionColor);
      const auto keep_out = rectangle(o, f.heading, -r.crossing_clearance, r.crossing_clearance,
                                      std::min(-side * y_other, side * r.side_by_side_min_width),
                                      std::max(-side * y_other, side * r.side_by_side_min_width));
      log::appendLine(plan, keep_out, true, 0.004, kKeepOutColor);
    }
  }
  entities.push_back(plan);

  Json push = log::sceneEntityJson(t, "world", "push");
  const double force = std::hypot(f.push_force[0], f.push_force[1], f.push_force[2]);
  if (force > 0.0) {
    // 1 cm of arrow per 4 N, ending at the base.
    const double scale = 0.0025;
    const Vec3 v{scale * f.push_force[0], scale * f.push_force[1], scale * f.push_force[2]};
    const Vec3 from{f.q[0] - v[0], f.q[1] - v[1], f.q[2] - v[2]};
    log::appendArrow(push, from, v, 0.015, kPushColor);
  }
  entities.push_back(push);
  return Json{{"deletions", Json::array()}, {"entities", entities}};
}

}  // namespace

const std::array<PatRunChannelInfo, kPatRunChannels>& patRunChannels() {
  namespace s = log::schemas;
  static const std::array<PatRunChannelInfo, kPatRunChannels> kChannels{{
      {PatRunChannel::kRobotDescription, "/robot_description", &s::robotDescription},
      {PatRunChannel::kTf, "/tf", &s::frameTransforms},
      {PatRunChannel::kJointStates, "/joint_states", &s::jointStates},
      {PatRunChannel::kSensors, "/sensors", &s::sensorFrame},
      {PatRunChannel::kBaseState, "/base_state", &s::baseState},
      {PatRunChannel::kControllerStatus, "/controller/status", &s::controllerStatus},
      {PatRunChannel::kFeet, "/feet", &s::feet},
      {PatRunChannel::kTiming, "/timing", &s::timing},
      {PatRunChannel::kScene, "/scene", &s::sceneUpdate},
  }};
  return kChannels;
}

std::string robotDescriptionJson(const std::string& urdf_path) {
  std::ifstream in(urdf_path);
  if (!in) throw std::runtime_error("run log: cannot read the robot description " + urdf_path);
  std::ostringstream s;
  s << in.rdbuf();
  return Json{{"data", s.str()}}.dump();
}

std::string encodePatRunMessage(PatRunChannel channel, const PatRunFrame& f) {
  switch (channel) {
    case PatRunChannel::kRobotDescription: break;
    case PatRunChannel::kTf: return transforms(f).dump();
    case PatRunChannel::kJointStates: return jointStates(f).dump();
    case PatRunChannel::kSensors: return sensors(f).dump();
    case PatRunChannel::kBaseState: return baseState(f).dump();
    case PatRunChannel::kControllerStatus: return controllerStatus(f).dump();
    case PatRunChannel::kFeet: return feet(f).dump();
    case PatRunChannel::kTiming: return timing(f).dump();
    case PatRunChannel::kScene: return scene(f).dump();
  }
  return "{}";
}

std::map<std::string, std::string> sceneMetadata(const PatRunFrame& f) {
  const auto& r = f.region;
  auto num = [](double v) { return std::to_string(v); };
  return {{"region_type", r.type == planning::SteppingRegionType::kConservative ? "conservative" : "extended"},
          {"min_forward", num(r.min_forward)}, {"max_forward", num(r.max_forward)},
          {"max_outward", num(r.max_outward)}, {"conservative_min_width", num(r.conservative_min_width)},
          {"max_crossing", num(r.max_crossing)}, {"side_by_side_min_width", num(r.side_by_side_min_width)},
          {"crossing_clearance", num(r.crossing_clearance)}};
}

}  // namespace rmpwbc::sim

#include "sim_host/scenarios/pat_run_log.hpp"

#include <Eigen/Geometry>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "firmware/log/log_messages.hpp"
#include "firmware/log/log_schemas.hpp"
#include "firmware/log/mcap_writer.hpp"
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

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("run log: cannot read the robot description " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The rectangle [x0, x1] x [y0, y1] of the heading frame around `origin`, in the world at height z.
std::vector<Vec3> rectangle(const Vec3& origin, double heading, double x0, double x1, double y0, double y1) {
  const double c = std::cos(heading), s = std::sin(heading);
  std::vector<Vec3> p;
  for (const auto& [x, y] : {std::pair{x0, y0}, std::pair{x1, y0}, std::pair{x1, y1}, std::pair{x0, y1}}) {
    p.push_back({origin[0] + c * x - s * y, origin[1] + s * x + c * y, origin[2]});
  }
  return p;
}

}  // namespace

PatRunLog::PatRunLog(const std::string& path, const PatRunLogSettings& settings)
    : writer_(std::make_unique<log::McapWriter>()), settings_(settings), path_(path) {
  if (const std::string e = writer_->open(path, "", "rmpwbc pat-sim"); !e.empty()) throw std::runtime_error(e);
  auto channel = [&](const log::schemas::NamedSchema& s, const char* topic) {
    return writer_->addChannel(writer_->addSchema(s.name, "jsonschema", s.json), topic, "json");
  };
  const std::uint16_t description = channel(log::schemas::robotDescription(), "/robot_description");
  tf_ = channel(log::schemas::frameTransforms(), "/tf");
  joints_ = channel(log::schemas::jointStates(), "/joint_states");
  sensors_ = channel(log::schemas::sensorFrame(), "/sensors");
  base_ = channel(log::schemas::baseState(), "/base_state");
  status_ = channel(log::schemas::controllerStatus(), "/controller/status");
  feet_ = channel(log::schemas::feet(), "/feet");
  timing_ = channel(log::schemas::timing(), "/timing");
  const Json d{{"data", readFile(settings.urdf_path.empty() ? std::string(RMPWBC_PAT_URDF) : settings.urdf_path)}};
  writer_->writeMessage(description, 0, 0, d.dump());
}

PatRunLog::~PatRunLog() = default;

std::uint64_t PatRunLog::messageCount() const { return writer_->messageCount(); }

void PatRunLog::record(const PatRunFrame& f) {
  const std::int64_t t = f.time_ns;
  const auto ut = static_cast<std::uint64_t>(t);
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
  writer_->writeMessage(tf_, ut, ut, tf.dump());

  std::vector<std::string> joint_names;
  for (int j = 0; j < kRunJoints; ++j) joint_names.emplace_back(desc.bodies[static_cast<std::size_t>(j + 1)].joint_name);
  log::JointStateView js{joint_names, f.joint_position, f.joint_velocity, f.joint_torque, f.q_des, f.qd_des, f.kp, f.kd,
                         f.tau_ff};
  writer_->writeMessage(joints_, ut, ut, log::jointStatesJson(t, js).dump());

  writer_->writeMessage(sensors_, ut, ut,
                        Json{{"timestamp", log::timeJson(t)},
                             {"imu_orientation", log::quatJson(f.imu_orientation[0], f.imu_orientation[1],
                                                               f.imu_orientation[2], f.imu_orientation[3])},
                             {"imu_angular_velocity", log::vec3Json(f.imu_angular_velocity)},
                             {"imu_acceleration", log::vec3Json(f.imu_acceleration)},
                             {"imu_fresh", f.imu_valid},
                             {"mocap_position", log::vec3Json(f.mocap_position)},
                             {"mocap_velocity", log::vec3Json(f.mocap_velocity)},
                             {"mocap_fresh", f.mocap_valid}}
                            .dump());

  const Eigen::Quaterniond base_q = quat(f.body_rotation[0]).normalized();
  const Eigen::Vector3d true_velocity = base_q * Eigen::Vector3d(f.v[0], f.v[1], f.v[2]);
  const Eigen::Vector3d error = Eigen::Vector3d(f.estimate_position.data()) - Eigen::Vector3d(f.q[0], f.q[1], f.q[2]);
  writer_->writeMessage(base_, ut, ut,
                        Json{{"timestamp", log::timeJson(t)},
                             {"estimate_position", log::vec3Json(f.estimate_position)},
                             {"estimate_velocity", log::vec3Json(f.estimate_velocity)},
                             {"reference_source", "simulator truth"},
                             {"reference_position", log::vec3Json(f.q[0], f.q[1], f.q[2])},
                             {"reference_velocity", log::vec3Json(true_velocity.x(), true_velocity.y(), true_velocity.z())},
                             {"position_error", error.norm()}}
                            .dump());

  writer_->writeMessage(status_, ut, ut,
                        Json{{"timestamp", log::timeJson(t)},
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
                             {"mpc_late_results", f.mpc_late_results}}
                            .dump());

  writer_->writeMessage(feet_, ut, ut,
                        Json{{"timestamp", log::timeJson(t)},
                             {"position", vec3Array(f.foot_position)},
                             {"force", vec3Array(f.foot_force)},
                             {"in_collision", f.in_collision},
                             {"push_force", log::vec3Json(f.push_force)}}
                            .dump());

  auto us = [](std::int64_t ns) { return 1e-3 * static_cast<double>(ns); };
  writer_->writeMessage(timing_, ut, ut,
                        Json{{"timestamp", log::timeJson(t)},
                             {"tick", f.tick},
                             {"wake_latency_us", 0.0},
                             {"read_us", us(f.read_ns)},
                             {"control_us", us(f.control_ns)},
                             {"write_us", us(f.write_ns)},
                             {"total_us", us(f.total_ns)},
                             {"overrun", false}}
                            .dump());

  if (scene_ == 0) {
    // /scene is announced with the first frame, when the stepping region is known; its parameters go into the
    // channel's metadata (the figures draw both regions from them).
    const auto& r = f.region;
    auto num = [](double v) { return std::to_string(v); };
    const std::map<std::string, std::string> metadata{
        {"region_type", r.type == planning::SteppingRegionType::kConservative ? "conservative" : "extended"},
        {"min_forward", num(r.min_forward)}, {"max_forward", num(r.max_forward)},
        {"max_outward", num(r.max_outward)}, {"conservative_min_width", num(r.conservative_min_width)},
        {"max_crossing", num(r.max_crossing)}, {"side_by_side_min_width", num(r.side_by_side_min_width)},
        {"crossing_clearance", num(r.crossing_clearance)}};
    const auto& sc = log::schemas::sceneUpdate();
    scene_ = writer_->addChannel(writer_->addSchema(sc.name, "jsonschema", sc.json), "/scene", "json", metadata);
  }
  if (settings_.scene_every_ticks > 0 && f.tick % static_cast<std::uint64_t>(settings_.scene_every_ticks) == 0) {
    writeScene(f);
  }
}

void PatRunLog::writeScene(const PatRunFrame& f) {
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
  const auto ut = static_cast<std::uint64_t>(t);
  writer_->writeMessage(scene_, ut, ut, Json{{"deletions", Json::array()}, {"entities", entities}}.dump());
}

void PatRunLog::close() {
  if (const std::string e = writer_->close(); !e.empty()) {
    throw std::runtime_error(e + "; " + std::to_string(writer_->lostMessages()) + " messages lost, " +
                             std::to_string(writer_->messageCount()) + " in the file (pat-log recover reads them)");
  }
}

}  // namespace rmpwbc::sim

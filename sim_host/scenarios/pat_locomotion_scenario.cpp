#include "sim_host/scenarios/pat_locomotion_scenario.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "firmware/control/locomotion_config_file.hpp"
#include "sim_host/scenarios/pat_stepping_setup.hpp"
#include "sim_host/scenarios/pat_walk_path.hpp"
#include "sim_host/plot/svg_plot.hpp"

namespace rmpwbc::sim {
namespace {

constexpr const char* kJoints[] = {"l_abad", "l_hip", "l_knee", "r_abad", "r_hip", "r_knee"};

std::vector<ColumnSpec> makeColumns() {
  std::vector<ColumnSpec> c = {{"t", "s", "simulated time"}};
  auto add = [&](const std::string& name, const char* unit, const std::string& meaning) {
    c.push_back({name, unit, meaning});
  };
  for (const char* n : {"px", "py", "pz"}) add(std::string("q_") + n, "m", "true base position (world)");
  for (const char* n : {"qx", "qy", "qz", "qw"}) add(std::string("q_") + n, "1", "true base orientation quaternion");
  for (const char* j : kJoints) add(std::string("q_") + j, "rad", "true joint angle");
  for (const char* f : {"l", "r"}) {
    for (const char* a : {"x", "y", "z"}) add(std::string("foot_") + f + "_" + a, "m", "true foot centre (world)");
  }
  for (const char* f : {"l", "r"}) add(std::string("contact_") + f, "bool", "the gait's contact state of the foot");
  for (const char* f : {"l", "r"}) {
    for (const char* a : {"x", "y"}) add(std::string("target_") + f + "_" + a, "m", "planned footstep (world)");
  }
  for (const char* j : kJoints) add(std::string("tau_") + j, "N m", "torque the simulator applied (last physics step)");
  add("est_pz", "m", "estimated base height");
  add("yaw", "rad", "true base yaw");
  add("min_capsule_distance", "m", "smallest distance of the capsule pairs given to the collision RMPs");
  add("in_collision", "bool", "two leg capsules overlap (simulator)");
  add("safety_state", "enum", "safety supervisor state (0 running)");
  // Added for debugging a run (issue 17); appended so that the columns above keep their places.
  for (const char* n : {"vx", "vy", "vz"}) add(std::string("v_") + n, "m/s", "true base linear velocity (base frame)");
  for (const char* n : {"wx", "wy", "wz"}) add(std::string("v_") + n, "rad/s", "true base angular velocity (base frame)");
  for (const char* j : kJoints) add(std::string("v_") + j, "rad/s", "true joint velocity");
  for (const char* j : kJoints) add(std::string("qd_meas_") + j, "rad/s", "joint velocity the controller read");
  for (const char* j : kJoints) add(std::string("q_des_") + j, "rad", "commanded joint angle");
  for (const char* j : kJoints) add(std::string("qd_des_") + j, "rad/s", "commanded joint velocity");
  for (const char* j : kJoints) add(std::string("kp_") + j, "N m/rad", "commanded stiffness");
  for (const char* j : kJoints) add(std::string("kd_") + j, "N m s/rad", "commanded damping");
  for (const char* j : kJoints) add(std::string("tau_ff_") + j, "N m", "commanded feed-forward torque");
  for (const char* a : {"x", "y"}) add(std::string("est_p") + a, "m", "estimated base position (world)");
  for (const char* a : {"x", "y", "z"}) add(std::string("est_v") + a, "m/s", "estimated base velocity (world)");
  for (const char* k : {"mpc", "wbc"}) {
    for (const char* f : {"l", "r"}) {
      for (const char* a : {"x", "y", "z"}) {
        add(std::string(k) + "_f_" + f + "_" + a, "N",
            std::string(k == std::string("mpc") ? "MPC" : "WBC") + " ground reaction force (world)");
      }
    }
  }
  for (const char* f : {"l", "r"}) {
    for (const char* a : {"x", "y", "z"}) add(std::string("grf_") + f + "_" + a, "N", "true ground reaction force");
  }
  for (const char* f : {"l", "r"}) add(std::string("touchdown_") + f, "bool", "the foot touched down this tick");
  add("gait_phase", "enum", "0 stand, 1 dual support, 2 unload, 3 swing, 4 load");
  for (const char* a : {"x", "y"}) add(std::string("push_f") + a, "N", "push on the base this tick");
  add("active_collision_rmps", "count", "collision RMPs active this tick");
  add("control_us", "us", "wall time of the controller update");
  return c;
}

std::vector<std::string> columns() {
  std::vector<std::string> names;
  for (const ColumnSpec& c : locomotionColumns()) names.push_back(c.name);
  return names;
}

}  // namespace

const std::vector<ColumnSpec>& locomotionColumns() {
  static const std::vector<ColumnSpec> columns = makeColumns();
  return columns;
}

const char* toString(PushStrategy strategy) {
  switch (strategy) {
    case PushStrategy::kBaseline: return "baseline";
    case PushStrategy::kProposed: return "proposed";
    case PushStrategy::kNoAvoidance: return "no-avoidance";
  }
  return "unknown";
}

LocomotionScenarioResult runLocomotionScenario(const LocomotionScenarioOptions& o) {
  if (o.scenario != "step" && o.scenario != "push" && o.scenario != "walk") {
    throw std::runtime_error("unknown scenario '" + o.scenario + "'");
  }
  if (o.scenario == "walk" && o.walk_profile.empty()) throw std::runtime_error("walk: no velocity command given");
  const std::string config_path = o.config_path.empty() ? std::string(RMPWBC_DEFAULT_CONFIG) : o.config_path;
  control::LocomotionConfig config = o.config ? *o.config : control::loadLocomotionConfig(config_path);
  if (o.scenario == "push") {
    config.tvr.region.type = o.strategy == PushStrategy::kBaseline ? planning::SteppingRegionType::kConservative
                                                                    : planning::SteppingRegionType::kExtended;
    config.collision_avoidance = o.strategy != PushStrategy::kNoAvoidance;
  }
  auto controller = std::make_unique<PatController>();
  if (const char* error = controller->setConfig(config)) {
    throw std::runtime_error(config_path + ": " + error);
  }
  auto sim = makePatSimulation(standingConfiguration({}), o.seed);
  if (o.scenario == "push" && o.push_force != 0.0 && o.push_duration > 0.0) {
    const double a = o.push_direction_deg * std::numbers::pi / 180.0;
    sim->addBasePush(BasePush{o.push_force * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0), o.push_start,
                              o.push_duration});
  }

  LocomotionScenarioResult r;
  const double dt = sim->settings().control_period;
  const auto ticks = static_cast<std::int64_t>(std::llround(o.duration / dt));
  if (o.record_table) r.table = RunRecorder(columns(), static_cast<std::size_t>(ticks));
  std::vector<double> row(r.table.columnCount());  // empty without a table
  if (o.record_frames) r.frames.reserve(static_cast<std::size_t>(ticks));
  const bool pushed = o.scenario == "push" && o.push_force != 0.0 && o.push_duration > 0.0;
  const double push_angle = o.push_direction_deg * std::numbers::pi / 180.0;
  std::array<bool, 2> was_contact{true, true};
  std::optional<std::uint64_t> collisions_at_fall;  // leg collisions begun until the fall, and their deepest
  double penetration_at_fall = 0.0;
  bool commanded = false;
  std::size_t next_setpoint = 0;  // the walk profile's next command to give
  double walk_start = -1.0;       // the first lift-off: walking can begin
  Pat::Data truth{};
  std::optional<StepReportRecorder> steps;
  if (o.record_steps) steps.emplace(config);
  const auto t0 = std::chrono::steady_clock::now();
  sim->run(*controller, ticks, [&](const PatSimulation& s, const control::TickRecord& record) {
    if (o.true_state) controller->overrideState(s.q(), s.v());
    if (!commanded && s.time() >= o.step_start) {
      controller->command({gait::CommandType::kStepInPlace, Eigen::Vector2d::Zero()});
      commanded = true;
    }
    // The operator's walk commands, each from its time on (after the step command).
    while (commanded && next_setpoint < o.walk_profile.size() && s.time() >= o.walk_profile[next_setpoint].time) {
      const WalkSetpoint& w = o.walk_profile[next_setpoint++];
      controller->command({gait::CommandType::kWalk, Eigen::Vector2d(w.vx, w.vy), w.yaw_rate});
    }
    const auto& st = controller->status();
    Pat::updateKinematics(truth, s.q(), s.v());
    Pat::computeFootKinematics(truth);
    const double yaw = trueYaw(s);
    if (s.time() > 0.5 && !s.fall().fallen()) {
      r.max_height_error = std::max(r.max_height_error, std::abs(s.q()[2] - config.body_height));
      r.max_yaw = std::max(r.max_yaw, std::abs(yaw));
      ++r.tracking_ticks;
    }
    // The result describes the robot until it fell (the fall's tick included); what follows, legs folding on the
    // ground, is shown in a single run's log but counted nowhere, so the summary does not depend on how long a run
    // goes on after a fall (time_after_fall).
    const bool up = !s.fall().fallen() || s.time() <= s.fall().fallTime();
    if (s.fall().fallen() && !collisions_at_fall) {
      collisions_at_fall = s.selfCollisions().eventCount();
      for (int i = 0; i < s.selfCollisions().storedEvents(); ++i) {
        penetration_at_fall = std::max(penetration_at_fall, s.selfCollisions().event(i).max_penetration);
      }
    }
    std::array<bool, 2> touchdown{false, false};
    for (int f = 0; f < 2; ++f) {
      if (walk_start < 0.0 && was_contact[f] && !st.in_contact[f]) walk_start = s.time();
      touchdown[f] = !was_contact[f] && st.in_contact[f];
      // Touchdowns are the gait's while it steps: after a safety stop the damped legs fold wherever they fall,
      // which is neither a planned footstep nor a crossing step.
      if (up && !was_contact[f] && st.in_contact[f] && st.safety == safety::SafetyState::kRunning) {
        Touchdown td;
        td.foot = f;
        td.time = s.time();
        td.x = truth.foot_position[f].x();
        td.y = truth.foot_position[f].y();
        td.target_x = st.swing_target[f].x();
        td.target_y = st.swing_target[f].y();
        const double left_y = f == 0 ? td.y : truth.foot_position[0].y();
        const double right_y = f == 1 ? td.y : truth.foot_position[1].y();
        td.crossed = left_y < right_y;
        if (!o.walk_profile.empty()) {
          Pat::computeCenterOfMass(truth);
          r.touchdown_poses.push_back({s.time(), truth.com_position.head<2>(), yaw});
        }
        r.crossing_steps += td.crossed ? 1 : 0;
        r.max_touchdown_error = std::max(r.max_touchdown_error, std::hypot(td.x - td.target_x, td.y - td.target_y));
        r.touchdowns.push_back(td);
      }
      was_contact[f] = st.in_contact[f];
    }
    if (up && !r.safety_stop && st.safety != safety::SafetyState::kRunning) {
      r.safety_stop = true;
      r.safety_reason = safety::toString(st.fault);
      r.safety_time = s.time();
    }
    const auto& est = controller->stateEstimate();
    const auto& cmd = s.lastCommands();
    const auto& sensors = s.lastSensors();
    // The push acts on the physics steps of the interval that ended now: (time - dt, time].
    const double t_prev = s.time() - dt;
    const bool push_now = pushed && t_prev + 1e-9 >= o.push_start && t_prev < o.push_start + o.push_duration - 1e-9;
    const Eigen::Vector3d push = push_now ? Eigen::Vector3d(o.push_force * std::cos(push_angle),
                                                            o.push_force * std::sin(push_angle), 0.0)
                                          : Eigen::Vector3d::Zero();
    if (o.record_table) {
      std::size_t k = 0;
      row[k++] = s.time();
      for (int i = 0; i < 13; ++i) row[k++] = s.q()[i];
      for (int f = 0; f < 2; ++f) {
        for (int a = 0; a < 3; ++a) row[k++] = truth.foot_position[f][a];
      }
      for (int f = 0; f < 2; ++f) row[k++] = st.in_contact[f] ? 1.0 : 0.0;
      for (int f = 0; f < 2; ++f) {
        for (int a = 0; a < 2; ++a) row[k++] = st.swing_target[f][a];
      }
      for (int j = 0; j < 6; ++j) row[k++] = s.appliedTorques()[j];
      row[k++] = controller->stateEstimate().base_position.z();
      row[k++] = yaw;
      row[k++] = st.min_collision_distance;
      row[k++] = s.selfCollisions().inCollision() ? 1.0 : 0.0;
      row[k++] = static_cast<double>(static_cast<int>(st.safety));
      for (int i = 0; i < 12; ++i) row[k++] = s.v()[i];
      for (int j = 0; j < 6; ++j) row[k++] = sensors.joint_velocity[j];
      for (int j = 0; j < 6; ++j) row[k++] = cmd.joints[j].q_des;
      for (int j = 0; j < 6; ++j) row[k++] = cmd.joints[j].qd_des;
      for (int j = 0; j < 6; ++j) row[k++] = cmd.joints[j].kp;
      for (int j = 0; j < 6; ++j) row[k++] = cmd.joints[j].kd;
      for (int j = 0; j < 6; ++j) row[k++] = cmd.joints[j].tau_ff;
      row[k++] = est.base_position.x();
      row[k++] = est.base_position.y();
      for (int a = 0; a < 3; ++a) row[k++] = est.base_velocity[a];
      for (int f = 0; f < 2; ++f) {
        for (int a = 0; a < 3; ++a) row[k++] = st.mpc_force[f][a];
      }
      for (int f = 0; f < 2; ++f) {
        for (int a = 0; a < 3; ++a) row[k++] = st.wbc_force[f][a];
      }
      for (int f = 0; f < 2; ++f) {
        const Eigen::Vector3d grf = s.footForce(f);
        for (int a = 0; a < 3; ++a) row[k++] = grf[a];
      }
      for (int f = 0; f < 2; ++f) row[k++] = touchdown[f] ? 1.0 : 0.0;
      row[k++] = static_cast<double>(static_cast<int>(st.phase));
      row[k++] = push.x();
      row[k++] = push.y();
      row[k++] = st.active_collision_rmps;
      row[k++] = 1e-3 * static_cast<double>(record.update_ns);
      r.table.addRow(row.data());
    }
    if (o.record_frames || o.on_frame) {
      PatRunFrame fr;
      fr.tick = static_cast<std::uint64_t>(s.tick());
      fr.time_ns = std::llround(s.time() * 1e9);
      for (int i = 0; i < 13; ++i) fr.q[i] = s.q()[i];
      for (int i = 0; i < 12; ++i) fr.v[i] = s.v()[i];
      for (int b = 0; b < kRunBodies; ++b) {
        const Eigen::Quaterniond qb(truth.body_rotation[b]);
        fr.body_position[b] = {truth.body_position[b].x(), truth.body_position[b].y(), truth.body_position[b].z()};
        fr.body_rotation[b] = {qb.x(), qb.y(), qb.z(), qb.w()};
      }
      for (int f = 0; f < 2; ++f) {
        const Eigen::Vector3d grf = s.footForce(f);
        fr.foot_position[f] = {truth.foot_position[f].x(), truth.foot_position[f].y(), truth.foot_position[f].z()};
        fr.foot_force[f] = {grf.x(), grf.y(), grf.z()};
        fr.mpc_force[f] = {st.mpc_force[f].x(), st.mpc_force[f].y(), st.mpc_force[f].z()};
        fr.wbc_force[f] = {st.wbc_force[f].x(), st.wbc_force[f].y(), st.wbc_force[f].z()};
        fr.footstep_target[f] = {st.swing_target[f].x(), st.swing_target[f].y(), st.swing_target[f].z()};
        fr.in_contact[f] = st.in_contact[f];
        fr.touchdown[f] = touchdown[f];
      }
      for (int c = 0; c < kRunCapsules; ++c) {
        const auto& cd = Pat::kDescription.capsules[c];
        const Eigen::Matrix3d& R = truth.body_rotation[cd.body];
        const Eigen::Vector3d& p = truth.body_position[cd.body];
        const Eigen::Vector3d p0 = p + R * Eigen::Vector3d(cd.p0[0], cd.p0[1], cd.p0[2]);
        const Eigen::Vector3d p1 = p + R * Eigen::Vector3d(cd.p1[0], cd.p1[1], cd.p1[2]);
        fr.capsules[c] = {{p0.x(), p0.y(), p0.z()}, {p1.x(), p1.y(), p1.z()}, cd.radius};
      }
      fr.in_collision = s.selfCollisions().inCollision();
      fr.push_force = {push.x(), push.y(), push.z()};
      for (int j = 0; j < 6; ++j) {
        fr.joint_position[j] = sensors.joint_position[j];
        fr.joint_velocity[j] = sensors.joint_velocity[j];
        fr.joint_torque[j] = sensors.joint_torque[j];
        fr.q_des[j] = cmd.joints[j].q_des;
        fr.qd_des[j] = cmd.joints[j].qd_des;
        fr.kp[j] = cmd.joints[j].kp;
        fr.kd[j] = cmd.joints[j].kd;
        fr.tau_ff[j] = cmd.joints[j].tau_ff;
        fr.tau_applied[j] = s.appliedTorques()[j];
      }
      const Eigen::Quaterniond& iq = sensors.imu.orientation;
      fr.imu_orientation = {iq.x(), iq.y(), iq.z(), iq.w()};
      fr.imu_angular_velocity = {sensors.imu.angular_velocity.x(), sensors.imu.angular_velocity.y(),
                                 sensors.imu.angular_velocity.z()};
      fr.imu_acceleration = {sensors.imu.linear_acceleration.x(), sensors.imu.linear_acceleration.y(),
                             sensors.imu.linear_acceleration.z()};
      fr.imu_valid = sensors.imu.valid;
      fr.mocap_position = {sensors.mocap.position.x(), sensors.mocap.position.y(), sensors.mocap.position.z()};
      fr.mocap_velocity = {sensors.mocap.velocity.x(), sensors.mocap.velocity.y(), sensors.mocap.velocity.z()};
      fr.mocap_valid = sensors.mocap.valid;
      fr.estimate_position = {est.base_position.x(), est.base_position.y(), est.base_position.z()};
      fr.estimate_velocity = {est.base_velocity.x(), est.base_velocity.y(), est.base_velocity.z()};
      fr.heading = config.tvr_heading_from_yaw ? est.yaw : 0.0;
      fr.region = config.tvr.region;
      fr.phase = gait::toString(st.phase);
      fr.mpc_status = mpc::toString(st.mpc);
      fr.footstep_planned = st.footstep_planned;
      fr.footstep_clamped = st.footstep_clamped;
      fr.min_capsule_distance = st.min_collision_distance;
      fr.active_collision_rmps = st.active_collision_rmps;
      fr.qp_iterations = st.qp_iterations;
      fr.safety_state = safety::toString(st.safety);
      fr.safety_reason = safety::toString(st.fault);
      fr.mpc_sequence = st.mpc_sequence;
      fr.mpc_late_results = st.mpc_late_results;
      fr.read_ns = record.read_ns;
      fr.control_ns = record.update_ns;
      fr.write_ns = record.write_ns;
      fr.total_ns = record.total_ns;
      if (o.on_frame) o.on_frame(fr);
      if (o.record_frames) r.frames.push_back(fr);
    }
    if (steps) {
      Pat::computeCenterOfMass(truth);
      steps->observe(s, *controller, truth);
    }
    // A stopped or fallen robot teaches nothing more after half a second (after the fall itself, for sweeps).
    if (o.on_branch && s.tick() == o.branch_tick && !o.on_branch(*sim)) return false;
    if (s.fall().fallen()) return !(s.time() > s.fall().fallTime() + o.time_after_fall);
    return !(r.safety_stop && s.time() > r.safety_time + 0.5);
  });
  r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (steps) r.steps = steps->steps();
  if (!o.walk_profile.empty()) r.tracking = measureVelocityTracking(r.touchdown_poses, o.walk_profile, walk_start);
  if (r.tracking_ticks == 0) {
    r.max_height_error = std::numeric_limits<double>::quiet_NaN();
    r.max_yaw = std::numeric_limits<double>::quiet_NaN();
  }
  r.simulated_time = sim->time();
  r.real_time_factor = r.wall_time > 0.0 ? r.simulated_time / r.wall_time : 0.0;
  r.fallen = sim->fall().fallen();
  r.fall_time = sim->fall().fallTime();
  r.min_capsule_clearance = sim->selfCollisions().minimumClearance();
  if (collisions_at_fall) {
    r.self_collisions = *collisions_at_fall;
    r.max_penetration = penetration_at_fall;
  } else {
    r.self_collisions = sim->selfCollisions().eventCount();
    for (int i = 0; i < sim->selfCollisions().storedEvents(); ++i) {
      r.max_penetration = std::max(r.max_penetration, sim->selfCollisions().event(i).max_penetration);
    }
  }
  return r;
}

namespace {

// <base>.csv (one row per gait cycle) and <base>.svg (commanded vs achieved vx, vy, yaw rate).
void writeVelocityTracking(const VelocityTracking& tracking, const std::string& base) {
  std::FILE* out = std::fopen((base + ".csv").c_str(), "w");
  if (out == nullptr) throw std::runtime_error("cannot write " + base + ".csv");
  std::fprintf(out, "start_s,end_s,commanded_vx_mps,commanded_vy_mps,commanded_yaw_rate_radps,achieved_vx_mps,"
                    "achieved_vy_mps,achieved_yaw_rate_radps,counted\n");
  for (const VelocityCycle& c : tracking.cycles) {
    std::fprintf(out, "%.3f,%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d\n", c.start, c.end, c.commanded.x(),
                 c.commanded.y(), c.commanded.z(), c.achieved.x(), c.achieved.y(), c.achieved.z(), c.counted ? 1 : 0);
  }
  if (std::fclose(out) != 0) throw std::runtime_error("cannot write " + base + ".csv");
  PlotFigure f;
  f.title = "Pat walk: commanded vs achieved velocity (per gait cycle, true CoM, heading frame)";
  const char* names[3] = {"forward vx [m/s]", "lateral vy [m/s]", "yaw rate [rad/s]"};
  for (int a = 0; a < 3; ++a) {
    PlotSeries commanded{"commanded", {}, {}, "#000000"}, achieved{"achieved", {}, {}, "#1f77b4"};
    for (const VelocityCycle& c : tracking.cycles) {
      const double t = c.end;
      commanded.x.push_back(t);
      commanded.y.push_back(c.commanded[a]);
      achieved.x.push_back(t);
      achieved.y.push_back(c.achieved[a]);
    }
    f.panels.push_back(PlotPanel{names[a], {commanded, achieved}, {}});
  }
  writeSvg(f, base + ".svg");
}

}  // namespace

void writeLocomotionOutputs(const LocomotionScenarioOptions& o, const LocomotionScenarioResult& r,
                            const std::string& folder) {
  std::filesystem::create_directories(folder);
  const std::string base = (std::filesystem::path(folder) / o.scenario).string();
  r.table.writeCsv(base + ".csv");
  {
    std::FILE* units = std::fopen((base + "_columns.csv").c_str(), "w");
    if (units == nullptr) throw std::runtime_error("cannot write " + base + "_columns.csv");
    std::fprintf(units, "column,unit,meaning\n");
    for (const ColumnSpec& c : locomotionColumns()) {
      std::fprintf(units, "%s,%s,\"%s\"\n", c.name.c_str(), c.unit.c_str(), c.meaning.c_str());
    }
    if (std::fclose(units) != 0) throw std::runtime_error("cannot write " + base + "_columns.csv");
  }

  JsonSummary j;
  j.set("scenario", o.scenario);
  j.set("seed", static_cast<long long>(o.seed));
  j.set("config", o.config_path.empty() ? std::string(RMPWBC_DEFAULT_CONFIG) : o.config_path);
  j.set("state", std::string(o.true_state ? "true" : "estimated"));
  j.set("duration_s", o.duration);
  if (o.scenario == "push") {
    j.set("strategy", std::string(toString(o.strategy)));
    j.set("push_force_n", o.push_force);
    j.set("push_direction_deg", o.push_direction_deg);
    j.set("push_start_s", o.push_start);
    j.set("push_duration_s", o.push_duration);
  }
  if (!o.walk_profile.empty()) {
    j.set("walk_setpoints", static_cast<long long>(o.walk_profile.size()));
    j.set("velocity_cycles_counted", static_cast<long long>(r.tracking.counted));
    j.set("velocity_error_rms_mps", r.tracking.linear_rms);
    j.set("yaw_rate_error_rms_radps", r.tracking.yaw_rate_rms);
    j.set("velocity_error_max_mps", r.tracking.max_linear_error);
    j.set("yaw_rate_error_max_radps", r.tracking.max_yaw_rate_error);
    j.set("forward_error_rms_mps", r.tracking.forward_rms);
    j.set("forward_error_mean_mps", r.tracking.forward_mean);
    j.set("lateral_error_rms_mps", r.tracking.lateral_rms);
    j.set("lateral_error_mean_mps", r.tracking.lateral_mean);
  }
  j.set("success", r.success());
  j.set("fallen", r.fallen);
  j.set("fall_time_s", r.fall_time);
  j.set("safety_stop", r.safety_stop);
  j.set("safety_reason", r.safety_reason);
  j.set("touchdowns", static_cast<long long>(r.touchdowns.size()));
  j.set("crossing_steps", static_cast<long long>(r.crossing_steps));
  j.set("max_height_error_m", r.max_height_error);
  j.set("max_yaw_rad", r.max_yaw);
  j.set("tracking_ticks", static_cast<long long>(r.tracking_ticks));
  j.set("max_touchdown_error_m", r.max_touchdown_error);
  j.set("self_collisions", static_cast<long long>(r.self_collisions));
  j.set("max_penetration_m", r.max_penetration);
  j.set("min_capsule_clearance_m", r.min_capsule_clearance);
  j.set("simulated_time_s", r.simulated_time);
  j.set("wall_time_s", r.wall_time);
  j.set("real_time_factor", r.real_time_factor);
  j.write(base + ".json");

  if (!o.walk_profile.empty()) writeVelocityTracking(r.tracking, base + "_velocity");
  if (r.table.rowCount() == 0) return;
  const std::size_t ct = r.table.column("t");
  auto series = [&](const std::string& label, const std::string& column, const char* color) {
    PlotSeries s{label, {}, {}, color};
    const std::size_t c = r.table.column(column);
    for (std::size_t i = 0; i < r.table.rowCount(); ++i) {
      s.x.push_back(r.table.at(i, ct));
      s.y.push_back(r.table.at(i, c));
    }
    return s;
  };
  PlotFigure f;
  f.title = "Pat " + o.scenario + (o.scenario == "push" ? std::string(" (") + toString(o.strategy) + ", " +
                                                            std::to_string(static_cast<int>(o.push_force)) + " N)"
                                                      : std::string());
  if (o.scenario == "push") {
    f.shade_from = o.push_start;
    f.shade_to = o.push_start + o.push_duration;
  }
  f.panels.push_back(PlotPanel{"base height [m]", {series("base z", "q_pz", "#1f77b4")}, {0.25}});
  f.panels.push_back(PlotPanel{"lateral [m]",
                               {series("base y", "q_py", "#000000"), series("left foot y", "foot_l_y", "#2ca02c"),
                                series("right foot y", "foot_r_y", "#d62728")},
                               {}});
  f.panels.push_back(PlotPanel{"forward [m]",
                               {series("base x", "q_px", "#000000"), series("left foot x", "foot_l_x", "#2ca02c"),
                                series("right foot x", "foot_r_x", "#d62728")},
                               {}});
  f.panels.push_back(PlotPanel{"shank distance [m]", {series("min capsule distance", "min_capsule_distance", "#9467bd")},
                               {0.0}});
  writeSvg(f, base + ".svg");

  // Top view of the foot paths (as the paper's Fig. 4(a)): lateral position on the horizontal axis. For a push,
  // only the recovery (from just before the push to two gait cycles after it), where the crossing step happens.
  PlotFigure top;
  double from = -1e300, to = 1e300;
  if (o.scenario == "push") {
    from = o.push_start - 0.25;
    to = o.push_start + 0.8;
  }
  char window[96] = "";
  if (o.scenario == "push") std::snprintf(window, sizeof window, " from %.2f to %.2f s", from, to);
  top.title = f.title + ": foot paths, top view" + window;
  top.x_label = "lateral y [m]";
  PlotSeries left{"left foot", {}, {}, "#2ca02c"}, right{"right foot", {}, {}, "#d62728"}, body{"base", {}, {}, "#000000"};
  const std::size_t lx = r.table.column("foot_l_x"), ly = r.table.column("foot_l_y");
  const std::size_t rx = r.table.column("foot_r_x"), ry = r.table.column("foot_r_y");
  const std::size_t bx = r.table.column("q_px"), by = r.table.column("q_py");
  const std::size_t tc = r.table.column("t");
  for (std::size_t i = 0; i < r.table.rowCount(); ++i) {
    if (r.table.at(i, tc) < from || r.table.at(i, tc) > to) continue;
    left.x.push_back(r.table.at(i, ly));
    left.y.push_back(r.table.at(i, lx));
    right.x.push_back(r.table.at(i, ry));
    right.y.push_back(r.table.at(i, rx));
    body.x.push_back(r.table.at(i, by));
    body.y.push_back(r.table.at(i, bx));
  }
  top.panels.push_back(PlotPanel{"forward x [m]", {left, right, body}, {}});
  top.panel_height = 420;
  writeSvg(top, base + "_feet.svg");

  // A walking run: its path from above on equal axes, with the heading and the footholds (pat_walk_path.hpp).
  if (!o.walk_profile.empty()) {
    std::vector<PathSample> path;
    path.reserve(r.table.rowCount());
    const std::size_t cyaw = r.table.column("yaw");
    for (std::size_t i = 0; i < r.table.rowCount(); ++i) {
      path.push_back({r.table.at(i, tc), r.table.at(i, bx), r.table.at(i, by), r.table.at(i, cyaw)});
    }
    // A crossing step in the robot's heading frame (the left foot landed right of the right foot as the robot
    // faces): Touchdown::crossed compares world y, which a robot turned past 90 degrees gets backwards.
    std::vector<PathFoothold> footholds;
    std::size_t row = 0;
    for (const Touchdown& td : r.touchdowns) {
      while (row + 1 < r.table.rowCount() && r.table.at(row, tc) < td.time - 1e-9) ++row;
      const double yaw = r.table.at(row, cyaw);
      const double across = -std::sin(yaw) * (r.table.at(row, lx) - r.table.at(row, rx)) +
                            std::cos(yaw) * (r.table.at(row, ly) - r.table.at(row, ry));
      footholds.push_back({td.foot, td.time, td.x, td.y, across < 0.0});
    }
    char what[160];
    std::snprintf(what, sizeof what, "Pat %s, seed %llu: path from above (true state; %zu footholds, %.0f s)",
                  o.scenario.c_str(), static_cast<unsigned long long>(o.seed), footholds.size(), r.simulated_time);
    writeWalkPathSvg(what, path, footholds, o.walk_profile, base + "_path.svg");
  }
}

}  // namespace rmpwbc::sim

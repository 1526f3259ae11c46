#include "sim_host/app/pat_locomotion_scenarios.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "firmware/control/locomotion_config_file.hpp"
#include "sim_host/app/pat_stepping_setup.hpp"
#include "sim_host/plot/svg_plot.hpp"

namespace rmpwbc::sim {
namespace {

std::vector<std::string> columns() {
  std::vector<std::string> c = {"t"};
  for (const char* n : {"px", "py", "pz", "qx", "qy", "qz", "qw"}) c.push_back(std::string("q_") + n);
  for (const char* j : {"l_abad", "l_hip", "l_knee", "r_abad", "r_hip", "r_knee"}) c.push_back(std::string("q_") + j);
  for (const char* f : {"l", "r"}) {
    for (const char* a : {"x", "y", "z"}) c.push_back(std::string("foot_") + f + "_" + a);
  }
  for (const char* f : {"l", "r"}) c.push_back(std::string("contact_") + f);
  for (const char* f : {"l", "r"}) {
    for (const char* a : {"x", "y"}) c.push_back(std::string("target_") + f + "_" + a);
  }
  for (const char* j : {"l_abad", "l_hip", "l_knee", "r_abad", "r_hip", "r_knee"}) c.push_back(std::string("tau_") + j);
  c.push_back("est_pz");
  c.push_back("yaw");
  c.push_back("min_capsule_distance");
  c.push_back("in_collision");
  c.push_back("safety_state");
  return c;
}

}  // namespace

const char* toString(PushStrategy strategy) {
  switch (strategy) {
    case PushStrategy::kBaseline: return "baseline";
    case PushStrategy::kProposed: return "proposed";
    case PushStrategy::kNoAvoidance: return "no-avoidance";
  }
  return "unknown";
}

LocomotionScenarioResult runLocomotionScenario(const LocomotionScenarioOptions& o) {
  if (o.scenario != "step" && o.scenario != "push") throw std::runtime_error("unknown scenario '" + o.scenario + "'");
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
  r.table = RunRecorder(columns(), static_cast<std::size_t>(ticks));
  std::vector<double> row(r.table.columnCount());
  std::array<bool, 2> was_contact{true, true};
  bool commanded = false;
  Pat::Data truth{};
  const auto t0 = std::chrono::steady_clock::now();
  sim->run(*controller, ticks, [&](const PatSimulation& s, const control::TickRecord&) {
    if (o.true_state) controller->overrideState(s.q(), s.v());
    if (!commanded && s.time() >= o.step_start) {
      controller->command({gait::CommandType::kStepInPlace, Eigen::Vector2d::Zero()});
      commanded = true;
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
    for (int f = 0; f < 2; ++f) {
      // Touchdowns are the gait's while it steps: after a safety stop the damped legs fold wherever they fall,
      // which is neither a planned footstep nor a crossing step.
      if (!was_contact[f] && st.in_contact[f] && st.safety == safety::SafetyState::kRunning) {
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
        r.crossing_steps += td.crossed ? 1 : 0;
        r.max_touchdown_error = std::max(r.max_touchdown_error, std::hypot(td.x - td.target_x, td.y - td.target_y));
        r.touchdowns.push_back(td);
      }
      was_contact[f] = st.in_contact[f];
    }
    if (!r.safety_stop && st.safety != safety::SafetyState::kRunning) {
      r.safety_stop = true;
      r.safety_reason = safety::toString(st.fault);
      r.safety_time = s.time();
    }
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
    r.table.addRow(row.data());
    // A stopped or fallen robot teaches nothing more after half a second.
    const bool over = s.fall().fallen() || r.safety_stop;
    const double since = s.fall().fallen() ? s.fall().fallTime() : r.safety_time;
    if (o.on_branch && s.tick() == o.branch_tick && !o.on_branch(*sim)) return false;
    return !(over && s.time() > since + 0.5);
  });
  r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (r.tracking_ticks == 0) {
    r.max_height_error = std::numeric_limits<double>::quiet_NaN();
    r.max_yaw = std::numeric_limits<double>::quiet_NaN();
  }
  r.simulated_time = sim->time();
  r.real_time_factor = r.wall_time > 0.0 ? r.simulated_time / r.wall_time : 0.0;
  r.fallen = sim->fall().fallen();
  r.fall_time = sim->fall().fallTime();
  r.self_collisions = sim->selfCollisions().eventCount();
  r.min_capsule_clearance = sim->selfCollisions().minimumClearance();
  for (int i = 0; i < sim->selfCollisions().storedEvents(); ++i) {
    r.max_penetration = std::max(r.max_penetration, sim->selfCollisions().event(i).max_penetration);
  }
  return r;
}

void writeLocomotionOutputs(const LocomotionScenarioOptions& o, const LocomotionScenarioResult& r,
                            const std::string& folder) {
  std::filesystem::create_directories(folder);
  const std::string base = (std::filesystem::path(folder) / o.scenario).string();
  r.table.writeCsv(base + ".csv");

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
}

}  // namespace rmpwbc::sim

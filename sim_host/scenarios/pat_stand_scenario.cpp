#include "sim_host/scenarios/pat_stand_scenario.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>
#include <vector>

#include "hal/motor/joint_mapping.hpp"
#include "rmpwbc/robots/pat_model.hpp"
#include "sim_host/plot/svg_plot.hpp"
#include "sim_host/simulation/mit_bus_actuation.hpp"
#include "sim_host/simulation/simulation.hpp"
#include "sim_host/stand/joint_pd_stand_controller.hpp"

namespace rmpwbc::sim {
namespace {

using Pat = robots::Pat;
using PatSimulation = Simulation<7, 10, 4, 2>;
static_assert(std::is_same_v<PatSimulation::Description, Pat::DescriptionType>);

std::vector<std::string> columns() {
  std::vector<std::string> c{"t"};
  const char* qn[] = {"px", "py", "pz", "qx", "qy", "qz", "qw"};
  for (const char* n : qn) c.emplace_back(std::string("q_") + n);
  for (int j = 0; j < 6; ++j) c.emplace_back(std::string("q_") + Pat::kDescription.bodies[j + 1].joint_name);
  const char* vn[] = {"vx", "vy", "vz", "wx", "wy", "wz"};
  for (const char* n : vn) c.emplace_back(std::string("v_") + n);
  for (int j = 0; j < 6; ++j) c.emplace_back(std::string("v_") + Pat::kDescription.bodies[j + 1].joint_name);
  for (int j = 0; j < 6; ++j) c.emplace_back(std::string("tau_") + Pat::kDescription.bodies[j + 1].joint_name);
  for (const char* f : {"left", "right"})
    for (const char* a : {"x", "y", "z"}) c.emplace_back(std::string("f_") + f + "_" + a);
  c.emplace_back("self_collision");
  c.emplace_back("fallen");
  return c;
}

}  // namespace

StandScenarioResult runStandScenario(const StandScenarioOptions& o) {
  const auto& d = Pat::kDescription;
  SimulationSettings s;
  s.seed = o.seed;
  s.world.base_box_size = Eigen::Vector3d(0.08, 0.09, 0.30);  // Pat's URDF body box, at the base origin
  std::unique_ptr<JointActuation<6>> actuation;
  if (o.actuation == PatActuation::kMitCan) {
    actuation = std::make_unique<MitBusActuation<6>>(hal::motor::patJointMapping());
  } else {
    actuation = std::make_unique<DirectTorqueActuation<6>>(jointEffortLimits(d), jointGearRatios(d), EncoderSettings{},
                                                           deriveSeed(o.seed, kSeedEncoders));
  }
  PatSimulation sim(d, s, std::move(actuation));

  JointPdStandController<Pat>::Settings cs;
  cs.posture << 0.16, -0.46, 1.2, -0.16, -0.46, 1.2;
  cs.base_height = o.base_height;
  cs.foot_height = d.foot_radius;
  cs.balance = o.balance;
  cs.control_period = s.control_period;
  for (int j = 0; j < 6; ++j) cs.effort_limit[j] = d.bodies[j + 1].effort_limit;
  JointPdStandController<Pat> controller(cs);
  const auto& eq = controller.equilibrium();
  sim.reset(eq.q, PatSimulation::TangentVector::Zero());
  if (o.push_force != 0.0 && o.push_duration > 0.0) {
    const double a = o.push_direction_deg * std::numbers::pi / 180.0;
    sim.addBasePush(BasePush{o.push_force * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0), o.push_start,
                             o.push_duration});
  }

  StandScenarioResult r;
  const std::int64_t ticks = std::llround(o.duration / s.control_period);
  if (o.record) r.table = RunRecorder(columns(), static_cast<std::size_t>(ticks));
  std::vector<double> row(r.table.columnCount());
  r.min_base_height = eq.q[2];
  const double y0 = eq.q[1];
  const auto t0 = std::chrono::steady_clock::now();
  r.ticks = sim.run(controller, ticks, [&](const PatSimulation& sm, const control::TickRecord&) {
    const double z = sm.q()[2];
    r.min_base_height = std::min(r.min_base_height, z);
    if (!sm.fall().fallen()) {
      r.max_height_error = std::max(r.max_height_error, std::abs(z - o.base_height));
      r.max_lateral_excursion = std::max(r.max_lateral_excursion, std::abs(sm.q()[1] - y0));
    }
    if (o.record) {
      std::size_t k = 0;
      row[k++] = sm.time();
      for (int i = 0; i < 13; ++i) row[k++] = sm.q()[i];
      for (int i = 0; i < 12; ++i) row[k++] = sm.v()[i];
      for (int i = 0; i < 6; ++i) row[k++] = sm.appliedTorques()[i];
      for (int f = 0; f < 2; ++f)
        for (int a = 0; a < 3; ++a) row[k++] = sm.footForce(f)[a];
      row[k++] = sm.selfCollisions().inCollision() ? 1.0 : 0.0;
      row[k++] = sm.fall().fallen() ? 1.0 : 0.0;
      r.table.addRow(row.data());
    }
    // Stop a little after a fall: nothing more to learn.
    return !(sm.fall().fallen() && sm.time() > sm.fall().fallTime() + 0.5);
  });
  r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.simulated_time = sim.time();
  r.real_time_factor = r.wall_time > 0.0 ? r.simulated_time / r.wall_time : 0.0;
  r.fallen = sim.fall().fallen();
  r.fall_time = sim.fall().fallTime();
  r.final_base_height = sim.q()[2];
  r.self_collisions = sim.selfCollisions().eventCount();
  r.min_capsule_clearance = sim.selfCollisions().minimumClearance();
  return r;
}

void writeStandOutputs(const StandScenarioOptions& o, const StandScenarioResult& r, const std::string& folder) {
  std::filesystem::create_directories(folder);
  const std::string base = (std::filesystem::path(folder) / "stand").string();
  if (r.table.rowCount() > 0) r.table.writeCsv(base + ".csv");

  JsonSummary j;
  j.set("scenario", std::string("stand"));
  j.set("seed", static_cast<long long>(o.seed));
  j.set("actuation", std::string(o.actuation == PatActuation::kMitCan ? "mit-can" : "direct"));
  j.set("duration_s", o.duration);
  j.set("push_force_n", o.push_force);
  j.set("push_direction_deg", o.push_direction_deg);
  j.set("push_start_s", o.push_start);
  j.set("push_duration_s", o.push_duration);
  j.set("commanded_base_height_m", o.base_height);
  j.set("fallen", r.fallen);
  j.set("fall_time_s", r.fall_time);
  j.set("min_base_height_m", r.min_base_height);
  j.set("max_height_error_m", r.max_height_error);
  j.set("final_base_height_m", r.final_base_height);
  j.set("max_lateral_excursion_m", r.max_lateral_excursion);
  j.set("self_collisions", static_cast<long long>(r.self_collisions));
  j.set("min_capsule_clearance_m", r.min_capsule_clearance);
  j.set("simulated_time_s", r.simulated_time);
  j.set("wall_time_s", r.wall_time);
  j.set("real_time_factor", r.real_time_factor);
  j.set("control_ticks", static_cast<long long>(r.ticks));
  j.write(base + ".json");

  if (r.table.rowCount() > 0) {
    PlotFigure f;
    f.title = "Pat stand, seed " + std::to_string(o.seed) + ", push " + std::to_string(o.push_force) + " N";
    if (o.push_force != 0.0) {
      f.shade_from = o.push_start;
      f.shade_to = o.push_start + o.push_duration;
    }
    PlotSeries z{"base height [m]", {}, {}, "#1f77b4"};
    PlotSeries y{"base lateral position y [m]", {}, {}, "#d62728"};
    const std::size_t ct = r.table.column("t"), cz = r.table.column("q_pz"), cy = r.table.column("q_py");
    for (std::size_t i = 0; i < r.table.rowCount(); ++i) {
      z.x.push_back(r.table.at(i, ct));
      z.y.push_back(r.table.at(i, cz));
      y.x.push_back(r.table.at(i, ct));
      y.y.push_back(r.table.at(i, cy));
    }
    f.panels.push_back(PlotPanel{"base height [m]", {z}, {o.base_height, 0.25}});
    f.panels.push_back(PlotPanel{"lateral position [m]", {y}, {}});
    writeSvg(f, base + ".svg");
  }
}

}  // namespace rmpwbc::sim

#include "sim_host/experiments/self_collision/mc_collision_scaling_outputs.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "firmware/config/strict_number.hpp"
#include "sim_host/plot/svg_scatter.hpp"

namespace rmpwbc::sim::mc {
namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

const char* color(const std::string& m) {
  if (m == "cbf") return "#ff7f0e";
  if (m == "cbf-slack") return "#d62728";
  if (m == "rmp") return "#2ca02c";
  return "#7f7f7f";
}

}  // namespace

InstructionCounts readInstructionCounts(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the instruction counts");
  InstructionCounts out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (n == 1 || line.empty()) continue;  // header
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    std::string why;
    const auto pairs = f.size() == 5 ? config::parseStrictDouble(f[1], why) : std::nullopt;
    const auto per_tick = f.size() == 5 ? config::parseStrictDouble(f[4], why) : std::nullopt;
    if (!pairs || !per_tick) throw std::runtime_error(path + ":" + std::to_string(n) + ": malformed line '" + line + "'");
    out[{f[0], static_cast<int>(*pairs)}] = *per_tick;
  }
  return out;
}

void writeScalingCsv(const std::string& path, const std::vector<ScalingPoint>& points, const InstructionCounts& ic) {
  std::ostringstream o;
  o << "method,pairs,ticks,tick_mean_us,tick_p99_us,tick_max_us,within_activation_mean,cbf_rows_mean,cbf_rows_max,"
       "cbf_active_mean,cbf_active_max,qp_iterations_mean,qp_iterations_max,rmp_leaves_mean,rmp_leaves_max,"
       "failed_ticks,instructions_per_tick\n";
  for (const ScalingPoint& p : points) {
    const auto it = ic.find({p.method, p.pairs});
    o << p.method << "," << p.pairs << "," << p.ticks << "," << num(p.mean_us) << "," << num(p.p99_us) << ","
      << num(p.max_us) << "," << num(p.within_mean) << "," << num(p.rows_mean) << "," << p.rows_max << ","
      << num(p.active_mean) << "," << p.active_max << "," << num(p.iterations_mean) << "," << p.iterations_max << ","
      << num(p.leaves_mean) << "," << p.leaves_max << "," << p.failed_ticks << ","
      << (it == ic.end() ? std::string("") : num(it->second)) << "\n";
  }
  std::ofstream f(path);
  if (!f || !(f << o.str())) throw std::runtime_error("cannot write " + path);
}

void writeScalingSvg(const std::string& path, const std::vector<ScalingPoint>& points, const InstructionCounts& ic,
                     const ScalingTrajectory& traj) {
  XyFigure fig;
  fig.title = "Scaling over the whole " + num(traj.q.size() * traj.control_period) +
              " s manoeuvre (shanks 8 capsules each, closest approach " + num(1e3 * kScalingClearance) +
              " mm; activation distance " + num(kScalingActivation) + " m for CBF rows and RMP leaves)";
  fig.columns = 3;
  fig.panel_width = 440;
  XyPanel wall{"(a) controller tick, wall clock (loaded machine)", "distinct pairs commanded", "us (solid mean, dashed p99)",
               true, true, {}, {}};
  XyPanel count{"(b) instructions per tick (callgrind)", "distinct pairs commanded", "instructions / tick", true, false,
                {}, {}};
  XyPanel qp{"(c) CBF rows, active rows, QP iterations; RMP leaves", "distinct pairs commanded",
             "count (mean over ticks)", true, false, {}, {}};
  for (const char* m : {"cbf", "cbf-slack", "rmp"}) {
    XySeries mean{m, {}, {}, {}, {}, color(m), true, 3.0, false, 1.0};
    XySeries p99{"", {}, {}, {}, {}, color(m), true, 2.0, true, 1.0, true};
    XySeries instr{m, {}, {}, {}, {}, color(m), true, 3.0, false, 1.0};
    XySeries rows{std::string(m) + (std::string(m) == "rmp" ? " live leaves" : " rows"), {}, {}, {}, {}, color(m), true,
                  2.0, true, 1.0, true};
    XySeries active{std::string(m) + " active rows", {}, {}, {}, {}, color(m), true, 3.0, false, 1.0};
    XySeries iter{std::string(m) + " QP iterations", {}, {}, {}, {}, color(m), true, 2.0, false, 0.5};
    for (const ScalingPoint& p : points) {
      if (p.method != m) continue;
      mean.x.push_back(p.pairs);
      mean.y.push_back(p.mean_us);
      p99.x.push_back(p.pairs);
      p99.y.push_back(p.p99_us);
      const auto it = ic.find({p.method, p.pairs});
      if (it != ic.end()) {
        instr.x.push_back(p.pairs);
        instr.y.push_back(it->second);
      }
      rows.x.push_back(p.pairs);
      rows.y.push_back(std::string(m) == "rmp" ? p.leaves_mean : p.rows_mean);
      active.x.push_back(p.pairs);
      active.y.push_back(p.active_mean);
      iter.x.push_back(p.pairs);
      iter.y.push_back(p.iterations_mean);
    }
    wall.series.push_back(mean);
    wall.series.push_back(p99);
    if (!instr.x.empty()) count.series.push_back(instr);
    qp.series.push_back(rows);
    if (std::string(m) != "rmp") {
      qp.series.push_back(active);
      qp.series.push_back(iter);
    }
  }
  if (ic.empty()) count.notes.push_back("no instruction counts given (--instructions)");
  fig.panels = {wall, count, qp};
  writeXySvg(fig, path);
}

}  // namespace rmpwbc::sim::mc

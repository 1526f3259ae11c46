#include "sim_host/experiments/self_collision/mc_collision_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sim_host/plot/svg_plot.hpp"

namespace rmpwbc::sim::mc {

const char* const kCollisionInstanceDefinition =
    "one contiguous interval of physics steps (0.25 ms) during which the capsules of one pair overlap "
    "(clearance < 0, checked after every step by the simulator's own segment distance); two pairs overlapping at "
    "once count as two instances";
const char* const kTrackingErrorDefinition =
    "Euclidean distance between desired and actual foot position at each control tick (1 kHz), averaged over "
    "the ticks of the whole run and over the four feet";

namespace {

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

std::string jsonNumber(double v) { return std::isfinite(v) ? number(v) : std::string("null"); }

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + path);
}

const char* methodColor(CollisionMethod m) {
  switch (m) {
    case CollisionMethod::kNone: return "#7f7f7f";
    case CollisionMethod::kApf: return "#1f77b4";
    case CollisionMethod::kCbf: return "#ff7f0e";
    case CollisionMethod::kRmp: return "#2ca02c";
  }
  return "#000000";
}

constexpr std::array<const char*, kNumFeet> kFootNames{"FR", "FL", "HR", "HL"};
constexpr std::array<const char*, kNumFeet> kFootColors{"#d62728", "#9467bd", "#17becf", "#bcbd22"};

// World top view (looking down on the inverted robot): world x = body x, world y = -body y.
struct TopViewFrame {
  double x0, y0, scale;  // pixel origin (world 0, 0) and pixels per metre
  [[nodiscard]] double px(double x) const { return x0 + scale * x; }
  [[nodiscard]] double py(double y_body) const { return y0 + scale * y_body; }  // world y up = body y down
};

void topViewPanel(std::ostringstream& o, const TopViewFrame& f, const TrialResult* r, const Manoeuvre& m,
                  const std::string& title) {
  // Body box and hips (upright body frame, data sheet).
  o << "<rect x=\"" << f.px(-0.19) << "\" y=\"" << f.py(-0.049) << "\" width=\"" << f.scale * 0.38 << "\" height=\""
    << f.scale * 0.098 << "\" fill=\"#eeeeee\" stroke=\"#999999\"/>\n";
  for (double hx : {0.19, -0.19})
    for (double hy : {0.111, -0.111})
      o << "<circle cx=\"" << f.px(hx) << "\" cy=\"" << f.py(hy) << "\" r=\"4\" fill=\"#555555\"/>\n";
  o << "<text x=\"" << f.px(-0.24) << "\" y=\"" << f.py(-0.15) << "\" font-size=\"12\">" << title << "</text>\n";
  // Desired paths, one cycle.
  std::array<wbc::PointReference, kNumFeet> feet{};
  for (int foot = 0; foot < kNumFeet; ++foot) {
    o << "<polyline fill=\"none\" stroke=\"#888888\" stroke-dasharray=\"3,2\" points=\"";
    for (int k = 0; k <= 64; ++k) {
      manoeuvreFeet(m, m.period * k / 64.0, feet);
      const auto& p = feet[static_cast<std::size_t>(foot)].position;
      o << f.px(p.x()) << "," << f.py(p.y()) << " ";
    }
    o << "\"/>\n";
  }
  if (r == nullptr) return;
  // Actual paths over the last cycle.
  const std::size_t n = r->record.time.size();
  if (n > 0) {
    const double t_end = r->record.time.back();
    for (std::size_t foot = 0; foot < static_cast<std::size_t>(kNumFeet); ++foot) {
      o << "<polyline fill=\"none\" stroke=\"" << kFootColors[foot] << "\" stroke-width=\"1.5\" points=\"";
      for (std::size_t k = 0; k < n; ++k) {
        if (r->record.time[k] < t_end - m.period) continue;
        const auto& p = r->record.actual[k][foot];
        o << f.px(p.x()) << "," << f.py(p.y()) << " ";
      }
      o << "\"/>\n";
    }
  }
  for (const CollisionPoint& c : r->collision_points)
    o << "<circle cx=\"" << f.px(c.point.x()) << "\" cy=\"" << f.py(c.point.y())
      << "\" r=\"3\" fill=\"none\" stroke=\"#ff0000\" stroke-opacity=\"0.5\"/>\n";
}

}  // namespace

void writeSweepCsv(const std::string& path, const std::vector<TrialResult>& results) {
  std::ostringstream o;
  o << "method,alpha,kp,collision_instances,steps_in_collision,max_penetration_m,min_clearance_m,"
       "mean_tracking_error_m,max_tracking_error_m,cbf_infeasible_ticks,cbf_failed_ticks,controller_error_ticks,"
       "ticks,saturated_fraction,mean_tick_us,wall_s\n";
  for (const TrialResult& r : results) {
    o << toString(r.method) << "," << number(r.alpha) << "," << number(2.0 * r.alpha) << "," << r.collision_instances
      << "," << r.steps_in_collision << "," << number(r.max_penetration) << "," << number(r.min_clearance) << ","
      << number(r.mean_tracking_error) << "," << number(r.max_tracking_error) << "," << r.cbf_infeasible_ticks << ","
      << r.cbf_failed_ticks << "," << r.controller_error_ticks << "," << r.ticks << ","
      << number(r.saturated_fraction) << "," << number(r.mean_tick_us) << "," << number(r.wall_seconds) << "\n";
  }
  writeFile(path, o.str());
}

void writeSweepJson(const std::string& path, const CollisionSweep& sweep, const std::vector<TrialResult>& results,
                    double wall_seconds, int threads) {
  const auto pairs = collisionPairs();
  const Manoeuvre& m = sweep.trial.manoeuvre;
  std::ostringstream o;
  o << "{\n  \"experiment\": \"mini_cheetah_high_speed_self_collision\",\n";
  o << "  \"collision_instance\": \"" << kCollisionInstanceDefinition << "\",\n";
  o << "  \"tracking_error\": \"" << kTrackingErrorDefinition << "\",\n";
  o << "  \"gains\": \"CBF a1 = a2 = alpha [1/s]; APF and RMP kp = 2 alpha [m/s^2]\",\n";
  o << "  \"duration_s\": " << number(sweep.trial.duration) << ", \"seed\": " << sweep.trial.seed
    << ", \"control_period_s\": " << number(sweep.trial.control_period)
    << ", \"physics_step_s\": " << number(sweep.trial.physics_step) << ",\n";
  o << "  \"manoeuvre\": {\"period_s\": " << number(m.period) << ", \"cx\": " << number(m.cx) << ", \"cy\": "
    << number(m.cy) << ", \"ax\": " << number(m.ax) << ", \"ay\": " << number(m.ay) << ", \"height\": "
    << number(m.height) << ", \"start_phase\": " << number(m.start_phase) << "},\n";
  o << "  \"pairs\": [";
  for (std::size_t p = 0; p < pairs.size(); ++p)
    o << (p ? ", " : "") << "[\"" << Robot::kDescription.capsules[static_cast<std::size_t>(pairs[p].first)].name
      << "\", \"" << Robot::kDescription.capsules[static_cast<std::size_t>(pairs[p].second)].name << "\"]";
  o << "],\n  \"wall_s\": " << number(wall_seconds) << ", \"threads\": " << threads << ",\n  \"trials\": [\n";
  for (std::size_t i = 0; i < results.size(); ++i) {
    const TrialResult& r = results[i];
    o << "    {\"method\": \"" << toString(r.method) << "\", \"alpha\": " << number(r.alpha)
      << ", \"kp\": " << number(2.0 * r.alpha) << ", \"collision_instances\": " << r.collision_instances
      << ", \"mean_tracking_error_m\": " << jsonNumber(r.mean_tracking_error)
      << ", \"max_tracking_error_m\": " << jsonNumber(r.max_tracking_error)
      << ", \"max_penetration_m\": " << jsonNumber(r.max_penetration)
      << ", \"steps_in_collision\": " << r.steps_in_collision << ", \"cbf_infeasible_ticks\": " << r.cbf_infeasible_ticks
      << ", \"cbf_failed_ticks\": " << r.cbf_failed_ticks << ", \"controller_error_ticks\": " << r.controller_error_ticks
      << ", \"ticks\": " << r.ticks << ", \"saturated_fraction\": " << jsonNumber(r.saturated_fraction)
      << ", \"mean_tick_us\": " << jsonNumber(r.mean_tick_us) << ", \"instances_per_pair\": [";
    for (std::size_t p = 0; p < r.instances_per_pair.size(); ++p) o << (p ? ", " : "") << r.instances_per_pair[p];
    o << "]}" << (i + 1 < results.size() ? "," : "") << "\n";
  }
  o << "  ]\n}\n";
  writeFile(path, o.str());
}

void writeFig6Svg(const std::string& path, const CollisionSweep& sweep, const std::vector<TrialResult>& results) {
  PlotFigure fig;
  fig.title = "Mini Cheetah high-speed self-collision (Fig. 6): " + number(sweep.trial.duration) +
              " s per trial; dashed: none (no avoidance)";
  fig.x_label = "log10(alpha [1/s])   (Kp = 2 alpha)";
  PlotPanel collisions;
  collisions.y_label = "(a) collision instances";
  PlotPanel tracking;
  tracking.y_label = "(b) mean tracking error [mm]";
  for (CollisionMethod m : sweep.methods) {
    PlotSeries c{toString(m), {}, {}, methodColor(m)};
    PlotSeries e{toString(m), {}, {}, methodColor(m)};
    for (const TrialResult& r : results) {
      if (r.method != m || !(r.alpha > 0.0)) continue;
      c.x.push_back(std::log10(r.alpha));
      c.y.push_back(static_cast<double>(r.collision_instances));
      e.x.push_back(std::log10(r.alpha));
      e.y.push_back(1000.0 * r.mean_tracking_error);
    }
    collisions.series.push_back(c);
    tracking.series.push_back(e);
  }
  // "none" has no gain: a dashed reference line at its value.
  for (const TrialResult& r : results) {
    if (r.method != CollisionMethod::kNone) continue;
    collisions.reference_lines.push_back(static_cast<double>(r.collision_instances));
    tracking.reference_lines.push_back(1000.0 * r.mean_tracking_error);
  }
  fig.panels = {collisions, tracking};
  fig.panel_height = 260;
  writeSvg(fig, path);
}

void writeTopViewSvg(const std::string& path, const std::vector<const TrialResult*>& trials, const Manoeuvre& m) {
  const int cols = std::max<int>(1, std::min<int>(2, static_cast<int>(trials.size())));
  const int rows = std::max<int>(1, (static_cast<int>(trials.size()) + cols - 1) / cols);
  const double pw = 420.0;
  const double ph = 300.0;
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << pw * cols << "\" height=\"" << ph * rows + 40
    << "\" font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"10\" y=\"18\" font-size=\"13\">Top view (Fig. 5): inverted Mini Cheetah seen from above its feet; "
       "dashed desired paths, coloured actual paths of the last cycle (FR red, FL purple, HR cyan, HL olive), red "
       "circles every collision instance</text>\n";
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const double ox = pw * static_cast<double>(static_cast<int>(i) % cols);
    const double oy = 40.0 + ph * static_cast<double>(static_cast<int>(i) / cols);
    o << "<rect x=\"" << ox + 4 << "\" y=\"" << oy + 4 << "\" width=\"" << pw - 8 << "\" height=\"" << ph - 8
      << "\" fill=\"none\" stroke=\"#cccccc\"/>\n";
    const TopViewFrame f{ox + pw / 2.0, oy + ph / 2.0, 750.0};
    const TrialResult* r = trials[i];
    char title[160];
    std::snprintf(title, sizeof title, "%s%s: %lld instances, tracking error %.1f mm", toString(r->method),
                  r->method == CollisionMethod::kNone ? "" : (" alpha " + number(r->alpha)).c_str(),
                  static_cast<long long>(r->collision_instances), 1000.0 * r->mean_tracking_error);
    topViewPanel(o, f, r, m, title);
  }
  o << "</svg>\n";
  writeFile(path, o.str());
}

void writeManoeuvreSvg(const std::string& path, const Manoeuvre& m) {
  PlotFigure fig;
  fig.title = "The manoeuvre: desired feet, upright body frame, two cycles of " + number(m.period) +
              " s (x: FL over FR, HL over HR; y: HL over FL, HR over FR)";
  PlotPanel px{"x [m]", {}, {}, false};
  PlotPanel py{"y [m]", {}, {}, false};
  std::array<wbc::PointReference, kNumFeet> feet{};
  for (std::size_t foot = 0; foot < static_cast<std::size_t>(kNumFeet); ++foot) {
    PlotSeries sx{kFootNames[foot], {}, {}, kFootColors[foot]};
    PlotSeries sy{kFootNames[foot], {}, {}, kFootColors[foot]};
    for (int k = 0; k <= 200; ++k) {
      const double t = 2.0 * m.period * k / 200.0;
      manoeuvreFeet(m, t, feet);
      sx.x.push_back(t);
      sx.y.push_back(feet[foot].position.x());
      sy.x.push_back(t);
      sy.y.push_back(feet[foot].position.y());
    }
    px.series.push_back(sx);
    py.series.push_back(sy);
  }
  fig.panels = {px, py};
  writeSvg(fig, path);
}

void printSweepTable(std::FILE* out, const CollisionSweep& sweep, const std::vector<TrialResult>& results) {
  std::fprintf(out, "collision instances / mean tracking error [mm] (CBF: infeasible QP ticks of %lld)\n",
               results.empty() ? 0LL : static_cast<long long>(results.front().ticks));
  for (const TrialResult& r : results)
    if (r.method == CollisionMethod::kNone)
      std::fprintf(out, "none (no avoidance): %lld / %.1f mm\n", static_cast<long long>(r.collision_instances),
                   1000.0 * r.mean_tracking_error);
  std::fprintf(out, "%10s %8s", "alpha", "Kp");
  for (CollisionMethod m : sweep.methods) std::fprintf(out, " %22s", toString(m));
  std::fprintf(out, "\n");
  for (double a : sweep.alphas) {
    std::fprintf(out, "%10g %8g", a, 2.0 * a);
    for (CollisionMethod m : sweep.methods) {
      for (const TrialResult& r : results) {
        if (r.method != m || r.alpha != a) continue;
        char cell[64];
        if (m == CollisionMethod::kCbf)
          std::snprintf(cell, sizeof cell, "%lld / %.1f (inf %lld)", static_cast<long long>(r.collision_instances),
                        1000.0 * r.mean_tracking_error, static_cast<long long>(r.cbf_infeasible_ticks + r.cbf_failed_ticks));
        else
          std::snprintf(cell, sizeof cell, "%lld / %.1f", static_cast<long long>(r.collision_instances),
                        1000.0 * r.mean_tracking_error);
        std::fprintf(out, " %22s", cell);
      }
    }
    std::fprintf(out, "\n");
  }
}

void writeTrialCsv(const std::string& path, const TrialResult& r) {
  std::ostringstream o;
  o << "t";
  for (const char* f : kFootNames) o << "," << f << "_des_x," << f << "_des_y," << f << "_des_z," << f << "_x," << f
                                     << "_y," << f << "_z";
  o << ",min_clearance\n";
  for (std::size_t k = 0; k < r.record.time.size(); ++k) {
    o << number(r.record.time[k]);
    for (std::size_t f = 0; f < static_cast<std::size_t>(kNumFeet); ++f) {
      const auto& d = r.record.desired[k][f];
      const auto& a = r.record.actual[k][f];
      o << "," << number(d.x()) << "," << number(d.y()) << "," << number(d.z()) << "," << number(a.x()) << ","
        << number(a.y()) << "," << number(a.z());
    }
    o << "," << number(r.record.min_clearance[k]) << "\n";
  }
  writeFile(path, o.str());
}

std::string trialSummary(const TrialResult& r) {
  const std::string method = toString(r.method);
  const std::string variant =
      r.method == CollisionMethod::kCbf && r.params.cbf_slack.enabled ? std::string("cbf-slack") : method;
  char b[640];
  std::snprintf(b, sizeof b,
                "%s (%s; torque limits %s): %lld collision instances (%lld steps in collision = %.1f ms, deepest "
                "%.4f m), tracking error mean %.2f mm max %.2f mm, CBF infeasible ticks %lld, failed %lld, relaxed "
                "%lld, controller errors %lld, ticks with a clamped torque %.1f%%, motor-limited ticks %lld, "
                "controller tick %.1f us, %.2f s wall",
                method.c_str(), settingText(variant, r.params).c_str(), collision::toString(r.params.torque_limits),
                static_cast<long long>(r.collision_instances), static_cast<long long>(r.steps_in_collision),
                1e3 * r.time_in_collision, r.max_penetration, 1000.0 * r.mean_tracking_error,
                1000.0 * r.max_tracking_error, static_cast<long long>(r.cbf_infeasible_ticks),
                static_cast<long long>(r.cbf_failed_ticks), static_cast<long long>(r.cbf_relaxed_ticks),
                static_cast<long long>(r.controller_error_ticks), 100.0 * r.saturated_fraction,
                static_cast<long long>(r.motor_limited_ticks), r.mean_tick_us, r.wall_seconds);
  return b;
}

}  // namespace rmpwbc::sim::mc

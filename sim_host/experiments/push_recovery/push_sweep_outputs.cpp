#include "sim_host/experiments/push_recovery/push_sweep_outputs.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "sim_host/experiments/push_recovery/push_sweep_figures.hpp"
#include "sim_host/plot/svg_plot.hpp"

namespace rmpwbc::sim {
namespace {

// Nine significant digits: exact for the forces, directions and push times of a sweep, short enough to read.
std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

std::string jsonNumber(double v) { return std::isfinite(v) ? number(v) : std::string("null"); }
std::string jsonNumber(const std::optional<double>& v) { return v ? jsonNumber(*v) : std::string("null"); }

std::string jsonString(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      o += b;
    } else {
      o += c;
    }
  }
  return o + "\"";
}

template <typename T, typename Format>
std::string jsonArray(const std::vector<T>& values, Format format) {
  std::string o = "[";
  for (std::size_t i = 0; i < values.size(); ++i) o += (i > 0 ? ", " : "") + format(values[i]);
  return o + "]";
}

std::string percent(const std::optional<double>& v) {
  if (!v) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.2f%%", 100.0 * *v);
  return b;
}

std::string padRight(std::string s, std::size_t width) {
  if (s.size() < width) s.append(width - s.size(), ' ');
  return s;
}

std::string padLeft(const std::string& s, std::size_t width) {
  return s.size() < width ? std::string(width - s.size(), ' ') + s : s;
}

// Strategy -> object of one value per strategy, e.g. {"baseline": 0.5, "proposed": 0.7}.
template <typename Value>
std::string perStrategy(const PushSweep& sweep, Value value) {
  std::string o = "{";
  for (std::size_t s = 0; s < sweep.strategies.size(); ++s) {
    o += (s > 0 ? ", " : "") + jsonString(toString(sweep.strategies[s])) + ": " + value(s);
  }
  return o + "}";
}

std::string groupJson(const PushSweep& sweep, const PushSweepGroupSummary& g, const std::string& indent) {
  std::ostringstream o;
  o << "{\n"
    << indent << "  \"group\": " << jsonString(g.label) << ",\n"
    << indent << "  \"trials\": "
    << perStrategy(sweep, [&](std::size_t s) { return std::to_string(g.strategies[s].trials); }) << ",\n"
    << indent << "  \"successes\": "
    << perStrategy(sweep, [&](std::size_t s) { return std::to_string(g.strategies[s].successes); }) << ",\n"
    << indent << "  \"success_rate\": "
    << perStrategy(sweep, [&](std::size_t s) { return jsonNumber(g.strategies[s].rate()); });
  if (g.paired) {
    o << ",\n"
      << indent << "  \"both_succeed\": " << g.both_succeed << ",\n"
      << indent << "  \"eta_b_given_p\": " << jsonNumber(g.eta_b_given_p) << ",\n"
      << indent << "  \"eta_p_given_b\": " << jsonNumber(g.eta_p_given_b) << ",\n"
      << indent << "  \"improvement\": " << jsonNumber(g.improvement);
  }
  o << "\n" << indent << "}";
  return o.str();
}

std::string strategyColor(PushStrategy s) {
  switch (s) {
    case PushStrategy::kBaseline: return "#d62728";  // the paper's red
    case PushStrategy::kProposed: return "#2ca02c";  // the paper's green
    case PushStrategy::kNoAvoidance: return "#9467bd";
  }
  return "#000000";
}

}  // namespace

const char* pushSweepCsvHeader() {
  return "strategy,force_n,direction_deg,instant,push_time_s,seed,success,fallen,fall_time_s,safety_stop,"
         "collisions,crossing_steps,max_penetration_m";
}

std::string pushSweepCsvRow(const PushTrialResult& r) {
  const PushTrial& t = r.trial;
  std::ostringstream out;
  out << toString(t.strategy) << ',' << number(t.force) << ',' << number(t.direction_deg) << ','
      << toString(t.instant) << ',' << number(t.push_time) << ',' << t.seed << ',' << (r.success ? 1 : 0) << ','
      << (r.fallen ? 1 : 0) << ',' << number(r.fall_time) << ',' << (r.safety_stop ? 1 : 0) << ',' << r.collisions
      << ',' << r.crossing_steps << ',' << number(r.max_penetration);
  return out.str();
}

void writePushSweepCsv(const std::vector<PushTrialResult>& results, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot open '" + path + "' for writing");
  out << pushSweepCsvHeader() << '\n';
  for (const PushTrialResult& r : results) out << pushSweepCsvRow(r) << '\n';
  if (!out) throw std::runtime_error("error while writing '" + path + "'");
}

void writePushSweepJson(const PushSweepPlan& plan, const PushSweepSummary& summary, const PushSweepRunInfo& info,
                        const std::string& path) {
  const PushSweep& sweep = plan.sweep;
  auto num = [](double v) { return jsonNumber(v); };
  std::ostringstream o;
  o << "{\n"
    << "  \"experiment\": \"push-recovery sweep (paper: Push recovery, Table I, Fig. 4(c))\",\n"
    << "  \"config\": " << jsonString(plan.config_path) << ",\n"
    << "  \"parameters\": {\n"
    << "    \"forces_n\": " << jsonArray(sweep.forces, num) << ",\n"
    << "    \"directions_deg\": " << jsonArray(sweep.directions_deg, num) << ",\n"
    << "    \"instants\": [";
  for (std::size_t i = 0; i < sweep.instants.size(); ++i) {
    const PushInstant instant = sweep.instants[i];
    o << (i > 0 ? ", " : "") << "{\"name\": " << jsonString(toString(instant))
      << ", \"push_time_s\": " << jsonNumber(plan.instant_times[static_cast<std::size_t>(instant)])
      << ", \"phase\": " << jsonString(describePushInstant(instant, plan.gait)) << "}";
  }
  o << "],\n"
    << "    \"strategies\": "
    << jsonArray(sweep.strategies, [](PushStrategy s) { return jsonString(toString(s)); }) << ",\n"
    << "    \"seeds\": " << sweep.seeds << ",\n"
    << (sweep.first_seed != 1 ? "    \"first_seed\": " + std::to_string(sweep.first_seed) + ",\n" : std::string())
    << "    \"push_duration_s\": " << jsonNumber(sweep.push_duration) << ",\n"
    << "    \"evaluation_window_s\": " << jsonNumber(sweep.evaluation_window) << ",\n"
    << "    \"cycle_after_s\": " << jsonNumber(sweep.cycle_after) << ",\n"
    << "    \"gait_period_s\": " << jsonNumber(plan.gait.period) << ",\n"
    << "    \"state\": " << jsonString(sweep.true_state ? "true" : "estimated") << ",\n"
    // Walking pushes only: a stepping-in-place sweep's file stays as it was.
    << (sweep.walk_vx != 0.0 ? "    \"walk_vx_mps\": " + jsonNumber(sweep.walk_vx) +
                                   ",\n    \"motion\": \"walking forward at walk_vx_mps (body frame) from the start\",\n"
                             : std::string())
    << "    \"failure\": \"base below 0.25 m, a leg collision or a safety stop before the window ends\"\n"
    << "  },\n"
    << "  \"trials\": " << plan.trials.size() << ",\n"
    << "  \"threads\": " << info.threads << ",\n"
    << "  \"wall_time_s\": " << jsonNumber(info.wall_time) << ",\n"
    << "  \"summary\": {\n"
    << "    \"all\": " << groupJson(sweep, summary.all, "    ") << ",\n"
    << "    \"per_instant\": [";
  for (std::size_t i = 0; i < summary.per_instant.size(); ++i) {
    o << (i > 0 ? ", " : "") << groupJson(sweep, summary.per_instant[i], "      ");
  }
  o << "],\n"
    << "    \"success_rate_vs_force\": {\n"
    << "      \"forces_n\": " << jsonArray(sweep.forces, num) << ",\n"
    << "      \"all\": "
    << perStrategy(sweep, [&](std::size_t s) { return jsonArray(summary.rate_by_force_all[s], num); });
  for (std::size_t i = 0; i < sweep.instants.size(); ++i) {
    o << ",\n      " << jsonString(toString(sweep.instants[i])) << ": "
      << perStrategy(sweep, [&](std::size_t s) { return jsonArray(summary.rate_by_force[i][s], num); });
  }
  o << "\n    }\n  }\n}\n";
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot open '" + path + "' for writing");
  out << o.str();
  if (!out) throw std::runtime_error("error while writing '" + path + "'");
}

void writePushSweepSvg(const PushSweepPlan& plan, const PushSweepSummary& summary, const std::string& path) {
  const PushSweep& sweep = plan.sweep;
  PlotFigure f;
  const std::size_t per_point = sweep.directions_deg.size() * static_cast<std::size_t>(sweep.seeds);
  f.title = "Pat push recovery: success rate vs push force (" + std::to_string(per_point) +
            (per_point == 1 ? " push" : " pushes") + " per point, " +
            number(1000.0 * sweep.push_duration) + " ms)";
  f.x_label = "push force [N]";
  for (std::size_t i = 0; i < sweep.instants.size(); ++i) {
    const PushInstant instant = sweep.instants[i];
    PlotPanel panel;
    panel.y_label = std::string(toString(instant)) + " success [%]";
    // 0 and 100 % as reference lines pin every panel to the same scale.
    panel.reference_lines = {0.0, 100.0};
    panel.legend_above = true;  // low forces sit at 100 %, right under an inside legend
    // A series without points is only a legend entry: it names the phase in the panel.
    panel.series.push_back(PlotSeries{std::string(toString(instant)) + ": " + describePushInstant(instant, plan.gait),
                                      {}, {}, "#000000"});
    for (std::size_t s = 0; s < sweep.strategies.size(); ++s) {
      PlotSeries series;
      series.label = toString(sweep.strategies[s]);
      series.color = strategyColor(sweep.strategies[s]);
      series.x = sweep.forces;
      for (double rate : summary.rate_by_force[i][s]) series.y.push_back(100.0 * rate);
      panel.series.push_back(series);
    }
    f.panels.push_back(panel);
  }
  writeSvg(f, path);
}

void writePushSweepOutputs(const PushSweepPlan& plan, const std::vector<PushTrialResult>& results,
                           const PushSweepSummary& summary, const PushSweepRunInfo& info, const std::string& folder) {
  std::filesystem::create_directories(folder);
  const std::filesystem::path base(folder);
  writePushSweepCsv(results, (base / "sweep.csv").string());
  writePushSweepJson(plan, summary, info, (base / "sweep.json").string());
  writePushSweepSvg(plan, summary, (base / "sweep.svg").string());
  // Fig. 4(c): one polar plot per instant; the paper comparisons as text.
  for (PushInstant instant : plan.sweep.instants) {
    writePushSweepPolarSvg(plan, results, instant, (base / ("sweep_polar_" + std::string(toString(instant)) + ".svg")).string());
  }
  {
    std::ofstream text((base / "sweep_vs_paper.md").string());
    if (plan.sweep.walk_vx != 0.0) {
      text << "Pushes while walking forward at " << number(plan.sweep.walk_vx)
           << " m/s (pat-sim sweep --walk-vx; the paper's pushes are while stepping in place).\n\n";
    }
    text << formatPaperComparison(plan, summary) << "\n```\n"
         << formatMatchedDifficulty(matchedDifficulty(plan, results)) << "```\n";
    if (!text) throw std::runtime_error("cannot write " + (base / "sweep_vs_paper.md").string());
  }
  if (const std::vector<Fig4bRow> cases = fig4bCases(results); !cases.empty()) {
    std::ofstream text((base / "sweep_fig4b.md").string());
    text << "The paper's Fig. 4(b) case per push (seeds): the baseline fails without crossing, no-avoidance crosses "
            "and collides, the proposed strategy crosses without a collision and recovers.\n\n"
         << formatFig4bCases(cases);
    if (!text) throw std::runtime_error("cannot write " + (base / "sweep_fig4b.md").string());
  }
  // The configuration exactly as the trials read it: the source tree's file may have moved on since.
  const std::string config_copy = (base / "sweep.cfg").string();
  std::ofstream out(config_copy, std::ios::binary);
  out << plan.config_text;
  if (!out) throw std::runtime_error("cannot write '" + config_copy + "'");
}

std::string formatPushSweepTable(const PushSweepPlan& plan, const PushSweepSummary& summary) {
  const PushSweep& sweep = plan.sweep;
  const bool paired = summary.all.paired;
  std::ostringstream o;
  constexpr std::size_t kLabel = 8, kPhase = 33, kTime = 9, kColumn = 13;
  o << padRight("instant", kLabel) << padRight("phase", kPhase) << padLeft("push at", kTime);
  if (paired) o << padLeft("eta_b|p", kColumn) << padLeft("eta_p|b", kColumn);
  for (PushStrategy s : sweep.strategies) o << padLeft(std::string(toString(s)) + " SR", kColumn + 3);
  if (paired) o << padLeft("improvement", kColumn + 1);
  o << "\n";
  auto row = [&](const PushSweepGroupSummary& g, const std::string& phase, const std::string& time) {
    o << padRight(g.label, kLabel) << padRight(phase, kPhase) << padLeft(time, kTime);
    if (paired) o << padLeft(percent(g.eta_b_given_p), kColumn) << padLeft(percent(g.eta_p_given_b), kColumn);
    for (const StrategyTally& t : g.strategies) o << padLeft(percent(t.rate()), kColumn + 3);
    if (paired) o << padLeft(percent(g.improvement), kColumn + 1);
    o << "\n";
  };
  for (std::size_t i = 0; i < sweep.instants.size(); ++i) {
    const PushInstant instant = sweep.instants[i];
    char t[32];
    std::snprintf(t, sizeof t, "%.3f s", plan.instant_times[static_cast<std::size_t>(instant)]);
    row(summary.per_instant[i], describePushInstant(instant, plan.gait), t);
  }
  row(summary.all, "all instants", "");

  o << "\nsuccess rate by push force (all instants, " << sweep.directions_deg.size() << " directions x "
    << sweep.seeds << (sweep.seeds == 1 ? " seed" : " seeds") << " per instant)\n"
    << padLeft("force [N]", 10);
  for (PushStrategy s : sweep.strategies) o << padLeft(toString(s), kColumn + 1);
  o << "\n";
  for (std::size_t f = 0; f < sweep.forces.size(); ++f) {
    o << padLeft(number(sweep.forces[f]), 10);
    for (std::size_t s = 0; s < sweep.strategies.size(); ++s) {
      o << padLeft(percent(summary.rate_by_force_all[s][f]), kColumn + 1);
    }
    o << "\n";
  }
  return o.str();
}

}  // namespace rmpwbc::sim

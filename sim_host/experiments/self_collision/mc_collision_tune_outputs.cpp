#include "sim_host/experiments/self_collision/mc_collision_tune_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "sim_host/experiments/self_collision/mc_collision_outputs.hpp"
#include "sim_host/plot/svg_scatter.hpp"

namespace rmpwbc::sim::mc {
namespace {

std::string num(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char b[48];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}
// `decimals` after the point, for tables.
std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return num(v);
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}
std::string json(double v) { return std::isfinite(v) ? num(v) : std::string("null"); }

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + path);
}

double timeMs(const TrialResult& r) { return 1e3 * r.time_in_collision; }
double timePercent(const TrialResult& r) { return r.duration > 0 ? 100.0 * r.time_in_collision / r.duration : 0.0; }
double instances(const TrialResult& r) { return static_cast<double>(r.collision_instances); }
double instancesPerSecond(const TrialResult& r) {
  return r.duration > 0 ? static_cast<double>(r.collision_instances) / r.duration : 0.0;
}
double depthMm(const TrialResult& r) { return 1e3 * r.max_penetration; }
double errorMm(const TrialResult& r) { return 1e3 * r.mean_tracking_error; }
double maxErrorMm(const TrialResult& r) { return 1e3 * r.max_tracking_error; }
double saturation(const TrialResult& r) { return static_cast<double>(r.saturation_ticks); }
double motorLimited(const TrialResult& r) { return static_cast<double>(r.motor_limited_ticks); }
double infeasible(const TrialResult& r) { return static_cast<double>(r.cbf_infeasible_ticks + r.cbf_failed_ticks); }
double relaxed(const TrialResult& r) { return static_cast<double>(r.cbf_relaxed_ticks); }

const char* variantColor(const std::string& v) {
  if (v == "none") return "#7f7f7f";
  if (v == "apf") return "#1f77b4";
  if (v == "cbf") return "#ff7f0e";
  if (v == "cbf-slack") return "#d62728";
  if (v == "rmp") return "#2ca02c";
  if (v == "rmp-fixed-metric") return "#9467bd";
  return "#000000";
}

std::string pm(const Spread& s, int decimals) { return fixed(s.mean, decimals) + " ± " + fixed(s.sd, decimals); }

const HeldOutRow* findRow(const TuneReport& rep, const std::string& variant, const std::string& purpose,
                          double period = std::numeric_limits<double>::quiet_NaN()) {
  for (const HeldOutRow& row : rep.held_out)
    if (row.variant == variant && row.purpose == purpose && (std::isnan(period) || row.period == period)) return &row;
  return nullptr;
}

const Candidate& chosen(const TuneReport& rep, const VariantChoice& c) {
  return rep.candidates[static_cast<std::size_t>(c.selected)];
}

std::string tableRow(const HeldOutRow& row) {
  const Spread t = spreadOf(row.runs, timeMs), n = spreadOf(row.runs, instances), d = spreadOf(row.runs, depthMm),
               e = spreadOf(row.runs, errorMm), m = spreadOf(row.runs, maxErrorMm),
               s = spreadOf(row.runs, saturation), mot = spreadOf(row.runs, motorLimited),
               inf = spreadOf(row.runs, infeasible), rel = spreadOf(row.runs, relaxed);
  std::ostringstream o;
  o << "| " << row.variant << " | " << pm(t, 1) << " (max " << fixed(t.max, 1) << ") | " << pm(n, 1)
    << " | " << fixed(d.mean, 1) << " (max " << fixed(d.max, 1) << ") | " << pm(e, 2) << " ["
     << fixed(e.min, 2) << ", " << fixed(e.max, 2) << "] | " << fixed(m.mean, 1) << " | " << fixed(s.mean, 0)
    << " / " << fixed(mot.mean, 0) << " | " << fixed(inf.mean, 0) << " / " << fixed(rel.mean, 0) << " |\n";
  return o.str();
}

const char* kTableHeader =
    "| variant | time in collision [ms] mean ± sd (max) | instances mean ± sd | deepest [mm] mean (max) | mean "
    "tracking error [mm] mean ± sd [min, max] | max tracking error [mm] (mean) | torque-saturation ticks: controller clamped / motor envelope cut (mean) | "
    "infeasible / relaxed QP ticks (mean) |\n|---|---|---|---|---|---|---|---|\n";

}  // namespace

Spread spreadOf(const std::vector<TrialResult>& runs, double (*metric)(const TrialResult&)) {
  Spread s;
  if (runs.empty()) return s;
  s.min = std::numeric_limits<double>::infinity();
  s.max = -s.min;
  double sum = 0.0;
  for (const TrialResult& r : runs) {
    const double v = metric(r);
    sum += v;
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
  }
  s.mean = sum / static_cast<double>(runs.size());
  if (runs.size() > 1) {
    double sq = 0.0;
    for (const TrialResult& r : runs) sq += (metric(r) - s.mean) * (metric(r) - s.mean);
    s.sd = std::sqrt(sq / static_cast<double>(runs.size() - 1));
  }
  return s;
}

void writeTuneCandidatesCsv(const std::string& path, const TuneReport& rep) {
  std::ostringstream o;
  o << "candidate,variant,stage";
  for (const ParamKey& k : methodParamKeys()) o << "," << k.key;
  o << ",seeds,collision_time_mean_s,collision_time_max_s,mean_tracking_error_m,max_tracking_error_m,"
       "max_penetration_m,instances_mean,collision_free,on_front,selected\n";
  for (std::size_t i = 0; i < rep.candidates.size(); ++i) {
    const Candidate& c = rep.candidates[i];
    const CandidateScore& s = rep.scores[i];
    bool front = false, selected = false;
    for (const VariantChoice& v : rep.choices) {
      if (v.selected == static_cast<int>(i)) selected = true;
      if (std::find(v.front.begin(), v.front.end(), static_cast<int>(i)) != v.front.end()) front = true;
    }
    o << i << "," << c.variant << "," << c.stage;
    for (const ParamKey& k : methodParamKeys()) o << "," << methodParamText(c.params, k.key);
    o << "," << s.seeds << "," << num(s.collision_time_mean) << "," << num(s.collision_time_max) << ","
      << num(s.tracking_error_mean) << "," << num(s.tracking_error_max) << "," << num(s.max_penetration) << ","
      << num(s.instances_mean) << "," << (s.collision_free ? 1 : 0) << "," << (front ? 1 : 0) << ","
      << (selected ? 1 : 0) << "\n";
  }
  writeFile(path, o.str());
}

void writeHeldOutRunsCsv(const std::string& path, const TuneReport& rep) {
  std::ostringstream o;
  o << "variant,purpose,change,torque_limits,period_s,alpha,seed,duration_s,collision_instances,time_in_collision_s,"
       "pair_time_in_collision_s,max_penetration_m,mean_tracking_error_m,max_tracking_error_m,"
       "mean_error_FR_m,mean_error_FL_m,mean_error_HR_m,mean_error_HL_m,max_error_FR_m,max_error_FL_m,"
       "max_error_HR_m,max_error_HL_m,saturation_ticks,motor_limited_ticks,torque_projected_ticks,"
       "cbf_infeasible_ticks,cbf_failed_ticks,cbf_relaxed_ticks,mean_cbf_rows,max_cbf_rows,mean_cbf_active,"
       "max_cbf_active,mean_qp_iterations,max_qp_iterations,controller_error_ticks,ticks\n";
  for (const HeldOutRow& row : rep.held_out)
    for (const TrialResult& r : row.runs) {
      o << row.variant << "," << row.purpose << ",\"" << row.change << "\"," << collision::toString(r.params.torque_limits) << ","
        << num(r.period) << "," << num(row.alpha) << "," << r.seed << "," << num(r.duration) << ","
        << r.collision_instances << "," << num(r.time_in_collision) << "," << num(r.pair_time_in_collision) << ","
        << num(r.max_penetration) << "," << num(r.mean_tracking_error) << "," << num(r.max_tracking_error);
      for (double e : r.mean_tracking_error_per_foot) o << "," << num(e);
      for (double e : r.max_tracking_error_per_foot) o << "," << num(e);
      o << "," << r.saturation_ticks << "," << r.motor_limited_ticks << "," << r.torque_projected_ticks << ","
        << r.cbf_infeasible_ticks << "," << r.cbf_failed_ticks << "," << r.cbf_relaxed_ticks << ","
        << num(r.mean_cbf_rows) << "," << r.max_cbf_rows << "," << num(r.mean_cbf_active) << "," << r.max_cbf_active
        << "," << num(r.mean_qp_iterations) << "," << r.max_qp_iterations << "," << r.controller_error_ticks << ","
        << r.ticks << "\n";
    }
  writeFile(path, o.str());
}

void writeTunedTableMarkdown(const std::string& path, const TuneReport& rep, const std::string& command) {
  std::ostringstream o;
  const TuneSpec& sp = rep.spec;
  o << "# Mini Cheetah self-collision: tuned APF / CBF / RMP on held-out seeds\n\n";
  o << "Produced by `" << command << "` (" << fixed(rep.tuning_wall_seconds, 0) << " s tuning + "
    << fixed(rep.held_out_wall_seconds, 0) << " s held-out on " << rep.threads << " threads).\n\n";
  o << "Training seeds " << rep.training_seeds.front() << ".." << rep.training_seeds.back() << " ("
    << num(sp.tune_duration) << " s each), held-out seeds " << rep.held_out_seeds.front() << ".."
    << rep.held_out_seeds.back() << " (" << num(sp.eval_duration)
    << " s each). Torque limits known to all methods while tuning. A seed varies: initial joint angles +-"
    << num(rep.spec.variation.joint_angle) << " rad and rates +-" << num(rep.spec.variation.joint_rate)
    << " rad/s, sensor noise sd " << num(rep.spec.variation.sensor_angle_noise) << " rad / "
    << num(rep.spec.variation.sensor_rate_noise) << " rad/s, start phase +-" << num(rep.spec.variation.phase)
    << " rad, amplitude x(1 +- " << num(rep.spec.variation.amplitude) << ").\n\n";
  o << "Selection rule: among the candidates with zero time in collision on every training seed, the lowest mean "
       "tracking error; if none is collision-free, the knee of the Pareto front (collision time vs tracking error, "
       "both scaled to [0, 1] over the front, closest to the origin).\n\n";
  o << "## Chosen settings\n\n| variant | candidates | rule | setting |\n|---|---|---|---|\n";
  for (const VariantChoice& c : rep.choices)
    o << "| " << c.variant << " | " << c.candidates.size() << " | " << c.rule << " | "
      << settingText(c.variant, chosen(rep, c).params) << " |\n";
  o << "\n## Held-out, torque limits known to all methods (period " << num(sp.trial.manoeuvre.period) << " s, "
    << rep.held_out_seeds.size() << " seeds)\n\n"
    << kTableHeader;
  for (const VariantChoice& c : rep.choices)
    if (const HeldOutRow* row = findRow(rep, c.variant, "main")) o << tableRow(*row);
  o << "\nMean tracking error per foot [mm] (FR FL HR HL), same runs:\n\n| variant | FR | FL | HR | HL |\n|---|---|---|---|---|\n";
  for (const VariantChoice& c : rep.choices)
    if (const HeldOutRow* row = findRow(rep, c.variant, "main")) {
      o << "| " << c.variant;
      for (std::size_t f = 0; f < static_cast<std::size_t>(kNumFeet); ++f) {
        double sum = 0.0;
        for (const TrialResult& r : row->runs) sum += r.mean_tracking_error_per_foot[f];
        o << " | " << fixed(1e3 * sum / static_cast<double>(row->runs.size()), 2);
      }
      o << " |\n";
    }
  o << "\n## Held-out, torque limits known to no method (the same settings)\n\n" << kTableHeader;
  for (const VariantChoice& c : rep.choices)
    if (const HeldOutRow* row = findRow(rep, c.variant, "torque limits none")) o << tableRow(*row);
  o << "\n## Ablation: manoeuvre period (the same settings, tuned at " << num(sp.trial.manoeuvre.period)
    << " s; torque limits known to all)\n\ntime in collision [ms] mean (max) / mean tracking error [mm] mean, over "
    << rep.held_out_seeds.size() << " held-out seeds of " << num(sp.ablation_duration) << " s\n\n| variant | "
    << num(sp.trial.manoeuvre.period) << " s";
  for (double p : sp.ablation_periods) o << " | " << num(p) << " s";
  o << " |\n|---|---";
  for (std::size_t i = 0; i < sp.ablation_periods.size(); ++i) o << "|---";
  o << "|\n";
  for (const VariantChoice& c : rep.choices) {
    o << "| " << c.variant;
    std::vector<const HeldOutRow*> rows{findRow(rep, c.variant, "main")};
    for (double p : sp.ablation_periods) rows.push_back(findRow(rep, c.variant, "period ablation", p));
    for (const HeldOutRow* row : rows) {
      if (row == nullptr) {
        o << " | -";
        continue;
      }
      const Spread t = spreadOf(row->runs, timeMs), e = spreadOf(row->runs, errorMm);
      o << " | " << fixed(t.mean, 1) << " (" << fixed(t.max, 1) << ") / " << fixed(e.mean, 2);
    }
    o << " |\n";
  }
  o << "\n## Ablation: the chosen RMP with one parameter (or group) back to its untuned value\n\n"
    << rep.held_out_seeds.size() << " held-out seeds of " << fixed(sp.ablation_duration, 0)
    << " s, period " << num(sp.trial.manoeuvre.period) << " s, torque limits known to all\n\n"
    << "| set back to untuned | time in collision [ms] mean (max) | instances mean | deepest [mm] max | mean "
       "tracking error [mm] mean ± sd |\n|---|---|---|---|---|\n";
  if (const HeldOutRow* main_rmp = findRow(rep, "rmp", "main")) {
    const Spread t = spreadOf(main_rmp->runs, timeMs), e = spreadOf(main_rmp->runs, errorMm);
    o << "| nothing (as chosen; the " << fixed(sp.eval_duration, 0) << " s runs above) | " << fixed(t.mean, 1) << " ("
      << fixed(t.max, 1) << ") | " << fixed(spreadOf(main_rmp->runs, instances).mean, 1) << " | "
      << fixed(spreadOf(main_rmp->runs, depthMm).max, 1) << " | " << pm(e, 2) << " |\n";
  }
  for (const HeldOutRow& row : rep.held_out) {
    if (row.purpose != "rmp ablation") continue;
    const Spread t = spreadOf(row.runs, timeMs), n = spreadOf(row.runs, instances), d = spreadOf(row.runs, depthMm),
                 e = spreadOf(row.runs, errorMm);
    o << "| " << row.change << " | " << fixed(t.mean, 1) << " (" << fixed(t.max, 1) << ") | " << fixed(n.mean, 1)
      << " | " << fixed(d.max, 1) << " | " << pm(e, 2) << " |\n";
  }
  o << "\nDefinitions: " << kCollisionInstanceDefinition << " (instance); time in collision: physics steps after "
       "which at least one pair overlaps, times the step; " << kTrackingErrorDefinition << " (tracking error).\n";
  writeFile(path, o.str());
}

void writeTunedJson(const std::string& path, const TuneReport& rep, const std::string& command) {
  std::ostringstream o;
  const TuneSpec& sp = rep.spec;
  const SeedVariation v = rep.spec.variation;
  o << "{\n  \"experiment\": \"mini_cheetah_self_collision_tuned\",\n  \"command\": \"" << command << "\",\n";
  o << "  \"threads\": " << rep.threads << ", \"tuning_wall_s\": " << json(rep.tuning_wall_seconds)
    << ", \"held_out_wall_s\": " << json(rep.held_out_wall_seconds) << ",\n";
  o << "  \"training_seeds\": [";
  for (std::size_t i = 0; i < rep.training_seeds.size(); ++i) o << (i ? ", " : "") << rep.training_seeds[i];
  o << "],\n  \"held_out_seeds\": [";
  for (std::size_t i = 0; i < rep.held_out_seeds.size(); ++i) o << (i ? ", " : "") << rep.held_out_seeds[i];
  o << "],\n  \"durations_s\": {\"tune\": " << json(sp.tune_duration) << ", \"held_out\": " << json(sp.eval_duration)
    << ", \"ablation\": " << json(sp.ablation_duration) << ", \"fig6\": " << json(sp.fig6_duration) << "},\n";
  o << "  \"variation\": {\"joint_angle_rad\": " << json(v.joint_angle) << ", \"joint_rate_rad_s\": "
    << json(v.joint_rate) << ", \"sensor_angle_sd_rad\": " << json(v.sensor_angle_noise)
    << ", \"sensor_rate_sd_rad_s\": " << json(v.sensor_rate_noise) << ", \"phase_rad\": " << json(v.phase)
    << ", \"amplitude\": " << json(v.amplitude) << "},\n";
  o << "  \"search\": {\"rmp_samples\": " << sp.search.rmp_samples << ", \"rmp_refine_samples\": "
    << sp.search.rmp_refine_samples << ", \"search_seed\": " << sp.search.search_seed << ", \"rmp_space\": [";
  for (std::size_t i = 0; i < rmpSearchSpace().size(); ++i) {
    const SearchRange& r = rmpSearchSpace()[i];
    o << (i ? ", " : "") << "{\"key\": \"" << r.key << "\", \"lo\": " << json(r.lo) << ", \"hi\": " << json(r.hi)
      << ", \"log\": " << (r.log ? "true" : "false") << "}";
  }
  o << "]},\n  \"selection_rule\": \"zero time in collision on every training seed, then lowest mean tracking error; "
       "else the Pareto knee\",\n  \"choices\": [\n";
  for (std::size_t i = 0; i < rep.choices.size(); ++i) {
    const VariantChoice& c = rep.choices[i];
    const Candidate& k = chosen(rep, c);
    const CandidateScore& s = rep.scores[static_cast<std::size_t>(c.selected)];
    o << "    {\"variant\": \"" << c.variant << "\", \"rule\": \"" << c.rule << "\", \"candidates\": "
      << c.candidates.size() << ", \"stage\": \"" << k.stage << "\", \"settings\": {";
    const auto keys = variantKeys(c.variant);
    for (std::size_t j = 0; j < keys.size(); ++j)
      o << (j ? ", " : "") << "\"" << keys[j] << "\": \"" << methodParamText(k.params, keys[j]) << "\"";
    o << "}, \"training\": {\"collision_time_mean_s\": " << json(s.collision_time_mean)
      << ", \"mean_tracking_error_m\": " << json(s.tracking_error_mean) << "}, \"held_out\": {";
    bool first = true;
    for (const HeldOutRow& row : rep.held_out) {
      if (row.variant != c.variant || row.purpose == "fig6") continue;
      const Spread t = spreadOf(row.runs, timeMs), n = spreadOf(row.runs, instances), d = spreadOf(row.runs, depthMm),
                   e = spreadOf(row.runs, errorMm), m = spreadOf(row.runs, maxErrorMm);
      o << (first ? "" : ", ") << "\"" << row.purpose << (row.change.empty() ? "" : ": ") << row.change << " "
        << num(row.period) << " s\": {\"time_in_collision_ms\": ["
        << json(t.mean) << ", " << json(t.sd) << ", " << json(t.min) << ", " << json(t.max) << "], \"instances\": ["
        << json(n.mean) << ", " << json(n.sd) << ", " << json(n.min) << ", " << json(n.max) << "], \"deepest_mm\": ["
        << json(d.mean) << ", " << json(d.sd) << ", " << json(d.min) << ", " << json(d.max)
        << "], \"mean_tracking_error_mm\": [" << json(e.mean) << ", " << json(e.sd) << ", " << json(e.min) << ", "
        << json(e.max) << "], \"max_tracking_error_mm\": [" << json(m.mean) << ", " << json(m.sd) << ", "
        << json(m.min) << ", " << json(m.max) << "]}";
      first = false;
    }
    o << "}, \"spread\": \"[mean, sd, min, max] over the held-out seeds\"}" << (i + 1 < rep.choices.size() ? "," : "")
      << "\n";
  }
  o << "  ]\n}\n";
  writeFile(path, o.str());
}

void writeParetoSvg(const std::string& path, const TuneReport& rep) {
  XyFigure fig;
  fig.title = "Training seeds: time in collision vs tracking error of every candidate (dots), Pareto front (line), "
              "chosen (large), its held-out result (black ring)";
  fig.columns = 3;
  XyPanel all;
  all.title = "all fronts";
  all.x_label = "mean tracking error [mm]";
  all.y_label = "time in collision [% of the run]";
  const double td = rep.spec.tune_duration;
  for (const VariantChoice& c : rep.choices) {
    if (c.variant == "none") continue;
    XyPanel p;
    p.title = c.variant;
    p.x_label = all.x_label;
    p.y_label = all.y_label;
    XySeries dots{"", {}, {}, {}, {}, variantColor(c.variant.c_str()), false, 2.0, true, 0.45};
    for (int i : c.candidates) {
      dots.x.push_back(1e3 * rep.scores[static_cast<std::size_t>(i)].tracking_error_mean);
      dots.y.push_back(100.0 * rep.scores[static_cast<std::size_t>(i)].collision_time_mean / td);
    }
    XySeries front{c.variant + " front", {}, {}, {}, {}, variantColor(c.variant.c_str()), true, 3.0, false, 1.0};
    for (int i : c.front) {
      front.x.push_back(1e3 * rep.scores[static_cast<std::size_t>(i)].tracking_error_mean);
      front.y.push_back(100.0 * rep.scores[static_cast<std::size_t>(i)].collision_time_mean / td);
    }
    const CandidateScore& s = rep.scores[static_cast<std::size_t>(c.selected)];
    XySeries pick{"chosen", {1e3 * s.tracking_error_mean}, {100.0 * s.collision_time_mean / td}, {}, {},
                  variantColor(c.variant.c_str()), false, 6.0, false, 1.0};
    p.series = {dots, front, pick};
    if (const HeldOutRow* row = findRow(rep, c.variant, "main")) {
      XySeries held{"held-out (mean)", {spreadOf(row->runs, errorMm).mean}, {spreadOf(row->runs, timePercent).mean},
                    {}, {}, "#000000", false, 8.0, true, 1.0};
      p.series.push_back(held);
    }
    fig.panels.push_back(p);
    all.series.push_back(front);
  }
  if (const HeldOutRow* none = findRow(rep, "none", "main")) {
    XySeries n{"none (held-out)", {spreadOf(none->runs, errorMm).mean}, {spreadOf(none->runs, timePercent).mean},
               {}, {}, variantColor("none"), false, 5.0, false, 1.0};
    all.series.push_back(n);
  }
  fig.panels.insert(fig.panels.begin(), all);
  writeXySvg(fig, path);
}

void writeFig6HeldOutSvg(const std::string& path, const TuneReport& rep) {
  XyFigure fig;
  fig.title = "Fig. 6 redrawn on the " + std::to_string(rep.held_out_seeds.size()) +
              " held-out seeds: each method's primary gain swept, its other parameters as chosen (mean, bars min..max)";
  fig.columns = 3;
  fig.panel_width = 430;
  XyPanel a{"(a) collision instances per second", "alpha [1/s] (APF, RMP: kp = 2 alpha)", "instances / s", true, false,
            {}, {}};
  XyPanel b{"(a') time in collision", a.x_label, "% of the run", true, false, {}, {}};
  XyPanel c{"(b) mean tracking error", a.x_label, "mm", true, false, {}, {}};
  std::map<std::string, std::vector<const HeldOutRow*>> by_variant;
  double a_lo = std::numeric_limits<double>::infinity(), a_hi = -a_lo;
  for (const HeldOutRow& row : rep.held_out)
    if (row.purpose == "fig6") {
      by_variant[row.variant].push_back(&row);
      a_lo = std::min(a_lo, row.alpha);
      a_hi = std::max(a_hi, row.alpha);
    }
  for (const VariantChoice& ch : rep.choices) {
    const auto it = by_variant.find(ch.variant);
    if (it == by_variant.end()) continue;
    const std::string col = variantColor(ch.variant.c_str());
    XySeries sa{ch.variant, {}, {}, {}, {}, col, true, 3.0, false, 1.0};
    XySeries sb = sa, sc = sa;
    for (const HeldOutRow* row : it->second) {
      const Spread n = spreadOf(row->runs, instancesPerSecond), t = spreadOf(row->runs, timePercent),
                   e = spreadOf(row->runs, errorMm);
      for (auto [s, v] : {std::pair<XySeries*, Spread>{&sa, n}, {&sb, t}, {&sc, e}}) {
        s->x.push_back(row->alpha);
        s->y.push_back(v.mean);
        s->y_lo.push_back(v.min);
        s->y_hi.push_back(v.max);
      }
    }
    a.series.push_back(sa);
    b.series.push_back(sb);
    c.series.push_back(sc);
  }
  if (const HeldOutRow* none = findRow(rep, "none", "main"); none != nullptr && std::isfinite(a_lo)) {
    for (auto [p, f] : {std::pair<XyPanel*, double (*)(const TrialResult&)>{&a, instancesPerSecond}, {&b, timePercent},
                        {&c, errorMm}}) {
      const double v = spreadOf(none->runs, f).mean;
      p->series.push_back(XySeries{"none", {a_lo, a_hi}, {v, v}, {}, {}, variantColor("none"), true, 0.0, false, 1.0,
                                   true});
    }
  }
  fig.panels = {a, b, c};
  writeXySvg(fig, path);
}

void printTunedTable(std::FILE* out, const TuneReport& rep) {
  std::fprintf(out, "chosen settings (selection rule on training seeds %llu..%llu):\n",
               static_cast<unsigned long long>(rep.training_seeds.front()),
               static_cast<unsigned long long>(rep.training_seeds.back()));
  for (const VariantChoice& c : rep.choices)
    std::fprintf(out, "  %-17s %s  [%s, %zu candidates]\n", c.variant.c_str(),
                 settingText(c.variant, chosen(rep, c).params).c_str(), c.rule.c_str(), c.candidates.size());
  for (const char* purpose : {"main", "torque limits none"}) {
    std::fprintf(out, "\nheld-out seeds %llu..%llu, %s (mean +- sd over seeds):\n",
                 static_cast<unsigned long long>(rep.held_out_seeds.front()),
                 static_cast<unsigned long long>(rep.held_out_seeds.back()),
                 std::string(purpose) == "main" ? "torque limits known to all" : "torque limits known to none");
    std::fprintf(out, "  %-17s %22s %16s %14s %18s %10s %10s\n", "variant", "collision time [ms]", "instances",
                 "deepest [mm]", "tracking [mm]", "sat ticks", "inf/rel");
    for (const VariantChoice& c : rep.choices) {
      const HeldOutRow* row = findRow(rep, c.variant, purpose);
      if (row == nullptr) continue;
      const Spread t = spreadOf(row->runs, timeMs), n = spreadOf(row->runs, instances), d = spreadOf(row->runs, depthMm),
                   e = spreadOf(row->runs, errorMm), s = spreadOf(row->runs, saturation),
                   inf = spreadOf(row->runs, infeasible), rel = spreadOf(row->runs, relaxed);
      std::fprintf(out, "  %-17s %12.1f +- %6.1f %8.1f +- %5.1f %6.1f (%5.1f) %9.2f +- %5.2f %10.0f %5.0f/%4.0f\n",
                   c.variant.c_str(), t.mean, t.sd, n.mean, n.sd, d.mean, d.max, e.mean, e.sd, s.mean, inf.mean,
                   rel.mean);
    }
  }
  std::fprintf(out, "\nchosen RMP with one parameter (group) back to its untuned value (time in collision [ms] mean, "
                    "deepest [mm] max, tracking [mm] mean):\n");
  for (const HeldOutRow& row : rep.held_out)
    if (row.purpose == "rmp ablation")
      std::fprintf(out, "  %-32s %8.1f %6.1f %7.2f\n", row.change.c_str(), spreadOf(row.runs, timeMs).mean,
                   spreadOf(row.runs, depthMm).max, spreadOf(row.runs, errorMm).mean);
  std::fprintf(out, "\nperiod ablation (time in collision [ms] mean / tracking [mm] mean):\n");
  for (const VariantChoice& c : rep.choices) {
    std::fprintf(out, "  %-17s", c.variant.c_str());
    std::vector<const HeldOutRow*> rows{findRow(rep, c.variant, "main")};
    for (double p : rep.spec.ablation_periods) rows.push_back(findRow(rep, c.variant, "period ablation", p));
    for (const HeldOutRow* row : rows)
      if (row != nullptr)
        std::fprintf(out, "   %.2f s: %7.1f / %6.2f", row->period, spreadOf(row->runs, timeMs).mean,
                     spreadOf(row->runs, errorMm).mean);
    std::fprintf(out, "\n");
  }
}

}  // namespace rmpwbc::sim::mc

#include "sim_host/experiments/push_recovery/push_sweep_figures.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace rmpwbc::sim {
namespace {

std::string pct(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f%%", 100.0 * v);
  return b;
}

std::string newtons(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g N", v);
  return b;
}

const char* color(PushStrategy s) {
  switch (s) {
    case PushStrategy::kBaseline:
      return "#d62728";
    case PushStrategy::kProposed:
      return "#2ca02c";
    case PushStrategy::kNoAvoidance:
      return "#9467bd";
  }
  return "#000000";
}

// Baseline and proposed outcomes of one push (same force, direction, instant, seed).
struct PairedPush {
  double force = 0.0;
  bool baseline = false, proposed = false;
};

std::vector<PairedPush> pairedPushes(const std::vector<PushTrialResult>& results, std::optional<PushInstant> instant) {
  std::map<std::tuple<double, double, int, std::uint64_t>, std::pair<int, int>> by_push;  // -1 absent, 0/1
  for (const PushTrialResult& r : results) {
    const PushTrial& t = r.trial;
    if (instant && t.instant != *instant) continue;
    auto [it, added] = by_push.try_emplace(
        std::make_tuple(t.force, t.direction_deg, static_cast<int>(t.instant), t.seed), std::make_pair(-1, -1));
    if (t.strategy == PushStrategy::kBaseline) it->second.first = r.success ? 1 : 0;
    if (t.strategy == PushStrategy::kProposed) it->second.second = r.success ? 1 : 0;
  }
  std::vector<PairedPush> out;
  for (const auto& [key, v] : by_push) {
    if (v.first < 0 || v.second < 0) continue;
    out.push_back(PairedPush{std::get<0>(key), v.first == 1, v.second == 1});
  }
  return out;
}

}  // namespace

const std::vector<PaperTableRow>& paperTableI() {
  static const std::vector<PaperTableRow> rows = {
      {PushInstant::kT1, 0.6806, 0.9355, 0.4776, 0.6564, 0.3743},
      {PushInstant::kT2, 0.6056, 0.9302, 0.1836, 0.2820, 0.5359},
      {PushInstant::kT3, 0.6878, 0.9087, 0.4956, 0.6548, 0.3212},
      {PushInstant::kT4, 0.6446, 0.9161, 0.1956, 0.2780, 0.4212},
  };
  return rows;
}

void writePushSweepPolarSvg(const PushSweepPlan& plan, const std::vector<PushTrialResult>& results, PushInstant instant,
                            const std::string& path) {
  const PushSweep& sweep = plan.sweep;
  const double max_force = *std::max_element(sweep.forces.begin(), sweep.forces.end());
  const double radius = 150.0, margin = 45.0, title_height = 50.0;
  const double panel = 2.0 * (radius + margin);
  const auto n = static_cast<double>(sweep.strategies.size());
  std::ostringstream svg;
  const double width = n * panel, height = panel + title_height + 20.0;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg << "<text x=\"" << width / 2 << "\" y=\"20\" text-anchor=\"middle\" font-size=\"15\">Pat push recovery, "
      << toString(instant) << " (" << describePushInstant(instant, plan.gait) << "): recovered pushes</text>\n";
  svg << "<text x=\"" << width / 2
      << "\" y=\"38\" text-anchor=\"middle\" fill=\"#555\">angle = push direction (0 = forward, 90 = left), "
      << "radius = force; disc area = fraction of " << sweep.seeds << (sweep.seeds == 1 ? " seed" : " seeds")
      << " recovered; failed pushes not drawn</text>\n";
  // (direction, force) -> successes per strategy.
  std::map<std::pair<double, double>, std::vector<int>> wins;
  for (const PushTrialResult& r : results) {
    if (r.trial.instant != instant) continue;
    auto& w = wins[{r.trial.direction_deg, r.trial.force}];
    w.resize(sweep.strategies.size(), 0);
    const auto s = static_cast<std::size_t>(
        std::find(sweep.strategies.begin(), sweep.strategies.end(), r.trial.strategy) - sweep.strategies.begin());
    if (s < w.size() && r.success) ++w[s];
  }
  const double dot = std::max(2.0, std::min(9.0, 0.45 * radius / static_cast<double>(sweep.forces.size())));
  for (std::size_t s = 0; s < sweep.strategies.size(); ++s) {
    const double cx = static_cast<double>(s) * panel + panel / 2, cy = title_height + panel / 2;
    int recovered = 0, total = 0;
    for (const PushTrialResult& r : results) {
      if (r.trial.instant == instant && r.trial.strategy == sweep.strategies[s]) {
        ++total;
        recovered += r.success ? 1 : 0;
      }
    }
    svg << "<text x=\"" << cx << "\" y=\"" << cy - radius - 22 << "\" text-anchor=\"middle\" font-size=\"14\" fill=\""
        << color(sweep.strategies[s]) << "\">" << toString(sweep.strategies[s]) << ": " << recovered << " of " << total
        << " recovered</text>\n";
    for (int k = 1; k <= 4; ++k) {
      const double rr = radius * k / 4.0;
      svg << "<circle cx=\"" << cx << "\" cy=\"" << cy << "\" r=\"" << rr
          << "\" fill=\"none\" stroke=\"#ccc\"/>\n<text x=\"" << cx + rr * 0.924 + 2 << "\" y=\"" << cy - rr * 0.383 - 2
          << "\" fill=\"#777\" font-size=\"10\">" << newtons(max_force * k / 4.0) << "</text>\n";
    }
    for (int a = 0; a < 360; a += 45) {
      const double t = a * std::numbers::pi / 180.0;
      svg << "<line x1=\"" << cx << "\" y1=\"" << cy << "\" x2=\"" << cx + radius * std::cos(t) << "\" y2=\""
          << cy - radius * std::sin(t) << "\" stroke=\"#ddd\"/>\n<text x=\"" << cx + (radius + 16) * std::cos(t)
          << "\" y=\"" << cy - (radius + 16) * std::sin(t) + 4 << "\" text-anchor=\"middle\" fill=\"#777\" "
          << "font-size=\"10\">" << a << "</text>\n";
    }
    for (const auto& [key, w] : wins) {
      if (w.empty() || w[s] == 0) continue;
      const double t = key.first * std::numbers::pi / 180.0, rr = radius * key.second / max_force;
      const double fraction = static_cast<double>(w[s]) / sweep.seeds;
      svg << "<circle cx=\"" << cx + rr * std::cos(t) << "\" cy=\"" << cy - rr * std::sin(t) << "\" r=\""
          << dot * std::sqrt(fraction) << "\" fill=\"" << color(sweep.strategies[s]) << "\" fill-opacity=\"0.8\"/>\n";
    }
  }
  svg << "</svg>\n";
  std::ofstream out(path);
  out << svg.str();
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
}

std::vector<MatchedDifficultyRow> matchedDifficulty(const PushSweepPlan& plan,
                                                    const std::vector<PushTrialResult>& results) {
  const PushSweep& sweep = plan.sweep;
  const auto has = [&](PushStrategy s) {
    return std::find(sweep.strategies.begin(), sweep.strategies.end(), s) != sweep.strategies.end();
  };
  std::vector<MatchedDifficultyRow> rows;
  if (!has(PushStrategy::kBaseline) || !has(PushStrategy::kProposed)) return rows;
  std::vector<double> forces = sweep.forces;
  std::sort(forces.begin(), forces.end());
  auto evaluate = [&](const std::string& label, std::optional<PushInstant> instant, double target_b,
                      double target_improvement) {
    const std::vector<PairedPush> pushes = pairedPushes(results, instant);
    MatchedDifficultyRow best;
    best.label = label;
    best.paper_baseline_rate = target_b;
    best.paper_improvement = target_improvement;
    double best_gap = 1e300;
    for (double low : forces) {
      int n = 0, b = 0, p = 0;
      for (const PairedPush& x : pushes) {
        if (x.force < low) continue;
        ++n;
        b += x.baseline ? 1 : 0;
        p += x.proposed ? 1 : 0;
      }
      if (n == 0) continue;
      const double rb = static_cast<double>(b) / n;
      if (std::abs(rb - target_b) < best_gap) {
        best_gap = std::abs(rb - target_b);
        best.force_low = low;
        best.force_high = forces.back();
        best.pushes = n;
        best.baseline_rate = rb;
        best.proposed_rate = static_cast<double>(p) / n;
        best.improvement = b > 0 ? std::optional<double>(static_cast<double>(p) / b - 1.0) : std::nullopt;
        best.reached = best_gap <= 0.05;
      }
    }
    if (best.pushes > 0) rows.push_back(best);
  };
  double mean_b = 0.0, mean_p = 0.0;
  for (const PaperTableRow& r : paperTableI()) {
    mean_b += r.baseline_rate / 4.0;
    mean_p += r.proposed_rate / 4.0;
    if (std::find(sweep.instants.begin(), sweep.instants.end(), r.instant) != sweep.instants.end()) {
      evaluate(toString(r.instant), r.instant, r.baseline_rate, r.improvement);
    }
  }
  evaluate("all", std::nullopt, mean_b, mean_p / mean_b - 1.0);
  return rows;
}

std::vector<Fig4bRow> fig4bCases(const std::vector<PushTrialResult>& results) {
  // (instant, direction, force) -> seed -> the three strategies' results (null until seen).
  using Key = std::tuple<int, double, double>;
  using Trio = std::array<const PushTrialResult*, 3>;
  std::map<Key, std::map<std::uint64_t, Trio>> pushes;
  for (const PushTrialResult& r : results) {
    const PushTrial& t = r.trial;
    Trio& trio = pushes[Key{static_cast<int>(t.instant), t.direction_deg, t.force}][t.seed];
    trio[static_cast<std::size_t>(t.strategy)] = &r;
  }
  const auto add = [](Fig4bStrategyOutcomes& o, const PushTrialResult& r) {
    o.recovered += r.success ? 1 : 0;
    o.fell += r.fallen ? 1 : 0;
    o.crossed += r.crossing_steps > 0 ? 1 : 0;
    o.collided += r.collisions > 0 ? 1 : 0;
  };
  std::vector<Fig4bRow> rows;
  for (const auto& [key, seeds] : pushes) {
    Fig4bRow row;
    row.instant = static_cast<PushInstant>(std::get<0>(key));
    row.direction_deg = std::get<1>(key);
    row.force = std::get<2>(key);
    for (const auto& [seed, trio] : seeds) {
      const PushTrialResult* b = trio[static_cast<std::size_t>(PushStrategy::kBaseline)];
      const PushTrialResult* p = trio[static_cast<std::size_t>(PushStrategy::kProposed)];
      const PushTrialResult* n = trio[static_cast<std::size_t>(PushStrategy::kNoAvoidance)];
      if (b == nullptr || p == nullptr || n == nullptr) continue;
      ++row.seeds;
      add(row.baseline, *b);
      add(row.proposed, *p);
      add(row.no_avoidance, *n);
      const bool baseline_fails_without_crossing = !b->success && b->crossing_steps == 0;
      const bool unavoided_crossing_collides = n->crossing_steps > 0 && n->collisions > 0;
      const bool proposed_crosses_clear_and_recovers = p->crossing_steps > 0 && p->collisions == 0 && p->success;
      row.cases += baseline_fails_without_crossing && unavoided_crossing_collides && proposed_crosses_clear_and_recovers;
    }
    if (row.seeds > 0) rows.push_back(row);
  }
  return rows;
}

std::string formatFig4bCases(const std::vector<Fig4bRow>& rows) {
  std::ostringstream o;
  o << "| instant | direction (deg) | force (N) | Fig. 4(b) case | baseline fell / collided | proposed recovered / "
       "crossed / collided | no-avoidance recovered / crossed / collided |\n|---|---|---|---|---|---|---|\n";
  for (const Fig4bRow& r : rows) {
    char line[256];
    std::snprintf(line, sizeof line, "| %s | %g | %g | %d of %d | %d / %d | %d / %d / %d | %d / %d / %d |\n",
                  toString(r.instant), r.direction_deg, r.force, r.cases, r.seeds, r.baseline.fell,
                  r.baseline.collided, r.proposed.recovered, r.proposed.crossed, r.proposed.collided,
                  r.no_avoidance.recovered, r.no_avoidance.crossed, r.no_avoidance.collided);
    o << line;
  }
  return o.str();
}

std::string formatMatchedDifficulty(const std::vector<MatchedDifficultyRow>& rows) {
  std::ostringstream o;
  o << "matched difficulty: the force window [low, top of the sweep] whose baseline success rate is nearest the "
       "paper's\n";
  o << "instant   window [N]   pushes   baseline SR (paper)   proposed SR   improvement (paper)\n";
  for (const MatchedDifficultyRow& r : rows) {
    char line[200];
    std::snprintf(line, sizeof line, "%-7s %5.0f-%-5.0f %8d %10s (%6s)%s %13s %12s (%s)\n", r.label.c_str(),
                  r.force_low, r.force_high, r.pushes, pct(r.baseline_rate).c_str(), pct(r.paper_baseline_rate).c_str(),
                  r.reached ? " " : "*", pct(r.proposed_rate).c_str(),
                  r.improvement ? pct(*r.improvement).c_str() : "-", pct(r.paper_improvement).c_str());
    o << line;
  }
  o << "(* the sweep's forces do not bring the baseline within 5 points of the paper's rate; \"all\" compares with "
       "the mean of the paper's four instants)\n";
  return o.str();
}

std::string formatPaperComparison(const PushSweepPlan& plan, const PushSweepSummary& summary) {
  const PushSweep& sweep = plan.sweep;
  std::ostringstream o;
  o << "| instant | eta_b\\|p (paper) | eta_p\\|b (paper) | baseline SR (paper) | proposed SR (paper) | improvement "
       "(paper) |\n|---|---|---|---|---|---|\n";
  const auto rate = [&](const PushSweepGroupSummary& g, PushStrategy s) -> std::string {
    const auto i = static_cast<std::size_t>(std::find(sweep.strategies.begin(), sweep.strategies.end(), s) -
                                            sweep.strategies.begin());
    return i < g.strategies.size() ? pct(g.strategies[i].rate()) : std::string("-");
  };
  const auto opt = [](const std::optional<double>& v) { return v ? pct(*v) : std::string("-"); };
  for (std::size_t i = 0; i < sweep.instants.size(); ++i) {
    const PushSweepGroupSummary& g = summary.per_instant[i];
    const auto paper = std::find_if(paperTableI().begin(), paperTableI().end(),
                                    [&](const PaperTableRow& r) { return r.instant == sweep.instants[i]; });
    o << "| " << g.label << " | " << opt(g.eta_b_given_p) << " (" << pct(paper->eta_b_given_p) << ") | "
      << opt(g.eta_p_given_b) << " (" << pct(paper->eta_p_given_b) << ") | " << rate(g, PushStrategy::kBaseline) << " ("
      << pct(paper->baseline_rate) << ") | " << rate(g, PushStrategy::kProposed) << " (" << pct(paper->proposed_rate)
      << ") | " << opt(g.improvement) << " (" << pct(paper->improvement) << ") |\n";
  }
  return o.str();
}

}  // namespace rmpwbc::sim

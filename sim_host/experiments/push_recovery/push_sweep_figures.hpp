// Figures and comparisons of a push sweep beyond Table I: the paper's Fig. 4(c) (per instant, the pushes each
// strategy recovered from, at their direction and force, in polar form; failed pushes are not drawn), and the
// "matched difficulty" comparison (the force range where the baseline's success rate is the paper's, and the
// proposed strategy's improvement there).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sim_host/experiments/push_recovery/push_sweep.hpp"

namespace rmpwbc::sim {

// The paper's Table I, for comparison in the outputs (never as a tuning target).
struct PaperTableRow {
  PushInstant instant;
  double eta_b_given_p, eta_p_given_b, baseline_rate, proposed_rate, improvement;  // fractions
};
const std::vector<PaperTableRow>& paperTableI();

// One SVG for one instant: two polar panels (baseline, proposed; or every strategy of the sweep), angle = push
// direction (0 deg = forward +x to the right, 90 deg = left +y up), radius = push force. A disc marks a (direction,
// force) the strategy recovered from; its area is the fraction of the seeds recovered there.
void writePushSweepPolarSvg(const PushSweepPlan& plan, const std::vector<PushTrialResult>& results,
                            PushInstant instant, const std::string& path);

// Over the pushes with force in [low, high] (forces of the sweep), per instant and for all instants.
struct MatchedDifficultyRow {
  std::string label;                  // "T1" ... or "all"
  double paper_baseline_rate = 0.0;   // the target (for "all": the mean of the paper's four)
  double paper_improvement = 0.0;
  double force_low = 0.0, force_high = 0.0;  // N, the window found
  int pushes = 0;                     // paired pushes in the window
  double baseline_rate = 0.0, proposed_rate = 0.0;
  std::optional<double> improvement;  // proposed / baseline - 1 (absent when the baseline never recovered)
  bool reached = false;               // the baseline rate is within 5 points of the paper's
};
// For each instant, the window [low, highest force] with `low` one of the sweep's forces whose baseline success
// rate is nearest the paper's (windows reach the top of the sweep: harder pushes are what lowers the rate).
// Needs both baseline and proposed in the sweep; otherwise returns an empty list.
std::vector<MatchedDifficultyRow> matchedDifficulty(const PushSweepPlan& plan,
                                                    const std::vector<PushTrialResult>& results);
std::string formatMatchedDifficulty(const std::vector<MatchedDifficultyRow>& rows);

// The paper's Fig. 4(b) case, counted per (instant, direction, force) over the seeds: the baseline fails without
// a crossing step, the extended region without collision RMPs (no-avoidance) crosses and collides, and the proposed
// strategy crosses without a collision and recovers; beside it, what each strategy did on those seeds. Needs all
// three strategies in the sweep; otherwise returns an empty list.
struct Fig4bStrategyOutcomes {
  int recovered = 0, fell = 0, crossed = 0, collided = 0;  // seeds (crossed: at least one crossing step)
};
struct Fig4bRow {
  PushInstant instant = PushInstant::kT2;
  double direction_deg = 0.0, force = 0.0;
  int seeds = 0;  // seeds run under all three strategies
  int cases = 0;  // of them, seeds showing the Fig. 4(b) case
  Fig4bStrategyOutcomes baseline, proposed, no_avoidance;
};
std::vector<Fig4bRow> fig4bCases(const std::vector<PushTrialResult>& results);
std::string formatFig4bCases(const std::vector<Fig4bRow>& rows);  // Markdown table

// Table I of this sweep next to the paper's (Markdown, for docs/experiments/push-recovery.md).
std::string formatPaperComparison(const PushSweepPlan& plan, const PushSweepSummary& summary);

}  // namespace rmpwbc::sim

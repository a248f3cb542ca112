// Operating a policy at a threshold: the decisions of a score threshold (YIELD when the score is
// at least t), the trade-off curve of a policy over a list of thresholds, and the threshold
// matched to a target false-yield rate on validation (the smallest threshold whose false-yield
// rate does not exceed the target, so the highest recall the target allows).
//   auto at = [&](double t) { return threshold_decisions(score, t, kAbove, kBelow); };
//   Result<MatchedThreshold> m = match_false_yield(val_timelines, at, candidates, 0.10, kAllCells, n_rules);
//   std::vector<CurvePoint> c = trade_off_curve(test_timelines, at, grid, kAllCells, n_rules, 30);
// Thread safety: pure functions (decisions_at is called from the calling thread only).
#pragma once

#include <functional>
#include <vector>

#include "curbside/planning/decision_tally.hpp"

namespace curbside::planning {

// The policy's decisions for every window of the timelines at threshold t. Raising t must never
// add a YIELD (false-yield rate non-increasing in t), which match_false_yield relies on.
using DecisionsAt = std::function<std::vector<FrameDecision>(double threshold)>;

// YIELD (rule_above) when score >= t or the score is NaN (no answer: the safe action), GO
// (rule_below) otherwise.
[[nodiscard]] std::vector<FrameDecision> threshold_decisions(const std::vector<double>& score, double t, int rule_above,
                                                             int rule_below);

// Sorted distinct finite values of the scores, then +infinity (nothing above it: no YIELD from
// the score): every threshold at which a score policy's decisions change.
[[nodiscard]] std::vector<double> candidate_thresholds(const std::vector<double>& score);

// `points` thresholds at the quantiles k / (points - 1) of the scores (numpy-linear), ascending,
// distinct, then +infinity: a curve spaced evenly in the rate of windows above the threshold.
[[nodiscard]] std::vector<double> quantile_thresholds(const std::vector<double>& score, int points);

struct CurvePoint {
  double threshold = 0;
  PlanningMeasures measures;
};
[[nodiscard]] Result<std::vector<CurvePoint>> trade_off_curve(const PedestrianTimelines& timelines,
                                                              const DecisionsAt& decisions_at,
                                                              const std::vector<double>& thresholds,
                                                              const CellMask& cells, int n_rules, double fps);

struct MatchedThreshold {
  double threshold = 0;
  double false_yield = 0;  // on the timelines it was chosen on
  bool reached = false;    // false: even the largest candidate yields more often than the target
};
// Binary search over `candidates` (ascending). When the target cannot be reached the largest
// candidate is returned with reached = false. invalid_argument for no candidates.
[[nodiscard]] Result<MatchedThreshold> match_false_yield(const PedestrianTimelines& timelines,
                                                         const DecisionsAt& decisions_at,
                                                         const std::vector<double>& candidates, double target,
                                                         const CellMask& cells, int n_rules);

}  // namespace curbside::planning

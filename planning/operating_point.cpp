#include "curbside/planning/operating_point.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "curbside/eval/selective.hpp"

namespace curbside::planning {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Result<double> false_yield_at(const PedestrianTimelines& tl, const DecisionsAt& at, double t, const CellMask& cells,
                              int n_rules) {
  auto table = TallyTable::tally(tl, at(t), n_rules);
  if (!table) return table.status();
  return measures(table->sum(cells), 1.0).false_yield;
}

}  // namespace

std::vector<FrameDecision> threshold_decisions(const std::vector<double>& score, double t, int rule_above,
                                               int rule_below) {
  std::vector<FrameDecision> d(score.size());
  for (size_t i = 0; i < score.size(); ++i) {
    const bool yield = std::isnan(score[i]) || score[i] >= t;
    d[i] = {yield ? PlanAction::yield : PlanAction::go, yield ? rule_above : rule_below};
  }
  return d;
}

std::vector<double> candidate_thresholds(const std::vector<double>& score) {
  std::vector<double> c;
  for (double s : score) {
    if (std::isfinite(s)) c.push_back(s);
  }
  std::sort(c.begin(), c.end());
  c.erase(std::unique(c.begin(), c.end()), c.end());
  c.push_back(kInf);
  return c;
}

std::vector<double> quantile_thresholds(const std::vector<double>& score, int points) {
  std::vector<double> finite;
  for (double s : score) {
    if (std::isfinite(s)) finite.push_back(s);
  }
  std::vector<double> c;
  if (!finite.empty() && points >= 2) {
    std::sort(finite.begin(), finite.end());
    for (int k = 0; k < points; ++k) c.push_back(eval::quantile(finite, static_cast<double>(k) / (points - 1)));
    c.erase(std::unique(c.begin(), c.end()), c.end());
  }
  c.push_back(kInf);
  return c;
}

Result<std::vector<CurvePoint>> trade_off_curve(const PedestrianTimelines& tl, const DecisionsAt& at,
                                                const std::vector<double>& thresholds, const CellMask& cells,
                                                int n_rules, double fps) {
  std::vector<CurvePoint> curve;
  for (double t : thresholds) {
    auto table = TallyTable::tally(tl, at(t), n_rules);
    if (!table) return table.status();
    curve.push_back({t, measures(table->sum(cells), fps)});
  }
  return curve;
}

Result<MatchedThreshold> match_false_yield(const PedestrianTimelines& tl, const DecisionsAt& at,
                                           const std::vector<double>& candidates, double target, const CellMask& cells,
                                           int n_rules) {
  if (candidates.empty()) return invalid_argument("candidates: no threshold to choose from");
  auto top = false_yield_at(tl, at, candidates.back(), cells, n_rules);
  if (!top) return top.status();
  if (!(*top <= target)) return MatchedThreshold{candidates.back(), *top, false};
  // Invariant: candidates[hi] reaches the target; find the smallest index that does.
  size_t lo = 0, hi = candidates.size() - 1;
  double hi_fy = *top;
  while (lo < hi) {
    const size_t mid = lo + (hi - lo) / 2;
    auto fy = false_yield_at(tl, at, candidates[mid], cells, n_rules);
    if (!fy) return fy.status();
    if (*fy <= target) {
      hi = mid;
      hi_fy = *fy;
    } else {
      lo = mid + 1;
    }
  }
  return MatchedThreshold{candidates[hi], hi_fy, true};
}

}  // namespace curbside::planning

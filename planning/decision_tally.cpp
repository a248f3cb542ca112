#include "curbside/planning/decision_tally.hpp"

#include <limits>
#include <string>

namespace curbside::planning {
namespace {

double ratio(double num, double den) { return den > 0 ? num / den : std::numeric_limits<double>::quiet_NaN(); }

}  // namespace

void DecisionTally::add(const DecisionTally& o, double w) {
  frames += w * o.frames;
  label1 += w * o.label1;
  yield_label1 += w * o.yield_label1;
  caution_label1 += w * o.caution_label1;
  label0 += w * o.label0;
  yield_label0 += w * o.yield_label0;
  caution_label0 += w * o.caution_label0;
  onsets += w * o.onsets;
  detected += w * o.detected;
  delay_frames += w * o.delay_frames;
  if (rule_frames.size() < o.rule_frames.size()) rule_frames.resize(o.rule_frames.size(), 0.0);
  for (size_t r = 0; r < o.rule_frames.size(); ++r) rule_frames[r] += w * o.rule_frames[r];
}

PlanningMeasures measures(const DecisionTally& t, double fps) {
  PlanningMeasures m;
  m.frames = t.frames;
  m.label1_frames = t.label1;
  m.label0_frames = t.label0;
  m.onsets = t.onsets;
  m.recall = ratio(t.yield_label1, t.label1);
  m.caution_label1 = ratio(t.caution_label1, t.label1);
  m.false_yield = ratio(t.yield_label0, t.label0);
  m.false_caution = ratio(t.caution_label0, t.label0);
  m.mean_delay_s = ratio(t.delay_frames, t.detected * fps);
  m.miss_rate = t.onsets > 0 ? 1.0 - t.detected / t.onsets : std::numeric_limits<double>::quiet_NaN();
  for (double f : t.rule_frames) m.rule_share.push_back(ratio(f, t.frames));
  return m;
}

Result<TallyTable> TallyTable::tally(const PedestrianTimelines& tl, const std::vector<FrameDecision>& decisions,
                                     int n_rules) {
  if (decisions.size() != tl.size()) {
    return invalid_argument("decisions: " + std::to_string(decisions.size()) + " for " + std::to_string(tl.size()) +
                            " windows");
  }
  TallyTable t;
  t.n_rules_ = n_rules;
  std::array<DecisionTally, kNumCells> empty;
  for (auto& c : empty) c.rule_frames.assign(static_cast<size_t>(n_rules), 0.0);
  t.per_video_.assign(tl.videos().size(), empty);
  // The open onset of the current label-1 run, if no YIELD has answered it yet.
  bool pending = false;
  int onset_frame = 0;
  DecisionTally* onset_cell = nullptr;
  int prev_label = 0;
  for (size_t k = 0; k < tl.order().size(); ++k) {
    const size_t i = tl.order()[k];
    const TimelineEntry& e = tl.entry(i);
    const FrameDecision& d = decisions[i];
    if (d.rule < 0 || d.rule >= n_rules) {
      return invalid_argument("decisions[" + std::to_string(i) + "].rule: " + std::to_string(d.rule) +
                              " is not in [0, " + std::to_string(n_rules) + ")");
    }
    DecisionTally& c = t.per_video_[static_cast<size_t>(e.video)][static_cast<size_t>(e.cell)];
    // A run of label 1 ends (label 0, or a new segment / a gap): an unanswered onset is a miss.
    if (pending && (!e.continues || e.label == 0)) pending = false;
    if (e.continues && prev_label == 0 && e.label == 1) {
      c.onsets += 1;
      pending = true;
      onset_frame = e.frame;
      onset_cell = &c;
    }
    const bool yield = d.action == PlanAction::yield;
    if (pending && yield) {
      onset_cell->detected += 1;
      onset_cell->delay_frames += e.frame - onset_frame;
      pending = false;
    }
    c.frames += 1;
    c.rule_frames[static_cast<size_t>(d.rule)] += 1;
    if (e.label == 1) {
      c.label1 += 1;
      if (yield) c.yield_label1 += 1;
      if (d.action == PlanAction::caution) c.caution_label1 += 1;
    } else {
      c.label0 += 1;
      if (yield) c.yield_label0 += 1;
      if (d.action == PlanAction::caution) c.caution_label0 += 1;
    }
    prev_label = e.label;
  }
  return t;
}

DecisionTally TallyTable::sum(const CellMask& cells, const std::vector<double>& video_weight) const {
  DecisionTally s;
  s.rule_frames.assign(static_cast<size_t>(n_rules_), 0.0);
  for (size_t v = 0; v < per_video_.size(); ++v) {
    const double w = video_weight.empty() ? 1.0 : video_weight[v];
    if (w == 0) continue;
    for (int c = 0; c < kNumCells; ++c) {
      if (cells[static_cast<size_t>(c)]) s.add(per_video_[v][static_cast<size_t>(c)], w);
    }
  }
  return s;
}

}  // namespace curbside::planning

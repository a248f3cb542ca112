// The decision-level measures of a planner's per-frame actions along pedestrian timelines
// (docs/planning.md defines each): the YIELD rate while the label is 1 (time-weighted recall),
// the YIELD and CAUTION rates while it is 0 (false yields, false cautions), for each change of
// the label from 0 to 1 the delay to the first YIELD or a miss, and the time under each rule.
// Frames are tallied per video and per cell (role x scene family), so any union of cells and any
// weighting of videos (a bootstrap replicate) is a weighted sum of tallies, not a re-scan.
//   TallyTable t = TallyTable::tally(timelines, decisions, n_rules);   // decisions[i]: window i
//   PlanningMeasures m = measures(t.sum(kAllCells), /*fps=*/30);
// Thread safety: immutable values and pure functions.
#pragma once

#include <array>
#include <vector>

#include "curbside/planning/pedestrian_timelines.hpp"

namespace curbside::planning {

enum class PlanAction : int { go = 0, caution = 1, yield = 2 };

struct FrameDecision {
  PlanAction action = PlanAction::go;
  int rule = 0;  // index into the caller's list of rule names (why the action was taken)
};

using CellMask = std::array<bool, kNumCells>;  // indexed by Cell
inline constexpr CellMask kAllCells = {true, true, true, true};

// Sums over frames (each frame counted once, times its video's weight).
struct DecisionTally {
  double frames = 0;
  double label1 = 0, yield_label1 = 0;                      // frames with label 1, and YIELD among them
  double caution_label1 = 0;                                // CAUTION among the frames with label 1
  double label0 = 0, yield_label0 = 0, caution_label0 = 0;  // frames with label 0, YIELD / CAUTION among them
  double onsets = 0;                // changes of the label from 0 to 1 between consecutive frames of a segment
  double detected = 0;              // onsets followed by a YIELD before the label leaves 1 or the segment ends
  double delay_frames = 0;          // sum over detected onsets of (first YIELD frame - onset frame)
  std::vector<double> rule_frames;  // frames per rule index

  void add(const DecisionTally& other, double weight);
};

struct PlanningMeasures {
  double frames = 0, label1_frames = 0, label0_frames = 0, onsets = 0;
  double recall = 0;               // yield_label1 / label1
  double caution_label1 = 0;       // caution_label1 / label1: crossing time the planner slows for but does not yield
  double false_yield = 0;          // yield_label0 / label0
  double false_caution = 0;        // caution_label0 / label0
  double mean_delay_s = 0;         // delay_frames / detected / fps
  double miss_rate = 0;            // 1 - detected / onsets
  std::vector<double> rule_share;  // rule_frames / frames
};
// NaN for a ratio whose denominator is 0.
[[nodiscard]] PlanningMeasures measures(const DecisionTally& t, double fps);

class TallyTable {
 public:
  // decisions has one entry per window of `timelines` (split row order); every rule index must
  // be in [0, n_rules). invalid_argument naming the field otherwise.
  [[nodiscard]] static Result<TallyTable> tally(const PedestrianTimelines& timelines,
                                                const std::vector<FrameDecision>& decisions, int n_rules);
  // The cells' sum over videos, video v weighted by video_weight[v] (1 for every video when empty).
  [[nodiscard]] DecisionTally sum(const CellMask& cells, const std::vector<double>& video_weight = {}) const;
  int videos() const noexcept { return static_cast<int>(per_video_.size()); }

 private:
  std::vector<std::array<DecisionTally, kNumCells>> per_video_;
  int n_rules_ = 0;
};

}  // namespace curbside::planning

// PedestrianTimelines: the windows of one feature split laid out as each pedestrian's timeline —
// one entry per label frame of a segment (val/test windows have stride 1, so consecutive label
// frames follow each other), with the truth the planner is scored against: the PSI label at that
// frame, the pedestrian's role (ego-relevant target or bystander) and the scene family (normal
// or shifted). The truth comes from the synthetic sidecar, which `curbside-data extract` joins
// into the split (docs/data.md, "Feature dataset format"). A decision for window i is the
// planner's action at the label frame of window i (it was taken from the 15 frames before it).
//   auto tl = PedestrianTimelines::from_split(dataset.split("test"));   // Result<...>
//   for (size_t k : tl->order()) ... tl->entry(k).label ...
// Thread safety: immutable after construction; share const.
#pragma once

#include <string>
#include <vector>

#include "curbside/base/status.hpp"
#include "curbside/data/feature_dataset.hpp"

namespace curbside::planning {

// The four cells every measure is tallied in: role x scene family.
enum class Cell : int { ego_normal = 0, bystander_normal = 1, ego_shifted = 2, bystander_shifted = 3 };
inline constexpr int kNumCells = 4;
[[nodiscard]] const char* to_string(Cell c) noexcept;  // "ego/normal", "bystander/normal", ...
[[nodiscard]] Cell make_cell(bool bystander, bool shifted) noexcept;

struct TimelineEntry {
  int video = 0;    // dense index into videos()
  int segment = 0;  // dense index over the split's (video, segment name) pairs
  int frame = 0;    // label frame id
  int label = 0;    // PSI label at `frame` (0/1)
  Cell cell = Cell::ego_normal;
  bool continues = false;  // the previous entry of order() is this segment's frame - 1
};

class PedestrianTimelines {
 public:
  // invalid_argument naming the split and field when the split has no keys, no `bystander` or
  // `shifted` arrays (not a synthetic tree, or a sidecar without roles) or a repeated key.
  [[nodiscard]] static Result<PedestrianTimelines> from_split(const data::FeatureSplit& split);
  // From plain arrays (tests): one entry per window; bystander/shifted 0/1.
  [[nodiscard]] static Result<PedestrianTimelines> from_keys(const std::vector<data::SampleKey>& keys,
                                                             const std::vector<int>& label,
                                                             const std::vector<int>& bystander,
                                                             const std::vector<int>& shifted);

  size_t size() const noexcept { return entries_.size(); }
  const TimelineEntry& entry(size_t window) const { return entries_[window]; }  // by window (split row)
  // Windows sorted by (segment, frame): each pedestrian's timeline in time order, one after another.
  const std::vector<size_t>& order() const noexcept { return order_; }
  const std::vector<std::string>& videos() const noexcept { return videos_; }
  int segments() const noexcept { return segments_; }

 private:
  std::vector<TimelineEntry> entries_;
  std::vector<size_t> order_;
  std::vector<std::string> videos_;
  int segments_ = 0;
};

}  // namespace curbside::planning

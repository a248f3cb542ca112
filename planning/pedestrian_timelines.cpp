#include "curbside/planning/pedestrian_timelines.hpp"

#include <algorithm>
#include <map>
#include <numeric>
#include <utility>

namespace curbside::planning {

const char* to_string(Cell c) noexcept {
  switch (c) {
    case Cell::ego_normal:
      return "ego/normal";
    case Cell::bystander_normal:
      return "bystander/normal";
    case Cell::ego_shifted:
      return "ego/shifted";
    case Cell::bystander_shifted:
      return "bystander/shifted";
  }
  return "?";
}

Cell make_cell(bool bystander, bool shifted) noexcept {
  return static_cast<Cell>((bystander ? 1 : 0) + (shifted ? 2 : 0));
}

Result<PedestrianTimelines> PedestrianTimelines::from_split(const data::FeatureSplit& split) {
  const size_t n = static_cast<size_t>(split.n);
  const std::string where = "split " + split.name + ": ";
  if (split.keys.size() != n)
    return invalid_argument(where + "keys: " + std::to_string(split.keys.size()) + " for " + std::to_string(n) +
                            " windows");
  if (split.bystander.size() != n) {
    return invalid_argument(where + "bystander: " + std::to_string(split.bystander.size()) + " flags for " +
                            std::to_string(n) + " windows (a synthetic tree whose sidecar lists the roles is needed)");
  }
  if (split.shifted.size() != n) {
    return invalid_argument(where + "shifted: " + std::to_string(split.shifted.size()) + " flags for " +
                            std::to_string(n) + " windows (a synthetic tree is needed)");
  }
  if (split.label.size() != n)
    return invalid_argument(where + "label: " + std::to_string(split.label.size()) + " for " + std::to_string(n) +
                            " windows");
  std::vector<int> label(n), bystander(n), shifted(n);
  for (size_t i = 0; i < n; ++i) {
    label[i] = split.label[i] > 0.5f ? 1 : 0;
    bystander[i] = split.bystander[i] ? 1 : 0;
    shifted[i] = split.shifted[i] ? 1 : 0;
  }
  auto t = from_keys(split.keys, label, bystander, shifted);
  if (!t) return Status(t.status().code(), where + t.status().message());
  return t;
}

Result<PedestrianTimelines> PedestrianTimelines::from_keys(const std::vector<data::SampleKey>& keys,
                                                           const std::vector<int>& label,
                                                           const std::vector<int>& bystander,
                                                           const std::vector<int>& shifted) {
  const size_t n = keys.size();
  if (label.size() != n || bystander.size() != n || shifted.size() != n) {
    return invalid_argument("label, bystander and shifted need one entry per key (" + std::to_string(n) + ")");
  }
  PedestrianTimelines t;
  std::map<std::string, int> video_id;
  std::map<std::pair<std::string, std::string>, int> segment_id;
  t.entries_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const auto v = video_id.emplace(keys[i].video, static_cast<int>(video_id.size()));
    if (v.second) t.videos_.push_back(keys[i].video);
    const auto s =
        segment_id.emplace(std::make_pair(keys[i].video, keys[i].track), static_cast<int>(segment_id.size()));
    TimelineEntry& e = t.entries_[i];
    e.video = v.first->second;
    e.segment = s.first->second;
    e.frame = keys[i].frame;
    e.label = label[i] ? 1 : 0;
    e.cell = make_cell(bystander[i] != 0, shifted[i] != 0);
  }
  t.segments_ = static_cast<int>(segment_id.size());
  t.order_.resize(n);
  std::iota(t.order_.begin(), t.order_.end(), size_t{0});
  std::sort(t.order_.begin(), t.order_.end(), [&](size_t a, size_t b) {
    const TimelineEntry &x = t.entries_[a], &y = t.entries_[b];
    return x.segment != y.segment ? x.segment < y.segment : x.frame < y.frame;
  });
  for (size_t k = 1; k < n; ++k) {
    const TimelineEntry& prev = t.entries_[t.order_[k - 1]];
    TimelineEntry& cur = t.entries_[t.order_[k]];
    if (prev.segment == cur.segment && prev.frame == cur.frame) {
      return invalid_argument("keys: " + keys[t.order_[k]].video + "/" + keys[t.order_[k]].track + "/" +
                              std::to_string(cur.frame) + " appears twice");
    }
    cur.continues = prev.segment == cur.segment && prev.frame + 1 == cur.frame;
  }
  return t;
}

}  // namespace curbside::planning

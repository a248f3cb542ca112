// The groups of windows every comparison in the report is made on: the non-shifted windows
// (all windows when the data has no `shifted` flag), and of those the ego-relevant targets and
// the bystanders (when the data names roles), with each window's video and pedestrian segment.
//   WindowSet w = window_set(split);                // or fill one from the trainer's split
//   for (const WindowGroup& g : evaluation_groups(w)) use(g.name, g.rows);
// Thread safety: pure functions over values.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "curbside/data/feature_dataset.hpp"

namespace curbside::baselines {

// What grouping needs of a split: labels, the synthetic flags (empty for real data) and keys.
struct WindowSet {
  std::vector<int> label;             // 0/1
  std::vector<uint8_t> shifted;       // empty: no scene families
  std::vector<uint8_t> bystander;     // empty: no roles
  std::vector<data::SampleKey> keys;  // one per window
};

WindowSet window_set(const data::FeatureSplit& split);

struct WindowGroup {
  std::string name;          // "non_shifted" (or "all"), "ego_relevant", "bystanders"
  std::vector<size_t> rows;  // indices into the split
};

// In this order; the role groups only when `bystander` is filled. Without `shifted`, the first
// group is "all" and the roles split every window.
std::vector<WindowGroup> evaluation_groups(const WindowSet& windows);

// Dense 0-based ids in order of first appearance: by video, or by (video, track) segment.
std::vector<int> video_ids(const std::vector<data::SampleKey>& keys);
std::vector<int> segment_ids(const std::vector<data::SampleKey>& keys);

}  // namespace curbside::baselines

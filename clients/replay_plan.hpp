// ReplayPlan: which pedestrians of a PSI tree go into which vehicle frame. A scene frame is one
// video frame id at which at least one 15-frame window ends (its last observed frame); it holds
// every such window. Videos are mapped onto N simulated vehicles round-robin: vehicle v plays
// videos v, v+N, v+2N, ... in turn (with fewer videos than vehicles, vehicles share videos).
//   ReplayPlan plan = make_replay_plan(dataset, /*vehicles=*/2);
//   for (const SceneFrame& f : plan.timelines[v]) ...
// Thread safety: plain values.
#pragma once

#include <cstdint>
#include <vector>

#include "curbside/data/psi_sample.hpp"

namespace curbside::client {

struct SceneFrame {
  int32_t video = 0;
  int32_t frame_id = 0;          // last observed frame (window position 14)
  std::vector<int32_t> windows;  // indices into PsiDataset::windows
};

struct ReplayPlan {
  std::vector<std::vector<SceneFrame>> timelines;  // per vehicle, in play order
  size_t scene_frames = 0;                         // distinct scene frames of the dataset
};

// Track id sent for a window: the PSI track number, or 1'000'000 + segment index when the
// track name is not of the form track_N.
[[nodiscard]] uint32_t replay_track_id(const data::PsiDataset& ds, const data::SampleWindow& w);

[[nodiscard]] ReplayPlan make_replay_plan(const data::PsiDataset& ds, int vehicles);

}  // namespace curbside::client

#include "curbside/clients/replay_plan.hpp"

#include <map>

namespace curbside::client {

uint32_t replay_track_id(const data::PsiDataset& ds, const data::SampleWindow& w) {
  const auto& seg = ds.videos[w.video].segments[w.segment];
  return seg.track_id >= 0 ? static_cast<uint32_t>(seg.track_id) : 1000000u + static_cast<uint32_t>(w.segment);
}

ReplayPlan make_replay_plan(const data::PsiDataset& ds, int vehicles) {
  std::vector<std::vector<SceneFrame>> per_video(ds.videos.size());
  {
    std::vector<std::map<int32_t, std::vector<int32_t>>> by_frame(ds.videos.size());
    for (size_t i = 0; i < ds.windows.size(); ++i) {
      const auto& w = ds.windows[i];
      const auto& seg = ds.videos[w.video].segments[w.segment];
      const int32_t last = seg.frame_ids[static_cast<size_t>(w.start + data::kObservedFrames - 1)];
      by_frame[w.video][last].push_back(static_cast<int32_t>(i));
    }
    for (size_t v = 0; v < by_frame.size(); ++v) {
      for (auto& [frame, wins] : by_frame[v]) {
        per_video[v].push_back(SceneFrame{static_cast<int32_t>(v), frame, std::move(wins)});
      }
    }
  }
  ReplayPlan plan;
  for (const auto& v : per_video) plan.scene_frames += v.size();
  const int nv = static_cast<int>(ds.videos.size());
  plan.timelines.resize(static_cast<size_t>(vehicles < 1 ? 1 : vehicles));
  const int n = static_cast<int>(plan.timelines.size());
  if (nv == 0) return plan;
  const int rounds = (nv + n - 1) / n;
  for (int v = 0; v < n; ++v) {
    for (int k = 0; k < rounds; ++k) {
      const int video = (v + k * n) % nv;
      if (k > 0 && v + k * n >= nv && n <= nv) break;  // the last round may be partial
      for (const auto& f : per_video[static_cast<size_t>(video)]) plan.timelines[static_cast<size_t>(v)].push_back(f);
    }
  }
  return plan;
}

}  // namespace curbside::client

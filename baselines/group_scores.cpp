#include "curbside/baselines/group_scores.hpp"

#include <numeric>

namespace curbside::baselines {

nlohmann::json score_groups(const std::vector<double>& score, const WindowSet& w, const BootstrapOptions& options) {
  std::vector<int> video, segment;
  if (w.keys.size() == w.label.size()) {
    video = video_ids(w.keys);
    segment = segment_ids(w.keys);
  } else {
    video.resize(w.label.size());
    std::iota(video.begin(), video.end(), 0);
    segment = video;
  }
  nlohmann::json out = nlohmann::json::object();
  for (const WindowGroup& g : evaluation_groups(w)) {
    std::vector<double> s;
    std::vector<int> y, v, seg;
    for (size_t i : g.rows) {
      s.push_back(score[i]);
      y.push_back(w.label[i]);
      v.push_back(video[i]);
      seg.push_back(segment[i]);
    }
    out[g.name] = bootstrap_auc(s, y, v, seg, options).to_json();
  }
  return out;
}

}  // namespace curbside::baselines

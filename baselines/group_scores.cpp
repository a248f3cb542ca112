#include "curbside/baselines/group_scores.hpp"

#include <cstdio>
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

std::string format_estimate(const nlohmann::json& e) {
  if (!e.is_object() || !e.contains("value") || !e["value"].is_number()) return "n/a";
  char buf[64];
  if (e.contains("lo") && e["lo"].is_number())
    std::snprintf(buf, sizeof buf, "%.3f [%.3f, %.3f]", e["value"].get<double>(), e["lo"].get<double>(),
                  e["hi"].get<double>());
  else
    std::snprintf(buf, sizeof buf, "%.3f", e["value"].get<double>());
  return buf;
}

}  // namespace curbside::baselines

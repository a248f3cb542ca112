#include "curbside/baselines/window_groups.hpp"

#include <map>

namespace curbside::baselines {
namespace {

std::vector<int> dense_ids(const std::vector<data::SampleKey>& keys, bool with_track) {
  std::map<std::string, int> id;
  std::vector<int> out;
  out.reserve(keys.size());
  for (const auto& k : keys) {
    const std::string name = with_track ? k.video + '\t' + k.track : k.video;
    out.push_back(id.emplace(name, static_cast<int>(id.size())).first->second);
  }
  return out;
}

}  // namespace

WindowSet window_set(const data::FeatureSplit& split) {
  WindowSet w;
  w.label.reserve(split.label.size());
  for (float y : split.label) w.label.push_back(y > 0.5f ? 1 : 0);
  w.shifted = split.shifted;
  w.bystander = split.bystander;
  w.keys = split.keys;
  return w;
}

std::vector<WindowGroup> evaluation_groups(const WindowSet& w) {
  const bool families = !w.shifted.empty(), roles = !w.bystander.empty();
  WindowGroup base{families ? "non_shifted" : "all", {}}, ego{"ego_relevant", {}}, bystanders{"bystanders", {}};
  for (size_t i = 0; i < w.label.size(); ++i) {
    if (families && w.shifted[i]) continue;
    base.rows.push_back(i);
    if (roles) (w.bystander[i] ? bystanders : ego).rows.push_back(i);
  }
  std::vector<WindowGroup> out{std::move(base)};
  if (roles) {
    out.push_back(std::move(ego));
    out.push_back(std::move(bystanders));
  }
  return out;
}

std::vector<int> video_ids(const std::vector<data::SampleKey>& keys) { return dense_ids(keys, false); }
std::vector<int> segment_ids(const std::vector<data::SampleKey>& keys) { return dense_ids(keys, true); }

}  // namespace curbside::baselines

#include "curbside/clients/walking_pedestrians.hpp"

#include <algorithm>
#include <random>

namespace curbside::client {
namespace {

constexpr float kImageWidth = 1280.0f;
constexpr float kEgoSpeedKmh = 30.0f;  // a vehicle in town

}  // namespace

WalkingPedestrians::WalkingPedestrians(int pedestrians, uint32_t seed) {
  const int n = std::clamp(pedestrians, 1, data::kMaxPedestriansPerFrame);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> speed(1.0f, 5.0f);  // pixels per frame: a slow to a brisk walk
  std::uniform_real_distribution<float> height(80.0f, 220.0f);
  walkers_.resize(static_cast<size_t>(n));
  users_.resize(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    Walker& w = walkers_[static_cast<size_t>(k)];
    w.height = height(rng);
    w.width = 0.4f * w.height;
    w.top = 420.0f - 0.5f * w.height;  // feet near the kerb line
    w.x = (kImageWidth - w.width) * static_cast<float>(k) / static_cast<float>(n);
    w.vx = (k % 2 == 0 ? 1.0f : -1.0f) * speed(rng);
    users_[static_cast<size_t>(k)].type = data::ObjectType::pedestrian;
    users_[static_cast<size_t>(k)].track_id = k + 1;
  }
  frame_.ego_speed_kmh = kEgoSpeedKmh;
  frame_.road_users = users_.data();
  frame_.n_road_users = n;
}

const data::ObservationFrame& WalkingPedestrians::next(int64_t stamp_ns) {
  for (size_t k = 0; k < walkers_.size(); ++k) {
    Walker& w = walkers_[k];
    w.x += w.vx;
    if (w.x < 0.0f || w.x + w.width > kImageWidth) {  // turn back at the image's edge
      w.vx = -w.vx;
      w.x = std::clamp(w.x, 0.0f, kImageWidth - w.width);
    }
    users_[k].box = data::Box{w.x, w.top, w.x + w.width, w.top + w.height};
  }
  frame_.stamp_ns = stamp_ns;
  frame_.frame_index = next_index_++;
  return frame_;
}

}  // namespace curbside::client

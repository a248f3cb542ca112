#include "curbside/dds/probe_frames.hpp"

#include <chrono>
#include <string>

namespace curbside::dds {
namespace {

// A value that differs for every (vehicle, frame, pedestrian, stream, index).
float probe_value(uint32_t vehicle, uint64_t seq, int ped, int stream, int i) {
  return static_cast<float>(vehicle) * 1000.0f + static_cast<float>(seq % 997) + 0.25f * static_cast<float>(ped) +
         0.03125f * static_cast<float>(stream * 16 + i);
}

constexpr int kValuesPerStream = 8;

}  // namespace

msg::FeatureFrame make_probe_frame(uint32_t vehicle_id, uint64_t frame_seq, int n_pedestrians) {
  msg::FeatureFrame f;
  f.vehicle_id(vehicle_id);
  f.frame_seq(frame_seq);
  f.schema_hash(0x9e3779b97f4a7c15ULL ^ vehicle_id);
  f.pedestrians().resize(static_cast<size_t>(n_pedestrians));
  for (int p = 0; p < n_pedestrians; ++p) {
    auto& ped = f.pedestrians()[static_cast<size_t>(p)];
    ped.track_id(static_cast<uint32_t>(100 + p));
    std::vector<float>* streams[3] = {&ped.attention(), &ped.positional(), &ped.situational()};
    for (int s = 0; s < 3; ++s) {
      streams[s]->resize(kValuesPerStream);
      for (int i = 0; i < kValuesPerStream; ++i)
        (*streams[s])[static_cast<size_t>(i)] = probe_value(vehicle_id, frame_seq, p, s, i);
    }
  }
  f.source_stamp_ns(now_ns());  // last, so the stamp excludes building the frame
  return f;
}

bool probe_frame_is_intact(const msg::FeatureFrame& f, int n_pedestrians) {
  if (f.schema_hash() != (0x9e3779b97f4a7c15ULL ^ f.vehicle_id())) return false;
  if (f.pedestrians().size() != static_cast<size_t>(n_pedestrians)) return false;
  for (int p = 0; p < n_pedestrians; ++p) {
    const auto& ped = f.pedestrians()[static_cast<size_t>(p)];
    if (ped.track_id() != static_cast<uint32_t>(100 + p)) return false;
    const std::vector<float>* streams[3] = {&ped.attention(), &ped.positional(), &ped.situational()};
    for (int s = 0; s < 3; ++s) {
      if (streams[s]->size() != static_cast<size_t>(kValuesPerStream)) return false;
      for (int i = 0; i < kValuesPerStream; ++i) {
        if ((*streams[s])[static_cast<size_t>(i)] != probe_value(f.vehicle_id(), f.frame_seq(), p, s, i)) return false;
      }
    }
  }
  return true;
}

Status FrameLedger::observe(uint32_t vehicle_id, uint64_t frame_seq) {
  auto& seen = seen_[vehicle_id];
  if (frame_seq >= seen.size()) seen.resize(static_cast<size_t>(frame_seq) + 1, false);
  if (seen[static_cast<size_t>(frame_seq)]) {
    return internal_error("vehicle " + std::to_string(vehicle_id) + ": frame " + std::to_string(frame_seq) +
                          " arrived twice");
  }
  seen[static_cast<size_t>(frame_seq)] = true;
  auto [newest, first] = newest_.try_emplace(vehicle_id, frame_seq);
  if (!first) {
    if (frame_seq < newest->second)
      ++reordered_;
    else
      newest->second = frame_seq;
  }
  return Status::ok_status();
}

long FrameLedger::missing(uint32_t vehicles, uint64_t frames_per_vehicle) const {
  long missing = 0;
  for (uint32_t v = 0; v < vehicles; ++v) {
    auto it = seen_.find(v);
    for (uint64_t f = 0; f < frames_per_vehicle; ++f) {
      if (it == seen_.end() || f >= it->second.size() || !it->second[static_cast<size_t>(f)]) ++missing;
    }
  }
  return missing;
}

}  // namespace curbside::dds

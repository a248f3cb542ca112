#include "dds/probe_frames.hpp"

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

uint64_t now_ns() {
  return static_cast<uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
}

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
      for (int i = 0; i < kValuesPerStream; ++i) (*streams[s])[static_cast<size_t>(i)] = probe_value(vehicle_id, frame_seq, p, s, i);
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

Status OrderChecker::observe(uint32_t vehicle_id, uint64_t frame_seq) {
  auto [it, inserted] = next_.try_emplace(vehicle_id, 0);
  if (frame_seq != it->second) {
    return internal_error("vehicle " + std::to_string(vehicle_id) + ": expected frame " + std::to_string(it->second) +
                          ", got " + std::to_string(frame_seq));
  }
  it->second = frame_seq + 1;
  return Status::ok_status();
}

}  // namespace curbside::dds

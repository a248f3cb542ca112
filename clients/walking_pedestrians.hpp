// WalkingPedestrians: one vehicle's camera view for curbside-load --observations — P pedestrians
// walking back and forth across the 1280x720 image at their own speeds, reported each tick as a
// tracker would (track ids 1..P, one box each, the ego's speed; no descriptions, no driving
// decision). The tracks are continuous, so every pedestrian holds a 15-frame window after its
// first 15 ticks and the service featurises and infers it as it would a real one; the values are
// deterministic by seed.
//   WalkingPedestrians walkers(/*pedestrians=*/20, /*seed=*/1);
//   const data::ObservationFrame& f = walkers.next(stamp_ns);   // frame_index 0, 1, 2, ...
// Thread safety: one thread per instance; next()'s frame points into the instance and holds until
// the next call.
#pragma once

#include <cstdint>
#include <vector>

#include "curbside/data/streaming_extractor_frame.hpp"

namespace curbside::client {

class WalkingPedestrians {
 public:
  // `pedestrians` in [1, data::kMaxPedestriansPerFrame] (clamped).
  WalkingPedestrians(int pedestrians, uint32_t seed);

  // The next tick's frame, stamped `stamp_ns`: every pedestrian one step further.
  const data::ObservationFrame& next(int64_t stamp_ns);

 private:
  struct Walker {
    float x = 0, vx = 0;  // left edge and pixels per frame (the sign is the direction)
    float width = 0, top = 0, height = 0;
  };
  std::vector<Walker> walkers_;
  std::vector<data::RoadUser> users_;
  data::ObservationFrame frame_;
  int64_t next_index_ = 0;
};

}  // namespace curbside::client

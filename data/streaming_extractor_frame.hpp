// What a vehicle or a simulator observes at one tick, as the streaming extractor
// (streaming_extractor.hpp) takes it: plain, DDS-free views with fixed capacities. The caller
// owns the arrays the pointers name; they need to live only for the push() call.
//   RoadUser users[2] = {{ObjectType::pedestrian, 7, {900, 300, 940, 420}}, {ObjectType::car, 3, {...}}};
//   ObservationFrame f;  f.stamp_ns = t_ns;  f.frame_index = n;  f.ego_speed_kmh = 31.5f;
//   f.road_users = users;  f.n_road_users = 2;
// A frame over a capacity is rejected whole (invalid_argument naming the field), never
// truncated. Thread safety: plain values.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include "curbside/data/description_cues.hpp"
#include "curbside/data/psi_sample.hpp"

namespace curbside::data {

// Capacities of one frame (the IDL's MAX_PEDESTRIANS is kMaxPedestriansPerFrame).
inline constexpr int kMaxRoadUsersPerFrame = 128;      // road users of every class
inline constexpr int kMaxPedestriansPerFrame = 64;     // of which pedestrians: windows per tick
inline constexpr int kMaxDecisionsPerFrame = 8;        // driving-decision votes
inline constexpr int kMaxDescriptionsPerFrame = 1024;  // descriptions over all pedestrians (16 each)
inline constexpr int kMaxDescriptionBytes = 1024;      // one description's text
// Capacities of one vehicle's history (StreamingExtractor).
inline constexpr int kMaxTracksPerVehicle = 256;   // live tracks of every class
inline constexpr int kMaxDescribersPerTrack = 24;  // describers of one pedestrian within 15 frames

// One driving-decision vote (a PSI driving annotator, or the vehicle's own planner).
struct ObservedDecision {
  SpeedDecision speed = SpeedDecision::maintain;
  DirectionDecision direction = DirectionDecision::straight;
};

// One description of one pedestrian at this frame. A PSI annotator's description holds from
// its key frame on; a live describer (a captioning model, an operator) sends its current text
// every frame it still holds. Empty text and no cues: no description.
struct ObservedDescription {
  int32_t track_id = -1;      // a pedestrian among this frame's road users
  uint32_t describer_id = 0;  // who describes; at most one description per describer and track
  std::string_view text;      // at most kMaxDescriptionBytes bytes; feeds the cues and the embedding
  // Structured cue flags (0 or 1 each). When set they replace the cues detected in `text`; a
  // description with cues and no text counts for the attention stream and embeds to zero.
  std::optional<CueFlags> cues;
};

// The model's grid is 30 frames per second (PSI's rate). A producer at a lower rate R numbers
// its observations on that grid, frame_index = round(capture time in s x 30): 0, 3, 6, ... at
// 10 Hz, 0, 2, 4, ... at 15 Hz, 0, 2, 3, 5, 6, ... at 20 Hz. A step of frame_index of at most
// kMaxResampledStepFrames is resampled: the grid frames between are filled (streaming_extractor.hpp);
// a longer step is a gap in every track.
inline constexpr int kMaxResampledStepFrames = 4;  // 133 ms: 10 Hz (3) plus one frame of capture jitter

struct ObservationFrame {
  int64_t stamp_ns = 0;                // strictly increasing per vehicle; places nothing on the grid (frame_index does)
  int64_t frame_index = 0;             // >= 0, strictly increasing: the observation's frame on the 30 fps grid (above)
  std::optional<float> ego_speed_kmh;  // finite when set
  const ObservedDecision* decisions = nullptr;  // none: the decision is missing
  int n_decisions = 0;                          // <= kMaxDecisionsPerFrame
  // Track id >= 0, unique in the frame, one class per id while the track lives; box finite,
  // x1 <= x2, y1 <= y2, within one image size of the 1280x720 image (x in [-1280, 2560], y in
  // [-720, 1440]); a box just beside the image, of an object leaving it, is accepted.
  const RoadUser* road_users = nullptr;
  int n_road_users = 0;  // <= kMaxRoadUsersPerFrame, of which <= kMaxPedestriansPerFrame pedestrians
  const ObservedDescription* descriptions = nullptr;
  int n_descriptions = 0;  // <= kMaxDescriptionsPerFrame
};

}  // namespace curbside::data

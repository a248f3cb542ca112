// The feature streams of a live vehicle, tick by tick: keeps a bounded history per track of the
// frames push()ed (streaming_extractor_frame.hpp) and, for every pedestrian of the newest frame
// whose current segment holds 15 frames, writes the attention, positional and situational
// streams of the window ending at that frame, bit-identical to FeatureExtractor on the same
// frames of a PSI tree (the same arithmetic: FeatureExtractor::extract(WindowInputs)).
//   auto sx = StreamingExtractor::create(fx, {});   // Result<StreamingExtractor>; fx outlives it
//   StreamingBatch out(fx.schema());               // caller-owned, sized once
//   Status s = sx->push(frame, out);               // out.size() windows, out.attention(i), ...
// Lower rates: when frame_index steps by 2 .. kMaxResampledStepFrames (10, 15, 20 Hz on the 30 fps
// grid), the grid frames between are filled before the frame is taken: the last observed frame
// held (driving votes, road users, descriptions), with the boxes of road users in both frames
// and the ego speed (when both have one) interpolated linearly; a pedestrian seen at both ends
// goes on through them as if observed. A step of 1 fills nothing, so a 30 Hz stream is exactly
// the offline extractor's; a longer step fills nothing either and is a gap.
// Segments follow the offline reader's (FORMAT.md §6.1, psi_segments.hpp): a frame index not
// following a track's last one is a gap, the first frame after a gap is dropped, and a run
// after an earlier run of more than 16 frames (an offline segment) is a later segment;
// track_age_s counts from the segment's first frame. A track unseen for more than evict_after_frames is forgotten (its
// id is then free for any class). push() allocates nothing in steady state: only a text new to
// its track (read once), a change in the set of a window's descriptions (its embedding is
// recomputed: on the change, and when the old text leaves the window) and a rejection's message do.
// Thread safety: one StreamingExtractor per vehicle, used by one thread at a time; the
// FeatureExtractor is shared const.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "curbside/base/status.hpp"
#include "curbside/data/feature_extractor.hpp"
#include "curbside/data/streaming_extractor_frame.hpp"

namespace curbside::data {

struct StreamingExtractorOptions {
  // A track not seen for more than this many frames is evicted (90 = 3 s at 30 frames/s).
  // Must exceed the longest gap that should still continue a track as a later segment.
  int evict_after_frames = 90;
};

// Which window a row of a StreamingBatch is.
struct StreamingWindow {
  int32_t track_id = -1;
  int64_t frame_index = 0;          // the window's newest frame (t = 14); it predicts frame_index + 1
  int64_t stamp_ns = 0;             // of that frame
  int64_t segment_first_frame = 0;  // the current segment's first frame
  bool later_segment = false;
};

// Caller-owned output of push(): up to kMaxPedestriansPerFrame rows of the three streams.
class StreamingBatch {
 public:
  explicit StreamingBatch(const FeatureSchema& schema);

  int size() const noexcept { return n_; }
  const StreamingWindow& window(int i) const { return windows_[static_cast<size_t>(i)]; }
  const float* attention(int i) const { return att_.data() + static_cast<size_t>(i) * dim_att_; }
  const float* positional(int i) const { return pos_.data() + static_cast<size_t>(i) * dim_pos_; }
  const float* situational(int i) const { return sit_.data() + static_cast<size_t>(i) * dim_sit_; }

 private:
  friend class StreamingExtractor;
  int n_ = 0;
  size_t dim_att_, dim_pos_, dim_sit_;
  std::vector<StreamingWindow> windows_;
  std::vector<float> att_, pos_, sit_;
};

class StreamingExtractor {
 public:
  // Errors: evict_after_frames < 1 (invalid_argument).
  static Result<StreamingExtractor> create(const FeatureExtractor& fx, const StreamingExtractorOptions& options);

  // Adds one frame and writes the windows it completes to `out` (out.size() = 0 when none:
  // a pedestrian with fewer than 15 frames in its current segment gets nothing yet). A frame
  // that breaks a rule of ObservationFrame or a capacity is invalid_argument naming the field,
  // e.g. "observation.road_users[3].box: x1 is not finite"; the extractor is then unchanged and
  // out.size() = 0. `out` must have been made from this extractor's schema.
  [[nodiscard]] Status push(const ObservationFrame& frame, StreamingBatch& out);

  int num_tracks() const noexcept { return static_cast<int>(index_.size()); }
  // Forgets every track and frame.
  void reset();

 private:
  struct TextEntry {
    std::string text;
    bool has_cues = false;
    CueFlags given{};
    int refs = 0;  // history cells holding it
  };
  struct Describer {
    bool used = false;
    uint32_t id = 0;
    int64_t last_frame = -1;
    TextId current = kNoText;                     // its text at last_frame
    TextId pending = kNoText;                     // this frame's, while pushing
    std::array<TextId, kObservedFrames> cells{};  // by frame_index % 15
  };
  struct Track {
    bool live = false;
    int32_t id = -1;
    ObjectType type = ObjectType::other;
    int64_t last_seen = -1;
    // Pedestrians only: the current segment and the history.
    int64_t run_first = -1;  // first frame of the current segment (-1: the dropped frame after a gap)
    int run_len = 0;
    bool earlier_segment = false;              // an earlier run of this track was a segment (> 16 frames)
    std::array<Box, kObservedFrames> boxes{};  // by frame_index % 15
    std::array<Describer, kMaxDescribersPerTrack> describers{};
    std::vector<TextEntry> entries;  // [kNoText] unused
    std::vector<CueFlags> cues;      // aligned with entries: what the attention stream reads
    std::vector<TermCounts> counts;  // aligned with entries: what the embedding reads
    std::vector<TextId> free_entries;
    WindowTextCache text_cache;
  };
  struct VehicleFrame {
    int64_t frame_index = -1;
    int64_t stamp_ns = 0;
    std::optional<float> speed_kmh;
    std::array<DrivingVote, kMaxDecisionsPerFrame> driving{};
    int n_driving = 0;
    std::array<RoadUser, kMaxRoadUsersPerFrame> objects{};
    int n_objects = 0;
    RoadUserCounts counts;  // of every object: a window's target is one of the pedestrians
  };
  struct Scratch {                                                      // validation and window assembly
    std::array<std::pair<int32_t, bool>, kMaxRoadUsersPerFrame> ids{};  // (track id, is a pedestrian), sorted
    std::array<std::pair<int32_t, uint32_t>, kMaxDescriptionsPerFrame> described{};
    std::array<std::array<TextId, kObservedFrames>, kMaxDescribersPerTrack> rows{};
    std::array<const TextId*, kMaxDescribersPerTrack> row_ptrs{};
    std::array<Box, kObservedFrames> boxes{};
    std::array<std::pair<int32_t, int>, kMaxRoadUsersPerFrame> current{};  // (track id, road user) of the frame, sorted
  };

  StreamingExtractor(const FeatureExtractor& fx, const StreamingExtractorOptions& options);
  Status validate(const ObservationFrame& f);
  Status validate_clock_and_ego(const ObservationFrame& f) const;
  Status validate_road_users(const ObservationFrame& f);  // fills scratch_->ids
  Status validate_descriptions(const ObservationFrame& f);
  bool evictable(const Track& t, int64_t frame) const noexcept;
  int find_track(int32_t id) const noexcept;  // slot or -1
  void evict(int slot);
  void observe(Track& t, const RoadUser& u, int64_t frame);
  void forget_stale_describers(Track& t, int64_t frame);
  void describe(Track& t, const ObservedDescription& o);
  void record_descriptions(Track& t, int64_t frame);
  TextId intern(Track& t, const Describer& d, const ObservedDescription& o);
  void set_cell(Track& t, Describer& d, int pos, TextId id);
  void resample(const ObservationFrame& f);  // fills the grid frames between last_frame_ and f's
  void emit(Track& t, const VehicleFrame& vf, StreamingBatch& out);

  const FeatureExtractor* fx_;
  StreamingExtractorOptions options_;
  int64_t last_frame_ = -1;
  int64_t last_stamp_ns_ = 0;
  std::vector<Track> tracks_;                   // kMaxTracksPerVehicle slots
  std::vector<std::pair<int32_t, int>> index_;  // (track id, slot) of live tracks, sorted by id
  std::vector<int> free_slots_;
  std::vector<VehicleFrame> frames_;  // by frame_index % 15
  std::unique_ptr<Scratch> scratch_;
  FeatureExtractor::Workspace ws_;
};

}  // namespace curbside::data

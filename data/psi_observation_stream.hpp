// PsiObservationStream: a PSI video as the ObservationFrames a vehicle would have sent, one per frame id:
// the frame's cv objects as road users, its speed and driving votes, and for every target
// pedestrian inside one of its segments the annotators' extended descriptions at that frame
// (describer id = the annotator's index in the segment). Frame f is stamped f * 1/30 s (a live
// replay restamps it with the clock) and has frame_index f. Used by curbside-replay
// --observations and the streaming parity tests.
//   PsiObservationStream stream(dataset.videos[0]);
//   for (int f = 0; f < stream.num_frames(); ++f) Status s = sx.push(stream.frame(f), out);
// Thread safety: one stream per thread; frame()'s result lives until the next call.
#pragma once

#include <vector>

#include "curbside/data/psi_sample.hpp"
#include "curbside/data/streaming_extractor_frame.hpp"

namespace curbside::data {

class PsiObservationStream {
 public:
  explicit PsiObservationStream(const PsiVideo& video) : video_(&video) {}

  int num_frames() const { return static_cast<int>(video_->frames.size()); }

  const ObservationFrame& frame(int f) {
    const VideoFrame& vf = video_->frames[static_cast<size_t>(f)];
    users_ = vf.objects;
    decisions_.clear();
    for (const DrivingVote& d : vf.driving) decisions_.push_back({d.speed, d.direction});
    descriptions_.clear();
    for (const PedestrianSegment& s : video_->segments) {
      if (f < s.frame_ids.front() || f > s.frame_ids.back()) continue;
      const size_t pos = static_cast<size_t>(f - s.frame_ids.front());
      for (size_t a = 0; a < s.annotators.size(); ++a) {
        const TextId id = s.annotators[a].description[pos];
        if (id == kNoText) continue;
        ObservedDescription d;
        d.track_id = s.track_id;
        d.describer_id = static_cast<uint32_t>(a);
        d.text = video_->text(id);
        descriptions_.push_back(d);
      }
    }
    frame_ = ObservationFrame{};
    frame_.stamp_ns = static_cast<int64_t>(f) * 33'333'333 + 1;
    frame_.frame_index = f;
    frame_.ego_speed_kmh = vf.speed_kmh;
    frame_.decisions = decisions_.data();
    frame_.n_decisions = static_cast<int>(decisions_.size());
    frame_.road_users = users_.data();
    frame_.n_road_users = static_cast<int>(users_.size());
    frame_.descriptions = descriptions_.data();
    frame_.n_descriptions = static_cast<int>(descriptions_.size());
    return frame_;
  }

 private:
  const PsiVideo* video_;
  std::vector<RoadUser> users_;
  std::vector<ObservedDecision> decisions_;
  std::vector<ObservedDescription> descriptions_;
  ObservationFrame frame_;
};

}  // namespace curbside::data

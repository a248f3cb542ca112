#include "curbside/data/psi_segments.hpp"

#include <algorithm>
#include <cstdlib>

namespace curbside::data {

std::vector<std::pair<size_t, size_t>> split_runs(const std::vector<int>& frames) {
  std::vector<std::pair<size_t, size_t>> runs;
  if (frames.empty()) return runs;
  // The first run starts with index 0; after a gap the run restarts empty and only frames that
  // follow a consecutive pair are added, so the frame right after the gap is lost.
  size_t begin = 0;
  for (size_t i = 1; i < frames.size(); ++i) {
    if (frames[i] != frames[i - 1] + 1) {
      runs.emplace_back(begin, i);
      begin = i + 1;  // frames[i] is dropped
    }
  }
  runs.emplace_back(std::min(begin, frames.size()), frames.size());
  // A run that lost its only frame is [i+1, i+1) or begins past the end: keep as empty.
  for (auto& r : runs) r.second = std::max(r.first, r.second);
  return runs;
}

Result<std::vector<PedestrianSegment>> build_segments(const RawPedestrian& p, const std::string& where,
                                                      int max_track_size) {
  const size_t n = p.observed_frames.size();
  for (size_t i = 1; i < n; ++i) {
    if (p.observed_frames[i] <= p.observed_frames[i - 1]) {
      return invalid_argument(where + ".observed_frames[" + std::to_string(i) + "]: frame " +
                              std::to_string(p.observed_frames[i]) + " does not follow " +
                              std::to_string(p.observed_frames[i - 1]));
    }
  }
  if (p.bboxes.size() != n) return internal_error(where + ": bboxes not aligned with observed_frames");
  std::vector<const RawAnnotator*> annotators;
  for (const RawAnnotator& a : p.annotators) {
    if (a.intent.size() != n || a.description.size() != n || a.key_frame.size() != n) {
      return internal_error(where + ".cognitive_annotations." + a.id + ": lists not aligned");
    }
    for (const auto& v : a.intent) {
      if (!v) return internal_error(where + ".cognitive_annotations." + a.id + ": intent not extended");
    }
    annotators.push_back(&a);
  }
  std::sort(annotators.begin(), annotators.end(),
            [](const RawAnnotator* a, const RawAnnotator* b) { return a->id < b->id; });

  std::vector<std::pair<size_t, size_t>> kept;
  for (const auto& r : split_runs(p.observed_frames)) {
    if (r.second - r.first > static_cast<size_t>(max_track_size)) kept.push_back(r);
  }
  int track_id = -1;
  if (p.track.rfind("track_", 0) == 0) {
    char* end = nullptr;
    const long v = std::strtol(p.track.c_str() + 6, &end, 10);
    if (end != nullptr && *end == '\0' && end != p.track.c_str() + 6) track_id = static_cast<int>(v);
  }

  std::vector<PedestrianSegment> out;
  for (size_t k = 0; k < kept.size(); ++k) {
    const auto [b, e] = kept[k];
    PedestrianSegment s;
    s.name = kept.size() == 1 ? p.track : p.track + "-" + std::to_string(k);
    s.source_track = p.track;
    s.track_id = track_id;
    s.frame_ids.assign(p.observed_frames.begin() + b, p.observed_frames.begin() + e);
    s.boxes.assign(p.bboxes.begin() + b, p.bboxes.begin() + e);
    for (const RawAnnotator* a : annotators) {
      AnnotatorLabels l;
      l.annotator = a->id;
      for (size_t i = b; i < e; ++i) l.intent.push_back(*a->intent[i]);
      l.description.assign(a->description.begin() + b, a->description.begin() + e);
      l.key_frame.assign(a->key_frame.begin() + b, a->key_frame.begin() + e);
      s.annotators.push_back(std::move(l));
    }
    std::vector<Intent> votes(s.annotators.size());
    for (size_t i = 0; i < e - b; ++i) {
      for (size_t a = 0; a < s.annotators.size(); ++a) votes[a] = s.annotators[a].intent[i];
      const VoteAggregate agg = aggregate_votes(votes);
      s.soft_label.push_back(agg.soft_label);
      s.label.push_back(agg.label);
      s.disagreement.push_back(agg.disagreement);
    }
    out.push_back(std::move(s));
  }
  return out;
}

int window_stride(double overlap) noexcept {
  const int s = static_cast<int>((1.0 - overlap) * 15.0);
  return std::max(1, s);
}

std::vector<SampleWindow> build_windows(const PsiVideo& video, int video_index, int stride) {
  stride = std::max(1, stride);
  std::vector<SampleWindow> out;
  for (size_t si = 0; si < video.segments.size(); ++si) {
    const PedestrianSegment& s = video.segments[si];
    const int len = static_cast<int>(s.frame_ids.size());
    for (int start = 0; start + kWindowFrames <= len; start += stride) {
      const int lab = start + kObservedFrames;
      SampleWindow w;
      w.video = video_index;
      w.segment = static_cast<int32_t>(si);
      w.start = start;
      w.split = video.split;
      w.label_frame = s.frame_ids[lab];
      w.label = s.label[lab];
      w.soft_label = s.soft_label[lab];
      w.disagreement = s.disagreement[lab];
      out.push_back(w);
    }
  }
  return out;
}

}  // namespace curbside::data

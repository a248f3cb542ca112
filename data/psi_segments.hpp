// The baseline's pedestrian segments and sample windows (PSI-Intent-Prediction
// create_database.py / process_sequence.py / prepare_data.py, FORMAT.md §6.1).
//   auto segs = build_segments(extended_pedestrian, where);   // Result<vector<PedestrianSegment>>
//   auto wins = build_windows(video, video_index, /*stride=*/1);
// Thread safety: pure functions.
#pragma once

#include <string>
#include <vector>

#include "curbside/base/status.hpp"
#include "curbside/data/psi_raw.hpp"
#include "curbside/data/psi_sample.hpp"

namespace curbside::data {

// max_track_size: observe + predict = 15 + 1 (the trajectory baseline uses 60).
inline constexpr int kMaxTrackSize = kWindowFrames;

// Splits the observed frames of an extended pedestrian into runs exactly as create_database.py:
// without gaps the whole track is one run; with gaps the runs are the maximal consecutive
// stretches, but every run after a gap loses its first frame (the quirk of §6.1). Runs of
// length > max_track_size survive; one survivor keeps the name track_N, two or more are named
// track_N-0, track_N-1, … in order. Each segment carries the annotators (sorted by key) sliced
// alike and the per-position vote aggregates. Errors: an annotator without an intent at some
// position (internal: the input was not extended), frames not ascending (invalid_argument).
[[nodiscard]] Result<std::vector<PedestrianSegment>> build_segments(const RawPedestrian& p, const std::string& where,
                                                                    int max_track_size = kMaxTrackSize);

// The runs of §6.1 as [begin, end) index ranges into p.observed_frames, before the length test.
[[nodiscard]] std::vector<std::pair<size_t, size_t>> split_runs(const std::vector<int>& frames);

// Windows of kWindowFrames positions starting at 0, stride, 2·stride, … ≤ length − 16, for every
// segment of `video` (stride = max(1, int((1 − overlap)·15)): 1 for train overlap 0.9 and for
// val/test overlap 1). Label fields are the segment's aggregates at start + 15.
[[nodiscard]] std::vector<SampleWindow> build_windows(const PsiVideo& video, int video_index, int stride = 1);

// max(1, int((1 - overlap) * 15)) in double arithmetic, as prepare_data.py.
[[nodiscard]] int window_stride(double overlap) noexcept;

}  // namespace curbside::data

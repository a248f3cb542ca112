// The official key-frame extension of PSI-Dataset (extend_intent_annotation.py and
// extend_driving_decision_annotation.py), reproduced with its quirks (FORMAT.md §5).
//   CURBSIDE_RETURN_IF_ERROR(extend_intent_key_frames(pedestrian, "video_0001/...json: pedestrians.track_3"));
//   CURBSIDE_RETURN_IF_ERROR(extend_driving_key_frames(driving, "video_0001/driving_decision.json"));
// Thread safety: pure functions on their argument.
#pragma once

#include <string>

#include "curbside/base/status.hpp"
#include "curbside/data/psi_raw.hpp"

namespace curbside::data {

// §5.1 on one pedestrian, in place:
//  1. per annotator, intent forward fill over list positions, the carried value starting not_sure;
//  2. per annotator, description backward fill, the carried value starting at the last element;
//  3. the already-crossed cut: if the mode of the annotators' last intents (file order, first of
//     the tied values wins) is cross, keep positions 0 … cut, where cut is the latest key frame K
//     of any annotator if the box centre at K is on the same side of x = 640 as at the end
//     ((cx(K)-640)·(cx(E)-640) >= 0), else the first position after K that is.
// Errors (invalid_argument, naming `where`): list lengths differ; no positions; mode cross but no
// annotator has a key frame (the official script crashes there).
[[nodiscard]] Status extend_intent_key_frames(RawPedestrian& p, const std::string& where);

// The mode rule of step 3, exposed for tests: the earliest value in `values` whose count is the
// maximum (only a strictly greater count replaces the current mode).
[[nodiscard]] Intent mode_first_wins(const std::vector<Intent>& values);

// §5.2 on one video, in place. Frames are visited in byte-wise order of their "frame_N" keys
// (frame_0, frame_1, frame_10, frame_100, …): speed and direction are forward-filled per annotator
// from maintainSpeed / goStraight, explanations backward-filled starting from the explanation at
// the lexicographically last key. Every annotator must be present in every frame.
[[nodiscard]] Status extend_driving_key_frames(RawDriving& d, const std::string& where);

}  // namespace curbside::data

// PSI annotation records as parsed from the cognitive-annotation files, before the official
// key-frame extension (data/psi_extension.hpp) and segmentation (data/psi_segments.hpp).
// An empty string in the file is std::nullopt / kNoText here; text is interned per video.
//   RawPedestrian p = ...;  CURBSIDE_RETURN_IF_ERROR(extend_intent_key_frames(p, where));
// Thread safety: plain values.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "curbside/data/psi_sample.hpp"

namespace curbside::data {

// One annotator of one pedestrian (pedestrian_intent.json cognitive_annotations.<id>).
struct RawAnnotator {
  std::string id;                             // "nlp_vid_11_uid_4760"
  std::vector<std::optional<Intent>> intent;  // nullopt where the file has ""
  std::vector<TextId> description;            // kNoText where the file has ""
  std::vector<uint8_t> key_frame;             // 1 where the file's key_frame != 0
};

// One target pedestrian (pedestrian_intent.json pedestrians.<track>).
struct RawPedestrian {
  std::string track;  // "track_13"
  std::vector<int> observed_frames;
  std::vector<Box> bboxes;  // aligned with observed_frames
  // (x1 + x2) / 2 of each box in double from the file's numbers, so the already-crossed midline
  // test (§5.1) decides exactly as Python does even where float boxes would round onto x = 640.
  std::vector<double> center_x;
  std::vector<RawAnnotator> annotators;  // in file (key) order: the tie rule of §5.1 needs it
};

// One annotator's driving decision at one frame (driving_decision.json).
struct RawDrivingVote {
  std::optional<SpeedDecision> speed;          // nullopt where the file has ""
  std::optional<DirectionDecision> direction;  // nullopt where the file has ""
  TextId explanation = kNoText;
  uint8_t key_frame = 0;
};

// driving_decision.json of one video.
struct RawDriving {
  std::vector<std::string> frame_keys;             // "frame_N", in file order
  std::vector<int> frame_ids;                      // N, aligned with frame_keys
  std::vector<std::string> annotators;             // keys of the first frame in file order (§5.2)
  std::vector<std::vector<RawDrivingVote>> votes;  // [frame][annotator]
};

}  // namespace curbside::data

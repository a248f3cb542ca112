// The IDL ObservationFrame (idl/curbside.idl, topic curbside/observations) as the streaming
// extractor's ObservationFrame (data/streaming_extractor_frame.hpp): the sibling of
// frame_translation.hpp for observations. translate_observation() checks what the IDL can carry
// but the model types cannot (an enum value out of range, a track id above 2^31 - 1, a frame
// index or stamp above 2^63 - 1, a cue octet other than 0 or 1) and copies the sample into a
// fixed-capacity ObservationRecord, which can wait in a queue after the DDS sample is reused;
// extractor_frame() views a record as the extractor's frame. Every other rule (boxes, time going
// backwards, a reused track id of another class, too many tracks, ...) is the extractor's,
// checked in StreamingExtractor::push() on the vehicle's worker. Nothing here allocates.
//   ObservationRecord rec;
//   ObservationError e = translate_observation(sample, rec);   // e.field != none: answer INVALID_ARGUMENT
//   ObservationViews views;
//   Status s = extractor.push(extractor_frame(rec, views), batch);
// Thread safety: pure functions over their arguments.
#pragma once

#include <array>
#include <cstdint>

#include "curbside/data/streaming_extractor_frame.hpp"
#include "curbside/idl/curbside.h"
#include "curbside/service/fixed_text.hpp"

namespace curbside::service {

inline constexpr int kMaxRoadUsers = static_cast<int>(msg::MAX_ROAD_USERS);
inline constexpr int kMaxDecisionVotes = static_cast<int>(msg::MAX_DECISION_VOTES);
inline constexpr int kMaxDescriptions = static_cast<int>(msg::MAX_DESCRIPTIONS);
inline constexpr int kMaxDescriptionChars = static_cast<int>(msg::MAX_DESCRIPTION_CHARS);
inline constexpr int kDescriptionCues = static_cast<int>(msg::DESCRIPTION_CUES);

// The IDL's capacities never exceed the extractor's, so every valid sample fits it.
static_assert(kMaxRoadUsers <= data::kMaxRoadUsersPerFrame);
static_assert(kMaxDecisionVotes <= data::kMaxDecisionsPerFrame);
static_assert(kMaxDescriptions <= data::kMaxDescriptionsPerFrame);
static_assert(kMaxDescriptionChars <= data::kMaxDescriptionBytes);
static_assert(kDescriptionCues == data::kNumDescriptionCues);
static_assert(static_cast<int>(msg::OBJECT_OTHER) + 1 == data::kNumObjectTypes);

// One observation, copied out of the DDS sample.
struct ObservationRecord {
  struct Description {
    int32_t track_id = -1;
    uint32_t describer_id = 0;
    int text_bytes = 0;
    bool has_cues = false;
    data::CueFlags cues{};
    char text[kMaxDescriptionChars] = {};
  };

  uint32_t vehicle_id = 0;
  uint64_t frame_seq = 0;
  uint64_t source_stamp_ns = 0;
  int64_t frame_index = 0;
  bool has_ego_speed = false;
  float ego_speed_kmh = 0.0f;
  int n_decisions = 0;
  int n_road_users = 0;
  int n_descriptions = 0;
  std::array<data::ObservedDecision, kMaxDecisionVotes> decisions{};
  std::array<data::RoadUser, kMaxRoadUsers> road_users{};
  std::array<Description, kMaxDescriptions> descriptions{};
};

// Which field of an ObservationFrame translate_observation() refused.
enum class ObservationField : uint8_t {
  none = 0,
  source_stamp_ns,       // got = the stamp (above 2^63 - 1)
  frame_index,           // got = the index (above 2^63 - 1)
  decisions,             // got = count, bound = MAX_DECISION_VOTES
  decision_speed,        // index = vote, got = the enum value
  decision_direction,    // index = vote, got = the enum value
  road_users,            // got = count, bound = MAX_ROAD_USERS
  road_user_track_id,    // index = road user, got = the id (above 2^31 - 1)
  road_user_class,       // index = road user, got = the enum value
  descriptions,          // got = count, bound = MAX_DESCRIPTIONS
  description_track_id,  // index = description, got = the id (above 2^31 - 1)
  description_text,      // index = description, got = bytes, bound = MAX_DESCRIPTION_CHARS
  description_cue,       // index = description, cue = flag, negated, got = the octet
};

struct ObservationError {
  ObservationField field = ObservationField::none;
  int index = -1;
  int cue = -1;
  bool negated = false;  // description_cue: cues_negated (else cues_stated)
  uint64_t got = 0;
  uint64_t bound = 0;
};

// Copies `in` into `out` (the header always, the rest when valid) and returns the first problem.
[[nodiscard]] ObservationError translate_observation(const msg::ObservationFrame& in, ObservationRecord& out) noexcept;

// "observation.road_users[3].object_class: 17 is not an ObjectClass", ... (the extractor's own
// messages name fields the same way: "observation.road_users[3].box: x1 is not finite").
void describe_observation_error(const ObservationError& e, FixedText<msg::MAX_MESSAGE_CHARS>& text) noexcept;

// Storage for extractor_frame()'s views of one record.
struct ObservationViews {
  std::array<data::ObservedDescription, kMaxDescriptions> descriptions{};
};

// The extractor's view of `record`: its pointers name `record` and `views`, which must outlive
// the push() that reads it. The ego speed is set only when has_ego_speed; no vote: decision missing.
data::ObservationFrame extractor_frame(const ObservationRecord& record, ObservationViews& views) noexcept;

}  // namespace curbside::service

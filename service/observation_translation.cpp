#include "curbside/service/observation_translation.hpp"

#include <cstring>
#include <limits>

namespace curbside::service {
namespace {

constexpr uint64_t kMaxInt64 = static_cast<uint64_t>(std::numeric_limits<int64_t>::max());
constexpr uint32_t kMaxInt32 = static_cast<uint32_t>(std::numeric_limits<int32_t>::max());

ObservationError error(ObservationField field, int index, uint64_t got, uint64_t bound = 0) noexcept {
  ObservationError e;
  e.field = field;
  e.index = index;
  e.got = got;
  e.bound = bound;
  return e;
}

ObservationError translate_decisions(const msg::ObservationFrame& in, ObservationRecord& out) noexcept {
  const auto& votes = in.decisions();
  if (votes.size() > static_cast<size_t>(kMaxDecisionVotes))
    return error(ObservationField::decisions, -1, votes.size(), kMaxDecisionVotes);
  for (size_t i = 0; i < votes.size(); ++i) {
    const auto speed = static_cast<uint32_t>(votes[i].speed());
    const auto direction = static_cast<uint32_t>(votes[i].direction());
    if (speed > static_cast<uint32_t>(msg::SPEED_INCREASE))
      return error(ObservationField::decision_speed, static_cast<int>(i), speed);
    if (direction > static_cast<uint32_t>(msg::DIRECTION_RIGHT))
      return error(ObservationField::decision_direction, static_cast<int>(i), direction);
    // The IDL enums and data::SpeedDecision / DirectionDecision share their order.
    out.decisions[i].speed = static_cast<data::SpeedDecision>(speed);
    out.decisions[i].direction = static_cast<data::DirectionDecision>(direction);
  }
  out.n_decisions = static_cast<int>(votes.size());
  return {};
}

ObservationError translate_road_users(const msg::ObservationFrame& in, ObservationRecord& out) noexcept {
  const auto& users = in.road_users();
  if (users.size() > static_cast<size_t>(kMaxRoadUsers))
    return error(ObservationField::road_users, -1, users.size(), kMaxRoadUsers);
  for (size_t i = 0; i < users.size(); ++i) {
    const msg::ObservedRoadUser& u = users[i];
    if (u.track_id() > kMaxInt32) return error(ObservationField::road_user_track_id, static_cast<int>(i), u.track_id());
    const auto cls = static_cast<uint32_t>(u.object_class());
    if (cls > static_cast<uint32_t>(msg::OBJECT_OTHER))
      return error(ObservationField::road_user_class, static_cast<int>(i), cls);
    data::RoadUser& r = out.road_users[i];
    r.type = static_cast<data::ObjectType>(cls);  // same order as the IDL's ObjectClass
    r.track_id = static_cast<int>(u.track_id());
    r.box = data::Box{u.box().x1(), u.box().y1(), u.box().x2(), u.box().y2()};
  }
  out.n_road_users = static_cast<int>(users.size());
  return {};
}

ObservationError translate_descriptions(const msg::ObservationFrame& in, ObservationRecord& out) noexcept {
  const auto& descriptions = in.descriptions();
  if (descriptions.size() > static_cast<size_t>(kMaxDescriptions))
    return error(ObservationField::descriptions, -1, descriptions.size(), kMaxDescriptions);
  for (size_t i = 0; i < descriptions.size(); ++i) {
    const msg::PedestrianDescription& d = descriptions[i];
    const int at = static_cast<int>(i);
    if (d.track_id() > kMaxInt32) return error(ObservationField::description_track_id, at, d.track_id());
    const size_t bytes = d.text().size();
    if (bytes > static_cast<size_t>(kMaxDescriptionChars))
      return error(ObservationField::description_text, at, bytes, kMaxDescriptionChars);
    ObservationRecord::Description& r = out.descriptions[i];
    r.track_id = static_cast<int32_t>(d.track_id());
    r.describer_id = d.describer_id();
    r.has_cues = d.has_cues();
    r.cues = data::CueFlags{};
    if (r.has_cues) {
      for (int c = 0; c < kDescriptionCues; ++c) {
        const uint8_t stated = d.cues_stated()[static_cast<size_t>(c)];
        const uint8_t negated = d.cues_negated()[static_cast<size_t>(c)];
        if (stated > 1 || negated > 1) {
          ObservationError e = error(ObservationField::description_cue, at, stated > 1 ? stated : negated);
          e.cue = c;
          e.negated = stated <= 1;
          return e;
        }
        r.cues.stated[static_cast<size_t>(c)] = stated;
        r.cues.negated[static_cast<size_t>(c)] = negated;
      }
    }
    std::memcpy(r.text, d.text().c_str(), bytes);
    r.text_bytes = static_cast<int>(bytes);
  }
  out.n_descriptions = static_cast<int>(descriptions.size());
  return {};
}

const char* cue_name(int c) noexcept {
  static constexpr const char* kNames[] = {"gaze",        "head_turn", "hesitation",   "stepping_back", "commitment",
                                           "distraction", "gesture",   "letting_pass", "ego_slowing",   "crosswalk"};
  static_assert(sizeof(kNames) / sizeof(kNames[0]) == data::kNumDescriptionCues);
  return c >= 0 && c < data::kNumDescriptionCues ? kNames[c] : "?";
}

}  // namespace

ObservationError translate_observation(const msg::ObservationFrame& in, ObservationRecord& out) noexcept {
  out.vehicle_id = in.vehicle_id();
  out.frame_seq = in.frame_seq();
  out.source_stamp_ns = in.source_stamp_ns();
  out.frame_index = 0;
  out.has_ego_speed = in.has_ego_speed();
  out.ego_speed_kmh = in.ego_speed_kmh();
  out.n_decisions = out.n_road_users = out.n_descriptions = 0;

  if (in.source_stamp_ns() > kMaxInt64) return error(ObservationField::source_stamp_ns, -1, in.source_stamp_ns());
  if (in.frame_index() > kMaxInt64) return error(ObservationField::frame_index, -1, in.frame_index());
  out.frame_index = static_cast<int64_t>(in.frame_index());
  ObservationError e = translate_decisions(in, out);
  if (e.field == ObservationField::none) e = translate_road_users(in, out);
  if (e.field == ObservationField::none) e = translate_descriptions(in, out);
  if (e.field != ObservationField::none) out.n_decisions = out.n_road_users = out.n_descriptions = 0;
  return e;
}

void describe_observation_error(const ObservationError& e, FixedText<msg::MAX_MESSAGE_CHARS>& t) noexcept {
  t.clear();
  auto element = [&t](const char* field, int index) -> FixedText<msg::MAX_MESSAGE_CHARS>& {
    return t.append("observation.").append(field).append("[").append_int(index).append("]");
  };
  switch (e.field) {
    case ObservationField::none:
      t.append("ok");
      return;
    case ObservationField::source_stamp_ns:
      t.append("observation.source_stamp_ns: ").append_uint(e.got).append(" is above 2^63 - 1");
      return;
    case ObservationField::frame_index:
      t.append("observation.frame_index: ").append_uint(e.got).append(" is above 2^63 - 1");
      return;
    case ObservationField::decisions:
      t.append("observation.decisions: ").append_uint(e.got).append(" votes, more than MAX_DECISION_VOTES = ");
      t.append_uint(e.bound);
      return;
    case ObservationField::decision_speed:
      element("decisions", e.index).append(".speed: ").append_uint(e.got).append(" is not a SpeedVote");
      return;
    case ObservationField::decision_direction:
      element("decisions", e.index).append(".direction: ").append_uint(e.got).append(" is not a DirectionVote");
      return;
    case ObservationField::road_users:
      t.append("observation.road_users: ").append_uint(e.got).append(" entries, more than MAX_ROAD_USERS = ");
      t.append_uint(e.bound);
      return;
    case ObservationField::road_user_track_id:
      element("road_users", e.index).append(".track_id: ").append_uint(e.got).append(" is above 2^31 - 1");
      return;
    case ObservationField::road_user_class:
      element("road_users", e.index).append(".object_class: ").append_uint(e.got).append(" is not an ObjectClass");
      return;
    case ObservationField::descriptions:
      t.append("observation.descriptions: ").append_uint(e.got).append(" entries, more than MAX_DESCRIPTIONS = ");
      t.append_uint(e.bound);
      return;
    case ObservationField::description_track_id:
      element("descriptions", e.index).append(".track_id: ").append_uint(e.got).append(" is above 2^31 - 1");
      return;
    case ObservationField::description_text:
      element("descriptions", e.index).append(".text: ").append_uint(e.got).append(" bytes, more than ");
      t.append("MAX_DESCRIPTION_CHARS = ").append_uint(e.bound);
      return;
    case ObservationField::description_cue:
      element("descriptions", e.index).append(e.negated ? ".cues_negated[" : ".cues_stated[").append_int(e.cue);
      t.append("] (").append(cue_name(e.cue)).append("): ").append_uint(e.got).append(", must be 0 or 1");
      return;
  }
  t.append("observation: unknown error");
}

data::ObservationFrame extractor_frame(const ObservationRecord& r, ObservationViews& views) noexcept {
  data::ObservationFrame f;
  f.stamp_ns = static_cast<int64_t>(r.source_stamp_ns);
  f.frame_index = r.frame_index;
  if (r.has_ego_speed) f.ego_speed_kmh = r.ego_speed_kmh;
  f.decisions = r.decisions.data();
  f.n_decisions = r.n_decisions;
  f.road_users = r.road_users.data();
  f.n_road_users = r.n_road_users;
  for (int i = 0; i < r.n_descriptions; ++i) {
    const ObservationRecord::Description& d = r.descriptions[static_cast<size_t>(i)];
    data::ObservedDescription& o = views.descriptions[static_cast<size_t>(i)];
    o.track_id = d.track_id;
    o.describer_id = d.describer_id;
    o.text = std::string_view(d.text, static_cast<size_t>(d.text_bytes));
    if (d.has_cues) {
      o.cues = d.cues;
    } else {
      o.cues.reset();
    }
  }
  f.descriptions = views.descriptions.data();
  f.n_descriptions = r.n_descriptions;
  return f;
}

}  // namespace curbside::service

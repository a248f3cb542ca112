#include "curbside/clients/observation_publisher.hpp"

#include <string>

#include "curbside/clients/subscription.hpp"

namespace curbside::client {
namespace {

std::string at(const char* field, int i) { return std::string("observation.") + field + "[" + std::to_string(i) + "]"; }

Status over(const char* field, int n, const char* bound_name, uint32_t bound) {
  return invalid_argument(std::string("observation.") + field + ": " + std::to_string(n) + " entries, more than " +
                          bound_name + " = " + std::to_string(bound));
}

}  // namespace

Result<std::unique_ptr<ObservationPublisher>> ObservationPublisher::create(dds::Participant& participant) {
  auto w =
      dds::Writer<msg::ObservationFramePubSubType>::create(participant, kObservationsTopic, "curbside_features_writer");
  if (!w) return w.status();
  return std::unique_ptr<ObservationPublisher>(new ObservationPublisher(std::move(*w)));
}

Status ObservationPublisher::to_sample(uint32_t vehicle_id, uint64_t frame_seq, const data::ObservationFrame& f,
                                       msg::ObservationFrame& o) {
  if (f.stamp_ns < 0) return invalid_argument("observation.stamp_ns: " + std::to_string(f.stamp_ns) + " is negative");
  if (f.frame_index < 0)
    return invalid_argument("observation.frame_index: " + std::to_string(f.frame_index) + " is negative");
  if (f.n_decisions < 0 || f.n_decisions > static_cast<int>(msg::MAX_DECISION_VOTES))
    return over("decisions", f.n_decisions, "MAX_DECISION_VOTES", msg::MAX_DECISION_VOTES);
  if (f.n_road_users < 0 || f.n_road_users > static_cast<int>(msg::MAX_ROAD_USERS))
    return over("road_users", f.n_road_users, "MAX_ROAD_USERS", msg::MAX_ROAD_USERS);
  if (f.n_descriptions < 0 || f.n_descriptions > static_cast<int>(msg::MAX_DESCRIPTIONS))
    return over("descriptions", f.n_descriptions, "MAX_DESCRIPTIONS", msg::MAX_DESCRIPTIONS);
  o.vehicle_id(vehicle_id);
  o.frame_seq(frame_seq);
  o.source_stamp_ns(static_cast<uint64_t>(f.stamp_ns));
  o.frame_index(static_cast<uint64_t>(f.frame_index));
  o.has_ego_speed(f.ego_speed_kmh.has_value());
  o.ego_speed_kmh(f.ego_speed_kmh.value_or(0.0f));
  o.decisions().resize(static_cast<size_t>(f.n_decisions));
  for (int i = 0; i < f.n_decisions; ++i) {
    // The IDL's SpeedVote / DirectionVote share data::SpeedDecision / DirectionDecision's order.
    o.decisions()[static_cast<size_t>(i)].speed(static_cast<msg::SpeedVote>(f.decisions[i].speed));
    o.decisions()[static_cast<size_t>(i)].direction(static_cast<msg::DirectionVote>(f.decisions[i].direction));
  }
  o.road_users().resize(static_cast<size_t>(f.n_road_users));
  for (int i = 0; i < f.n_road_users; ++i) {
    const data::RoadUser& u = f.road_users[i];
    if (u.track_id < 0)
      return invalid_argument(at("road_users", i) + ".track_id: " + std::to_string(u.track_id) + " is negative");
    msg::ObservedRoadUser& r = o.road_users()[static_cast<size_t>(i)];
    r.track_id(static_cast<uint32_t>(u.track_id));
    r.object_class(static_cast<msg::ObjectClass>(u.type));  // same order as data::ObjectType
    r.box().x1(u.box.x1);
    r.box().y1(u.box.y1);
    r.box().x2(u.box.x2);
    r.box().y2(u.box.y2);
  }
  o.descriptions().resize(static_cast<size_t>(f.n_descriptions));
  for (int i = 0; i < f.n_descriptions; ++i) {
    const data::ObservedDescription& d = f.descriptions[i];
    if (d.track_id < 0)
      return invalid_argument(at("descriptions", i) + ".track_id: " + std::to_string(d.track_id) + " is negative");
    if (d.text.size() > msg::MAX_DESCRIPTION_CHARS) {
      return invalid_argument(
          at("descriptions", i) + ".text: " + std::to_string(d.text.size()) +
          " bytes, more than MAX_DESCRIPTION_CHARS = " + std::to_string(msg::MAX_DESCRIPTION_CHARS));
    }
    if (const size_t nul = d.text.find('\0'); nul != std::string_view::npos) {
      // The IDL's string ends at its first NUL: the service would read a shorter text.
      return invalid_argument(at("descriptions", i) + ".text: a NUL byte at offset " + std::to_string(nul));
    }
    msg::PedestrianDescription& p = o.descriptions()[static_cast<size_t>(i)];
    p.track_id(static_cast<uint32_t>(d.track_id));
    p.describer_id(d.describer_id);
    // fixed_string::assign(data, n) copies n bytes and writes no terminator, while the generated
    // serialiser sends c_str(): in a reused sample a text shorter than the one before would go
    // out with that one's tail. A zeroed string first (512 bytes) keeps it terminated.
    p.text() = eprosima::fastrtps::fixed_string<msg::MAX_DESCRIPTION_CHARS>();
    p.text().assign(d.text.data(), d.text.size());
    p.has_cues(d.cues.has_value());
    for (size_t c = 0; c < msg::DESCRIPTION_CUES; ++c) {
      p.cues_stated()[c] = d.cues ? d.cues->stated[c] : 0;
      p.cues_negated()[c] = d.cues ? d.cues->negated[c] : 0;
    }
  }
  return Status::ok_status();
}

Status ObservationPublisher::publish(uint32_t vehicle_id, uint64_t frame_seq, const data::ObservationFrame& frame) {
  if (auto s = to_sample(vehicle_id, frame_seq, frame, sample_); !s.ok()) return s;
  return writer_->write(sample_);
}

}  // namespace curbside::client

// ObservationPublisher::to_sample: an extractor frame becomes the IDL sample field by field, and
// what the IDL cannot carry is refused with the field named (never truncated).
#include "curbside/clients/observation_publisher.hpp"

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace curbside::client {
namespace {

struct Frame {
  std::vector<data::RoadUser> users = {{data::ObjectType::pedestrian, 7, {900, 300, 940, 420}},
                                       {data::ObjectType::motorcycle, 3, {10, 20, 30, 40}}};
  std::vector<data::ObservedDecision> votes;
  Frame() {
    // Filled here, not by a default member initializer: GCC 12 -O3 then warns maybe-uninitialized.
    data::ObservedDecision d;
    d.speed = data::SpeedDecision::increase;
    d.direction = data::DirectionDecision::right;
    votes.push_back(d);
  }
  std::vector<data::ObservedDescription> descriptions;
  std::string text = "She waits at the curb.";
  data::ObservationFrame view() {
    descriptions.resize(2);
    descriptions[0].track_id = 7;
    descriptions[0].describer_id = 4;
    descriptions[0].text = text;
    descriptions[1].track_id = 7;
    descriptions[1].describer_id = 9;
    data::CueFlags cues{};
    cues.stated[data::kCueGesture] = 1;
    cues.negated[data::kCueGaze] = 1;
    descriptions[1].cues = cues;
    data::ObservationFrame f;
    f.stamp_ns = 1'000'000'123;
    f.frame_index = 77;
    f.ego_speed_kmh = 12.0f;
    f.decisions = votes.data();
    f.n_decisions = static_cast<int>(votes.size());
    f.road_users = users.data();
    f.n_road_users = static_cast<int>(users.size());
    f.descriptions = descriptions.data();
    f.n_descriptions = static_cast<int>(descriptions.size());
    return f;
  }
};

TEST(ObservationPublisher, EveryFieldReachesTheSample) {
  Frame fr;
  msg::ObservationFrame o;
  ASSERT_TRUE(ObservationPublisher::to_sample(5, 41, fr.view(), o).ok());
  EXPECT_EQ(o.vehicle_id(), 5u);
  EXPECT_EQ(o.frame_seq(), 41u);
  EXPECT_EQ(o.source_stamp_ns(), 1'000'000'123u);
  EXPECT_EQ(o.frame_index(), 77u);
  EXPECT_TRUE(o.has_ego_speed());
  EXPECT_EQ(o.ego_speed_kmh(), 12.0f);
  ASSERT_EQ(o.decisions().size(), 1u);
  EXPECT_EQ(o.decisions()[0].speed(), msg::SPEED_INCREASE);
  EXPECT_EQ(o.decisions()[0].direction(), msg::DIRECTION_RIGHT);
  ASSERT_EQ(o.road_users().size(), 2u);
  EXPECT_EQ(o.road_users()[0].object_class(), msg::OBJECT_PEDESTRIAN);
  EXPECT_EQ(o.road_users()[1].object_class(), msg::OBJECT_MOTORCYCLE);
  EXPECT_EQ(o.road_users()[0].track_id(), 7u);
  EXPECT_EQ(o.road_users()[0].box().x2(), 940.0f);
  ASSERT_EQ(o.descriptions().size(), 2u);
  EXPECT_EQ(std::string(o.descriptions()[0].text()), "She waits at the curb.");
  EXPECT_FALSE(o.descriptions()[0].has_cues());
  EXPECT_TRUE(o.descriptions()[1].has_cues());
  EXPECT_EQ(o.descriptions()[1].cues_stated()[data::kCueGesture], 1);
  EXPECT_EQ(o.descriptions()[1].cues_negated()[data::kCueGaze], 1);
  EXPECT_EQ(o.descriptions()[1].describer_id(), 9u);

  data::ObservationFrame missing = fr.view();  // no speed, no votes: both missing
  missing.ego_speed_kmh.reset();
  missing.n_decisions = 0;
  ASSERT_TRUE(ObservationPublisher::to_sample(5, 42, missing, o).ok());
  EXPECT_FALSE(o.has_ego_speed());
  EXPECT_TRUE(o.decisions().empty());
}

// The sample is reused frame after frame: a shorter text after a longer one must go out as
// itself (the serialiser sends c_str(), so a missing terminator would send the old tail too).
TEST(ObservationPublisher, AShorterTextInAReusedSampleIsSentWithoutTheOldTail) {
  Frame fr;
  msg::ObservationFrame o;
  fr.text = "She waits at the curb, looking at the traffic, then at her phone, then at the car.";
  ASSERT_TRUE(ObservationPublisher::to_sample(5, 1, fr.view(), o).ok());
  fr.text = "She waits.";
  ASSERT_TRUE(ObservationPublisher::to_sample(5, 2, fr.view(), o).ok());
  EXPECT_STREQ(o.descriptions()[0].text().c_str(), "She waits.");
  EXPECT_EQ(o.descriptions()[0].text().size(), 10u);
  // What the wire carries: serialised and read back, the text is the short one.
  msg::ObservationFramePubSubType wire;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(wire.getSerializedSizeProvider(&o)());
  ASSERT_TRUE(wire.serialize(&o, &payload)) << "the size provider counts size(), the serialiser c_str()";
  msg::ObservationFrame back;
  ASSERT_TRUE(wire.deserialize(&payload, &back));
  EXPECT_EQ(std::string(back.descriptions()[0].text().c_str()), "She waits.");
}

TEST(ObservationPublisher, WhatTheIdlCannotCarryIsRefusedByName) {
  Frame fr;
  msg::ObservationFrame o;
  fr.text.assign(msg::MAX_DESCRIPTION_CHARS + 1, 'x');
  EXPECT_EQ(ObservationPublisher::to_sample(1, 1, fr.view(), o).message(),
            "observation.descriptions[0].text: 512 bytes, more than MAX_DESCRIPTION_CHARS = 511");
  Frame nul;
  nul.text = std::string("She waits", 9) + '\0' + "at the curb.";
  EXPECT_EQ(ObservationPublisher::to_sample(1, 1, nul.view(), o).message(),
            "observation.descriptions[0].text: a NUL byte at offset 9");
  Frame many;
  many.users.resize(msg::MAX_ROAD_USERS + 1);
  EXPECT_EQ(ObservationPublisher::to_sample(1, 1, many.view(), o).message(),
            "observation.road_users: 129 entries, more than MAX_ROAD_USERS = 128");
  Frame negative;
  negative.users[1].track_id = -4;
  EXPECT_EQ(ObservationPublisher::to_sample(1, 1, negative.view(), o).message(),
            "observation.road_users[1].track_id: -4 is negative");
}

}  // namespace
}  // namespace curbside::client

// IDL ObservationFrame -> the streaming extractor's frame: every field lands where it should, the
// views point into the record, each value the model types cannot hold is refused with a message
// naming the field, and the largest sample stays within the documented size.
#include "curbside/service/observation_translation.hpp"

#include <cmath>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include "curbside/idl/curbsidePubSubTypes.h"

namespace curbside::service {
namespace {

msg::ObservedRoadUser user(uint32_t id, msg::ObjectClass cls, float x1, float y1, float x2, float y2) {
  msg::ObservedRoadUser u;
  u.track_id(id);
  u.object_class(cls);
  u.box().x1(x1);
  u.box().y1(y1);
  u.box().x2(x2);
  u.box().y2(y2);
  return u;
}

msg::ObservationFrame sample() {
  msg::ObservationFrame f;
  f.vehicle_id(7);
  f.frame_seq(12);
  f.source_stamp_ns(1'700'000'000'000'000'000ULL);
  f.frame_index(345);
  f.has_ego_speed(true);
  f.ego_speed_kmh(31.5f);
  msg::DecisionVote v;
  v.speed(msg::SPEED_DECREASE);
  v.direction(msg::DIRECTION_LEFT);
  f.decisions().push_back(v);
  f.road_users().push_back(user(4, msg::OBJECT_PEDESTRIAN, 900, 300, 940, 420));
  f.road_users().push_back(user(9, msg::OBJECT_SEMI_TRUCK, 100, 200, 400, 500));
  msg::PedestrianDescription text;
  text.track_id(4);
  text.describer_id(2);
  text.text("She looks at the car and waits.");
  f.descriptions().push_back(text);
  msg::PedestrianDescription cues;
  cues.track_id(4);
  cues.describer_id(100);
  cues.has_cues(true);
  cues.cues_stated()[data::kCueGaze] = 1;
  cues.cues_negated()[data::kCueCommitment] = 1;
  f.descriptions().push_back(cues);
  return f;
}

class ObservationTranslation : public ::testing::Test {
 protected:
  std::string error_of(const msg::ObservationFrame& f) {
    const ObservationError e = translate_observation(f, *record_);
    FixedText<msg::MAX_MESSAGE_CHARS> t;
    describe_observation_error(e, t);
    return t.c_str();
  }
  std::unique_ptr<ObservationRecord> record_ = std::make_unique<ObservationRecord>();
  ObservationViews views_;
};

TEST_F(ObservationTranslation, EveryFieldReachesTheExtractorFrame) {
  ASSERT_EQ(translate_observation(sample(), *record_).field, ObservationField::none);
  EXPECT_EQ(record_->vehicle_id, 7u);
  EXPECT_EQ(record_->frame_seq, 12u);

  const data::ObservationFrame f = extractor_frame(*record_, views_);
  EXPECT_EQ(f.stamp_ns, 1'700'000'000'000'000'000LL);
  EXPECT_EQ(f.frame_index, 345);
  ASSERT_TRUE(f.ego_speed_kmh.has_value());
  EXPECT_EQ(*f.ego_speed_kmh, 31.5f);
  ASSERT_EQ(f.n_decisions, 1);
  EXPECT_EQ(f.decisions[0].speed, data::SpeedDecision::decrease);
  EXPECT_EQ(f.decisions[0].direction, data::DirectionDecision::left);
  ASSERT_EQ(f.n_road_users, 2);
  EXPECT_EQ(f.road_users[0].type, data::ObjectType::pedestrian);
  EXPECT_EQ(f.road_users[0].track_id, 4);
  EXPECT_EQ(f.road_users[0].box.x1, 900.0f);
  EXPECT_EQ(f.road_users[0].box.y2, 420.0f);
  EXPECT_EQ(f.road_users[1].type, data::ObjectType::semi_truck);
  ASSERT_EQ(f.n_descriptions, 2);
  EXPECT_EQ(f.descriptions[0].track_id, 4);
  EXPECT_EQ(f.descriptions[0].describer_id, 2u);
  EXPECT_EQ(f.descriptions[0].text, "She looks at the car and waits.");
  EXPECT_FALSE(f.descriptions[0].cues.has_value());
  EXPECT_TRUE(f.descriptions[1].text.empty());
  ASSERT_TRUE(f.descriptions[1].cues.has_value());
  EXPECT_EQ(f.descriptions[1].cues->stated[data::kCueGaze], 1);
  EXPECT_EQ(f.descriptions[1].cues->negated[data::kCueCommitment], 1);
  EXPECT_EQ(f.descriptions[1].cues->stated[data::kCueCommitment], 0);
}

TEST_F(ObservationTranslation, MissingSpeedAndNoVotesAreMissing) {
  msg::ObservationFrame s = sample();
  s.has_ego_speed(false);
  s.ego_speed_kmh(std::nanf(""));  // ignored without has_ego_speed
  s.decisions().clear();
  ASSERT_EQ(translate_observation(s, *record_).field, ObservationField::none);
  const data::ObservationFrame f = extractor_frame(*record_, views_);
  EXPECT_FALSE(f.ego_speed_kmh.has_value());
  EXPECT_EQ(f.n_decisions, 0);
}

TEST_F(ObservationTranslation, ANonFiniteSpeedIsLeftToTheExtractorWhichNamesIt) {
  msg::ObservationFrame s = sample();
  s.ego_speed_kmh(std::nanf(""));
  ASSERT_EQ(translate_observation(s, *record_).field, ObservationField::none);
  const data::ObservationFrame f = extractor_frame(*record_, views_);
  ASSERT_TRUE(f.ego_speed_kmh.has_value());
  EXPECT_TRUE(std::isnan(*f.ego_speed_kmh));
}

TEST_F(ObservationTranslation, ATextOfTheFullBoundIsKeptWhole) {
  msg::ObservationFrame s = sample();
  const std::string longest(static_cast<size_t>(kMaxDescriptionChars), 'w');
  s.descriptions()[0].text(longest);
  ASSERT_EQ(translate_observation(s, *record_).field, ObservationField::none);
  EXPECT_EQ(extractor_frame(*record_, views_).descriptions[0].text, longest);
}

TEST_F(ObservationTranslation, EnumValuesOutOfRangeAreNamed) {
  msg::ObservationFrame s = sample();
  s.road_users()[1].object_class(static_cast<msg::ObjectClass>(17));
  EXPECT_EQ(error_of(s), "observation.road_users[1].object_class: 17 is not an ObjectClass");
  EXPECT_EQ(record_->n_road_users, 0);  // nothing of a refused sample is kept

  s = sample();
  s.decisions()[0].speed(static_cast<msg::SpeedVote>(3));
  EXPECT_EQ(error_of(s), "observation.decisions[0].speed: 3 is not a SpeedVote");
  s = sample();
  s.decisions()[0].direction(static_cast<msg::DirectionVote>(9));
  EXPECT_EQ(error_of(s), "observation.decisions[0].direction: 9 is not a DirectionVote");
}

TEST_F(ObservationTranslation, IntegersTheModelTypesCannotHoldAreNamed) {
  msg::ObservationFrame s = sample();
  s.road_users()[0].track_id(2147483648u);
  EXPECT_EQ(error_of(s), "observation.road_users[0].track_id: 2147483648 is above 2^31 - 1");
  s = sample();
  s.descriptions()[1].track_id(4294967295u);
  EXPECT_EQ(error_of(s), "observation.descriptions[1].track_id: 4294967295 is above 2^31 - 1");
  s = sample();
  s.frame_index(9223372036854775808ULL);
  EXPECT_EQ(error_of(s), "observation.frame_index: 9223372036854775808 is above 2^63 - 1");
  s = sample();
  s.source_stamp_ns(18446744073709551615ULL);
  EXPECT_EQ(error_of(s), "observation.source_stamp_ns: 18446744073709551615 is above 2^63 - 1");
}

TEST_F(ObservationTranslation, CueFlagsMustBeZeroOrOne) {
  msg::ObservationFrame s = sample();
  s.descriptions()[1].cues_stated()[data::kCueHesitation] = 2;
  EXPECT_EQ(error_of(s), "observation.descriptions[1].cues_stated[2] (hesitation): 2, must be 0 or 1");
  s = sample();
  s.descriptions()[1].cues_negated()[data::kCueCrosswalk] = 255;
  EXPECT_EQ(error_of(s), "observation.descriptions[1].cues_negated[9] (crosswalk): 255, must be 0 or 1");
  s = sample();  // flags without has_cues are not read
  s.descriptions()[0].cues_stated()[0] = 7;
  EXPECT_EQ(error_of(s), "ok");
}

// The generated code does not check sequence bounds (shared/dds/NOTES.md); the guarded type
// support refuses such samples before decoding, and translation refuses them again.
TEST_F(ObservationTranslation, SequencesBeyondTheirBoundsAreNamed) {
  msg::ObservationFrame s = sample();
  s.decisions().resize(static_cast<size_t>(kMaxDecisionVotes) + 1);
  EXPECT_EQ(error_of(s), "observation.decisions: 9 votes, more than MAX_DECISION_VOTES = 8");
  s = sample();
  s.road_users().resize(static_cast<size_t>(kMaxRoadUsers) + 1);
  EXPECT_EQ(error_of(s), "observation.road_users: 129 entries, more than MAX_ROAD_USERS = 128");
  s = sample();
  s.descriptions().resize(static_cast<size_t>(kMaxDescriptions) + 1);
  EXPECT_EQ(error_of(s), "observation.descriptions: 65 entries, more than MAX_DESCRIPTIONS = 64");
}

TEST_F(ObservationTranslation, TheHeaderIsKeptWhenTheRestIsRefused) {
  msg::ObservationFrame s = sample();
  s.road_users()[0].object_class(static_cast<msg::ObjectClass>(11));
  ASSERT_NE(translate_observation(s, *record_).field, ObservationField::none);
  EXPECT_EQ(record_->vehicle_id, 7u);
  EXPECT_EQ(record_->frame_seq, 12u);
  EXPECT_EQ(record_->source_stamp_ns, 1'700'000'000'000'000'000ULL);
}

// docs/idl.md quotes the largest ObservationFrame: every sequence full, every text at its bound.
TEST(ObservationFrameSize, TheLargestSampleIsAboutHalfAFeatureFrame) {
  msg::ObservationFramePubSubType type;
  msg::FeatureFramePubSubType features;
  msg::ObservationFrame f = sample();
  f.decisions().resize(static_cast<size_t>(kMaxDecisionVotes));
  f.road_users().resize(static_cast<size_t>(kMaxRoadUsers));
  f.descriptions().resize(static_cast<size_t>(kMaxDescriptions));
  for (auto& d : f.descriptions()) {
    d.text(std::string(static_cast<size_t>(kMaxDescriptionChars), 'x'));
    d.has_cues(true);
  }
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  ASSERT_TRUE(type.serialize(&f, &payload));
  EXPECT_EQ(payload.length, 38'261u);
  EXPECT_LE(payload.length, type.m_typeSize);
  EXPECT_LT(2 * type.m_typeSize, features.m_typeSize + 2'000u);
}

}  // namespace
}  // namespace curbside::service
